"""Sun direction, cylindrical shadow and shadow intervals against dates and closed forms."""

from __future__ import annotations

import dataclasses
import math
from datetime import date, datetime, timedelta, timezone

import numpy as np
import pytest

from webmbs.errors import InputError
from webmbs.orbits.constants import OBLIQUITY_J2000, R_EARTH
from webmbs.orbits.eclipse import (
    ECLIPTIC_POLE_J2000,
    SUN_MEAN_RATE,
    Eclipse,
    beta_angle,
    circular_shadow_fraction,
    critical_beta_angle,
    in_shadow,
    julian_date,
    precession_matrix,
    shadow_function,
    shadow_intervals,
    sun_direction,
)
from webmbs.orbits.orbit import Orbit
from webmbs.units import deg, km

# Dates of the 2024 equinox and solstice: US Naval Observatory, "Earth's Seasons and Apsides"
# (aa.usno.navy.mil/data/Earth_Seasons): March equinox 2024-03-20 03:06 UTC, June solstice
# 2024-06-20 20:51 UTC.
MARCH_EQUINOX_2024 = datetime(2024, 3, 20, 3, 6)
JUNE_SOLSTICE_2024 = datetime(2024, 6, 20, 20, 51)


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.atan2(np.linalg.norm(np.cross(a, b)), float(a @ b)))


# ---------------------------------------------------------------------------------------------
# Dates and the Sun
# ---------------------------------------------------------------------------------------------


def test_julian_date_of_known_instants() -> None:
    """J2000.0 is JD 2451545.0 and the Unix epoch JD 2440587.5 (Meeus, ch. 7); aware datetimes
    are converted to UTC."""
    assert julian_date(datetime(2000, 1, 1, 12)) == 2451545.0
    assert julian_date(datetime(1970, 1, 1)) == 2440587.5
    tz = timezone(timedelta(hours=2))
    assert julian_date(datetime(2000, 1, 1, 14, tzinfo=tz)) == 2451545.0
    assert julian_date(datetime(2000, 1, 1, 12, 0, 0, 500000)) == pytest.approx(
        2451545.0 + 0.5 / 86400.0, abs=1e-9
    )


def test_sun_at_the_march_equinox_2024_is_along_x_of_date() -> None:
    """At the equinox the Sun's ecliptic longitude of date is 0: direction (1, 0, 0) within the
    Almanac's 0.01 deg plus nutation (tolerance 0.02 deg)."""
    s = sun_direction(MARCH_EQUINOX_2024, frame="of_date")
    assert _angle_deg(s, np.array([1.0, 0.0, 0.0])) < 0.02


def test_j2000_direction_differs_by_the_precession_since_2000() -> None:
    """The J2000 and of-date directions differ by the general precession in longitude,
    50.29 arcsec/yr over 24.2 yr = 0.338 deg (IAU 1976: p_A = 5029.0966 arcsec/century), and
    the J2000 vector stays on the J2000 ecliptic (its motion, 47 arcsec/century, moves it by
    less than 1e-4 rad)."""
    s = sun_direction(MARCH_EQUINOX_2024)
    s_date = sun_direction(MARCH_EQUINOX_2024, frame="of_date")
    years = (julian_date(MARCH_EQUINOX_2024) - 2451545.0) / 365.25
    assert _angle_deg(s, s_date) == pytest.approx(50.29 * years / 3600.0, abs=0.002)
    assert float(s @ ECLIPTIC_POLE_J2000) == pytest.approx(0.0, abs=1e-4)
    assert s[1] < 0.0  # the equinox of date lies west of (behind) the J2000 equinox


@pytest.mark.parametrize("frame", ["of_date", "j2000"])
def test_declination_at_the_june_solstice_2024(frame: str) -> None:
    """At the solstice the declination equals the obliquity, 23.436 deg in 2024 (within
    0.01 deg; precession hardly moves a point at RA 90 deg in declination)."""
    s = sun_direction(JUNE_SOLSTICE_2024, frame=frame)
    assert math.degrees(math.asin(s[2])) == pytest.approx(23.436, abs=0.01)
    assert np.linalg.norm(s) == pytest.approx(1.0, abs=1e-15)


