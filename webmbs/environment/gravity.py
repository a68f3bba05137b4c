"""Zonal gravity: the Earth's field beyond the point mass, degrees 2 to 6.

The zonal potential energy per unit mass is

    U_zonal = +(mu / r) sum_{k=2..N} J_k (R / r)^k P_k(s),   s = z / r,

(the complete potential being -(mu / r) [1 - sum J_k (R / r)^k P_k(s)]), so the acceleration
a = -grad U_zonal of degree k is

    a_k = mu J_k R^k / r^(k+2) [((k+1) P_k(s) + s P_k'(s)) r_hat - P_k'(s) e_z],

with e_z the Earth's spin axis. The Legendre polynomials come from the recurrence
(k+1) P_{k+1} = (2k+1) s P_k - k P_{k-1} and their derivatives from
P'_{k+1} = P'_{k-1} + (2k+1) P_k, which, unlike the form with 1 / (1 - s^2), holds at the poles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from webmbs import validators as check
from webmbs.errors import InputError

#: Unnormalised zonal coefficients (J2, J3, J4, J5, J6) [-] of the JGM-3 model, as listed by
#: Vallado, *Fundamentals of Astrodynamics and Applications*, ch. 8 (JGM-3 / EGM-96 values).
JGM3_ZONALS: tuple[float, ...] = (
    1.08262668e-3,
    -2.53265649e-6,
    -1.61962159e-6,
    -2.27296083e-7,
    5.40681239e-7,
)

#: Highest degree a :class:`ZonalGravity` evaluates.
MAX_DEGREE = 6


@dataclass(frozen=True)
class ZonalGravity:
    """The zonal part of the Earth's field beyond the point mass, in axes whose z is the
    Earth's spin axis (the inertial frame's z).

    Attributes:
        j_max: Highest degree kept, 2 to 6 (2: J2 only).
        coefficients: J2, J3, ... in order [-]; at least ``j_max - 1`` finite values (any
            beyond degree ``j_max`` are ignored). Defaults to :data:`JGM3_ZONALS`.
    """

    j_max: int = 2
    coefficients: tuple[float, ...] = JGM3_ZONALS

    def __post_init__(self) -> None:
        j_max = check.integer_at_least("j_max", self.j_max, 2)
        if j_max > MAX_DEGREE:
            raise InputError(f"'j_max' must be an integer in [2, {MAX_DEGREE}] (got {j_max!r})")
        items = check.records("coefficients", self.coefficients, "real numbers (J2, J3, ...)")
        values = tuple(check.real(f"coefficients[{i}]", c) for i, c in enumerate(items))
        if len(values) < j_max - 1:
            raise InputError(
                f"'coefficients' must hold at least {j_max - 1} values (J2..J{j_max}) for "
                f"j_max = {j_max} (got {len(values)})"
            )
        object.__setattr__(self, "j_max", j_max)
        object.__setattr__(self, "coefficients", values)

    @property
    def degrees(self) -> tuple[int, ...]:
        """The degrees evaluated, 2..j_max."""
        return tuple(range(2, self.j_max + 1))

    def acceleration(self, r: np.ndarray, mu: float, radius: float) -> np.ndarray:
        """Zonal accelerations at positions ``r`` (n, 3) [m], without the point-mass term
        -mu r / r^3 [m/s^2], shape (n, 3). ``mu`` [m^3/s^2], ``radius`` the reference
        (equatorial) radius R [m]."""
        r = _positions(r)
        dist, s, r_hat = _geometry(r)
        p, dp = legendre(s, self.j_max)
        radial = np.zeros_like(dist)
        axial = np.zeros_like(dist)
        ratio = radius / dist
        scale = mu / (dist * dist) * ratio  # mu R^k / r^(k+2) at k = 1, then times R / r
        for k in self.degrees:
            scale = scale * ratio
            factor = self.coefficients[k - 2] * scale
            radial += factor * ((k + 1) * p[k] + s * dp[k])
            axial -= factor * dp[k]
        out = radial[:, None] * r_hat
        out[:, 2] += axial
        return out

    def potential(self, r: np.ndarray, mu: float, radius: float) -> np.ndarray:
        """Potential energy per unit mass of the zonal terms, +(mu / r) sum J_k (R / r)^k
        P_k(z / r) [J/kg], shape (n,), so that :meth:`acceleration` = -grad of it."""
        r = _positions(r)
        dist, s, _ = _geometry(r)
        p, _ = legendre(s, self.j_max)
        total = np.zeros_like(dist)
        for k in self.degrees:
            total += self.coefficients[k - 2] * (radius / dist) ** k * p[k]
        return mu / dist * total


def legendre(s: np.ndarray, degree: int) -> tuple[np.ndarray, np.ndarray]:
    """Legendre polynomials P_0..P_degree and their derivatives at ``s`` (n,), each of shape
    (degree + 1, n), by the three-term recurrence (valid for |s| <= 1, poles included)."""
    s = np.asarray(s, dtype=float)
    p = np.empty((degree + 1, *s.shape))
    dp = np.empty_like(p)
    p[0], dp[0] = 1.0, 0.0
    if degree >= 1:
        p[1], dp[1] = s, 1.0
    for k in range(1, degree):
        p[k + 1] = ((2 * k + 1) * s * p[k] - k * p[k - 1]) / (k + 1)
        dp[k + 1] = dp[k - 1] + (2 * k + 1) * p[k]
    return p, dp


def secular_rates(
    a: float, e: float, inclination: float, mu: float, radius: float, j2: float
) -> tuple[float, float, float]:
    """First-order secular rates of a Keplerian orbit under J2 [rad/s]:
    (dRAAN/dt, d(argument of perigee)/dt, dM/dt), with n = sqrt(mu / a^3), p = a (1 - e^2):

        dRAAN/dt = -(3/2) n J2 (R / p)^2 cos i,
        domega/dt = (3/4) n J2 (R / p)^2 (5 cos^2 i - 1),
        dM/dt = n [1 + (3/4) J2 (R / p)^2 sqrt(1 - e^2) (3 cos^2 i - 1)].

    ``a`` semi-major axis [m], ``e`` eccentricity in [0, 1), ``inclination`` [rad], ``mu``
    [m^3/s^2], ``radius`` R [m], ``j2`` [-]. These are rates of mean elements.
    """
    a = check.positive("a", a, "m")
    e = check.in_range("e", e, 0.0, 1.0, high_open=True)
    inclination = check.real("inclination", inclination, "rad")
    mu = check.positive("mu", mu, "m^3/s^2")
    radius = check.positive("radius", radius, "m")
    j2 = check.real("j2", j2)
    n = math.sqrt(mu / a**3)
    k = j2 * (radius / (a * (1.0 - e * e))) ** 2
    c = math.cos(inclination)
    raan_rate = -1.5 * n * k * c
    argp_rate = 0.75 * n * k * (5.0 * c * c - 1.0)
    mean_anomaly_rate = n * (1.0 + 0.75 * k * math.sqrt(1.0 - e * e) * (3.0 * c * c - 1.0))
    return raan_rate, argp_rate, mean_anomaly_rate


def _positions(r: np.ndarray) -> np.ndarray:
    """``r`` as a float (n, 3) array, or InputError."""
    arr = check.numeric_array("r", r, "an (n, 3) array of positions", "m")
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(f"'r' must be an (n, 3) array of positions [m] (got shape {arr.shape})")
    return arr


def _geometry(r: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """|r| (n,), s = z / |r| (n,) and r_hat (n, 3); InputError for a point at the centre."""
    dist = np.sqrt(np.einsum("ij,ij->i", r, r))
    if np.any(dist == 0.0):
        raise InputError("'r' must not contain the Earth's centre (got a position of norm 0 m)")
    r_hat = r / dist[:, None]
    return dist, r_hat[:, 2], r_hat


def fitted_secular_rate(
    t: np.ndarray, angle: np.ndarray, phase: np.ndarray, harmonics: int = 4
) -> float:
    """The secular rate [rad/s] of an osculating ``angle`` [rad] (unwrapped) sampled at
    ``t`` [s]: the slope of a least-squares line fitted together with ``harmonics``
    harmonics of ``phase`` [rad] (the mean anomaly), which take out the short-period terms
    of order J2 that a plain line would keep (compare it with :func:`secular_rates`)."""
    t = check.real_array("t", t, "s")
    angle, phase = (check.real_array(n, x, "rad") for n, x in (("angle", angle), ("phase", phase)))
    if not t.shape == angle.shape == phase.shape or t.ndim != 1 or len(t) < 2 * harmonics + 3:
        raise InputError(
            f"'t', 'angle' and 'phase' must be 1-D of one length, at least {2 * harmonics + 3} "
            f"(got shapes {t.shape}, {angle.shape}, {phase.shape})"
        )
    cols = [np.ones_like(t), t - t.mean()]
    for k in range(1, harmonics + 1):
        cols += [np.cos(k * phase), np.sin(k * phase)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), angle, rcond=None)
    return float(coef[1])
