"""Rigid dumbbell libration: linear gravity gradient, centre of mass on a Keplerian orbit.

The tether is a rigid line of inertia I about its centre of mass (CoM); its direction is the
unit vector ``u`` in the LVLH frame (x radial outward, y along-track, z orbit normal), which
rotates at the mean motion ``n`` [rad/s] about z on a circular orbit. With the linear
gravity-gradient potential

    T = 1/2 I |du/dt + n e_z × u|^2,     V = -(3/2) n^2 I (u · e_x)^2,

Lagrange's equations (derived with sympy in ``tools/derive_libration.py``; the tests check
the expressions below against that derivation) give, for the two angle sequences:

ZY sequence (``psi`` about z, then ``alpha`` about the new y), ``u = (cos a cos p,
cos a sin p, sin a)``; ``psi = atan2(u_y, u_x)`` is the in-plane angle from the local
vertical and ``alpha = asin(u_z)`` the elevation above the orbit plane. Singular only at
``alpha = ±90°`` (tether along the orbit normal)::

    psi''   = 2 (psi' + n) alpha' tan(alpha) - (3/2) n^2 sin(2 psi)
    alpha'' = -[(psi' + n)^2 + 3 n^2 cos^2(psi)] sin(alpha) cos(alpha)

YZ sequence (``alpha`` about y, then ``psi`` about the new z), ``u = (cos a cos p,
sin p, sin a cos p)``; ``psi = asin(u_y)``, ``alpha = atan2(u_z, u_x)``. Singular at
``psi = ±90°`` (tether along the velocity direction, which a tumbling tether passes every
half turn)::

    psi''   = -sin p cos p alpha'^2 + 2 n sin a cos^2 p alpha'
              - n^2 sin p cos p (3 cos^2 a - sin^2 a)
    alpha'' = 2 tan p psi' alpha' - 2 n sin a psi' - 4 n^2 sin a cos a

The planar case (alpha = 0) is the pitch equation ``psi'' + (3/2) n^2 sin 2psi = tau/I``.
The Jacobi integral per unit inertia, ``(T2 - T0 + V)/I + n^2/2``, is sequence independent:

    J = 1/2 |du/dt|_LVLH^2 + (n^2/2) (u_z^2 - 3 u_x^2)        [1/s^2],

which reduces to the planar form ``1/2 psidot^2 - (3/2) n^2 cos^2 psi`` in the orbit plane.
Eccentric orbits are handled by :mod:`webmbs.analytic.eccentric`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.special import ellipk

from webmbs import validators
from webmbs.analytic._common import callable_or_none, real_array, results_or_raise, time_grid
from webmbs.errors import InputError, SimulationError
from webmbs.results.series import Results

SEQUENCES = ("ZY", "YZ")


class SingularityError(SimulationError):
    """The angle sequence reached (a margin before) its singular attitude.

    ``partial`` holds the :class:`~webmbs.results.series.Results` up to the stop. For the YZ
    sequence this happens as ``|psi| -> 90°``, for ZY as ``|alpha| -> 90°``; integrate in
    the other sequence (convert with :func:`convert_angles`) to pass through.
    """


# Unit vector and angle conversions ----------------------------------------------------------
def unit_vector(psi: Any, alpha: Any, sequence: str = "ZY") -> np.ndarray:
    """Tether unit vector ``u`` in LVLH, shape ``(..., 3)``, from ``psi``, ``alpha`` [rad]."""
    sequence = validators.one_of("sequence", sequence, SEQUENCES)
    p = real_array("psi", psi, "rad")
    a = real_array("alpha", alpha, "rad")
    cp, sp_, ca, sa = np.cos(p), np.sin(p), np.cos(a), np.sin(a)
    if sequence == "ZY":
        return np.stack(np.broadcast_arrays(ca * cp, ca * sp_, sa), axis=-1)
    return np.stack(np.broadcast_arrays(ca * cp, sp_, sa * cp), axis=-1)


def unit_vector_rate(
    psi: Any, alpha: Any, psidot: Any, alphadot: Any, sequence: str = "ZY"
) -> np.ndarray:
    """Rate of ``u`` relative to the LVLH frame [1/s], shape ``(..., 3)``.

    ``psi``, ``alpha`` [rad] and their rates ``psidot``, ``alphadot`` [rad/s].
    """
    sequence = validators.one_of("sequence", sequence, SEQUENCES)
    p = real_array("psi", psi, "rad")
    a = real_array("alpha", alpha, "rad")
    pd = real_array("psidot", psidot, "rad/s")
    ad = real_array("alphadot", alphadot, "rad/s")
    cp, sp_, ca, sa = np.cos(p), np.sin(p), np.cos(a), np.sin(a)
    if sequence == "ZY":
        comps = (-sa * cp * ad - ca * sp_ * pd, -sa * sp_ * ad + ca * cp * pd, ca * ad)
    else:
        comps = (-sa * cp * ad - ca * sp_ * pd, cp * pd, ca * cp * ad - sa * sp_ * pd)
    return np.stack(np.broadcast_arrays(*comps), axis=-1)


@dataclass(frozen=True)
class TetherAngles:
    """Tether direction as angles of one sequence: ``psi``, ``alpha`` [rad] and their rates
    ``psidot``, ``alphadot`` [rad/s] (None when no rate was given). Scalars or arrays."""

    psi: Any
    alpha: Any
    psidot: Any = None
    alphadot: Any = None
    sequence: str = "ZY"

    def __post_init__(self) -> None:
        validators.one_of("sequence", self.sequence, SEQUENCES)
        if (self.psidot is None) != (self.alphadot is None):
            raise InputError(
                "'psidot' and 'alphadot' must both be given or both be None "
                f"(got psidot={self.psidot!r}, alphadot={self.alphadot!r})"
            )


def angles_from_unit_vector(u: Any, udot: Any = None, sequence: str = "ZY") -> TetherAngles:
    """Angles (and rates, if ``udot`` [1/s] is given) of the unit vector(s) ``u`` (``(..., 3)``,
    normalised here) in the given sequence. The rates are singular where the sequence is
    (ZY: ``u_z = ±1``; YZ: ``u_y = ±1``)."""
    sequence = validators.one_of("sequence", sequence, SEQUENCES)
    u = real_array("u", u)
    if u.shape[-1:] != (3,):
        raise InputError(f"'u' must have a last axis of length 3 (got shape {u.shape})")
    norm = np.linalg.norm(u, axis=-1, keepdims=True)
    if np.any(norm == 0.0):
        raise InputError("'u' must be non-zero")
    u = u / norm
    ux, uy, uz = u[..., 0], u[..., 1], u[..., 2]
    if sequence == "ZY":
        psi = np.arctan2(uy, ux)
        alpha = np.arctan2(uz, np.hypot(ux, uy))
    else:
        psi = np.arctan2(uy, np.hypot(ux, uz))
        alpha = np.arctan2(uz, ux)
    if udot is None:
        return TetherAngles(_plain(psi), _plain(alpha), None, None, sequence)
    ud = real_array("udot", udot, "1/s")
    if ud.shape != u.shape:
        raise InputError(f"'udot' must have the shape of 'u' {u.shape} (got shape {ud.shape})")
    udx, udy, udz = ud[..., 0], ud[..., 1], ud[..., 2]
    if sequence == "ZY":
        rho2 = ux**2 + uy**2
        psidot = (ux * udy - uy * udx) / rho2
        alphadot = udz / np.sqrt(rho2)
    else:
        rho2 = ux**2 + uz**2
        psidot = udy / np.sqrt(rho2)
        alphadot = (ux * udz - uz * udx) / rho2
    return TetherAngles(_plain(psi), _plain(alpha), _plain(psidot), _plain(alphadot), sequence)


def _plain(value: np.ndarray) -> float | np.ndarray:
    """A Python float for a 0-d result, the array otherwise."""
    return float(value) if np.ndim(value) == 0 else value


def convert_angles(angles: TetherAngles, to_sequence: str) -> TetherAngles:
    """The same tether direction (and rates) expressed in ``to_sequence``, via ``u``."""
    to_sequence = validators.one_of("to_sequence", to_sequence, SEQUENCES)
    u = unit_vector(angles.psi, angles.alpha, angles.sequence)
    udot = None
    if angles.psidot is not None:
        udot = unit_vector_rate(
            angles.psi, angles.alpha, angles.psidot, angles.alphadot, angles.sequence
        )
    return angles_from_unit_vector(u, udot, to_sequence)


# Equations of motion ------------------------------------------------------------------------
def pitch_rhs(
    t: float,
    y: Any,
    n: float,
    angular_acceleration: Callable[[float, np.ndarray], Any] | None = None,
) -> np.ndarray:
    """Planar pitch ``psi'' = -(3/2) n^2 sin 2psi + tau/I``; ``y = (psi, psidot)`` [rad,
    rad/s], shape ``(2,)`` or ``(2, k)``; ``angular_acceleration(t, y)`` = tau/I [rad/s^2]."""
    psi, psidot = np.asarray(y, dtype=float)
    extra = 0.0 if angular_acceleration is None else angular_acceleration(t, y)
    psi_dd = -1.5 * n**2 * np.sin(2.0 * psi) + extra
    return np.array(np.broadcast_arrays(psidot, psi_dd))


def libration_rhs(t: float, y: Any, n: float, sequence: str = "ZY") -> np.ndarray:
    """3-D libration rhs for ``y = (psi, alpha, psidot, alphadot)`` [rad, rad, rad/s, rad/s]
    (shape ``(4,)`` or ``(4, k)``) at mean motion ``n`` [rad/s]; equations in the module
    docstring. ``t`` [s] is unused (autonomous)."""
    p, a, pd, ad = np.asarray(y, dtype=float)
    cp, sp_, ca, sa = np.cos(p), np.sin(p), np.cos(a), np.sin(a)
    n2 = n * n
    if sequence == "ZY":
        w = pd + n
        psi_dd = 2.0 * w * ad * sa / ca - 3.0 * n2 * sp_ * cp
        alpha_dd = -(w * w + 3.0 * n2 * cp * cp) * sa * ca
    elif sequence == "YZ":
        psi_dd = (
            -sp_ * cp * ad * ad
            + 2.0 * n * sa * cp * cp * ad
            - n2 * sp_ * cp * (3.0 * ca * ca - sa * sa)
        )
        alpha_dd = 2.0 * sp_ / cp * pd * ad - 2.0 * n * sa * pd - 4.0 * n2 * sa * ca
    else:
        raise InputError(f"'sequence' must be one of {list(SEQUENCES)} (got {sequence!r})")
    return np.array(np.broadcast_arrays(pd, ad, psi_dd, alpha_dd))


# Conserved quantity -------------------------------------------------------------------------
def jacobi_planar(psi: Any, psidot: Any, n: float) -> np.ndarray:
    """Planar Jacobi integral per unit inertia ``1/2 psidot^2 - (3/2) n^2 cos^2 psi`` [1/s^2].

    Zero on the separatrix; the tether tumbles when it is positive."""
    n = validators.positive("n", n, "rad/s")
    psi = real_array("psi", psi, "rad")
    psidot = real_array("psidot", psidot, "rad/s")
    return 0.5 * psidot**2 - 1.5 * n**2 * np.cos(psi) ** 2


def jacobi_integral(
    psi: Any, alpha: Any, psidot: Any, alphadot: Any, n: float, sequence: str = "ZY"
) -> np.ndarray:
    """3-D Jacobi integral per unit inertia ``(T2 - T0 + V)/I + n^2/2`` [1/s^2].

    Equals ``1/2 |du/dt|^2 + (n^2/2)(u_z^2 - 3 u_x^2)`` (rates relative to LVLH), the same
    number in either sequence, and :func:`jacobi_planar` when alpha = 0."""
    n = validators.positive("n", n, "rad/s")
    u = unit_vector(psi, alpha, sequence)
    udot = unit_vector_rate(psi, alpha, psidot, alphadot, sequence)
    return 0.5 * np.sum(udot**2, axis=-1) + 0.5 * n**2 * (u[..., 2] ** 2 - 3.0 * u[..., 0] ** 2)


# Periods ------------------------------------------------------------------------------------
def small_libration_period(n: float) -> float:
    """Small-amplitude in-plane (pitch) libration period ``2 pi / (sqrt(3) n)`` [s];
    ``n`` [rad/s] mean motion."""
    n = validators.positive("n", n, "rad/s")
    return 2.0 * math.pi / (math.sqrt(3.0) * n)


def large_libration_period(n: float, psi0: float) -> float:
    """In-plane libration period [s] from rest at amplitude ``psi0`` [rad] (|psi0| < pi/2):
    ``4 K(k) / (sqrt(3) n)`` with ``k = sin psi0`` (scipy's ``ellipk`` takes ``m = k^2``)."""
    n = validators.positive("n", n, "rad/s")
    psi0 = validators.in_range(
        "psi0", psi0, -math.pi / 2, math.pi / 2, "rad", low_open=True, high_open=True
    )
    return 4.0 * float(ellipk(math.sin(psi0) ** 2)) / (math.sqrt(3.0) * n)


def out_of_plane_period(n: float) -> float:
    """Small-amplitude out-of-plane (roll) libration period ``pi / n`` [s] (frequency 2n)."""
    n = validators.positive("n", n, "rad/s")
    return math.pi / n


# Integration --------------------------------------------------------------------------------
def integrate_pitch(
    n: float,
    psi0: float,
    psidot0: float,
    t_eval: Any,
    torque: Callable[[float, np.ndarray], Any] | None = None,
    inertia: float | None = None,
    rtol: float = 1e-12,
) -> Results:
    """Planar pitch libration ``psi'' + (3/2) n^2 sin 2psi = tau/I`` on a circular orbit.

    ``n`` [rad/s]; ``psi0`` [rad], ``psidot0`` [rad/s] at ``t_eval[0]``; ``t_eval`` [s];
    ``torque(t, (psi, psidot))`` [N m] with ``inertia`` [kg m^2] (required with a torque).
    Returns Results with ``psi``, ``psidot`` and ``jacobi`` (:func:`jacobi_planar`; constant
    without torque). DOP853 at ``rtol``, ``atol = rtol * (1, n)``.
    """
    n = validators.positive("n", n, "rad/s")
    y0 = np.array(
        [validators.real("psi0", psi0, "rad"), validators.real("psidot0", psidot0, "rad/s")]
    )
    t = time_grid("t_eval", t_eval)
    torque = callable_or_none("torque", torque)
    rtol = validators.positive("rtol", rtol)
    accel = None
    if torque is not None:
        if inertia is None:
            raise InputError("'inertia' must be given with a torque [kg m^2] (got None)")
        inertia = validators.positive("inertia", inertia, "kg m^2")

        def accel(tt: float, yy: np.ndarray, _inertia: float = inertia) -> Any:
            return np.asarray(torque(tt, yy), dtype=float) / _inertia

    sol = solve_ivp(
        pitch_rhs,
        (t[0], t[-1]),
        y0,
        method="DOP853",
        t_eval=t,
        rtol=rtol,
        atol=rtol * np.array([1.0, n]),
        args=(n, accel),
    )
    entries = {
        "psi": (sol.y[0], "rad", "in-plane tether angle from the local vertical", ("time",)),
        "psidot": (sol.y[1], "rad/s", "pitch rate relative to LVLH", ("time",)),
        "jacobi": (
            jacobi_planar(sol.y[0], sol.y[1], n),
            "1/s^2",
            "planar Jacobi integral per unit inertia",
            ("time",),
        ),
    }
    metadata = {
        "model": "rigid dumbbell pitch, linear gravity gradient, circular orbit",
        "n": n,
        "inertia": inertia,
        "torque": torque is not None,
        "integrator": "scipy solve_ivp DOP853",
        "rtol": rtol,
    }
    return results_or_raise(sol, entries, metadata, "pitch")


def solve_angles(
    rhs: Callable[..., np.ndarray],
    t: np.ndarray,
    y0: np.ndarray,
    n: float,
    rtol: float,
    args: tuple[Any, ...],
    singular_index: int,
    margin: float,
) -> Any:
    """DOP853 on a state (psi, alpha, psidot, alphadot) that stops where the cosine of
    ``y[singular_index]`` falls to ``margin`` (the singular attitude of the sequence)."""

    def near_singularity(_t: float, y: np.ndarray, *_args: Any) -> float:
        return math.cos(y[singular_index]) - margin

    near_singularity.terminal = True  # type: ignore[attr-defined]
    return solve_ivp(
        rhs,
        (t[0], t[-1]),
        y0,
        method="DOP853",
        t_eval=t,
        rtol=rtol,
        atol=rtol * np.array([1.0, 1.0, n, n]),
        args=args,
        events=near_singularity,
    )


def angles_results_or_raise(
    sol: Any,
    entries: Mapping[str, tuple[np.ndarray, str, str, tuple[str, ...]]],
    metadata: Mapping[str, Any],
    what: str,
    sequence: str,
    singular_name: str,
    margin: float,
    hint: str = "",
) -> Results:
    """Results of :func:`solve_angles`, or SingularityError (partial results attached) if
    it stopped at the singular attitude; other failures as :func:`results_or_raise`."""
    if sol.status == 1:
        t_stop = float(sol.t_events[0][0])
        message = (
            f"{sequence} sequence reached cos({singular_name}) = {margin:g} at t = {t_stop:g} s "
            f"(singular at |{singular_name}| = 90 deg){hint}"
        )
        results = Results.from_arrays(sol.t, entries, metadata, f"stopped: {message}")
        raise SingularityError(message, partial=results)
    return results_or_raise(sol, entries, metadata, what)


def initial_angles(psi0: float, alpha0: float, psidot0: float, alphadot0: float) -> np.ndarray:
    """The validated initial state ``(psi, alpha, psidot, alphadot)`` [rad, rad, rad/s, rad/s]."""
    return np.array(
        [
            validators.real("psi0", psi0, "rad"),
            validators.real("alpha0", alpha0, "rad"),
            validators.real("psidot0", psidot0, "rad/s"),
            validators.real("alphadot0", alphadot0, "rad/s"),
        ]
    )


def check_margin(singularity_margin: float) -> float:
    """``singularity_margin`` in (0, 1): the smallest cosine of the singular angle allowed."""
    return validators.in_range(
        "singularity_margin", singularity_margin, 0.0, 1.0, low_open=True, high_open=True
    )


def integrate_libration(
    n: float,
    psi0: float,
    alpha0: float,
    psidot0: float,
    alphadot0: float,
    t_eval: Any,
    sequence: str = "ZY",
    rtol: float = 1e-12,
    singularity_margin: float = 1e-3,
) -> Results:
    """3-D rigid-dumbbell libration on a circular orbit in the ZY or YZ sequence.

    ``n`` [rad/s]; initial angles ``psi0``, ``alpha0`` [rad] and rates ``psidot0``,
    ``alphadot0`` [rad/s] at ``t_eval[0]``, all in ``sequence``; ``t_eval`` [s]. DOP853 at
    ``rtol``, ``atol = rtol * (1, 1, n, n)``.

    Returns Results with ``psi``, ``alpha`` [rad], ``psidot``, ``alphadot`` [rad/s],
    ``jacobi`` [1/s^2] (:func:`jacobi_integral`) and ``u`` (LVLH unit vector, axes
    ``("time", "xyz")``). Raises :class:`SingularityError` (partial results attached) when
    the cosine of the singular angle falls below ``singularity_margin``: ``cos psi`` for YZ
    (tether near the along-track direction), ``cos alpha`` for ZY (near the orbit normal).
    """
    n = validators.positive("n", n, "rad/s")
    sequence = validators.one_of("sequence", sequence, SEQUENCES)
    y0 = initial_angles(psi0, alpha0, psidot0, alphadot0)
    t = time_grid("t_eval", t_eval)
    rtol = validators.positive("rtol", rtol)
    margin = check_margin(singularity_margin)
    singular_index = 0 if sequence == "YZ" else 1
    singular_name = "psi" if sequence == "YZ" else "alpha"
    if math.cos(y0[singular_index]) <= margin:
        raise InputError(
            f"'{singular_name}0' must keep cos({singular_name}0) > {margin!r} in the {sequence} "
            f"sequence (got {y0[singular_index]!r} rad); use the other sequence"
        )

    sol = solve_angles(libration_rhs, t, y0, n, rtol, (n, sequence), singular_index, margin)
    metadata = {
        "model": "rigid dumbbell 3-D libration, linear gravity gradient, circular orbit",
        "n": n,
        "sequence": sequence,
        "integrator": "scipy solve_ivp DOP853",
        "rtol": rtol,
        "singularity_margin": margin,
    }
    return angles_results_or_raise(
        sol,
        _libration_entries(sol.y, n, sequence),
        metadata,
        "libration",
        sequence,
        singular_name,
        margin,
        "; integrate in the other sequence",
    )


def _libration_entries(
    y: np.ndarray, n: float, sequence: str
) -> dict[str, tuple[np.ndarray, str, str, tuple[str, ...]]]:
    """The labelled series of :func:`integrate_libration` from the state history ``y``."""
    psi, alpha, psidot, alphadot = y
    return {
        "psi": (psi, "rad", f"in-plane angle ({sequence} sequence)", ("time",)),
        "alpha": (alpha, "rad", f"out-of-plane angle ({sequence} sequence)", ("time",)),
        "psidot": (psidot, "rad/s", "rate of psi relative to LVLH", ("time",)),
        "alphadot": (alphadot, "rad/s", "rate of alpha relative to LVLH", ("time",)),
        "jacobi": (
            jacobi_integral(psi, alpha, psidot, alphadot, n, sequence),
            "1/s^2",
            "Jacobi integral per unit inertia (T2 - T0 + V)/I + n^2/2",
            ("time",),
        ),
        "u": (
            unit_vector(psi, alpha, sequence).reshape(-1, 3),
            "1",
            "tether unit vector in LVLH (x radial, y along-track, z normal)",
            ("time", "xyz"),
        ),
    }