def test_julian_date_and_datetime_agree() -> None:
    """A Julian date float gives the same direction as the datetime."""
    jd = julian_date(JUNE_SOLSTICE_2024)
    np.testing.assert_array_equal(sun_direction(jd), sun_direction(JUNE_SOLSTICE_2024))


def test_precession_matrix_is_a_rotation_and_identity_at_j2000() -> None:
    """P is orthonormal and equals the identity at J2000.0."""
    np.testing.assert_allclose(precession_matrix(2451545.0), np.eye(3), atol=1e-15)
    P = precession_matrix(2460389.6)
    np.testing.assert_allclose(P @ P.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(P) == pytest.approx(1.0, abs=1e-14)


def test_sun_direction_refuses_bad_epochs() -> None:
    """A date without time, a string, a bool or an unknown frame raise InputError."""
    with pytest.raises(InputError, match="'epoch' must be a datetime"):
        sun_direction(date(2024, 3, 20))  # type: ignore[arg-type]
    with pytest.raises(InputError, match="'epoch'"):
        sun_direction("2024-03-20")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="'epoch'"):
        sun_direction(True)
    with pytest.raises(InputError, match="'frame' must be one of"):
        sun_direction(MARCH_EQUINOX_2024, frame="icrf")
    with pytest.raises(InputError, match="'moment' must be a datetime"):
        julian_date(2451545.0)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------
# Cylindrical shadow
# ---------------------------------------------------------------------------------------------


def test_in_shadow_geometry() -> None:
    """Behind the Earth inside the cylinder: shadow; sunward, beside the cylinder or exactly on
    its boundary: lit. Vectorised over (..., 3)."""
    s = np.array([1.0, 0.0, 0.0])
    r = 7000e3
    assert in_shadow([-r, 0.0, 0.0], s) is True
    assert in_shadow([r, 0.0, 0.0], s) is False
    assert in_shadow([-r, R_EARTH * 0.999, 0.0], s) is True
    assert in_shadow([-r, 0.0, R_EARTH * 1.001], s) is False
    assert in_shadow([-r, R_EARTH, 0.0], s) is False  # boundary: lit
    assert in_shadow([0.0, r, 0.0], s) is False  # terminator plane
    grid = np.array([[[-r, 0, 0], [r, 0, 0]], [[-1e9, 6e6, 0], [-1e9, 7e6, 0]]], dtype=float)
    np.testing.assert_array_equal(in_shadow(grid, s), [[True, False], [True, False]])
    # The Sun vector is normalised and other body radii are honoured.
    assert in_shadow([-r, 0.0, 0.0], [5.0, 0.0, 0.0], body_radius=1.0) is True
    assert in_shadow([-r, 2.0, 0.0], [5.0, 0.0, 0.0], body_radius=1.0) is False


def test_in_shadow_refuses_bad_input() -> None:
    """Wrong shapes, a zero Sun vector and a non-positive radius raise InputError."""
    with pytest.raises(InputError, match=r"'r' must have shape \(\.\.\., 3\)"):
        in_shadow([1.0, 2.0], [1.0, 0.0, 0.0])
    with pytest.raises(InputError, match="'sun_dir' must be a non-zero 3-vector"):
        in_shadow([1.0, 2.0, 3.0], [0.0, 0.0, 0.0])
    with pytest.raises(InputError, match=r"'body_radius' must be > 0 \[m\] \(got -1.0\)"):
        in_shadow([1.0, 2.0, 3.0], [1.0, 0.0, 0.0], body_radius=-1.0)


