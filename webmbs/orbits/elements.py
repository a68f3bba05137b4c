"""Osculating elements of any state (r, v): ellipses, parabolas and hyperbolas.

Degenerate cases of :func:`elements_from_state` (thresholds ``EQUATORIAL_TOLERANCE`` on sin i
and ``CIRCULAR_TOLERANCE`` on e): an equatorial orbit has ``raan = 0`` with the node line
along the inertial x-axis; a circular orbit has ``arg_perigee = 0`` with the true anomaly
measured from the node (see :mod:`webmbs.orbits.orbit`). SI: [m], [m/s], [rad], [m^3/s^2].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.orbits.constants import MU_EARTH, R_EARTH
from webmbs.orbits.kepler import TWO_PI

#: Below this eccentricity an orbit is treated as circular by :func:`elements_from_state`.
CIRCULAR_TOLERANCE = 1e-11
#: Below this sin(inclination) an orbit is treated as equatorial by :func:`elements_from_state`.
EQUATORIAL_TOLERANCE = 1e-11


# ---------------------------------------------------------------------------------------------
# Rotations
# ---------------------------------------------------------------------------------------------


def perifocal_rotation(raan: float, inclination: float, arg_perigee: float) -> np.ndarray:
    """R3(-raan) R1(-i) R3(-argp): perifocal (P, Q, W) to inertial, as columns."""
    cO, sO = math.cos(raan), math.sin(raan)
    ci, si = math.cos(inclination), math.sin(inclination)
    cw, sw = math.cos(arg_perigee), math.sin(arg_perigee)
    return np.array(
        [
            [cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si],
            [sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si],
            [sw * si, cw * si, ci],
        ]
    )


# ---------------------------------------------------------------------------------------------
# Osculating elements of any state
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class OsculatingElements:
    """The osculating conic (ellipse, parabola or hyperbola) of an inertial state.

    Built by :func:`elements_from_state`. The stored fields define the conic; the rest are
    derived properties. See the module docstring for the equatorial and circular conventions.

    Attributes:
        semi_latus_rectum: p = h^2 / mu [m], > 0.
        eccentricity: e [-], >= 0 (1 parabolic, > 1 hyperbolic).
        inclination: i [rad] in [0, pi].
        raan: Right ascension of the ascending node [rad] in [0, 2 pi) (0 if equatorial).
        arg_perigee: Argument of perigee [rad] in [0, 2 pi) (0 if circular).
        true_anomaly: True anomaly [rad] in [0, 2 pi).
        mu: Gravitational parameter [m^3/s^2].
        body_radius: Radius [m] the altitudes are measured from.
    """

    semi_latus_rectum: float
    eccentricity: float
    inclination: float
    raan: float
    arg_perigee: float
    true_anomaly: float
    mu: float = MU_EARTH
    body_radius: float = R_EARTH

    def __post_init__(self) -> None:
        fields = {
            "semi_latus_rectum": check.positive("semi_latus_rectum", self.semi_latus_rectum, "m"),
            "eccentricity": check.non_negative("eccentricity", self.eccentricity),
            "inclination": check.in_range("inclination", self.inclination, 0.0, math.pi, "rad"),
            "raan": check.real("raan", self.raan, "rad"),
            "arg_perigee": check.real("arg_perigee", self.arg_perigee, "rad"),
            "true_anomaly": check.real("true_anomaly", self.true_anomaly, "rad"),
            "mu": check.positive("mu", self.mu, "m^3/s^2"),
            "body_radius": check.non_negative("body_radius", self.body_radius, "m"),
        }
        for key, value in fields.items():
            object.__setattr__(self, key, value)

    @property
    def is_bound(self) -> bool:
        """True for an ellipse (e < 1): the state does not escape."""
        return self.eccentricity < 1.0

    @property
    def semi_major_axis(self) -> float:
        """a = p / (1 - e^2) [m]: > 0 ellipse, inf parabola, < 0 hyperbola."""
        d = 1.0 - self.eccentricity**2
        return math.inf if d == 0.0 else self.semi_latus_rectum / d

    @property
    def perigee_radius(self) -> float:
        """r_p = p / (1 + e) [m]."""
        return self.semi_latus_rectum / (1.0 + self.eccentricity)

    @property
    def apogee_radius(self) -> float:
        """r_a = p / (1 - e) [m]; inf if unbound (e >= 1)."""
        if not self.is_bound:
            return math.inf
        return self.semi_latus_rectum / (1.0 - self.eccentricity)

    @property
    def perigee_altitude(self) -> float:
        """Perigee radius minus the body radius [m] (negative: the conic hits the surface)."""
        return self.perigee_radius - self.body_radius

    @property
    def apogee_altitude(self) -> float:
        """Apogee radius minus the body radius [m]; inf if unbound."""
        return self.apogee_radius - self.body_radius

    @property
    def period(self) -> float:
        """Orbital period 2 pi sqrt(a^3 / mu) [s]; inf if unbound."""
        if not self.is_bound:
            return math.inf
        return TWO_PI * math.sqrt(self.semi_major_axis**3 / self.mu)

    @property
    def specific_energy(self) -> float:
        """Specific orbital energy v^2/2 - mu/r = -mu (1 - e^2) / (2 p) [m^2/s^2]."""
        return -self.mu * (1.0 - self.eccentricity**2) / (2.0 * self.semi_latus_rectum)

    @property
    def specific_angular_momentum(self) -> float:
        """|r x v| = sqrt(mu p) [m^2/s]."""
        return math.sqrt(self.mu * self.semi_latus_rectum)

    @property
    def arg_latitude(self) -> float:
        """Argument of latitude u = arg_perigee + true_anomaly [rad] in [0, 2 pi)."""
        return (self.arg_perigee + self.true_anomaly) % TWO_PI


def _unit_vector(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _angle_about(axis: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Angle [rad] in [0, 2 pi) from unit vector a to unit vector b, positive about axis."""
    angle = math.atan2(float(np.dot(axis, np.cross(a, b))), float(np.dot(a, b)))
    return angle % TWO_PI


