"""Keplerian orbits of the centre of mass: elements, states and two-body propagation.

Two records:

- :class:`Orbit` an *elliptic* orbit (0 <= e < 1, perigee above the body's surface) that a
  tether system starts on. It converts to an inertial state, gives the orbital (LVLH) frame and
  propagates analytically with Kepler's equation. Propagating returns a new :class:`Orbit`.
- :class:`OsculatingElements` the osculating conic of any state (r, v), including parabolic and
  hyperbolic escape (e >= 1), e.g. of a payload released from a tether tip (defined in
  :mod:`webmbs.orbits.elements`, re-exported here; Kepler's equation is in
  :mod:`webmbs.orbits.kepler`).

Frames and conventions. Inertial frame: Earth-centred inertial (ECI), x towards the vernal
equinox, z along the rotation axis. Perifocal frame: P towards perigee, Q 90 degrees ahead in
the direction of motion, W along the angular momentum;
``r_eci = perifocal_to_inertial() @ r_pqw`` with the 3-1-3 sequence
R3(-raan) R1(-i) R3(-arg_perigee). Orbital (LVLH / Hill) frame: x radial outward, z along the
orbit normal h = r x v, y = z x x (along-track; equal to the velocity direction on a circular
orbit).

Degenerate cases of :func:`elements_from_state` (thresholds ``EQUATORIAL_TOLERANCE`` on sin i
and ``CIRCULAR_TOLERANCE`` on e):

- equatorial orbit (i = 0 or pi): the node is undefined; ``raan = 0`` and the node line is
  taken along the inertial x-axis, so ``arg_perigee`` is measured from the x-axis (the
  longitude of perigee), in the direction of motion.
- circular orbit (e = 0): the perigee is undefined; ``arg_perigee = 0`` and ``true_anomaly``
  is measured from the ascending node (the argument of latitude).
- circular and equatorial: ``raan = arg_perigee = 0`` and ``true_anomaly`` is the true
  longitude, measured from the x-axis.

With these conventions ``Orbit(...).state()`` reproduces the state the elements came from.

All quantities are SI: [m], [m/s], [s], [rad], [m^3/s^2].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.orbits.constants import EARTH, CentralBody
from webmbs.orbits.elements import (
    CIRCULAR_TOLERANCE,
    EQUATORIAL_TOLERANCE,
    OsculatingElements,
    elements_from_state,
    perifocal_rotation,
)
from webmbs.orbits.kepler import (
    TWO_PI,
    eccentric_from_true,
    mean_from_true,
    solve_kepler,
    true_from_eccentric,
    true_from_mean,
)


class StateVector(NamedTuple):
    """Inertial position [m] and velocity [m/s]; unpacks as ``r, v = orbit.state()``.

    For a scalar time each is a 3-vector; for an array of N times each has shape (N, 3).
    """

    position: np.ndarray
    velocity: np.ndarray


def _above_surface(name: str, altitude: float, body: CentralBody) -> None:
    """Refuse an altitude that vanishes in round-off against the body's radius."""
    if not body.radius + altitude > body.radius:
        raise InputError(
            f"'{name}' must be > 0 [m] and above the round-off of {body.name}'s radius "
            f"{body.radius!r} m (got {altitude!r})"
        )