def test_eclipse_record_normalises_and_validates() -> None:
    """The Sun vector is stored unit-length as a tuple; the record is frozen and validated."""
    ecl = Eclipse(sun_direction=(0.0, 3.0, 4.0))
    assert ecl.sun_direction == (0.0, 0.6, 0.8)
    assert ecl.body_radius == R_EARTH and ecl.sun_rate == 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        ecl.sun_rate = 1.0  # type: ignore[misc]
    with pytest.raises(InputError, match="'sun_direction' must be a non-zero"):
        Eclipse(sun_direction=(0.0, 0.0, 0.0))
    with pytest.raises(InputError, match="'sun_direction' must be a 3-vector"):
        Eclipse(sun_direction=(1.0, 0.0))  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"'body_radius' must be > 0 \[m\] \(got 0.0\)"):
        Eclipse(sun_direction=(1.0, 0.0, 0.0), body_radius=0.0)
    with pytest.raises(InputError, match=r"'sun_rate' must be finite \[rad/s\]"):
        Eclipse(sun_direction=(1.0, 0.0, 0.0), sun_rate=math.inf)


def test_eclipse_at_uses_sun_direction() -> None:
    """Eclipse.at(epoch) holds sun_direction(epoch)."""
    ecl = Eclipse.at(JUNE_SOLSTICE_2024, sun_rate=SUN_MEAN_RATE)
    np.testing.assert_allclose(ecl.sun_direction, sun_direction(JUNE_SOLSTICE_2024), atol=1e-15)
    assert ecl.sun_rate == SUN_MEAN_RATE


def test_fixed_sun_and_moving_sun() -> None:
    """sun_rate = 0 keeps the direction; the mean rate turns it about the ecliptic pole by
    2 pi per 365.2422 d, eastward (x to y at the equinox), keeping its ecliptic latitude."""
    fixed = Eclipse(sun_direction=(1.0, 0.0, 0.0))
    np.testing.assert_array_equal(fixed.sun_at([0.0, 1e6]), [[1.0, 0, 0], [1.0, 0, 0]])
    moving = Eclipse(sun_direction=(1.0, 0.0, 0.0), sun_rate=SUN_MEAN_RATE)
    quarter = 365.2422 * 86400.0 / 4.0
    eps = OBLIQUITY_J2000
    np.testing.assert_allclose(
        moving.sun_at(quarter), [0.0, math.cos(eps), math.sin(eps)], atol=1e-12
    )
    np.testing.assert_allclose(moving.sun_at(4.0 * quarter), [1.0, 0.0, 0.0], atol=1e-12)
    t = np.linspace(0.0, 4.0 * quarter, 7)
    s = moving.sun_at(t)
    assert s.shape == (7, 3)
    np.testing.assert_allclose(np.linalg.norm(s, axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(s @ ECLIPTIC_POLE_J2000, 0.0, atol=1e-14)


def test_shadow_and_illumination_broadcast_over_time_and_positions() -> None:
    """One time for many positions, one position per time; illumination = 1 - shadow."""
    ecl = Eclipse(sun_direction=(1.0, 0.0, 0.0))
    r = np.array([[-7e6, 0.0, 0.0], [7e6, 0.0, 0.0]])
    np.testing.assert_array_equal(ecl.shadow(0.0, r), [True, False])
    np.testing.assert_array_equal(ecl.shadow([0.0, 10.0], r), [True, False])
    np.testing.assert_array_equal(ecl.illumination(0.0, r), [0.0, 1.0])
    assert ecl.illumination(0.0, r[0]) == 0.0
    assert ecl.shadow(0.0, r[1]) is False


# ---------------------------------------------------------------------------------------------
# Closed forms
# ---------------------------------------------------------------------------------------------


def test_circular_fraction_closed_form() -> None:
    """beta = 0: asin(R/r)/pi; at and above the critical beta asin(R/r): 0; even in beta;
    decreasing in |beta|; brute-force sampling of in_shadow agrees."""
    r = R_EARTH + 400 * km
    crit = critical_beta_angle(r)
    assert crit == pytest.approx(math.asin(R_EARTH / r))
    assert circular_shadow_fraction(r, 0.0) == pytest.approx(
        math.asin(R_EARTH / r) / math.pi, rel=1e-15
    )
    assert circular_shadow_fraction(r, crit) == pytest.approx(0.0, abs=1e-7)  # sqrt roundoff
    assert circular_shadow_fraction(r, crit + 1e-9) == 0.0
    assert circular_shadow_fraction(r, 80 * deg) == 0.0
    betas = np.linspace(0.0, crit, 9)
    f = circular_shadow_fraction(r, betas)
    assert np.all(np.diff(f) < 0.0)
    np.testing.assert_allclose(circular_shadow_fraction(r, -betas), f, rtol=0, atol=0)
    # Sampling a circle with the Sun at beta = 40 deg above its plane.
    beta = 40 * deg
    phi = (np.arange(200000) + 0.5) * (2 * math.pi / 200000)
    pts = r * np.stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)], axis=1)
    s = [math.cos(beta), 0.0, math.sin(beta)]
    assert np.mean(in_shadow(pts, s)) == pytest.approx(circular_shadow_fraction(r, beta), abs=2e-5)


