"""Payload release: the osculating orbit of a payload let go from a tether tip, and aiming.

The analytic side of payload release (McKenzie 2010, ch. 4; Ziegler & Cartmell, J. Spacecraft
& Rockets 38(6), 2001). A payload cut loose at time t with inertial (ECI) state (r, v) flies
the Keplerian conic of that state; :func:`release_outcome` records it (apogee, perigee,
inclination, escape, and the delta-v relative to the centre of mass). The Exudyn simulation
of the detach event samples the tip's state and calls these functions; nothing here imports
Exudyn.

- :func:`rigid_tip_state`: the tip of a *rigid* tether whose centre of mass (CoM) follows a
  Kepler orbit while the tether turns uniformly relative to the orbital (LVLH) frame.
- Aiming a release (the time or the spin rate that reaches a target) is in
  :mod:`webmbs.throw.aiming`.
- Closed-form checks: :func:`hanging_release` (the "7 L" rule of a hanging tether) and
  :func:`spinning_tip_speed` (n R +- omega L).

Kinematics of a rigid tether (ZY sequence of :mod:`webmbs.model.attitude`). In the LVLH
frame of the CoM (x radial outward, y along-track, z orbit normal) the unit vector from the
CoM to the tip is u = (cos alpha cos psi, cos alpha sin psi, sin alpha). The frame turns at
the orbit's rate thetadot = |r x v| / |r|^2 about z, so the tip's inertial state is

    r_tip = r_com + arm C u,      v_tip = v_com + arm C [du/dpsi (thetadot + psidot)],

with C = [x y z] the LVLH basis in inertial axes (:func:`webmbs.orbits.frames.lvlh_basis`) and the
bracket :meth:`webmbs.model.attitude.Attitude.direction_rate` (alpha fixed). The tether
turns at the absolute (inertial) rate thetadot + psidot.

SI units throughout: [m], [m/s], [s], [rad], [rad/s], [m^3/s^2].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.model.attitude import Attitude
from webmbs.orbits.constants import MU_EARTH, R_EARTH
from webmbs.orbits.frames import lvlh_basis
from webmbs.orbits.orbit import Orbit, OsculatingElements, StateVector, elements_from_state

#: Unit of every named quantity of a :class:`ReleaseOutcome` (see :meth:`ReleaseOutcome.value`).
QUANTITY_UNITS: Mapping[str, str] = MappingProxyType(
    {
        "apogee_altitude": "m",
        "perigee_altitude": "m",
        "apogee_radius": "m",
        "perigee_radius": "m",
        "inclination": "rad",
        "eccentricity": "",
        "semi_major_axis": "m",
        "specific_energy": "m^2/s^2",
        "delta_v": "m/s",
    }
)

TipStateFn = Callable[[float], Any]


# ---------------------------------------------------------------------------------------------
# The outcome of one release
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class ReleaseOutcome:
    """A payload released at ``time`` with the inertial state (``position``, ``velocity``).

    The osculating conic ``elements`` is computed from the state (not passed in), so a
    record can never disagree with its state. Build it with :func:`release_outcome`.

    Attributes:
        time: Release time [s].
        position: ECI position at release [m] (read-only 3-vector).
        velocity: ECI velocity at release [m/s] (read-only 3-vector).
        mu: Gravitational parameter of the central body [m^3/s^2].
        body_radius: Radius the altitudes are measured from [m].
        com_velocity: ECI velocity of the system's centre of mass at release [m/s], or ``None``;
            gives :attr:`delta_v`.
        elements: The payload's :class:`~webmbs.orbits.orbit.OsculatingElements` (derived; ellipse,
            parabola or hyperbola).
    """

    time: float
    position: np.ndarray
    velocity: np.ndarray
    mu: float = MU_EARTH
    body_radius: float = R_EARTH
    com_velocity: np.ndarray | None = None
    elements: OsculatingElements = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "time", check.real("time", self.time, "s"))
        object.__setattr__(self, "position", check.vector3("position", self.position, "m"))
        object.__setattr__(self, "velocity", check.vector3("velocity", self.velocity, "m/s"))
        object.__setattr__(self, "mu", check.positive("mu", self.mu, "m^3/s^2"))
        object.__setattr__(
            self, "body_radius", check.non_negative("body_radius", self.body_radius, "m")
        )
        if self.com_velocity is not None:
            object.__setattr__(
                self, "com_velocity", check.vector3("com_velocity", self.com_velocity, "m/s")
            )
        elements = elements_from_state(self.position, self.velocity, self.mu, self.body_radius)
        object.__setattr__(self, "elements", elements)

    # -- orbit of the payload ----------------------------------------------------------------

    @property
    def apogee_altitude(self) -> float:
        """Apogee radius minus the body radius [m]; ``inf`` if the payload escapes."""
        return self.elements.apogee_altitude

    @property
    def perigee_altitude(self) -> float:
        """Perigee radius minus the body radius [m] (negative: the conic meets the surface)."""
        return self.elements.perigee_altitude

    @property
    def apogee_radius(self) -> float:
        """Apogee radius p / (1 - e) [m]; ``inf`` if the payload escapes."""
        return self.elements.apogee_radius

    @property
    def perigee_radius(self) -> float:
        """Perigee radius p / (1 + e) [m]."""
        return self.elements.perigee_radius

    @property
    def inclination(self) -> float:
        """Inclination of the payload's orbit [rad] in [0, pi]."""
        return self.elements.inclination

    @property
    def eccentricity(self) -> float:
        """Eccentricity [-] of the payload's conic."""
        return self.elements.eccentricity

    @property
    def semi_major_axis(self) -> float:
        """a [m]: > 0 ellipse, ``inf`` parabola, < 0 hyperbola."""
        return self.elements.semi_major_axis

    @property
    def specific_energy(self) -> float:
        """v^2 / 2 - mu / r [m^2/s^2]."""
        return self.elements.specific_energy

    @property
    def escaped(self) -> bool:
        """True if the payload is not bound (e >= 1: parabolic or hyperbolic escape)."""
        return not self.elements.is_bound

    @property
    def hits_body(self) -> bool:
        """True if the conic's perigee lies below ``body_radius`` (re-entry or impact)."""
        return self.elements.perigee_radius < self.body_radius

    @property
    def radius(self) -> float:
        """|r| at release [m]."""
        return float(np.linalg.norm(self.position))

    @property
    def speed(self) -> float:
        """|v| at release [m/s]."""
        return float(np.linalg.norm(self.velocity))

    # -- relative to the centre of mass ------------------------------------------------------

    @property
    def relative_velocity(self) -> np.ndarray | None:
        """v - v_com at release [m/s] (ECI components), or ``None`` without ``com_velocity``."""
        if self.com_velocity is None:
            return None
        return self.velocity - self.com_velocity

    @property
    def delta_v(self) -> float | None:
        """|v - v_com| [m/s]: the speed the tether gave the payload relative to the centre of
        mass, or ``None`` without ``com_velocity``."""
        rel = self.relative_velocity
        return None if rel is None else float(np.linalg.norm(rel))

    # -- named access ------------------------------------------------------------------------

    def value(self, quantity: str) -> float:
        """The named quantity (a key of :data:`QUANTITY_UNITS`) in its SI unit."""
        check.one_of("quantity", quantity, tuple(QUANTITY_UNITS))
        result = getattr(self, quantity)
        if result is None:
            raise InputError(
                "'quantity' 'delta_v' needs the record's 'com_velocity' [m/s] (got None)"
            )
        return float(result)

    def quantities(self) -> dict[str, float]:
        """Every named quantity as ``{name: value}`` (``delta_v`` only with ``com_velocity``).

        Handy as the output of a model function for :mod:`webmbs.throw.error_analysis`.
        """
        names = [q for q in QUANTITY_UNITS if q != "delta_v" or self.com_velocity is not None]
        return {q: self.value(q) for q in names}


