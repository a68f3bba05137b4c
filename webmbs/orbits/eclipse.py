"""Earth's shadow: the Sun's direction at a date, the cylindrical shadow and eclipse times.

A solar-powered tether motor (the MMET of McKenzie 2010, ch. 4) is switched off while the
facility is in the Earth's shadow. This module gives the pieces, in plain numpy/scipy:

- :func:`sun_direction` the unit vector from the Earth to the Sun in the Earth-centred
  inertial frame at a date, from the Astronomical Almanac's low-precision solar coordinates.
- :func:`in_shadow` the cylindrical shadow test, vectorised over positions.
- :class:`Eclipse` a record of the Sun's direction (fixed over a run, or turning at a given
  rate about the ecliptic pole) and the shadowing body's radius; ``shadow(t, r)`` and
  ``illumination(t, r)`` give the motor switch along a trajectory.
- :func:`shadow_intervals` the entry and exit times of the shadow on a Keplerian orbit.
- Closed forms for checks: :func:`beta_angle`, :func:`critical_beta_angle` and
  :func:`circular_shadow_fraction`.

Shadow model. Cylindrical (no penumbra): a point r is in shadow when r . s < 0 and
|r - (r . s) s| < R, with s the unit vector to the Sun and R the body's radius
(analytic-references.md, Eclipse). The Sun is taken to be infinitely far away; the real umbra
is a cone of half-angle about 0.27 deg, so near a 400 km orbit the cylinder overestimates the
umbra and underestimates the penumbra by some seconds per pass.

Frames and time. ECI is the J2000 mean equator and equinox (x towards the mean vernal equinox
of J2000.0, z along the J2000 mean pole), the frame orbit elements are usually given in.
:func:`sun_direction` can also return the mean equator and equinox *of date*, which the
Almanac formulae refer to. Times ``t`` [s] of :class:`Eclipse` and :func:`shadow_intervals`
are measured from the same epoch as the :class:`~webmbs.orbits.orbit.Orbit` (its t = 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import date, datetime, timezone
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq, minimize_scalar

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.orbits.constants import OBLIQUITY_J2000, R_EARTH
from webmbs.orbits.orbit import Orbit

TWO_PI = 2.0 * math.pi

#: Julian date of the epoch J2000.0, 2000-01-01 12:00 [d].
JD_J2000: float = 2451545.0

#: Days in a Julian century [d].
DAYS_PER_JULIAN_CENTURY: float = 36525.0

#: Tropical year (equinox to equinox) used for the Sun's mean apparent motion [d].
TROPICAL_YEAR_DAYS: float = 365.2422

#: Mean apparent angular rate of the Sun about the ecliptic pole, 2 pi / 365.2422 d [rad/s].
SUN_MEAN_RATE: float = TWO_PI / (TROPICAL_YEAR_DAYS * 86400.0)

#: Frames :func:`sun_direction` can return.
SUN_FRAMES: tuple[str, ...] = ("j2000", "of_date")

_UNIX_EPOCH_JD = 2440587.5  # 1970-01-01 00:00 UTC
_UNIX_EPOCH = datetime(1970, 1, 1, tzinfo=timezone.utc)
_ARCSEC = math.pi / (180.0 * 3600.0)

# ---------------------------------------------------------------------------------------------
# Dates and the Sun's direction
# ---------------------------------------------------------------------------------------------


def julian_date(moment: datetime) -> float:
    """Julian date [d] of a :class:`~datetime.datetime` (naive means UTC).

    A time-zone aware datetime is converted to UTC first. JD = 2440587.5 + days since
    1970-01-01 00:00 UTC, to the microsecond. Leap seconds are ignored (UTC is treated as
    uniform), and no UT1 or TT correction is applied; both are far below the accuracy of
    :func:`sun_direction`.
    """
    if not isinstance(moment, datetime):
        raise InputError(
            f"'moment' must be a datetime (naive = UTC) (got {type(moment).__name__} {moment!r})"
        )
    aware = moment.replace(tzinfo=timezone.utc) if moment.tzinfo is None else moment
    delta = aware - _UNIX_EPOCH
    days = delta.days + (delta.seconds + delta.microseconds * 1e-6) / 86400.0
    return _UNIX_EPOCH_JD + days


EPOCH_SPAN_D = 3.7e6  # Julian dates within +-10 000 years of J2000 [d]


def _epoch_jd(epoch: Any) -> float:
    if isinstance(epoch, datetime):
        return julian_date(epoch)
    if isinstance(epoch, date):
        raise InputError(
            f"'epoch' must be a datetime (naive = UTC) or a Julian date [d], not a date "
            f"without a time of day (got {epoch!r}): use datetime({epoch.year}, {epoch.month}, "
            f"{epoch.day})"
        )
    if isinstance(epoch, bool) or not isinstance(epoch, (int, float, np.integer, np.floating)):
        raise InputError(
            "'epoch' must be a datetime (naive = UTC) or a Julian date [d] "
            f"(got {type(epoch).__name__} {epoch!r})"
        )
    # the almanac's series (and its precession, a cubic in centuries) hold for a few
    # thousand years about J2000; far beyond, T**3 overflows
    return check.in_range("epoch", epoch, JD_J2000 - EPOCH_SPAN_D, JD_J2000 + EPOCH_SPAN_D, "d")


def _rot1(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _rot2(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _rot3(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def precession_matrix(jd: float) -> np.ndarray:
    """IAU 1976 precession matrix P [-] from J2000 to the mean equator and equinox of date.

    ``r_of_date = P @ r_j2000`` with P = R3(-z) R2(theta) R3(-zeta) and (T Julian centuries
    from J2000.0, angles in arcsec; Lieske et al., Astron. Astrophys. 58, 1-16 (1977); Meeus,
    *Astronomical Algorithms*, 2nd ed. (1998), eq. 21.2):
    zeta = 2306.2181 T + 0.30188 T^2 + 0.017998 T^3,
    z = 2306.2181 T + 1.09468 T^2 + 0.018203 T^3,
    theta = 2004.3109 T - 0.42665 T^2 - 0.041833 T^3.
    ``jd`` is a Julian date [d] (the TT - UT difference, about a minute, is neglected).
    """
    T = (check.real("jd", jd, "d") - JD_J2000) / DAYS_PER_JULIAN_CENTURY
    zeta = (2306.2181 * T + 0.30188 * T**2 + 0.017998 * T**3) * _ARCSEC
    z = (2306.2181 * T + 1.09468 * T**2 + 0.018203 * T**3) * _ARCSEC
    theta = (2004.3109 * T - 0.42665 * T**2 - 0.041833 * T**3) * _ARCSEC
    return _rot3(-z) @ _rot2(theta) @ _rot3(-zeta)


def sun_direction(epoch: datetime | float, frame: str = "j2000") -> np.ndarray:
    """Unit vector from the Earth's centre to the Sun [-] at ``epoch``, in an equatorial frame.

    ``epoch`` is a :class:`~datetime.datetime` (UTC; naive means UTC) or a Julian date [d].
    With d = JD - 2451545.0 (Astronomical Almanac, section C, "Low precision formulas for the
    Sun"; accuracy about 0.01 deg between 1950 and 2050)::

        L = 280.460 + 0.9856474 d                 mean longitude [deg]
        g = 357.528 + 0.9856003 d                 mean anomaly [deg]
        lambda = L + 1.915 sin g + 0.020 sin 2g   ecliptic longitude [deg] (latitude 0)
        eps = 23.439 - 0.0000004 d                obliquity of the ecliptic [deg]
        s = (cos lambda, cos eps sin lambda, sin eps sin lambda)

    These are referred to the mean equator and equinox *of date* (``frame="of_date"``).
    The default ``frame="j2000"`` rotates them to the J2000 mean equator and equinox, the ECI
    frame of :class:`~webmbs.orbits.orbit.Orbit`, with the IAU 1976 precession
    (:func:`precession_matrix`): the two differ by about 0.014 deg per year from 2000
    (0.34 deg in 2024), more than the formulae's error. Nutation (< 0.006 deg) is neglected.
    Outside 1950-2050 the error grows slowly (a few hundredths of a degree a century away).
    Returns a read-only 3-vector.
    """
    jd = _epoch_jd(epoch)
    frame = check.one_of("frame", frame, SUN_FRAMES)
    d = jd - JD_J2000
    mean_longitude = (280.460 + 0.9856474 * d) % 360.0
    g = math.radians((357.528 + 0.9856003 * d) % 360.0)
    lam = math.radians(mean_longitude + 1.915 * math.sin(g) + 0.020 * math.sin(2.0 * g))
    eps = math.radians(23.439 - 0.0000004 * d)
    s = np.array([math.cos(lam), math.cos(eps) * math.sin(lam), math.sin(eps) * math.sin(lam)])
    if frame == "j2000":
        s = precession_matrix(jd).T @ s
    s = s / np.linalg.norm(s)
    s.setflags(write=False)
    return s


#: North pole of the J2000 ecliptic in J2000 equatorial coordinates [-]: R1(-eps0) (0, 0, 1).
ECLIPTIC_POLE_J2000: np.ndarray = _rot1(-OBLIQUITY_J2000) @ np.array([0.0, 0.0, 1.0])
ECLIPTIC_POLE_J2000.setflags(write=False)

# ---------------------------------------------------------------------------------------------
# Cylindrical shadow
# ---------------------------------------------------------------------------------------------


def _positions(r: ArrayLike) -> np.ndarray:
    arr = check.real_array("r", r, "m")
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise InputError(f"'r' must have shape (..., 3) [m] (got shape {arr.shape})")
    return arr


def _unit_sun(sun_dir: ArrayLike, name: str = "sun_dir") -> np.ndarray:
    s = check.vector3(name, sun_dir)
    norm = float(np.linalg.norm(s))
    if norm == 0.0:
        raise InputError(f"'{name}' must be a non-zero 3-vector (got {s.tolist()})")
    return s / norm


def _shadow_core(r: np.ndarray, s: np.ndarray, body_radius: float) -> np.ndarray:
    """Cylindrical shadow test for positions r (..., 3) and unit Sun vectors s (..., 3)."""
    rs = np.sum(r * s, axis=-1)
    perp = r - rs[..., None] * s
    return (rs < 0.0) & (np.sum(perp * perp, axis=-1) < body_radius * body_radius)


def _as_result(mask: np.ndarray) -> np.ndarray | bool:
    return bool(mask) if mask.ndim == 0 else mask


def in_shadow(r: ArrayLike, sun_dir: ArrayLike, body_radius: float = R_EARTH) -> np.ndarray | bool:
    """True where the position r [m] is in the body's cylindrical shadow.

    ``r`` is one position (3,) or an array of them (..., 3) in the frame of ``sun_dir`` (a
    3-vector towards the Sun, normalised here). In shadow when r . s < 0 (night side) and
    |r - (r . s) s| < ``body_radius`` [m] (inside the cylinder); points on the boundary are lit.
    Returns a bool for one position, otherwise a bool array of shape r.shape[:-1].
    """
    positions = _positions(r)
    s = _unit_sun(sun_dir)
    radius = check.positive("body_radius", body_radius, "m")
    return _as_result(_shadow_core(positions, s, radius))


@dataclass(frozen=True)
class Eclipse:
    """The Sun's direction and the shadowing body, to switch a solar-powered motor.

    Attributes:
        sun_direction: Unit vector to the Sun at t = 0 in the orbit's inertial frame [-]; any
            non-zero 3-vector is accepted and stored normalised as a tuple. :meth:`at` builds it
            from a date.
        body_radius: Radius of the shadow cylinder [m], > 0 (default the Earth's equatorial radius).
        sun_rate: Angular rate [rad/s] at which the Sun direction turns about the J2000 ecliptic
            north pole (:data:`ECLIPTIC_POLE_J2000`), eastward for a positive rate. 0 (default): the
            direction is fixed over a run, a good approximation for runs of a few days (the Sun
            moves about 1 deg a day). :data:`SUN_MEAN_RATE` = 2 pi / 365.2422 d: the Sun's mean
            apparent motion, neglecting the orbit's eccentricity (the true rate varies by +-3.4 %,
            up to 2 deg of longitude by the equation of centre).

    ``t`` in the methods is the time [s] from the orbit's epoch (t = 0).
    """

    sun_direction: tuple[float, float, float]
    body_radius: float = R_EARTH
    sun_rate: float = 0.0

    def __post_init__(self) -> None:
        s = _unit_sun(self.sun_direction, "sun_direction")
        object.__setattr__(self, "sun_direction", tuple(float(x) for x in s))
        object.__setattr__(
            self, "body_radius", check.positive("body_radius", self.body_radius, "m")
        )
        object.__setattr__(self, "sun_rate", check.real("sun_rate", self.sun_rate, "rad/s"))

    @classmethod
    def at(
        cls,
        epoch: datetime | float,
        *,
        sun_rate: float = 0.0,
        body_radius: float = R_EARTH,
        frame: str = "j2000",
    ) -> Eclipse:
        """The Sun's direction at ``epoch`` (datetime in UTC, or Julian date [d]).

        See :func:`sun_direction` for the formulae and ``frame``; pass
        ``sun_rate=SUN_MEAN_RATE`` to let the Sun advance during the run.
        """
        return cls(
            sun_direction=tuple(sun_direction(epoch, frame)),
            body_radius=body_radius,
            sun_rate=sun_rate,
        )

    def sun_at(self, t: ArrayLike) -> np.ndarray:
        """Unit vector to the Sun at time(s) ``t`` [s]: shape (3,) or t.shape + (3,).

        s(t) = s0 cos a + (k x s0) sin a + k (k . s0)(1 - cos a), a = sun_rate t, with k the
        ecliptic pole (Rodrigues' rotation).
        """
        t_arr = check.real_array("t", t, "s")
        s0 = np.array(self.sun_direction)
        if self.sun_rate == 0.0:
            return np.broadcast_to(s0, (*t_arr.shape, 3)).copy()
        k = ECLIPTIC_POLE_J2000
        a = (self.sun_rate * t_arr)[..., None]
        return s0 * np.cos(a) + np.cross(k, s0) * np.sin(a) + k * float(k @ s0) * (1.0 - np.cos(a))

    def shadow(self, t: ArrayLike, r: ArrayLike) -> np.ndarray | bool:
        """True where position ``r`` [m] (3,) or (..., 3) is in shadow at time(s) ``t`` [s].

        ``t`` and r.shape[:-1] broadcast against each other (one time per position, or one
        time for all). A bool for a single time and position.
        """
        s = self.sun_at(t)
        return _as_result(_shadow_core(_positions(r), s, self.body_radius))

    def illumination(self, t: ArrayLike, r: ArrayLike) -> np.ndarray | float:
        """1.0 where ``r`` [m] is sunlit at ``t`` [s], 0.0 in shadow (a motor's power switch)."""
        lit = 1.0 - np.asarray(self.shadow(t, r), dtype=float)
        return float(lit) if lit.ndim == 0 else lit


# ---------------------------------------------------------------------------------------------
# Shadow entry and exit on a Keplerian orbit
# ---------------------------------------------------------------------------------------------


def shadow_function(orbit: Orbit, eclipse: Eclipse, t: ArrayLike) -> np.ndarray | float:
    """The signed shadow function f(t) [m] along ``orbit``; negative exactly in shadow.

    On the night side (r . s < 0) f = |r - (r . s) s| - R, the distance outside the shadow
    cylinder; on the day side f = |r| - R (> 0 above the surface). The two agree at r . s = 0,
    so f is continuous and its zeros are the shadow entries and exits.
    """
    t_arr = check.real_array("t", t, "s")
    r = orbit.state_at(t_arr).position
    s = eclipse.sun_at(t_arr)
    rs = np.sum(r * s, axis=-1)
    perp = np.linalg.norm(r - rs[..., None] * s, axis=-1)
    f = np.where(rs < 0.0, perp, np.linalg.norm(r, axis=-1)) - eclipse.body_radius
    return float(f) if f.ndim == 0 else f


def shadow_intervals(
    orbit: Orbit,
    eclipse: Eclipse,
    t_start: float,
    t_end: float,
    *,
    max_step: float | None = None,
) -> np.ndarray:
    """Shadow entry and exit times [s] on a Keplerian ``orbit`` between t_start and t_end.

    Returns an array of shape (N, 2), one row (t_entry, t_exit) per shadow pass, in time
    order (shape (0, 2) if the orbit stays lit). A pass already under way at ``t_start`` starts
    there; one still under way at ``t_end`` ends there.

    Method: :func:`shadow_function` is sampled on a uniform grid of step <= ``max_step`` [s]
    (default period / 720); each sign change is refined with :func:`scipy.optimize.brentq`
    (to about 1e-12 s relative). A grazing pass shorter than a step, which leaves no sampled
    point in shadow, is found from the sampled local minima of f: each low enough to hide a
    dip below zero is minimised (bounded Brent), and a negative minimum splits into an entry
    and an exit. Passes in the first or last step of the window may still be missed.
    """
    if not isinstance(orbit, Orbit):
        raise InputError(f"'orbit' must be an Orbit (got {type(orbit).__name__} {orbit!r})")
    if not isinstance(eclipse, Eclipse):
        raise InputError(f"'eclipse' must be an Eclipse (got {type(eclipse).__name__} {eclipse!r})")
    t0 = check.real("t_start", t_start, "s")
    t1 = check.real("t_end", t_end, "s")
    if t1 <= t0:
        raise InputError(f"'t_end' must be > 't_start' {t0!r} [s] (got {t1!r})")
    step = orbit.period / 720.0 if max_step is None else check.positive("max_step", max_step, "s")
    n = max(2, math.ceil((t1 - t0) / step))
    grid = np.linspace(t0, t1, n + 1)
    f = np.asarray(shadow_function(orbit, eclipse, grid))

    def fun(t: float) -> float:
        return float(shadow_function(orbit, eclipse, t))

    xtol = 1e-12 * max(1.0, abs(t0), abs(t1))
    roots: list[float] = []
    inside = f < 0.0
    for i in np.flatnonzero(inside[:-1] != inside[1:]):
        roots.append(brentq(fun, grid[i], grid[i + 1], xtol=xtol))

    # Grazing passes between samples: a sampled local minimum above zero, but low compared
    # with its neighbours (for a parabola the dip below the lowest sample is at most a quarter
    # of the larger neighbouring difference; allow the whole difference).
    mid = f[1:-1]
    rise = np.maximum(f[:-2] - mid, f[2:] - mid)
    candidates = np.flatnonzero((mid >= 0.0) & (f[:-2] > mid) & (f[2:] >= mid) & (mid < rise))
    for j in candidates:
        a, b = grid[j], grid[j + 2]
        best = minimize_scalar(fun, bounds=(a, b), method="bounded", options={"xatol": xtol})
        if best.fun < 0.0:
            roots.append(brentq(fun, a, best.x, xtol=xtol))
            roots.append(brentq(fun, best.x, b, xtol=xtol))

    edges = sorted(roots)
    if inside[0]:
        edges.insert(0, t0)
    if inside[-1]:
        edges.append(t1)
    return np.array(edges, dtype=float).reshape(-1, 2)


# ---------------------------------------------------------------------------------------------
# Closed forms for checks
# ---------------------------------------------------------------------------------------------


def beta_angle(orbit: Orbit, sun_dir: ArrayLike) -> float:
    """Beta angle [rad] in [-pi/2, pi/2]: the Sun's elevation above the orbit plane.

    beta = asin(h . s), h the unit orbit normal (along r x v) and s the unit vector to the
    Sun (``sun_dir``, normalised here); positive when the Sun is on the side of h.
    """
    if not isinstance(orbit, Orbit):
        raise InputError(f"'orbit' must be an Orbit (got {type(orbit).__name__} {orbit!r})")
    s = _unit_sun(sun_dir)
    h = orbit.perifocal_to_inertial()[:, 2]
    return math.asin(max(-1.0, min(1.0, float(h @ s))))


def _circular_radius(radius: Any, body_radius: Any) -> tuple[float, float]:
    r = check.positive("radius", radius, "m")
    rb = check.positive("body_radius", body_radius, "m")
    if r <= rb:
        raise InputError(f"'radius' must be > 'body_radius' {rb!r} [m] (got {r!r})")
    return r, rb


def critical_beta_angle(radius: float, body_radius: float = R_EARTH) -> float:
    """Largest |beta| [rad] at which a circular orbit of ``radius`` [m] still enters the
    cylindrical shadow: asin(body_radius / radius)."""
    r, rb = _circular_radius(radius, body_radius)
    return math.asin(rb / r)


def circular_shadow_fraction(
    radius: float, beta: ArrayLike, body_radius: float = R_EARTH
) -> np.ndarray | float:
    """Fraction of a circular orbit of ``radius`` [m] spent in the cylindrical shadow [-].

    Derivation: write s = cos(beta) p + sin(beta) h, with p the unit projection of the Sun
    direction on the orbit plane and h the orbit normal, and let phi be the orbit angle
    measured from the anti-Sun projection -p. Then r . s = -r cos(beta) cos(phi) and
    |r_perp|^2 = r^2 - (r . s)^2 = r^2 (sin^2 phi + cos^2 phi sin^2 beta). In shadow when
    cos(phi) > 0 and |r_perp| < R, i.e. cos^2 phi > (1 - (R/r)^2) / cos^2 beta: a single arc
    centred on the anti-Sun point with half-angle

        phi_h = acos( sqrt(1 - (R/r)^2) / cos(beta) )
              = asin( sqrt((R/r)^2 - sin^2 beta) / cos(beta) ),

    so the fraction is phi_h / pi (uniform motion). For beta = 0, phi_h = asin(R/r). The arc
    exists while |beta| < asin(R/r) (:func:`critical_beta_angle`); above it the fraction is 0.
    Near the critical beta phi_h ~ sqrt(beta_c - |beta|), so a roundoff of beta gives a
    fraction of order 1e-8 there rather than 0. Vectorised over ``beta`` [rad] in [-pi/2, pi/2].
    """
    r, rb = _circular_radius(radius, body_radius)
    b = check.real_array("beta", beta, "rad")
    if np.any(np.abs(b) > math.pi / 2.0):
        raise InputError(f"'beta' must be in [-pi/2, pi/2] [rad] (got {check.short_repr(b)})")
    x = rb / r
    sin_b = np.abs(np.sin(b))
    gap = np.maximum((x - sin_b) * (x + sin_b), 0.0)
    cos_b = np.where(gap > 0.0, np.cos(b), 1.0)  # cos(beta) > 0 wherever gap > 0
    fraction = np.arcsin(np.minimum(np.sqrt(gap) / cos_b, 1.0)) / math.pi
    return float(fraction) if fraction.ndim == 0 else fraction


__all__ = [
    "DAYS_PER_JULIAN_CENTURY",
    "ECLIPTIC_POLE_J2000",
    "JD_J2000",
    "SUN_FRAMES",
    "SUN_MEAN_RATE",
    "TROPICAL_YEAR_DAYS",
    "Eclipse",
    "beta_angle",
    "circular_shadow_fraction",
    "critical_beta_angle",
    "in_shadow",
    "julian_date",
    "precession_matrix",
    "shadow_function",
    "shadow_intervals",
    "sun_direction",
]
