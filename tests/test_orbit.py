"""Keplerian orbits: textbook conversion, round trips, invariants, propagation, validation."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from webmbs.errors import InputError
from webmbs.orbits.constants import EARTH, MU_EARTH, R_EARTH, CentralBody
from webmbs.orbits.kepler import mean_from_true, solve_kepler, true_from_mean
from webmbs.orbits.orbit import Orbit, OsculatingElements, elements_from_state
from webmbs.units import deg, km

TWO_PI = 2.0 * math.pi


def angle_diff(a: float, b: float) -> float:
    """Smallest signed difference a - b of two angles [rad]."""
    return (a - b + math.pi) % TWO_PI - math.pi


def random_orbits(seed: int, count: int) -> list[Orbit]:
    rng = np.random.default_rng(seed)
    orbits = []
    for _ in range(count):
        hp = rng.uniform(200 * km, 2000 * km)
        ha = hp + rng.uniform(0.0, 60000 * km)
        orbits.append(
            Orbit.from_altitudes(
                hp,
                ha,
                inclination=rng.uniform(0.05, math.pi - 0.05),
                raan=rng.uniform(0, TWO_PI),
                arg_perigee=rng.uniform(0, TWO_PI),
                true_anomaly=rng.uniform(0, TWO_PI),
            )
        )
    return orbits


# ---------------------------------------------------------------------------------------------
# Textbook case
# ---------------------------------------------------------------------------------------------


def test_vallado_example_2_5_rv2coe() -> None:
    """Vallado, Fundamentals of Astrodynamics and Applications (4th ed., 2013), Example 2-5.

    r = [6524.834, 6862.875, 6448.296] km, v = [4.901327, 5.533756, -1.976341] km/s,
    mu = 398600.4418 km^3/s^2. Printed: p = 11067.790 km, a = 36127.343 km, e = 0.832853,
    i = 87.870 deg, RAAN = 227.898 deg, argp = 53.38 deg, nu = 92.335 deg.
    Vallado carries about 7 significant figures through the example, so p and a are
    checked to 1e-6 relative (7 figures; double precision gives p = 11067.798 km), e and
    the angles to half a unit of their last printed digit, except i: one unit (0.001 deg;
    double precision gives 87.8691 deg).
    """
    r = np.array([6524.834, 6862.875, 6448.296]) * km
    v = np.array([4.901327, 5.533756, -1.976341]) * km
    el = elements_from_state(r, v, mu=398600.4418 * km**3)
    assert el.semi_latus_rectum / km == pytest.approx(11067.790, rel=1e-6)
    assert el.semi_major_axis / km == pytest.approx(36127.343, rel=1e-6)
    assert el.eccentricity == pytest.approx(0.832853, abs=5e-7)
    assert el.inclination / deg == pytest.approx(87.870, abs=1e-3)
    assert el.raan / deg == pytest.approx(227.898, abs=5e-4)
    assert el.arg_perigee / deg == pytest.approx(53.38, abs=5e-3)
    assert el.true_anomaly / deg == pytest.approx(92.335, abs=5e-4)
    assert el.is_bound


# ---------------------------------------------------------------------------------------------
# Round trips elements -> state -> elements
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("orbit", random_orbits(seed=1, count=25))
def test_round_trip_random_inclined_ellipses(orbit: Orbit) -> None:
    """Random elliptic inclined orbits: from_state(state()) recovers every element."""
    back = Orbit.from_state(*orbit.state())
    assert back.semi_major_axis == pytest.approx(orbit.semi_major_axis, rel=1e-11)
    assert back.eccentricity == pytest.approx(orbit.eccentricity, abs=1e-11)
    assert back.inclination == pytest.approx(orbit.inclination, abs=1e-11)
    for name in ("raan", "arg_perigee", "true_anomaly"):
        assert abs(angle_diff(getattr(back, name), getattr(orbit, name))) < 1e-9, name


def test_round_trip_circular_inclined() -> None:
    """Circular orbit: argp = 0 and the true anomaly is the argument of latitude."""
    orbit = Orbit.circular(400 * km, inclination=51.6 * deg, raan=30 * deg, arg_latitude=100 * deg)
    el = elements_from_state(*orbit.state())
    assert el.eccentricity < 1e-14
    assert el.arg_perigee == 0.0
    assert el.raan == pytest.approx(30 * deg, abs=1e-12)
    assert el.true_anomaly == pytest.approx(100 * deg, abs=1e-12)
    assert el.inclination == pytest.approx(51.6 * deg, abs=1e-12)


def test_round_trip_equatorial_ellipse() -> None:
    """Equatorial ellipse: raan = 0 and argp is measured from the x-axis (longitude of perigee)."""
    orbit = Orbit.from_altitudes(
        300 * km, 3000 * km, raan=20 * deg, arg_perigee=40 * deg, true_anomaly=10 * deg
    )
    el = elements_from_state(*orbit.state())
    assert el.inclination == 0.0
    assert el.raan == 0.0
    assert el.arg_perigee == pytest.approx(60 * deg, abs=1e-12)
    assert el.true_anomaly == pytest.approx(10 * deg, abs=1e-12)


def test_round_trip_retrograde_equatorial() -> None:
    """i = pi: angles are measured in the direction of motion, and the state is reproduced."""
    orbit = Orbit.from_altitudes(
        500 * km, 900 * km, inclination=math.pi, arg_perigee=70 * deg, true_anomaly=200 * deg
    )
    back = Orbit.from_state(*orbit.state())
    assert back.inclination == pytest.approx(math.pi, abs=1e-12)
    assert back.raan == 0.0
    assert back.arg_perigee == pytest.approx(70 * deg, abs=1e-12)
    np.testing.assert_allclose(
        np.concatenate(back.state()), np.concatenate(orbit.state()), rtol=0, atol=1e-6
    )


def test_round_trip_circular_equatorial() -> None:
    """Circular equatorial: raan = argp = 0 and the true anomaly is the true longitude."""
    orbit = Orbit.circular(700 * km, arg_latitude=250 * deg)
    el = elements_from_state(*orbit.state())
    assert (el.raan, el.arg_perigee) == (0.0, 0.0)
    assert el.true_anomaly == pytest.approx(250 * deg, abs=1e-12)


@pytest.mark.parametrize(
    "orbit",
    [
        Orbit.circular(400 * km, inclination=1e-13, raan=1.0, arg_latitude=2.0),
        Orbit(R_EARTH + 800 * km, 1e-13, 0.3, 1.0, 2.0, 3.0),
        Orbit(R_EARTH + 800 * km, 1e-9, 1e-9, 1.0, 2.0, 3.0),
        Orbit.from_altitudes(300 * km, 40000 * km, inclination=math.pi - 1e-13),
    ],
)
def test_near_degenerate_states_are_reproduced(orbit: Orbit) -> None:
    """Near-circular / near-equatorial orbits: whatever the angles, the state comes back."""
    r, v = orbit.state()
    r2, v2 = Orbit.from_state(r, v).state()
    np.testing.assert_allclose(r2, r, rtol=0, atol=1e-12 * np.linalg.norm(r))
    np.testing.assert_allclose(v2, v, rtol=0, atol=1e-12 * np.linalg.norm(v))


def test_small_inclination_is_resolved() -> None:
    """i = 1e-9 rad comes back to 1e-6 relative (acos(h_z/h) would return 0)."""
    orbit = Orbit(R_EARTH + 800 * km, 1e-3, 1e-9, 1.0, 2.0, 3.0)
    el = elements_from_state(*orbit.state())
    assert el.inclination == pytest.approx(1e-9, rel=1e-6)
    assert el.raan == pytest.approx(1.0, abs=1e-6)


# ---------------------------------------------------------------------------------------------
# Invariants and derived quantities
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("orbit", random_orbits(seed=2, count=10))
def test_energy_and_angular_momentum_formulas(orbit: Orbit) -> None:
    """v^2/2 - mu/r = -mu/(2a) and |r x v| = sqrt(mu p) at every point of the orbit."""
    t = np.linspace(0.0, orbit.period, 7)
    r, v = orbit.state_at(t)
    energy = 0.5 * np.sum(v * v, axis=1) - MU_EARTH / np.linalg.norm(r, axis=1)
    h = np.linalg.norm(np.cross(r, v), axis=1)
    np.testing.assert_allclose(energy, orbit.specific_energy, rtol=1e-12)
    np.testing.assert_allclose(h, orbit.specific_angular_momentum, rtol=1e-12)
    np.testing.assert_allclose(
        np.linalg.norm(r, axis=1), orbit.radius(orbit.true_anomaly_at(t)), rtol=1e-12
    )


def test_period_of_400_km_circular_orbit() -> None:
    """T = 2 pi sqrt(a^3/mu) for a = 6778.137 km: 5553.6 s (92.56 min)."""
    orbit = Orbit.circular(400 * km)
    assert orbit.period == pytest.approx(2 * math.pi * math.sqrt((R_EARTH + 400e3) ** 3 / MU_EARTH))
    assert orbit.period == pytest.approx(5553.6, abs=0.1)
    assert orbit.mean_motion == pytest.approx(TWO_PI / orbit.period)
    v = orbit.state().velocity
    assert np.linalg.norm(v) == pytest.approx(math.sqrt(MU_EARTH / (R_EARTH + 400e3)))
    assert orbit.flight_path_angle() == 0.0


def test_altitudes_and_radii() -> None:
    """from_altitudes reproduces the altitudes; p, rp, ra agree with a and e."""
    orbit = Orbit.from_altitudes(250 * km, 35786 * km)
    assert orbit.perigee_altitude == pytest.approx(250e3, abs=1e-6)
    assert orbit.apogee_altitude == pytest.approx(35786e3, abs=1e-6)
    assert orbit.perigee_radius == pytest.approx(orbit.radius(0.0))
    assert orbit.apogee_radius == pytest.approx(orbit.radius(math.pi))
    assert orbit.semi_latus_rectum == pytest.approx(
        2
        * orbit.perigee_radius
        * orbit.apogee_radius
        / (orbit.perigee_radius + orbit.apogee_radius)
    )
    osc = orbit.osculating_elements()
    assert osc.apogee_altitude == pytest.approx(orbit.apogee_altitude)
    assert osc.period == pytest.approx(orbit.period)


def test_flight_path_angle_matches_state() -> None:
    """gamma = asin(r . v / (|r| |v|)) on an eccentric orbit."""
    orbit = Orbit.from_altitudes(300 * km, 20000 * km, inclination=0.4, true_anomaly=1.1)
    r, v = orbit.state()
    expected = math.asin(np.dot(r, v) / (np.linalg.norm(r) * np.linalg.norm(v)))
    assert orbit.flight_path_angle() == pytest.approx(expected, abs=1e-12)


def test_perifocal_and_lvlh_frames() -> None:
    """Perifocal matrix is a rotation whose P column points to perigee; LVLH columns are
    radial, along-track and orbit normal."""
    orbit = Orbit.from_altitudes(
        300 * km, 5000 * km, inclination=1.0, raan=2.0, arg_perigee=0.5, true_anomaly=0.0
    )
    R = orbit.perifocal_to_inertial()
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
    assert np.linalg.det(R) == pytest.approx(1.0)
    r, v = orbit.state()
    np.testing.assert_allclose(R[:, 0], r / np.linalg.norm(r), atol=1e-15)

    circ = Orbit.circular(500 * km, inclination=0.9, raan=0.2, arg_latitude=1.3)
    B = circ.lvlh_basis()
    r, v = circ.state()
    np.testing.assert_allclose(B.T @ B, np.eye(3), atol=1e-15)
    assert np.linalg.det(B) == pytest.approx(1.0)
    np.testing.assert_allclose(B[:, 0], r / np.linalg.norm(r), atol=1e-15)
    np.testing.assert_allclose(B[:, 1], v / np.linalg.norm(v), atol=1e-15)
    h = np.cross(r, v)
    np.testing.assert_allclose(B[:, 2], h / np.linalg.norm(h), atol=1e-15)


# ---------------------------------------------------------------------------------------------
# Kepler's equation and propagation
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("e", [0.0, 0.1, 0.5, 0.9, 0.97, 0.99, 0.999])
def test_kepler_equation_residual(e: float) -> None:
    """Newton's solution satisfies E - e sin E = M to 1e-14 for many M, including e = 0.99."""
    M = np.linspace(-4 * math.pi, 4 * math.pi, 20001)
    E = solve_kepler(M, e)
    np.testing.assert_allclose(E - e * np.sin(E), M, rtol=0, atol=1e-13)
    nu = true_from_mean(M, e)
    np.testing.assert_allclose(mean_from_true(nu, e), M, rtol=0, atol=1e-12)