def release_outcome(
    t: float,
    r: ArrayLike,
    v: ArrayLike,
    mu: float = MU_EARTH,
    body_radius: float = R_EARTH,
    com_velocity: ArrayLike | None = None,
) -> ReleaseOutcome:
    """The :class:`ReleaseOutcome` of a payload released at ``t`` [s] with the ECI state
    ``r`` [m], ``v`` [m/s] about a body of GM ``mu`` [m^3/s^2] and radius ``body_radius``
    [m]; ``com_velocity`` [m/s] (optional) gives the delta-v relative to the centre of mass.
    """
    return ReleaseOutcome(
        time=check.real("t", t, "s"),
        position=check.vector3("r", r, "m"),
        velocity=check.vector3("v", v, "m/s"),
        mu=mu,
        body_radius=body_radius,
        com_velocity=None if com_velocity is None else np.asarray(com_velocity, dtype=float),
    )


# ---------------------------------------------------------------------------------------------
# Tip of a rigid tether
# ---------------------------------------------------------------------------------------------


def _rigid_tip_one(
    com_orbit: Orbit, t: float, arm: float, psi: float, rate: float, alpha: float
) -> tuple[np.ndarray, np.ndarray]:
    r_com, v_com = com_orbit.state_at(t)
    basis = lvlh_basis(r_com, v_com)
    frame_rate = float(np.linalg.norm(np.cross(r_com, v_com))) / float(np.dot(r_com, r_com))
    attitude = Attitude(psi=psi + rate * t, alpha=alpha, psi_rate=rate, prestretch=False)
    r_tip = r_com + arm * (basis @ attitude.direction())
    v_tip = v_com + arm * (basis @ attitude.direction_rate(frame_rate))
    return r_tip, v_tip


