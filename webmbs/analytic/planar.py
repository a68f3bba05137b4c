"""Rigid planar tether: point masses on a straight line, orbiting a point-mass Earth.

The model is the in-plane reference for the Exudyn tether models. Gravity is exact
point-mass gravity, ``V = -Σ mu m_i / |r_i|``, so the orbit-attitude coupling that the
linear gravity-gradient model drops is kept.

Coordinates (all in the orbit plane):

- ``R`` [m], ``theta`` [rad]: polar coordinates of the centre of mass (CoM) in the inertial
  orbit plane, ``theta`` measured in the direction of orbital motion;
- ``psi`` [rad]: angle of the tether line from the local vertical (the outward radial
  direction of the CoM), positive in the direction of orbital motion. In the LVLH frame
  (x radial outward, y along-track) the unit vector of the line is
  ``u = (cos psi, sin psi, 0)``, so ``psi = atan2(u_y, u_x)``. Point ``i`` sits at
  ``s_i u`` from the CoM (``s_i`` its signed offset along the line).

Because ``Σ m_i s_i = 0`` the kinetic energy separates,

    T = 1/2 M (Rdot^2 + R^2 thetadot^2) + 1/2 I (thetadot + psidot)^2,

and ``|r_i|^2 = R^2 + s_i^2 + 2 R s_i cos psi`` makes ``V = V(R, psi)``. With
``phi = theta + psi`` the absolute (inertial) tether angle and ``tau`` an external torque
on it [N m], Lagrange's equations (generalised forces ``Q_theta = Q_psi = tau``) give

    R''     = R thetadot^2 - V_R / M
    I phi'' = tau - V_psi
    M R^2 theta'' + 2 M R Rdot thetadot = V_psi     (so d/dt H = tau)

with ``H = M R^2 thetadot + I (thetadot + psidot)`` the angular momentum about Earth's
centre. Energy ``E = T + V`` changes as ``dE/dt = tau (thetadot + psidot)``. The
derivation is repeated with sympy, from the particle kinetic energy, in
``tools/derive_planar.py``; the tests compare it with :func:`planar_rhs`.

State vector order, used throughout: ``(R, theta, psi, Rdot, thetadot, psidot)`` in
``[m, rad, rad, m/s, rad/s, rad/s]``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from webmbs import validators
from webmbs.analytic._common import (
    MU_EARTH,
    callable_or_none,
    real_array,
    results_or_raise,
    state_vector,
    time_grid,
)
from webmbs.errors import InputError
from webmbs.results.series import Results

Torque = Callable[[float, np.ndarray], Any]
"""``tau(t, state) -> torque [N m]`` on the absolute tether angle; ``state`` as in
:data:`STATE_NAMES` (shape ``(6,)``, or ``(6, k)`` when the rhs is called on k states)."""

STATE_NAMES = ("R", "theta", "psi", "Rdot", "thetadot", "psidot")
STATE_UNITS = ("m", "rad", "rad", "m/s", "rad/s", "rad/s")
_STATE_DESCRIPTIONS = (
    "distance of the centre of mass from Earth's centre",
    "polar angle of the centre of mass in the inertial orbit plane",
    "tether angle from the local vertical, positive along the orbital motion",
    "radial velocity of the centre of mass",
    "orbital angular rate of the centre of mass",
    "tether angular rate relative to the LVLH frame",
)


@dataclass(frozen=True)
class RigidLineBody:
    """Point masses fixed on a rigid massless line, moving in the orbit plane.

    ``masses`` [kg] and ``positions`` [m] (coordinates along the line, any origin) give
    the points; the derived fields are computed here: ``total_mass`` M [kg],
    ``com_position`` [m] (same origin as ``positions``), ``offsets`` s_i [m] from the CoM
    (``Σ m_i s_i = 0``; positive s points along ``u``, i.e. radially outward at psi = 0)
    and ``inertia`` I = Σ m_i s_i^2 [kg m^2] about the CoM. ``mu`` [m^3/s^2] is the
    gravitational parameter of the central body.
    """

    masses: tuple[float, ...]
    positions: tuple[float, ...]
    mu: float = MU_EARTH
    total_mass: float = field(init=False)
    com_position: float = field(init=False)
    offsets: tuple[float, ...] = field(init=False)
    inertia: float = field(init=False)

    def __post_init__(self) -> None:
        masses = _float_tuple("masses", self.masses, "kg")
        positions = _float_tuple("positions", self.positions, "m")
        for i, m in enumerate(masses):
            validators.positive(f"masses[{i}]", m, "kg")
        if len(masses) < 2:
            raise InputError(f"'masses' must hold at least 2 points (got {len(masses)})")
        if len(positions) != len(masses):
            raise InputError(
                f"'positions' must have one entry per mass ({len(masses)}) (got {len(positions)})"
            )
        mu = validators.positive("mu", self.mu, "m^3/s^2")
        m = np.array(masses)
        x = np.array(positions)
        total = float(m.sum())
        com = float(m @ x / total)
        s = x - com
        inertia = float(m @ s**2)
        if inertia <= 0.0:
            raise InputError(f"'positions' must not all coincide [m] (got {positions})")
        object.__setattr__(self, "masses", masses)
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "total_mass", total)
        object.__setattr__(self, "com_position", com)
        object.__setattr__(self, "offsets", tuple(float(v) for v in s))
        object.__setattr__(self, "inertia", inertia)

    @classmethod
    def dumbbell(cls, m1: float, m2: float, length: float, mu: float = MU_EARTH) -> RigidLineBody:
        """Two masses ``m1``, ``m2`` [kg] a distance ``length`` [m] apart.

        ``m1`` sits at position 0 and ``m2`` at ``length``, so at psi = 0 ``m1`` is the
        lower (Earth-side) mass and ``m2`` the upper one.
        """
        length = validators.positive("length", length, "m")
        return cls(masses=(m1, m2), positions=(0.0, length), mu=mu)

    @classmethod
    def through_points(
        cls, masses: Sequence[float], points: Any, mu: float = MU_EARTH
    ) -> RigidLineBody:
        """Masses [kg] at 3-D ``points`` [m] on a line (e.g. a simulated chain's initial
        nodes), the first point first; positions are the distances from it."""
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise InputError(f"'points' must have shape (k, 3) [m] (got {pts.shape})")
        along = np.linalg.norm(pts - pts[0], axis=1)
        return cls(masses=tuple(float(m) for m in masses), positions=tuple(along), mu=mu)

    @property
    def length(self) -> float:
        """Distance between the outermost points [m]."""
        return max(self.positions) - min(self.positions)


def _float_tuple(name: str, value: Any, unit: str) -> tuple[float, ...]:
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)):
        raise InputError(
            f"'{name}' must be a sequence of numbers [{unit}] (got {type(value).__name__} "
            f"{value!r})"
        )
    return tuple(validators.real(f"{name}[{i}]", v, unit) for i, v in enumerate(value))


# Potential ---------------------------------------------------------------------------------
def _point_terms(body: RigidLineBody, R: Any, psi: Any):
    """``R``, ``psi`` broadcast together, and per-point masses, offsets, distances d_i and
    ``R^2 - d_i^2`` with a leading point axis."""
    R, psi = np.broadcast_arrays(np.asarray(R, dtype=float), np.asarray(psi, dtype=float))
    shape = (-1,) + (1,) * np.ndim(R)
    m = np.asarray(body.masses).reshape(shape)
    s = np.asarray(body.offsets).reshape(shape)
    delta = -(s * s + 2.0 * R * s * np.cos(psi))  # R^2 - d_i^2, computed without cancellation
    d = np.sqrt(R * R - delta)
    return R, psi, m, s, d, delta


def planar_potential(body: RigidLineBody, R: Any, psi: Any) -> np.ndarray:
    """Exact point-mass gravitational potential energy ``V = -Σ mu m_i / |r_i|`` [J].

    ``R`` [m] CoM distance, ``psi`` [rad] tether angle from the local vertical; arrays
    broadcast. The small attitude-dependent part is summed separately from ``-mu M / R``
    (``1/d - 1/R`` computed without cancellation) to keep its digits.
    """
    R, _psi, m, _s, d, delta = _point_terms(body, R, psi)
    correction = np.sum(m * delta / ((R + d) * R * d), axis=0)  # Σ m_i (1/d_i - 1/R)
    return -body.mu * (body.total_mass / R + correction)


def planar_potential_gradient(
    body: RigidLineBody, R: Any, psi: Any
) -> tuple[np.ndarray, np.ndarray]:
    """Partial derivatives ``(dV/dR [N], dV/dpsi [N m])`` of :func:`planar_potential`.

    ``dV/dpsi = -mu R sin psi Σ m_i s_i / d_i^3``; since ``Σ m_i s_i = 0`` this is evaluated
    as ``Σ m_i s_i (1/d_i^3 - 1/R^3)`` with the difference formed without cancellation.
    """
    R, psi, m, s, d, delta = _point_terms(body, R, psi)
    d3 = d**3
    dV_dR = body.mu * np.sum(m * (R + s * np.cos(psi)) / d3, axis=0)
    # 1/d^3 - 1/R^3 = (R^3 - d^3)/(R^3 d^3), R^3 - d^3 = delta (R^2 + R d + d^2)/(R + d)
    inv_d3_minus = delta * (R * R + R * d + d * d) / ((R + d) * R**3 * d3)
    dV_dpsi = -body.mu * R * np.sin(psi) * np.sum(m * s * inv_d3_minus, axis=0)
    return dV_dR, dV_dpsi


# Equations of motion -----------------------------------------------------------------------
def planar_rhs(t: float, y: Any, body: RigidLineBody, torque: Torque | None = None) -> np.ndarray:
    """Time derivative of the state ``(R, theta, psi, Rdot, thetadot, psidot)``.

    ``t`` [s]; ``y`` of shape ``(6,)`` or ``(6, k)`` (k states at once, vectorised);
    ``torque(t, y)`` [N m] on the absolute tether angle, or None. Returns the same shape
    as ``y``: ``(Rdot, thetadot, psidot, R'', theta'', psi'')`` in SI units.
    """
    y = np.asarray(y, dtype=float)
    R, _theta, psi, Rdot, thetadot, psidot = y
    dV_dR, dV_dpsi = planar_potential_gradient(body, R, psi)
    M = body.total_mass
    tau = 0.0 if torque is None else np.asarray(torque(t, y), dtype=float)
    R_dd = R * thetadot**2 - dV_dR / M
    theta_dd = (dV_dpsi - 2.0 * M * R * Rdot * thetadot) / (M * R**2)
    phi_dd = (tau - dV_dpsi) / body.inertia
    psi_dd = phi_dd - theta_dd
    return np.array(np.broadcast_arrays(Rdot, thetadot, psidot, R_dd, theta_dd, psi_dd))


def planar_energy(body: RigidLineBody, y: Any) -> np.ndarray:
    """Total energy ``T + V`` [J] of the state(s) ``y`` (shape ``(6,)`` or ``(6, k)``)."""
    y = np.asarray(y, dtype=float)
    R, _theta, psi, Rdot, thetadot, psidot = y
    kinetic = (
        0.5 * body.total_mass * (Rdot**2 + (R * thetadot) ** 2)
        + 0.5 * body.inertia * (thetadot + psidot) ** 2
    )
    return kinetic + planar_potential(body, R, psi)


def planar_angular_momentum(body: RigidLineBody, y: Any) -> np.ndarray:
    """Angular momentum about Earth's centre ``M R^2 thetadot + I (thetadot + psidot)``
    [kg m^2/s] of the state(s) ``y`` (shape ``(6,)`` or ``(6, k)``)."""
    y = np.asarray(y, dtype=float)
    R, _theta, _psi, _Rdot, thetadot, psidot = y
    return body.total_mass * R**2 * thetadot + body.inertia * (thetadot + psidot)


def equilibrium_orbit_rate(body: RigidLineBody, radius: float, psi: float = 0.0) -> float:
    """Orbital rate [rad/s] that makes ``R'' = 0`` at CoM radius ``radius`` [m] and tether
    angle ``psi`` [rad]: ``thetadot^2 = V_R / (M R)``.

    At psi = 0 (radial, upper point outward) or psi = pi this is the rate of the exact
    relative equilibrium of the rigid tether (slightly above the Kepler rate
    ``sqrt(mu/R^3)`` by O((L/R)^2)); elsewhere the gravity torque makes psi move.
    """
    radius = validators.positive("radius", radius, "m")
    psi = validators.real("psi", psi, "rad")
    dV_dR, _ = planar_potential_gradient(body, radius, psi)
    return math.sqrt(float(dV_dR) / (body.total_mass * radius))


def circular_orbit_state(
    body: RigidLineBody,
    radius: float,
    psi0: float = 0.0,
    psidot0: float = 0.0,
    theta0: float = 0.0,
    rate: str = "kepler",
) -> np.ndarray:
    """Initial state ``(R, theta, psi, Rdot, thetadot, psidot)`` with the CoM on a circle.

    ``radius`` [m] of the CoM, ``theta0`` [rad] its polar angle, ``psi0`` [rad] and
    ``psidot0`` [rad/s] the tether angle and rate relative to the LVLH frame.
    ``rate="kepler"`` sets ``thetadot = n = sqrt(mu/R^3)`` (the CoM then oscillates in R by
    O((L/R)^2) because exact gravity on an extended body is not ``mu M/R^2``);
    ``rate="equilibrium"`` uses :func:`equilibrium_orbit_rate` at ``psi0``, which is an
    exact relative equilibrium for psi0 = 0 or pi with psidot0 = 0.
    """
    radius = validators.positive("radius", radius, "m")
    psi0 = validators.real("psi0", psi0, "rad")
    psidot0 = validators.real("psidot0", psidot0, "rad/s")
    theta0 = validators.real("theta0", theta0, "rad")
    rate = validators.one_of("rate", rate, ("kepler", "equilibrium"))
    if rate == "kepler":
        thetadot = math.sqrt(body.mu / radius**3)
    else:
        thetadot = equilibrium_orbit_rate(body, radius, psi0)
    return np.array([radius, theta0, psi0, 0.0, thetadot, psidot0])


def integrate_planar(
    body: RigidLineBody,
    y0: Any,
    t_eval: Any,
    torque: Torque | None = None,
    rtol: float = 1e-12,
    atol: float | Sequence[float] | None = None,
) -> Results:
    """Integrate the planar rigid-line model from ``y0`` over the times ``t_eval`` [s].

    ``y0``: state ``(R, theta, psi, Rdot, thetadot, psidot)`` [m, rad, rad, m/s, rad/s,
    rad/s] at ``t_eval[0]``; ``torque(t, y)`` [N m] on the absolute tether angle, or None.
    Integrated with scipy's DOP853 at ``rtol``; ``atol`` defaults to ``rtol`` times the
    state scales ``(R0, 1, 1, n R0, n, n)`` with ``n = sqrt(mu/R0^3)``.

    Returns :class:`~webmbs.results.series.Results` with the six state series, ``energy`` [J]
    and ``angular_momentum`` [kg m^2/s]. Raises :class:`~webmbs.errors.SimulationError`
    (with the partial results) if the integrator fails.
    """
    y0 = state_vector("y0", y0, 6)
    validators.positive("y0[0] (R)", y0[0], "m")
    t = time_grid("t_eval", t_eval)
    torque = callable_or_none("torque", torque)
    rtol = validators.positive("rtol", rtol)
    n0 = math.sqrt(body.mu / y0[0] ** 3)
    if atol is None:
        atol_arr = rtol * np.array([y0[0], 1.0, 1.0, n0 * y0[0], n0, n0])
    else:
        atol_arr = real_array("atol", atol)
        if np.any(atol_arr <= 0.0) or atol_arr.shape not in ((), (6,)):
            raise InputError(f"'atol' must be > 0, a scalar or 6 values (got {atol!r})")
    sol = solve_ivp(
        planar_rhs,
        (t[0], t[-1]),
        y0,
        method="DOP853",
        t_eval=t,
        rtol=rtol,
        atol=atol_arr,
        args=(body, torque),
    )
    metadata = {
        "model": "rigid planar line of point masses, exact point-mass gravity",
        "masses": list(body.masses),
        "offsets": list(body.offsets),
        "total_mass": body.total_mass,
        "inertia": body.inertia,
        "mu": body.mu,
        "torque": torque is not None,
        "integrator": "scipy solve_ivp DOP853",
        "rtol": rtol,
        "atol": atol_arr.tolist(),
        "nfev": int(sol.nfev),
    }
    return results_or_raise(sol, _planar_entries(body, sol.y), metadata, "planar")


def _planar_entries(body: RigidLineBody, y: np.ndarray) -> dict[str, tuple]:
    entries = {
        name: (y[i], unit, desc, ("time",))
        for i, (name, unit, desc) in enumerate(
            zip(STATE_NAMES, STATE_UNITS, _STATE_DESCRIPTIONS, strict=True)
        )
    }
    entries["energy"] = (
        planar_energy(body, y),
        "J",
        "total energy T + V with exact point-mass gravity",
        ("time",),
    )
    entries["angular_momentum"] = (
        planar_angular_momentum(body, y),
        "kg m^2/s",
        "angular momentum about Earth's centre, M R^2 thetadot + I (thetadot + psidot)",
        ("time",),
    )
    return entries