# ---------------------------------------------------------------------------------------------
# Elliptic orbit
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Orbit:
    """A Keplerian elliptic orbit about ``body``, with the anomaly at the epoch (t = 0).

    Attributes:
        semi_major_axis: a [m], > 0.
        eccentricity: e [-] in [0, 1). Parabolic and hyperbolic conics are rejected (use
            :func:`elements_from_state` for an escaping payload).
        inclination: i [rad] in [0, pi].
        raan: Right ascension of the ascending node [rad].
        arg_perigee: Argument of perigee [rad].
        true_anomaly: True anomaly at the epoch [rad].
        body: The central body (default :data:`webmbs.orbits.constants.EARTH`).

    The perigee radius a (1 - e) must exceed the body's radius. Angles are stored as given
    (any finite value); :meth:`propagate` returns the true anomaly in [0, 2 pi). Variants are
    made with :func:`dataclasses.replace`, which validates again.
    """

    semi_major_axis: float
    eccentricity: float
    inclination: float
    raan: float
    arg_perigee: float
    true_anomaly: float
    body: CentralBody = EARTH

    def __post_init__(self) -> None:
        a = check.positive("semi_major_axis", self.semi_major_axis, "m")
        e = check.real("eccentricity", self.eccentricity)
        if e < 0.0:
            raise InputError(f"'eccentricity' must be in [0.0, 1.0) (got {e!r})")
        if e >= 1.0:
            raise InputError(
                f"'eccentricity' must be in [0.0, 1.0) (got {e!r}): parabolic and hyperbolic "
                "trajectories are not orbits a tether system starts on (use "
                "elements_from_state for an escaping payload)"
            )
        i = check.in_range("inclination", self.inclination, 0.0, math.pi, "rad")
        raan = check.real("raan", self.raan, "rad")
        argp = check.real("arg_perigee", self.arg_perigee, "rad")
        nu = check.real("true_anomaly", self.true_anomaly, "rad")
        if not isinstance(self.body, CentralBody):
            raise InputError(
                f"'body' must be a CentralBody (got {type(self.body).__name__} {self.body!r})"
            )
        rp = a * (1.0 - e)
        if rp <= self.body.radius:
            raise InputError(
                f"'perigee radius' a (1 - e) of 'semi_major_axis' {a!r} [m] and 'eccentricity' "
                f"{e!r} must be > the radius of {self.body.name} {self.body.radius!r} [m] "
                f"(got {rp!r}): the orbit is below the surface (perigee altitude "
                f"{rp - self.body.radius!r} m)"
            )
        for key, value in (
            ("semi_major_axis", a),
            ("eccentricity", e),
            ("inclination", i),
            ("raan", raan),
            ("arg_perigee", argp),
            ("true_anomaly", nu),
        ):
            object.__setattr__(self, key, value)

    # -- constructors ----------------------------------------------------------------------

    @classmethod
    def circular(
        cls,
        altitude: float,
        inclination: float = 0.0,
        raan: float = 0.0,
        arg_latitude: float = 0.0,
        body: CentralBody = EARTH,
    ) -> Orbit:
        """A circular orbit at ``altitude`` [m] above the body's radius.

        ``arg_latitude`` [rad] is the angle from the ascending node (from the x-axis if
        equatorial) at the epoch; it is stored as the true anomaly with ``arg_perigee = 0``.
        """
        if not isinstance(body, CentralBody):
            raise InputError(f"'body' must be a CentralBody (got {type(body).__name__} {body!r})")
        altitude = check.positive("altitude", altitude, "m")
        _above_surface("altitude", altitude, body)
        return cls(
            semi_major_axis=body.radius + altitude,
            eccentricity=0.0,
            inclination=inclination,
            raan=raan,
            arg_perigee=0.0,
            true_anomaly=check.real("arg_latitude", arg_latitude, "rad"),
            body=body,
        )

    @classmethod
    def from_altitudes(
        cls,
        perigee_altitude: float,
        apogee_altitude: float,
        inclination: float = 0.0,
        raan: float = 0.0,
        arg_perigee: float = 0.0,
        true_anomaly: float = 0.0,
        body: CentralBody = EARTH,
    ) -> Orbit:
        """An ellipse from its perigee and apogee altitudes [m] above the body's radius."""
        if not isinstance(body, CentralBody):
            raise InputError(f"'body' must be a CentralBody (got {type(body).__name__} {body!r})")
        hp = check.positive("perigee_altitude", perigee_altitude, "m")
        ha = check.real("apogee_altitude", apogee_altitude, "m")
        if ha < hp:
            raise InputError(
                f"'apogee_altitude' must be >= 'perigee_altitude' {hp!r} [m] (got {ha!r})"
            )
        _above_surface("perigee_altitude", hp, body)
        rp = body.radius + hp
        ra = body.radius + ha
        e = (ra - rp) / (ra + rp)
        if not e < 1.0:
            raise InputError(
                f"'apogee_altitude' must be small enough for an ellipse about {body.name} "
                f"(got {ha!r} m with perigee altitude {hp!r} m: eccentricity {e!r} rounds to 1)"
            )
        return cls(
            semi_major_axis=(rp + ra) / 2.0,
            eccentricity=e,
            inclination=inclination,
            raan=raan,
            arg_perigee=arg_perigee,
            true_anomaly=true_anomaly,
            body=body,
        )

    @classmethod
    def from_state(cls, r: ArrayLike, v: ArrayLike, body: CentralBody = EARTH) -> Orbit:
        """The elliptic orbit through the inertial state r [m], v [m/s] at the epoch.

        Raises :class:`~webmbs.errors.InputError` if the state is not bound (e >= 1) or its
        perigee is below the body's surface. Degenerate angles follow
        :func:`elements_from_state`.
        """
        if not isinstance(body, CentralBody):
            raise InputError(f"'body' must be a CentralBody (got {type(body).__name__} {body!r})")
        osc = elements_from_state(r, v, body.mu, body.radius)
        if not osc.is_bound:
            raise InputError(
                f"the state (r, v) must be bound to {body.name}: its 'eccentricity' is "
                f"{osc.eccentricity!r} >= 1 (specific energy {osc.specific_energy!r} m^2/s^2); "
                "parabolic and hyperbolic trajectories are not orbits a tether system starts "
                "on (use elements_from_state)"
            )
        if not osc.perigee_radius > body.radius:
            raise InputError(
                f"the state 'r', 'v' must be on an orbit above the surface of {body.name}: its "
                f"perigee radius {osc.perigee_radius!r} m is below the radius "
                f"{body.radius!r} m"
            )
        return cls(
            semi_major_axis=osc.semi_major_axis,
            eccentricity=osc.eccentricity,
            inclination=osc.inclination,
            raan=osc.raan,
            arg_perigee=osc.arg_perigee,
            true_anomaly=osc.true_anomaly,
            body=body,
        )

    # -- derived quantities ----------------------------------------------------------------

    @property
    def mu(self) -> float:
        """Gravitational parameter of the central body [m^3/s^2]."""
        return self.body.mu

    @property
    def mean_motion(self) -> float:
        """n = sqrt(mu / a^3) [rad/s]."""
        return math.sqrt(self.mu / self.semi_major_axis**3)

    @property
    def period(self) -> float:
        """T = 2 pi / n [s]."""
        return TWO_PI / self.mean_motion

    @property
    def perigee_radius(self) -> float:
        """a (1 - e) [m]."""
        return self.semi_major_axis * (1.0 - self.eccentricity)

    @property
    def apogee_radius(self) -> float:
        """a (1 + e) [m]."""
        return self.semi_major_axis * (1.0 + self.eccentricity)

    @property
    def perigee_altitude(self) -> float:
        """Perigee radius minus the body's radius [m]."""
        return self.perigee_radius - self.body.radius

    @property
    def apogee_altitude(self) -> float:
        """Apogee radius minus the body's radius [m]."""
        return self.apogee_radius - self.body.radius

    @property
    def semi_latus_rectum(self) -> float:
        """p = a (1 - e^2) [m]."""
        return self.semi_major_axis * (1.0 - self.eccentricity**2)

    @property
    def specific_energy(self) -> float:
        """-mu / (2 a) [m^2/s^2]."""
        return -self.mu / (2.0 * self.semi_major_axis)

    @property
    def specific_angular_momentum(self) -> float:
        """h = sqrt(mu p) [m^2/s]."""
        return math.sqrt(self.mu * self.semi_latus_rectum)

    @property
    def eccentric_anomaly(self) -> float:
        """Eccentric anomaly at the epoch [rad] (same revolution as ``true_anomaly``)."""
        return float(eccentric_from_true(self.true_anomaly, self.eccentricity))

    @property
    def mean_anomaly(self) -> float:
        """Mean anomaly at the epoch [rad] (same revolution as ``true_anomaly``)."""
        return float(mean_from_true(self.true_anomaly, self.eccentricity))

    # -- geometry --------------------------------------------------------------------------

    def perifocal_to_inertial(self) -> np.ndarray:
        """Rotation matrix from perifocal (P, Q, W) to inertial axes: R3(-raan) R1(-i) R3(-argp).

        Its columns are P (to perigee), Q and W (orbit normal) in inertial coordinates.
        """
        return perifocal_rotation(self.raan, self.inclination, self.arg_perigee)

    def radius(self, true_anomaly: ArrayLike | None = None) -> np.ndarray | float:
        """Orbit radius r = p / (1 + e cos nu) [m] at the epoch, or at ``true_anomaly`` [rad]."""
        nu = self.true_anomaly if true_anomaly is None else true_anomaly
        nu_arr = check.real_array("true_anomaly", nu, "rad")
        r = self.semi_latus_rectum / (1.0 + self.eccentricity * np.cos(nu_arr))
        return float(r) if r.ndim == 0 else r

    def flight_path_angle(self, true_anomaly: ArrayLike | None = None) -> np.ndarray | float:
        """Angle of the velocity above the local horizontal [rad] (positive climbing).

        gamma = atan2(e sin nu, 1 + e cos nu), at the epoch or at ``true_anomaly`` [rad].
        """
        nu = self.true_anomaly if true_anomaly is None else true_anomaly
        nu_arr = check.real_array("true_anomaly", nu, "rad")
        e = self.eccentricity
        g = np.arctan2(e * np.sin(nu_arr), 1.0 + e * np.cos(nu_arr))
        return float(g) if g.ndim == 0 else g

    def _state_from_anomaly(self, nu: np.ndarray) -> StateVector:
        p, e = self.semi_latus_rectum, self.eccentricity
        r = p / (1.0 + e * np.cos(nu))
        speed_scale = math.sqrt(self.mu / p)
        r_pqw = np.stack([r * np.cos(nu), r * np.sin(nu), np.zeros_like(nu)], axis=-1)
        v_pqw = np.stack(
            [-speed_scale * np.sin(nu), speed_scale * (e + np.cos(nu)), np.zeros_like(nu)],
            axis=-1,
        )
        rot = self.perifocal_to_inertial()
        return StateVector(position=r_pqw @ rot.T, velocity=v_pqw @ rot.T)

    def state(self) -> StateVector:
        """Inertial (ECI) position [m] and velocity [m/s] at the epoch, as 3-vectors."""
        return self._state_from_anomaly(np.asarray(self.true_anomaly, dtype=float))

    def state_at(self, t: ArrayLike) -> StateVector:
        """Inertial position [m] and velocity [m/s] at time(s) ``t`` [s] after the epoch.

        3-vectors for a scalar ``t``, arrays of shape (N, 3) for N times.
        """
        return self._state_from_anomaly(np.asarray(self.true_anomaly_at(t), dtype=float))

    def lvlh_basis(self) -> np.ndarray:
        """Orbital (LVLH / Hill) frame at the epoch as the columns of a 3x3 rotation matrix.

        Column 0: x radial outward r/|r|; column 2: z orbit normal h/|h|; column 1:
        y = z x x, along-track (the velocity direction when the orbit is circular).
        ``basis @ x_lvlh`` maps LVLH components to inertial ones.
        """
        r, v = self.state()
        x = r / np.linalg.norm(r)
        h = np.cross(r, v)
        z = h / np.linalg.norm(h)
        y = np.cross(z, x)
        return np.column_stack([x, y, z])

    # -- time ------------------------------------------------------------------------------

    def true_anomaly_at(self, t: ArrayLike) -> np.ndarray | float:
        """True anomaly [rad] at time(s) ``t`` [s] after the epoch (vectorised).

        Solves Kepler's equation M = M0 + n t by Newton's method (robust up to e = 0.99 and
        beyond). The result is continuous in t: it equals ``true_anomaly`` at t = 0 and gains
        2 pi per period (not wrapped), so it can be differentiated or plotted directly.
        """
        t_arr = check.real_array("t", t, "s")
        M = self.mean_anomaly + self.mean_motion * t_arr
        return true_from_mean(M, self.eccentricity)

    def propagate(self, dt: float) -> Orbit:
        """A new :class:`Orbit` whose epoch is ``dt`` [s] later (two-body motion).

        Only the true anomaly changes; it is returned in [0, 2 pi).
        """
        dt = check.real("dt", dt, "s")
        nu = float(self.true_anomaly_at(dt)) % TWO_PI
        return Orbit(
            semi_major_axis=self.semi_major_axis,
            eccentricity=self.eccentricity,
            inclination=self.inclination,
            raan=self.raan,
            arg_perigee=self.arg_perigee,
            true_anomaly=nu,
            body=self.body,
        )

    def osculating_elements(self) -> OsculatingElements:
        """The same orbit as an :class:`OsculatingElements` record."""
        return OsculatingElements(
            semi_latus_rectum=self.semi_latus_rectum,
            eccentricity=self.eccentricity,
            inclination=self.inclination,
            raan=self.raan % TWO_PI,
            arg_perigee=self.arg_perigee % TWO_PI,
            true_anomaly=self.true_anomaly % TWO_PI,
            mu=self.mu,
            body_radius=self.body.radius,
        )


__all__ = [
    "CIRCULAR_TOLERANCE",
    "EQUATORIAL_TOLERANCE",
    "Orbit",
    "OsculatingElements",
    "StateVector",
    "eccentric_from_true",
    "elements_from_state",
    "mean_from_true",
    "solve_kepler",
    "true_from_eccentric",
    "true_from_mean",
]