def test_closed_forms_refuse_bad_input() -> None:
    """A radius inside the body and |beta| > pi/2 raise InputError naming the argument."""
    with pytest.raises(InputError, match="'radius' must be > 'body_radius'"):
        circular_shadow_fraction(R_EARTH * 0.5, 0.0)
    with pytest.raises(InputError, match=r"'beta' must be in \[-pi/2, pi/2\]"):
        circular_shadow_fraction(2 * R_EARTH, 2.0)
    with pytest.raises(InputError, match=r"'radius' must be > 0 \[m\] \(got -1.0\)"):
        critical_beta_angle(-1.0)
    with pytest.raises(InputError, match="'orbit' must be an Orbit"):
        beta_angle("leo", [1.0, 0.0, 0.0])  # type: ignore[arg-type]


def test_beta_angle_of_simple_geometries() -> None:
    """Equatorial orbit: beta = Sun declination; polar orbit with the Sun along its node:
    beta = 0; Sun along the normal: 90 deg."""
    eq = Orbit.circular(400 * km)
    assert beta_angle(eq, [math.cos(0.3), 0.0, math.sin(0.3)]) == pytest.approx(0.3)
    polar = Orbit.circular(400 * km, inclination=90 * deg, raan=30 * deg)
    node = [math.cos(30 * deg), math.sin(30 * deg), 0.0]
    assert beta_angle(polar, node) == pytest.approx(0.0, abs=1e-15)
    normal = polar.perifocal_to_inertial()[:, 2]
    assert beta_angle(polar, normal) == pytest.approx(math.pi / 2)


# ---------------------------------------------------------------------------------------------
# Shadow intervals
# ---------------------------------------------------------------------------------------------


def test_shadow_intervals_of_a_400_km_orbit_with_beta_zero() -> None:
    """Sun in the orbit plane: each full pass lasts period * asin(R/r)/pi (1e-6 relative), the
    passes repeat once per period and the whole window's fraction matches too."""
    orbit = Orbit.circular(400 * km, inclination=51.6 * deg, raan=20 * deg)
    node = np.array([math.cos(20 * deg), math.sin(20 * deg), 0.0])
    ecl = Eclipse(sun_direction=tuple(node))
    assert beta_angle(orbit, node) == pytest.approx(0.0, abs=1e-15)
    T = orbit.period
    iv = shadow_intervals(orbit, ecl, 0.0, 5 * T)
    fraction = circular_shadow_fraction(orbit.semi_major_axis, 0.0)
    assert iv.shape == (5, 2)
    np.testing.assert_allclose(iv[:, 1] - iv[:, 0], fraction * T, rtol=1e-6)
    np.testing.assert_allclose(np.diff(iv[:, 0]), T, rtol=1e-9)
    assert np.sum(iv[:, 1] - iv[:, 0]) / (5 * T) == pytest.approx(fraction, rel=1e-6)
    # Centred on the anti-Sun point, half an orbit after the node crossing (t = 0).
    np.testing.assert_allclose(0.5 * (iv[:, 0] + iv[:, 1]) % T, T / 2, rtol=1e-9)
    # The roots sit on the cylinder.
    np.testing.assert_allclose(shadow_function(orbit, ecl, iv.ravel()), 0.0, atol=1e-3)