def rigid_tip_state(
    com_orbit: Orbit,
    t: ArrayLike,
    arm: float,
    psi: float,
    spin_rate_rel: float,
    alpha: float = 0.0,
) -> StateVector:
    """ECI position [m] and velocity [m/s] of the tip of a rigid tether at time(s) ``t`` [s].

    The CoM follows ``com_orbit`` (two-body, :meth:`~webmbs.orbits.orbit.Orbit.state_at`); the tip
    is ``arm`` [m] from it along u(psi(t), alpha) of the ZY sequence, with the in-plane angle
    turning uniformly relative to LVLH, psi(t) = ``psi`` + ``spin_rate_rel`` t (``psi`` [rad]
    at the orbit's epoch t = 0, ``spin_rate_rel`` [rad/s] relative to LVLH, positive in the
    direction of orbital motion), and the out-of-plane angle ``alpha`` [rad] fixed
    (|alpha| < pi/2). See the module docstring for the velocity. The opposite tip of a
    symmetric tether is at ``psi + pi`` and ``-alpha``.

    This is prescribed kinematics (a motor holding the relative rate), not free dynamics:
    on its own a rigid tether would librate. 3-vectors for a scalar ``t``; arrays of shape
    (N, 3) for N times.
    """
    if not isinstance(com_orbit, Orbit):
        raise InputError(
            f"'com_orbit' must be an Orbit (got {type(com_orbit).__name__} {com_orbit!r})"
        )
    times = check.real_array("t", t, "s")
    arm = check.positive("arm", arm, "m")
    psi = check.real("psi", psi, "rad")
    rate = check.real("spin_rate_rel", spin_rate_rel, "rad/s")
    alpha = check.in_range(
        "alpha", alpha, -math.pi / 2, math.pi / 2, "rad", low_open=True, high_open=True
    )
    if times.ndim == 0:
        r_tip, v_tip = _rigid_tip_one(com_orbit, float(times), arm, psi, rate, alpha)
        return StateVector(position=r_tip, velocity=v_tip)
    if times.ndim != 1:
        raise InputError(f"'t' must be a scalar or a 1-D array [s] (got shape {times.shape})")
    pairs = [_rigid_tip_one(com_orbit, float(ti), arm, psi, rate, alpha) for ti in times]
    return StateVector(
        position=np.array([p[0] for p in pairs]).reshape(-1, 3),
        velocity=np.array([p[1] for p in pairs]).reshape(-1, 3),
    )


