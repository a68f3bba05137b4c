"""Deployment and retrieval: a dumbbell whose length l(t) is prescribed, on a circular orbit.

A massless tether of length ``l`` joins two end masses of reduced mass ``m`` (equivalently a
dumbbell of inertia ``m l^2``). The relative position is ``r = l u`` with ``u`` the ZY unit
vector of :mod:`~webmbs.analytic.libration` in the LVLH frame (x radial, y along-track, z
orbit normal; ``psi`` from the local vertical, positive along the orbital motion; ``alpha``
the elevation toward +z). With the linear gravity gradient

    T = 1/2 m |d/dt (l u) + n e_z × (l u)|^2,     V = 1/2 m n^2 l^2 (1 - 3 u_x^2),

(``V`` is the tidal potential; the rotating-frame Hill form ``-(3/2) n^2 x^2 + (1/2) n^2 z^2``
is ``T0 - V``, the centrifugal part being in T here), Lagrange's equations (derived with sympy
in ``tools/derive_deployment.py``; the tests check these against it) are::

    psi''   = -2 (l'/l)(psi' + n) + 2 (psi' + n) alpha' tan(alpha) - (3/2) n^2 sin(2 psi)
    alpha'' = -2 (l'/l) alpha' - [(psi' + n)^2 + 3 n^2 cos^2(psi)] sin(alpha) cos(alpha)
    T/m     = l [alpha'^2 + (psi' + n)^2 cos^2(alpha) + n^2 (3 cos^2(psi) cos^2(alpha) - 1)] - l''

The length is an input (a profile record with ``length``, ``rate`` and ``acceleration``); the
tension ``T`` [N] needed to follow it is an output (negative: the tether would have to push).
In the plane the angle equation is the torque balance

    d/dt [m l^2 (psi' + n)] = -(3/2) m n^2 l^2 sin(2 psi).

With ``l' = c n l`` (:class:`ExponentialLength`) the in-plane angle has the steady value
``sin 2psi = -4c/3`` (:func:`exponential_deployment_angle`; none for ``|c| > 3/4``). About it
the Coriolis term ``-2 c n psi'`` damps libration while paying out (c > 0) and amplifies it
while reeling in (c < 0): to first order the amplitude scales as ``1/l``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from webmbs import validators
from webmbs.analytic._common import real_array, time_grid
from webmbs.analytic.libration import (
    angles_results_or_raise,
    check_margin,
    initial_angles,
    solve_angles,
)
from webmbs.errors import InputError
from webmbs.model.profiles import (  # noqa: F401  (re-exported: the reference's profiles)
    ConstantRate,
    ExponentialLength,
    LengthFunction,
    LengthProfile,
    QuinticLength,
    _plain,
)
from webmbs.results.series import Results


# Closed forms -------------------------------------------------------------------------------
def exponential_deployment_angle(c: float) -> float:
    """Steady in-plane angle [rad] for ``l' = c n l``: ``psi = asin(-4c/3) / 2``.

    The stable branch (``|psi| <= 45°``): trailing (psi < 0) while deploying, leading while
    retrieving. Raises InputError for ``|c| > 3/4``, where no steady angle exists (the
    Coriolis torque exceeds the largest gravity-gradient torque)."""
    c = validators.real("c", c)
    if abs(c) > 0.75:
        raise InputError(
            f"'c' must satisfy |c| <= 3/4 for a steady deployment angle (sin 2psi = -4c/3) "
            f"(got {c!r})"
        )
    return 0.5 * math.asin(-4.0 * c / 3.0)


def spin_rate_with_length(l0: float, omega0: float, l: Any) -> Any:  # noqa: E741 (l: length, as in the equations)
    """Absolute spin rate [rad/s] ``omega0 (l0 / l)^2`` of a spinning tether reeled from
    ``l0`` to ``l`` [m] without torque (``I(l) omega`` conserved, ``I = m l^2``).

    The orbital gravity gradient is neglected: valid for ``omega >> n`` (its torque then
    averages out over a turn); paying out spins down, reeling in spins up."""
    l0 = validators.positive("l0", l0, "m")
    omega0 = validators.real("omega0", omega0, "rad/s")
    arr = real_array("l", l, "m")
    if np.any(arr <= 0.0):
        raise InputError(f"'l' must be > 0 [m] (got {validators.short_repr(arr)})")
    return _plain(omega0 * (l0 / arr) ** 2)


# Equations of motion ------------------------------------------------------------------------
def deployment_rhs(t: float, y: Any, n: float, profile: LengthProfile) -> np.ndarray:
    """rhs for ``y = (psi, alpha, psidot, alphadot)`` [rad, rad, rad/s, rad/s] (shape ``(4,)``
    or ``(4, k)``) with the length ``profile``; equations in the module docstring."""
    p, a, pd, ad = np.asarray(y, dtype=float)
    ratio = np.asarray(profile.rate(t)) / np.asarray(profile.length(t))
    w = pd + n
    cp, sa, ca = np.cos(p), np.sin(a), np.cos(a)
    psi_dd = -2.0 * ratio * w + 2.0 * w * ad * sa / ca - 1.5 * n * n * np.sin(2.0 * p)
    alpha_dd = -2.0 * ratio * ad - (w * w + 3.0 * n * n * cp * cp) * sa * ca
    return np.array(np.broadcast_arrays(pd, ad, psi_dd, alpha_dd))


def deployment_tension(
    psi: Any,
    alpha: Any,
    psidot: Any,
    alphadot: Any,
    length: Any,
    acceleration: Any,
    n: float,
    mass: float,
) -> Any:
    """Tension [N] needed to follow the length profile (from the l equation):
    ``m (l [alpha'^2 + (psi'+n)^2 cos^2 alpha + n^2 (3 cos^2 psi cos^2 alpha - 1)] - l'')``."""
    ca2 = np.cos(alpha) ** 2
    spin2 = alphadot**2 + (psidot + n) ** 2 * ca2
    gradient = n * n * (3.0 * np.cos(psi) ** 2 * ca2 - 1.0)
    return mass * (length * (spin2 + gradient) - acceleration)


# Integration --------------------------------------------------------------------------------
def integrate_deployment(
    n: float,
    psi0: float,
    psidot0: float,
    t_eval: Any,
    length: LengthProfile | str = "exponential",
    *,
    c: float | None = None,
    length0: float | None = None,
    alpha0: float = 0.0,
    alphadot0: float = 0.0,
    mass: float = 1.0,
    rtol: float = 1e-12,
    singularity_margin: float = 1e-3,
) -> Results:
    """Attitude of a dumbbell with prescribed length on a circular orbit (ZY angles).

    ``n`` [rad/s]; ``psi0`` [rad], ``psidot0`` [rad/s] (and ``alpha0``, ``alphadot0`` for
    out-of-plane motion) at ``t_eval[0]``; ``t_eval`` [s]. ``length`` is a profile record
    (:class:`QuinticLength`, :class:`ExponentialLength` or any object with ``length``,
    ``rate``, ``acceleration``), or ``"exponential"`` with ``c`` and ``length0`` [m] (then
    ``l = length0 exp(c n (t - t_eval[0]))``). ``mass`` [kg] is the reduced mass; it only
    scales the tension and angular momentum (at 1 they are per unit mass).

    Returns Results with ``psi``, ``alpha`` [rad], ``psidot``, ``alphadot`` [rad/s],
    ``length`` [m], ``length_rate`` [m/s], ``length_acceleration`` [m/s^2], ``tension`` [N],
    ``angular_momentum`` (z component ``m l^2 cos^2(alpha) (psi' + n)`` [kg m^2/s]) and
    ``gravity_gradient_torque`` (its rate, ``-(3/2) m n^2 l^2 cos^2(alpha) sin 2psi``
    [N m]). DOP853 at ``rtol``, ``atol = rtol * (1, 1, n, n)``. Raises
    :class:`~webmbs.analytic.libration.SingularityError` near ``|alpha| = 90°``.
    """
    n = validators.positive("n", n, "rad/s")
    y0 = initial_angles(psi0, alpha0, psidot0, alphadot0)
    t = time_grid("t_eval", t_eval)
    mass = validators.positive("mass", mass, "kg")
    rtol = validators.positive("rtol", rtol)
    margin = check_margin(singularity_margin)
    profile = _profile(length, c, length0, n, float(t[0]))
    lengths = real_array("length", profile.length(t), "m")
    if np.any(lengths <= 0.0):
        raise InputError(
            f"'length' must be > 0 [m] over t_eval (got {validators.short_repr(lengths)})"
        )
    if math.cos(y0[1]) <= margin:
        raise InputError(f"'alpha0' must keep cos(alpha0) > {margin!r} (got {y0[1]!r} rad)")

    sol = solve_angles(deployment_rhs, t, y0, n, rtol, (n, profile), 1, margin)
    metadata = {
        "model": "variable-length dumbbell, linear gravity gradient, circular orbit (ZY)",
        "n": n,
        "mass": mass,
        "length_profile": repr(profile),
        "integrator": "scipy solve_ivp DOP853",
        "rtol": rtol,
        "singularity_margin": margin,
    }
    entries = _deployment_entries(sol, profile, n, mass)
    return angles_results_or_raise(sol, entries, metadata, "deployment", "ZY", "alpha", margin)


def _deployment_entries(
    sol: Any, profile: LengthProfile, n: float, mass: float
) -> dict[str, tuple[np.ndarray, str, str, tuple[str, ...]]]:
    """The labelled series of :func:`integrate_deployment` from the solution ``sol``."""
    psi, alpha, psidot, alphadot = sol.y
    lv = np.asarray(profile.length(sol.t), dtype=float)
    ldot = np.asarray(profile.rate(sol.t), dtype=float)
    lddot = np.asarray(profile.acceleration(sol.t), dtype=float)
    ca2 = np.cos(alpha) ** 2
    return {
        "psi": (psi, "rad", "in-plane angle from the local vertical (ZY)", ("time",)),
        "alpha": (alpha, "rad", "out-of-plane angle (ZY)", ("time",)),
        "psidot": (psidot, "rad/s", "rate of psi relative to LVLH", ("time",)),
        "alphadot": (alphadot, "rad/s", "rate of alpha relative to LVLH", ("time",)),
        "length": (lv, "m", "prescribed tether length", ("time",)),
        "length_rate": (ldot, "m/s", "prescribed length rate", ("time",)),
        "length_acceleration": (lddot, "m/s^2", "prescribed length acceleration", ("time",)),
        "tension": (
            deployment_tension(psi, alpha, psidot, alphadot, lv, lddot, n, mass),
            "N",
            "tether tension needed to follow the length profile",
            ("time",),
        ),
        "angular_momentum": (
            mass * lv**2 * ca2 * (psidot + n),
            "kg m^2/s",
            "angular momentum about the orbit normal, m l^2 cos^2(alpha) (psi' + n)",
            ("time",),
        ),
        "gravity_gradient_torque": (
            -1.5 * mass * n**2 * lv**2 * ca2 * np.sin(2.0 * psi),
            "N m",
            "gravity-gradient torque about the orbit normal (rate of angular_momentum)",
            ("time",),
        ),
    }


def _profile(
    length: Any, c: float | None, length0: float | None, n: float, t0: float
) -> LengthProfile:
    """The length profile record from ``integrate_deployment``'s arguments."""
    if isinstance(length, str):
        validators.one_of("length", length, ("exponential",))
        if c is None or length0 is None:
            raise InputError(
                "'c' and 'length0' must be given with length='exponential' "
                f"(got c={c!r}, length0={length0!r})"
            )
        return ExponentialLength(length0, c, n, t0)
    if c is not None or length0 is not None:
        raise InputError(
            f"'c' and 'length0' apply only to length='exponential' (got c={c!r}, "
            f"length0={length0!r} with a profile record)"
        )
    missing = [
        name
        for name in ("length", "rate", "acceleration")
        if not callable(getattr(length, name, None))
    ]
    if missing:
        raise InputError(
            "'length' must be 'exponential' or a profile with length(t), rate(t) and "
            f"acceleration(t) methods (got {type(length).__name__} missing {missing})"
        )
    return length