@pytest.mark.parametrize("beta_deg", [10.0, 45.0, 69.0])
def test_shadow_duration_depends_on_beta(beta_deg: float) -> None:
    """With the Sun beta above the plane the pass lasts period * phi_h / pi (1e-6 relative)."""
    orbit = Orbit.circular(400 * km)
    beta = beta_deg * deg
    ecl = Eclipse(sun_direction=(math.cos(beta), 0.0, math.sin(beta)))
    assert beta_angle(orbit, ecl.sun_direction) == pytest.approx(beta)
    iv = shadow_intervals(orbit, ecl, 0.0, 3 * orbit.period)
    expected = circular_shadow_fraction(orbit.semi_major_axis, beta) * orbit.period
    assert iv.shape == (3, 2)
    np.testing.assert_allclose(iv[:, 1] - iv[:, 0], expected, rtol=1e-6)


def test_no_eclipse_above_the_critical_beta() -> None:
    """Just above asin(R/r) (70.2 deg at 400 km) the orbit never enters the shadow."""
    orbit = Orbit.circular(400 * km)
    beta = critical_beta_angle(orbit.semi_major_axis) + 0.01 * deg
    ecl = Eclipse(sun_direction=(math.cos(beta), 0.0, math.sin(beta)))
    iv = shadow_intervals(orbit, ecl, 0.0, 10 * orbit.period)
    assert iv.shape == (0, 2)


def test_grazing_pass_shorter_than_the_grid_step_is_found() -> None:
    """Just below the critical beta a pass of a few seconds lies between grid samples; the
    local-minimum refinement still finds it, with the closed-form duration."""
    orbit = Orbit.circular(400 * km)
    beta = critical_beta_angle(orbit.semi_major_axis) - 1e-4 * deg
    ecl = Eclipse(sun_direction=(math.cos(beta), 0.0, math.sin(beta)))
    expected = circular_shadow_fraction(orbit.semi_major_axis, beta) * orbit.period
    step = orbit.period / 50.0
    assert expected < step / 10.0
    iv = shadow_intervals(orbit, ecl, 0.0, 2 * orbit.period, max_step=step)
    assert iv.shape == (2, 2)
    np.testing.assert_allclose(iv[:, 1] - iv[:, 0], expected, rtol=1e-4)


def test_window_edges_clip_a_pass_under_way() -> None:
    """Starting in shadow the first pass starts at t_start; ending in it the last ends at t_end."""
    orbit = Orbit.circular(400 * km)
    ecl = Eclipse(sun_direction=(-1.0, 0.0, 0.0))  # the orbit starts at the anti-Sun point
    T = orbit.period
    iv = shadow_intervals(orbit, ecl, 0.0, T)
    half = circular_shadow_fraction(orbit.semi_major_axis, 0.0) * T / 2.0
    assert iv.shape == (2, 2)
    assert iv[0, 0] == 0.0 and iv[-1, 1] == T
    assert iv[0, 1] == pytest.approx(half, rel=1e-6)
    assert iv[1, 0] == pytest.approx(T - half, rel=1e-6)


def test_shadow_intervals_of_an_elliptic_orbit_match_dense_sampling() -> None:
    """A 300 x 3000 km orbit with the Sun of 2024-03-20: entries and exits agree with a
    1e6-sample scan of in_shadow to one sample spacing and lie on the cylinder."""
    orbit = Orbit.from_altitudes(300 * km, 3000 * km, inclination=30 * deg, arg_perigee=40 * deg)
    s = sun_direction(MARCH_EQUINOX_2024)
    ecl = Eclipse(sun_direction=tuple(s))
    T = orbit.period
    iv = shadow_intervals(orbit, ecl, 0.0, T)
    t = np.linspace(0.0, T, 1_000_001)
    inside = in_shadow(orbit.state_at(t).position, s)
    changes = t[1:][inside[1:] != inside[:-1]]
    dt = t[1] - t[0]
    edges = iv.ravel()
    edges = edges[(edges > 0.0) & (edges < T)]
    assert len(changes) == len(edges) >= 2
    np.testing.assert_allclose(edges, changes, atol=1.01 * dt)
    np.testing.assert_allclose(shadow_function(orbit, ecl, edges), 0.0, atol=1e-3)