def interpolated_tip_state(
    time: ArrayLike, position: ArrayLike, velocity: ArrayLike
) -> Callable[[float], StateVector]:
    """A tip-state callable t -> (r, v) from sampled tip states, for :func:`aim_release`.

    ``time`` [s] strictly increasing (N >= 2), ``position`` [m] and ``velocity`` [m/s] of
    shape (N, 3), Earth-centred inertial, e.g. a simulation's tip node
    ``results["position"].values[:, k]`` and ``results["velocity"].values[:, k]`` (inertial
    whatever the simulation's frame; not ``relative_position``). The position is a cubic
    Hermite spline through the samples *and* their velocities (so it is C1 and consistent
    with v); the velocity is a not-a-knot cubic spline of the samples. Between samples the
    error of both is fourth order in the sample spacing. Times outside the samples raise
    :class:`~webmbs.errors.InputError`.
    """
    t_arr = check.real_array("time", time, "s")
    r_arr = check.real_array("position", position, "m")
    v_arr = check.real_array("velocity", velocity, "m/s")
    if t_arr.ndim != 1 or t_arr.size < 2 or np.any(np.diff(t_arr) <= 0.0):
        raise InputError(
            f"'time' must be a strictly increasing 1-D array of at least 2 samples [s] "
            f"(got {check.short_repr(t_arr)})"
        )
    for name, arr, unit in (("position", r_arr, "m"), ("velocity", v_arr, "m/s")):
        if arr.shape != (t_arr.size, 3):
            raise InputError(
                f"'{name}' must have shape ({t_arr.size}, 3) [{unit}] (got {arr.shape})"
            )
    r_spline = CubicHermiteSpline(t_arr, r_arr, v_arr, axis=0)
    v_spline = CubicSpline(t_arr, v_arr, axis=0) if t_arr.size >= 4 else None
    t_lo, t_hi = float(t_arr[0]), float(t_arr[-1])

    def tip_state(t: float) -> StateVector:
        tt = check.real("t", t, "s")
        if not t_lo <= tt <= t_hi:
            raise InputError(f"'t' must be in [{t_lo!r}, {t_hi!r}] [s] (got {tt!r})")
        v_t = v_spline(tt) if v_spline is not None else r_spline(tt, 1)
        return StateVector(position=np.asarray(r_spline(tt)), velocity=np.asarray(v_t))

    return tip_state


# ---------------------------------------------------------------------------------------------
# Closed-form checks
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HangingRelease:
    """A payload released from a tip of a hanging (radial, non-spinning) rigid tether.

    The CoM is on a circular orbit of radius R = ``com_radius`` at the mean motion
    n = sqrt(mu / R^3); the tip at r = R + s L (s = +1 upper, -1 lower) moves with the
    tether at the speed n r, horizontally, so the release point is an apse of the payload's
    orbit (perigee for the upper tip, apogee for the lower tip) and the other apse,
    :attr:`far_radius`, follows from vis-viva (see :func:`hanging_release`).

    Attributes:
        arm: L [m], distance of the tip from the CoM.
        com_radius: R [m].
        side: ``"upper"`` or ``"lower"``.
        mu: [m^3/s^2].
    """

    arm: float
    com_radius: float
    side: str
    mu: float = MU_EARTH

    def __post_init__(self) -> None:
        arm = check.positive("arm", self.arm, "m")
        radius = check.positive("com_radius", self.com_radius, "m")
        check.one_of("side", self.side, ("upper", "lower"))
        check.positive("mu", self.mu, "m^3/s^2")
        if self.side == "lower" and arm >= radius:
            raise InputError(
                f"'arm' must be < com_radius = {radius!r} [m] for the lower tip (got {arm!r})"
            )
        object.__setattr__(self, "arm", arm)
        object.__setattr__(self, "com_radius", radius)
        object.__setattr__(self, "mu", float(self.mu))

    @property
    def _lam(self) -> float:
        """Signed lambda = s L / R."""
        return (1.0 if self.side == "upper" else -1.0) * self.arm / self.com_radius

    @property
    def mean_motion(self) -> float:
        """n = sqrt(mu / R^3) [rad/s]."""
        return math.sqrt(self.mu / self.com_radius**3)

    @property
    def release_radius(self) -> float:
        """R + s L [m]."""
        return self.com_radius * (1.0 + self._lam)

    @property
    def release_speed(self) -> float:
        """n (R + s L) [m/s], horizontal."""
        return self.mean_motion * self.release_radius

    @property
    def escaped(self) -> bool:
        """True if r v^2 / mu = (1 + lambda)^3 >= 2 (upper tip of an arm >= 0.26 R)."""
        return (1.0 + self._lam) ** 3 >= 2.0

    @property
    def far_radius(self) -> float:
        """The other apse [m]: the apogee (upper) or perigee (lower); ``inf`` if escaped."""
        if self.escaped:
            return math.inf
        return self.com_radius + self.rise

    @property
    def rise(self) -> float:
        """Exact far_radius - R [m] (signed: > 0 upper, < 0 lower; ``inf`` if escaped).

        With lambda = s L / R and delta = (1 + lambda)^3 - 1, the release point is an apse
        with r v^2 / mu = 1 + delta, the other apse is r (1 + delta) / (1 - delta), and
        far_radius - R = R (lambda + 2 delta + delta lambda) / (1 - delta), written without
        cancellation for small lambda. Series: s L [7 + 30 lambda + 116 lambda^2 + ...].
        """
        lam = self._lam
        delta = lam * (3.0 + lam * (3.0 + lam))
        if delta >= 1.0:
            return math.inf
        return self.com_radius * (lam + 2.0 * delta + delta * lam) / (1.0 - delta)

    @property
    def rise_per_arm(self) -> float:
        """|rise| / L [-]: tends to 7 as L / R -> 0."""
        return abs(self.rise) / self.arm

    @property
    def first_order_rise(self) -> float:
        """s 7 L [m]: the first-order (Hill / Clohessy-Wiltshire) value."""
        return 7.0 * self._lam * self.com_radius

    @property
    def second_order_rise(self) -> float:
        """s L (7 + 30 lambda) [m], lambda = s L / R: the series to second order in L / R."""
        lam = self._lam
        return self.com_radius * lam * (7.0 + 30.0 * lam)

    @property
    def rise_above_release(self) -> float:
        """far_radius - release_radius [m]: about s 6 L (the 7 L is counted from the CoM)."""
        return self.rise - self._lam * self.com_radius