def elements_from_state(
    r: ArrayLike, v: ArrayLike, mu: float = MU_EARTH, body_radius: float = R_EARTH
) -> OsculatingElements:
    """Osculating elements of the inertial state r [m], v [m/s] about a body of GM ``mu``.

    Handles ellipses, parabolas and hyperbolas (escape: a < 0, apogee inf, period inf).
    Altitudes are measured from ``body_radius`` [m]. Equatorial orbits get ``raan = 0`` and
    ``arg_perigee`` from the x-axis; circular orbits get ``arg_perigee = 0`` and
    ``true_anomaly`` from the node (see the module docstring). A radial (rectilinear) state,
    r parallel to v, has no orbit plane and raises :class:`~webmbs.errors.InputError`.
    """
    r_vec = check.vector3("r", r, "m")
    v_vec = check.vector3("v", v, "m/s")
    mu = check.positive("mu", mu, "m^3/s^2")
    body_radius = check.non_negative("body_radius", body_radius, "m")
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
            return _elements(r_vec, v_vec, mu, body_radius)
    except (FloatingPointError, OverflowError, InputError) as exc:
        if isinstance(exc, InputError) and ("'r'" in str(exc) or "'v'" in str(exc)):
            raise
        raise InputError(
            f"'r' {r_vec.tolist()} m and 'v' {v_vec.tolist()} m/s (with 'mu' {mu!r}) must "
            f"give finite osculating elements ({exc})"
        ) from None


def _elements(
    r_vec: np.ndarray, v_vec: np.ndarray, mu: float, body_radius: float
) -> OsculatingElements:
    """The elements of a checked state (any overflow raises)."""
    r_norm = float(np.linalg.norm(r_vec))
    if r_norm == 0.0:
        raise InputError("'r' must be a non-zero position [m] (got [0.0, 0.0, 0.0])")
    h_vec = np.cross(r_vec, v_vec)
    h_norm = float(np.linalg.norm(h_vec))
    if h_norm <= 1e-12 * r_norm * max(float(np.linalg.norm(v_vec)), 1e-300):
        raise InputError(
            f"'r' and 'v' must not be parallel: a rectilinear trajectory has no orbit plane "
            f"(got r = {r_vec.tolist()} m, v = {v_vec.tolist()} m/s)"
        )
    h_hat = h_vec / h_norm
    e_vec = (
        (float(np.dot(v_vec, v_vec)) - mu / r_norm) * r_vec - float(np.dot(r_vec, v_vec)) * v_vec
    ) / mu
    # Remove the roundoff component of e along h so that e lies in the orbit plane.
    e_vec = e_vec - float(np.dot(e_vec, h_hat)) * h_hat
    e = float(np.linalg.norm(e_vec))
    p = h_norm**2 / mu
    k_cross_h = np.array([-h_vec[1], h_vec[0], 0.0])  # z x h, along the ascending node
    node_norm = float(np.linalg.norm(k_cross_h))
    # atan2 keeps full precision near i = 0 and i = pi, where acos(h_z / h) does not.
    inclination = math.atan2(node_norm, float(h_vec[2]))

    if node_norm / h_norm < EQUATORIAL_TOLERANCE:
        node = np.array([1.0, 0.0, 0.0])
        raan = 0.0
    else:
        node = _unit_vector(k_cross_h)
        raan = math.atan2(float(node[1]), float(node[0])) % TWO_PI

    if e < CIRCULAR_TOLERANCE:
        perigee_dir = node
        arg_perigee = 0.0
    else:
        perigee_dir = e_vec / e
        arg_perigee = _angle_about(h_hat, node, perigee_dir)

    true_anomaly = _angle_about(h_hat, perigee_dir, r_vec / r_norm)
    return OsculatingElements(
        semi_latus_rectum=p,
        eccentricity=e,
        inclination=inclination,
        raan=raan,
        arg_perigee=arg_perigee,
        true_anomaly=true_anomaly,
        mu=mu,
        body_radius=body_radius,
    )


__all__ = [
    "CIRCULAR_TOLERANCE",
    "EQUATORIAL_TOLERANCE",
    "OsculatingElements",
    "elements_from_state",
]