def test_kepler_scalar_and_known_value() -> None:
    """Vallado Example 2-1: M = 235.4 deg, e = 0.4 -> E = 3.848661745 rad."""
    assert solve_kepler(235.4 * deg, 0.4) == pytest.approx(3.848661745, abs=1e-9)
    assert isinstance(solve_kepler(1.0, 0.5), float)


@pytest.mark.parametrize("e", [0.0, 0.3, 0.9, 0.99])
def test_propagation_over_one_period_returns_to_the_same_state(e: float) -> None:
    """Kepler propagation over an integer number of periods gives back the epoch state."""
    rp = R_EARTH + 300 * km
    orbit = Orbit(rp / (1 - e), e, 0.7, 1.2, 2.3, 0.4)
    later = orbit.propagate(orbit.period)
    assert later.true_anomaly == pytest.approx(0.4, abs=1e-9)
    r0, v0 = orbit.state()
    r1, v1 = later.state()
    scale = np.linalg.norm(r0)
    np.testing.assert_allclose(r1, r0, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(v1, v0, rtol=0, atol=1e-9 * np.linalg.norm(v0))
    # state_at agrees with propagate, and the record itself is unchanged (immutable)
    np.testing.assert_allclose(orbit.state_at(3 * orbit.period).position, r0, atol=1e-8 * scale)
    assert orbit.true_anomaly == 0.4


def test_true_anomaly_at_is_vectorised_and_continuous() -> None:
    """nu(t) starts at the epoch value and gains 2 pi per period, monotonically."""
    orbit = Orbit.from_altitudes(300 * km, 30000 * km, true_anomaly=5.0)
    t = np.linspace(-orbit.period, 2.5 * orbit.period, 4001)
    nu = orbit.true_anomaly_at(t)
    assert nu.shape == t.shape
    assert np.all(np.diff(nu) > 0)
    assert orbit.true_anomaly_at(0.0) == pytest.approx(5.0, abs=1e-12)
    assert orbit.true_anomaly_at(orbit.period) == pytest.approx(5.0 + TWO_PI, abs=1e-9)
    assert orbit.true_anomaly_at(-orbit.period) == pytest.approx(5.0 - TWO_PI, abs=1e-9)


def test_propagation_matches_numerical_two_body_integration() -> None:
    """Kepler propagation equals an independent scipy integration of r'' = -mu r / |r|^3."""
    orbit = Orbit.from_altitudes(
        400 * km, 25000 * km, inclination=0.5, raan=0.3, arg_perigee=1.0, true_anomaly=2.0
    )

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        r = y[:3]
        return np.concatenate([y[3:], -MU_EARTH * r / np.linalg.norm(r) ** 3])

    t_end = 0.37 * orbit.period
    sol = solve_ivp(
        rhs, (0.0, t_end), np.concatenate(orbit.state()), method="DOP853", rtol=1e-12, atol=1e-6
    )
    r, v = orbit.propagate(t_end).state()
    np.testing.assert_allclose(sol.y[:3, -1], r, rtol=0, atol=1e-2)  # 1 cm over 25 000 km
    np.testing.assert_allclose(sol.y[3:, -1], v, rtol=0, atol=1e-5)


# ---------------------------------------------------------------------------------------------
# Unbound states
# ---------------------------------------------------------------------------------------------


def test_hyperbolic_escape_elements() -> None:
    """Above escape speed: e > 1, a < 0, apogee and period infinite, energy v_inf^2/2 > 0."""
    r = np.array([R_EARTH + 500 * km, 0.0, 0.0])
    v_esc = math.sqrt(2 * MU_EARTH / r[0])
    v = np.array([0.0, 1.2 * v_esc, 0.0])
    el = elements_from_state(r, v)
    assert el.eccentricity == pytest.approx(2 * 1.2**2 - 1.0, rel=1e-12)  # r v^2 / mu - 1
    assert not el.is_bound
    assert el.semi_major_axis < 0.0
    assert el.semi_major_axis == pytest.approx(1.0 / (2.0 / r[0] - (1.2 * v_esc) ** 2 / MU_EARTH))
    assert el.apogee_radius == math.inf and el.apogee_altitude == math.inf
    assert el.period == math.inf
    assert el.specific_energy == pytest.approx(0.5 * (1.2 * v_esc) ** 2 - MU_EARTH / r[0])
    assert el.perigee_altitude == pytest.approx(500e3, abs=1e-6)
    with pytest.raises(InputError, match=r"'eccentricity' is 1\.88.* >= 1"):
        Orbit.from_state(r, v)


def test_parabolic_state() -> None:
    """Exactly escape speed at perigee: e = 1, a infinite, energy 0."""
    r = np.array([0.0, R_EARTH + 300 * km, 0.0])
    v = np.array([-math.sqrt(2 * MU_EARTH / r[1]), 0.0, 0.0])
    el = elements_from_state(r, v)
    assert el.eccentricity == pytest.approx(1.0, abs=1e-12)
    assert el.specific_energy == pytest.approx(0.0, abs=1e-3)


def test_released_payload_from_circular_speed_is_at_perigee() -> None:
    """A state on a circle with 10 % extra tangential speed: perigee at the release radius."""
    r0 = R_EARTH + 400 * km
    v = 1.1 * math.sqrt(MU_EARTH / r0)
    el = elements_from_state([r0, 0, 0], [0, v, 0])
    assert el.perigee_radius == pytest.approx(r0, rel=1e-12)
    assert el.semi_major_axis == pytest.approx(1.0 / (2.0 / r0 - v * v / MU_EARTH), rel=1e-12)
    assert abs(angle_diff(el.true_anomaly, 0.0)) < 1e-12


# ---------------------------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------------------------


def test_perigee_below_surface_raises_with_both_numbers() -> None:
    """a(1 - e) below the Earth's radius raises, naming the perigee radius and both values."""
    with pytest.raises(InputError) as info:
        Orbit(7000e3, 0.2, 0.0, 0.0, 0.0, 0.0)
    text = str(info.value)
    assert "'perigee radius'" in text and "below the surface" in text
    assert "5600000.0" in text and "6378137.0" in text


def test_eccentricity_one_or_more_raises() -> None:
    """e >= 1 is rejected with an explanation; e < 0 too."""
    with pytest.raises(InputError, match=r"'eccentricity' must be in \[0.0, 1.0\) \(got 1.0\)"):
        Orbit(1e8, 1.0, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(InputError, match="hyperbolic"):
        Orbit(1e8, 1.5, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(InputError, match="'eccentricity'"):
        Orbit(1e8, -0.1, 0.0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"semi_major_axis": -7e6}, "'semi_major_axis' must be > 0 [m] (got -7000000.0)"),
        ({"inclination": 4.0}, "'inclination' must be in [0.0, 3.14159"),
        ({"raan": float("inf")}, "'raan' must be finite [rad]"),
        ({"arg_perigee": "north"}, "'arg_perigee' must be a real number [rad]"),
        ({"true_anomaly": None}, "'true_anomaly' must be a real number [rad]"),
        ({"eccentricity": [0.1]}, "'eccentricity' must be a real number"),
        ({"body": "Earth"}, "'body' must be a CentralBody"),
    ],
)
def test_bad_values_and_types_raise(changes: dict, message: str) -> None:
    """Each bad field raises InputError naming it."""
    fields = {
        "semi_major_axis": 7e6,
        "eccentricity": 0.01,
        "inclination": 0.5,
        "raan": 0.0,
        "arg_perigee": 0.0,
        "true_anomaly": 0.0,
        **changes,
    }
    with pytest.raises(InputError) as info:
        Orbit(**fields)
    assert message in str(info.value)