def hanging_release(
    arm: float, com_radius: float, mu: float = MU_EARTH, side: str = "upper"
) -> HangingRelease:
    """The payload orbit from the ``side`` tip of a hanging tether (see :class:`HangingRelease`).

    Derivation. CoM on a circle of radius R at n = sqrt(mu / R^3); the rigid radial tether
    turns with the frame, so the tip at r = R (1 + lambda), lambda = s L / R, moves
    horizontally at v = n r. Then r v^2 / mu = n^2 r^3 / mu = (1 + lambda)^3 =: 1 + delta.
    A horizontal velocity makes r an apse, and vis-viva with h = r v gives the other apse
    r' = r (1 + delta) / (1 - delta). Hence

        r' - R = R (lambda + 2 delta + delta lambda) / (1 - delta)
               = s L (7 + 30 lambda + 116 lambda^2 + ...)   (series checked with sympy),

    so the apogee of the upper-tip payload is about 7 L above the *CoM* radius (6 L above
    the release point), half an orbit later; the lower-tip payload's perigee is about 7 L
    below it. The first-order 7 L is the Clohessy-Wiltshire result x(t) = x0 (4 - 3 cos n t)
    for a particle released at rest in the Hill frame at x0 = L.

    The CoM rate is taken as the Kepler rate n of its radius; the rate of a real hanging
    dumbbell differs from n at second order in L / R (see
    :func:`webmbs.analytic.tension.hanging_tension_exact`).
    """
    return HangingRelease(arm=arm, com_radius=com_radius, side=side, mu=mu)


def hanging_release_apogee_rise(arm: float, com_radius: float, mu: float = MU_EARTH) -> float:
    """Exact apogee radius minus CoM radius [m] of a payload released from the upper tip of a
    hanging tether of arm ``arm`` [m] with its CoM at ``com_radius`` [m]: about 7 ``arm``
    (see :func:`hanging_release`; ``inf`` if the payload escapes)."""
    return hanging_release(arm, com_radius, mu, "upper").rise


def spinning_tip_speed(
    com_radius: float,
    arm: float,
    spin_rate_abs: float,
    mu: float = MU_EARTH,
    side: str = "upper",
) -> float:
    """Inertial speed [m/s] of a tip of a tether spinning in the orbit plane at the top
    (``"upper"``: psi = 0) or bottom (``"lower"``: psi = pi) of its swing: n R +- omega L.

    The CoM is on a circular orbit of radius R = ``com_radius`` [m] at speed n R; the tip at
    arm L = ``arm`` [m] moves relative to it at omega L along-track, omega =
    ``spin_rate_abs`` [rad/s] the absolute (inertial) spin rate, positive prograde
    (omega = n + psidot). The tip velocity is then horizontal, so the release point is an
    apse of the payload's orbit.
    """
    radius = check.positive("com_radius", com_radius, "m")
    arm = check.positive("arm", arm, "m")
    omega = check.real("spin_rate_abs", spin_rate_abs, "rad/s")
    mu = check.positive("mu", mu, "m^3/s^2")
    check.one_of("side", side, ("upper", "lower"))
    n = math.sqrt(mu / radius**3)
    sign = 1.0 if side == "upper" else -1.0
    return n * radius + sign * omega * arm


__all__ = [
    "QUANTITY_UNITS",
    "HangingRelease",
    "ReleaseOutcome",
    "hanging_release",
    "hanging_release_apogee_rise",
    "interpolated_tip_state",
    "release_outcome",
    "rigid_tip_state",
    "spinning_tip_speed",
]