@pytest.mark.parametrize("shadow_at", ["apogee", "perigee"])
def test_elliptic_pass_centred_on_an_apse_matches_keplers_equation(shadow_at: str) -> None:
    """Sun along the apse line, in the orbit plane: the shadow is symmetric about the apse
    opposite the Sun and ends where r(nu) |sin nu| = R, i.e. p |sin nu| = R (1 + e cos nu).
    Solving that for nu (brentq in anomaly, not time) and converting with Kepler's equation
    gives the pass duration 2 |M(nu_exit) - M(apse)| / n (1e-6 relative)."""
    from scipy.optimize import brentq

    from webmbs.orbits.kepler import mean_from_true

    orbit = Orbit.from_altitudes(300 * km, 3000 * km, inclination=30 * deg, arg_perigee=40 * deg)
    P_hat = orbit.perifocal_to_inertial()[:, 0]
    e, p = orbit.eccentricity, orbit.semi_latus_rectum
    apse = math.pi if shadow_at == "apogee" else 0.0
    sun = P_hat if shadow_at == "apogee" else -P_hat
    ecl = Eclipse(sun_direction=tuple(sun))

    def g(nu: float) -> float:
        return p * abs(math.sin(nu)) - R_EARTH * (1.0 + e * math.cos(nu))

    nu_exit = brentq(g, apse, apse + math.pi / 2.0, xtol=1e-15)
    duration = 2.0 * (mean_from_true(nu_exit, e) - mean_from_true(apse, e)) / orbit.mean_motion
    T = orbit.period
    iv = shadow_intervals(
        orbit,
        ecl,
        T / 4.0 if shadow_at == "perigee" else 0.0,
        T / 4.0 + T if shadow_at == "perigee" else T,
    )
    assert iv.shape == (1, 2)
    assert iv[0, 1] - iv[0, 0] == pytest.approx(duration, rel=1e-6)


def test_moving_sun_roots_lie_on_the_moving_cylinder() -> None:
    """With a (deliberately fast) Sun rate the roots satisfy the shadow condition at their own
    time, and the passes differ from those with the Sun fixed."""
    orbit = Orbit.circular(400 * km, inclination=51.6 * deg)
    fast = Eclipse(sun_direction=(1.0, 0.0, 0.0), sun_rate=1000 * SUN_MEAN_RATE)
    t_end = 3 * orbit.period
    iv = shadow_intervals(orbit, fast, 0.0, t_end)
    roots = iv.ravel()[(iv.ravel() > 0.0) & (iv.ravel() < t_end)]
    assert len(roots) >= 5
    np.testing.assert_allclose(shadow_function(orbit, fast, roots), 0.0, atol=1e-3)
    fixed = shadow_intervals(orbit, dataclasses.replace(fast, sun_rate=0.0), 0.0, 3 * orbit.period)
    assert abs(iv[-1, 0] - fixed[-1, 0]) > 1.0


def test_shadow_intervals_refuse_bad_input() -> None:
    """Wrong types, an empty window and a non-positive step raise InputError."""
    orbit = Orbit.circular(400 * km)
    ecl = Eclipse(sun_direction=(1.0, 0.0, 0.0))
    with pytest.raises(InputError, match="'orbit' must be an Orbit"):
        shadow_intervals("leo", ecl, 0.0, 1.0)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="'eclipse' must be an Eclipse"):
        shadow_intervals(orbit, (1, 0, 0), 0.0, 1.0)  # type: ignore[arg-type]
    with pytest.raises(InputError, match=r"'t_end' must be > 't_start' 10.0 \[s\] \(got 5.0\)"):
        shadow_intervals(orbit, ecl, 10.0, 5.0)
    with pytest.raises(InputError, match=r"'max_step' must be > 0 \[s\] \(got 0.0\)"):
        shadow_intervals(orbit, ecl, 0.0, 10.0, max_step=0.0)