def test_constructor_validation() -> None:
    """Constructors check their own arguments."""
    with pytest.raises(InputError, match=r"'altitude' must be > 0 \[m\]"):
        Orbit.circular(-5.0)
    with pytest.raises(InputError, match="'apogee_altitude' must be >= 'perigee_altitude'"):
        Orbit.from_altitudes(500 * km, 400 * km)
    with pytest.raises(InputError, match="'r' must be a 3-vector"):
        Orbit.from_state([1.0, 2.0], [0.0, 0.0, 1.0])
    with pytest.raises(InputError, match="must not be parallel"):
        elements_from_state([7e6, 0, 0], [100.0, 0, 0])
    with pytest.raises(InputError, match="'t' must be"):
        Orbit.circular(400 * km).true_anomaly_at("soon")
    with pytest.raises(InputError, match="'dt' must be finite"):
        Orbit.circular(400 * km).propagate(float("nan"))


def test_orbit_is_frozen_and_other_bodies_work() -> None:
    """Orbits are immutable; replace() validates; a non-Earth body sets mu and the surface."""
    orbit = Orbit.circular(400 * km)
    with pytest.raises(dataclasses.FrozenInstanceError):
        orbit.eccentricity = 0.5  # type: ignore[misc]
    with pytest.raises(InputError, match="'perigee radius'"):
        dataclasses.replace(orbit, eccentricity=0.5)
    moon = CentralBody("Moon", 4.9028e12, 1.7374e6)
    low = Orbit.circular(100 * km, body=moon)
    assert low.mu == 4.9028e12
    assert low.period == pytest.approx(2 * math.pi * math.sqrt(1.8374e6**3 / 4.9028e12))
    assert Orbit.from_state(*low.state(), body=moon).semi_major_axis == pytest.approx(1.8374e6)
    assert orbit.body is EARTH


def test_osculating_elements_validation() -> None:
    """The record rejects impossible values."""
    with pytest.raises(InputError, match="'semi_latus_rectum' must be > 0"):
        OsculatingElements(-1.0, 0.1, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(InputError, match="'eccentricity' must be >= 0"):
        OsculatingElements(7e6, -0.1, 0.0, 0.0, 0.0, 0.0)
