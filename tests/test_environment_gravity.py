"""Zonal gravity: the J2 term against its Cartesian closed form, every degree against a finite
difference of its potential, symmetries, the poles, input checks and the J2 secular rates."""

from __future__ import annotations

import math

import numpy as np
import pytest

from webmbs.environment.gravity import (
    JGM3_ZONALS,
    ZonalGravity,
    legendre,
    secular_rates,
)
from webmbs.errors import InputError
from webmbs.orbits.constants import MU_EARTH, R_EARTH

MU, R = MU_EARTH, R_EARTH


def _points(n: int = 40, seed: int = 3) -> np.ndarray:
    """Random positions between 6 700 and 42 000 km, all directions."""
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    return direction * rng.uniform(6.7e6, 4.2e7, size=n)[:, None]


def _single(k: int) -> ZonalGravity:
    """A field of degree k alone (J_k = 1e-3 and the others zero)."""
    coefficients = tuple(1e-3 if j == k else 0.0 for j in range(2, 7))
    return ZonalGravity(j_max=6, coefficients=coefficients)


def test_j2_matches_cartesian_formulas():
    r = _points()
    x, y, z = r.T
    rn = np.linalg.norm(r, axis=1)
    j2 = JGM3_ZONALS[0]
    c = -1.5 * j2 * MU * R**2 / rn**5
    expected = np.stack(
        [
            c * x * (1 - 5 * z**2 / rn**2),
            c * y * (1 - 5 * z**2 / rn**2),
            c * z * (3 - 5 * z**2 / rn**2),
        ],
        axis=1,
    )
    got = ZonalGravity(j_max=2).acceleration(r, MU, R)
    # Relative to the J2 acceleration's scale (3/2) J2 mu R^2 / r^4 at each point: two ways
    # of summing the same few terms agree to a few ulps.
    scale = 1.5 * j2 * MU * R**2 / rn**4
    assert np.max(np.abs(got - expected) / scale[:, None]) < 1e-13


def test_j2_potential_matches_closed_form():
    r = _points()
    rn = np.linalg.norm(r, axis=1)
    s = r[:, 2] / rn
    j2 = JGM3_ZONALS[0]
    expected = MU / rn * j2 * (R / rn) ** 2 * 0.5 * (3 * s**2 - 1)
    got = ZonalGravity(j_max=2).potential(r, MU, R)
    scale = MU / rn * j2 * (R / rn) ** 2
    assert np.max(np.abs(got - expected) / scale) < 1e-13


@pytest.mark.parametrize("k", [2, 3, 4, 5, 6])
def test_each_degree_is_minus_gradient_of_its_potential(k):
    field = _single(k)
    r = _points(20, seed=k)
    h = 100.0  # [m]
    numeric = np.empty_like(r)
    for axis in range(3):
        step = np.zeros(3)
        step[axis] = h
        numeric[:, axis] = -(field.potential(r + step, MU, R) - field.potential(r - step, MU, R))
    numeric /= 2 * h
    got = field.acceleration(r, MU, R)
    # Relative to the acceleration's scale mu J_k R^k / r^(k+2) (|U| is about that scale
    # times r): the central difference's truncation is ~ (k+2)^2 (h / r)^2 <= 64 (100 /
    # 6.7e6)^2 = 1.4e-8; its rounding ~ (a few ulps of U) r / h <= 1e-15 * 4.2e7 / 100 = 4e-10.
    # Measured: 1.4e-9 at worst (h = 1 m gives 4e-8, rounding-dominated). 1e-7 leaves a margin
    # of 7 over the truncation bound.
    rn = np.linalg.norm(r, axis=1)
    scale = MU * 1e-3 * R**k / rn ** (k + 2)
    assert np.max(np.abs(got - numeric) / scale[:, None]) < 1e-7


def test_sum_of_degrees_is_sum_of_single_degrees():
    r = _points()
    full = ZonalGravity(j_max=6).acceleration(r, MU, R)
    parts = sum(
        ZonalGravity(
            j_max=6,
            coefficients=tuple(c if j == k else 0.0 for j, c in enumerate(JGM3_ZONALS, start=2)),
        ).acceleration(r, MU, R)
        for k in range(2, 7)
    )
    assert np.allclose(full, parts, rtol=1e-13, atol=1e-20)


def test_odd_degree_flips_under_reflection():
    r = _points()
    mirrored = r * np.array([1.0, 1.0, -1.0])
    for k in (3, 5):
        a, b = _single(k).acceleration(r, MU, R), _single(k).acceleration(mirrored, MU, R)
        # odd degree: U(x, y, -z) = -U(x, y, z), so a_z(-z) = +a_z(z), a_xy(-z) = -a_xy(z)
        assert np.allclose(b[:, 2], a[:, 2], rtol=1e-13, atol=0)
        assert np.allclose(b[:, :2], -a[:, :2], rtol=1e-13, atol=0)
    for k in (2, 4, 6):
        a, b = _single(k).acceleration(r, MU, R), _single(k).acceleration(mirrored, MU, R)
        # even degree: a_z flips, a_xy is unchanged
        assert np.allclose(b[:, 2], -a[:, 2], rtol=1e-13, atol=0)
        assert np.allclose(b[:, :2], a[:, :2], rtol=1e-13, atol=0)


def test_j3_pushes_both_poles_the_same_way():
    """J3 < 0: the k = 3 part of a_z has the same sign at both poles (a pear-shaped Earth)."""
    gravity = ZonalGravity(j_max=3, coefficients=(0.0, JGM3_ZONALS[1]))
    poles = np.array([[0.0, 0.0, 7e6], [0.0, 0.0, -7e6]])
    a = gravity.acceleration(poles, MU, R)
    assert a[0, 2] == pytest.approx(a[1, 2], rel=1e-14)
    # At the north pole (s = 1, r_hat = e_z): a_z = mu J3 R^3 / r^5 [(k+1) P_k(1) + P_k'(1)
    # - P_k'(1)] = 4 mu J3 R^3 / r^5, with P_k(1) = 1.
    assert a[0, 2] == pytest.approx(4 * MU * JGM3_ZONALS[1] * R**3 / 7e6**5, rel=1e-13)


def test_poles_are_finite_and_axial():
    poles = np.array([[0.0, 0.0, 7e6], [0.0, 0.0, -7e6], [0.0, 0.0, R]])
    gravity = ZonalGravity(j_max=6)
    a = gravity.acceleration(poles, MU, R)
    u = gravity.potential(poles, MU, R)
    assert np.all(np.isfinite(a)) and np.all(np.isfinite(u))
    assert np.all(a[:, :2] == 0.0)


def test_legendre_values_and_derivatives():
    s = np.linspace(-1, 1, 11)
    p, dp = legendre(s, 6)
    assert np.allclose(p[4], (35 * s**4 - 30 * s**2 + 3) / 8, rtol=0, atol=1e-15)
    assert np.allclose(dp[4], (140 * s**3 - 60 * s) / 8, rtol=0, atol=1e-14)
    assert np.allclose(p[:, -1], 1.0) and np.allclose(
        dp[:, -1], [k * (k + 1) / 2 for k in range(7)]
    )


@pytest.mark.parametrize("j_max", [1, 7, 2.0, True, "2"])
def test_bad_j_max(j_max):
    with pytest.raises(InputError, match="'j_max'"):
        ZonalGravity(j_max=j_max)


def test_bad_coefficients():
    with pytest.raises(InputError, match="'coefficients' must hold at least 3"):
        ZonalGravity(j_max=4, coefficients=(1e-3, 1e-6))
    with pytest.raises(InputError, match=r"'coefficients\[1\]' must be finite"):
        ZonalGravity(j_max=3, coefficients=(1e-3, math.nan))
    with pytest.raises(InputError, match="'coefficients'"):
        ZonalGravity(coefficients=1e-3)


def test_bad_positions():
    gravity = ZonalGravity()
    with pytest.raises(InputError, match=r"'r' must be an \(n, 3\) array"):
        gravity.acceleration(np.zeros(3), MU, R)
    with pytest.raises(InputError, match="'r' must not contain the Earth's centre"):
        gravity.potential(np.zeros((1, 3)), MU, R)


def test_coefficients_are_a_tuple_of_floats():
    gravity = ZonalGravity(j_max=3, coefficients=[1e-3, -2e-6, 5])
    assert gravity.coefficients == (1e-3, -2e-6, 5.0)
    assert gravity.degrees == (2, 3)


def test_secular_rates_signs_and_values():
    a, e = R + 400e3, 0.001
    raan, argp, mean = secular_rates(a, e, math.radians(51.6), MU, R, JGM3_ZONALS[0])
    n = math.sqrt(MU / a**3)
    assert raan < 0  # prograde: the node regresses
    # ISS-like orbit: about -5.0 deg/day
    assert math.degrees(raan) * 86400 == pytest.approx(-5.0, abs=0.1)
    assert argp > 0  # below the critical inclination the perigee advances
    assert mean > n
    raan_retro, _, _ = secular_rates(a, e, math.radians(98.0), MU, R, JGM3_ZONALS[0])
    assert raan_retro > 0  # retrograde (sun-synchronous): the node advances
    critical = math.acos(math.sqrt(1 / 5))  # 63.43 deg
    _, argp_critical, _ = secular_rates(a, e, critical, MU, R, JGM3_ZONALS[0])
    assert abs(argp_critical) < 1e-12 * n
    _, argp_polar, _ = secular_rates(a, e, math.radians(90.0), MU, R, JGM3_ZONALS[0])
    assert argp_polar < 0


def test_secular_rates_bad_inputs():
    j2 = JGM3_ZONALS[0]
    with pytest.raises(InputError, match="'a' must be > 0"):
        secular_rates(-1.0, 0.0, 0.0, MU, R, j2)
    with pytest.raises(InputError, match="'e' must be in"):
        secular_rates(7e6, 1.0, 0.0, MU, R, j2)
    with pytest.raises(InputError, match="'inclination'"):
        secular_rates(7e6, 0.0, math.nan, MU, R, j2)


def test_fitted_secular_rate_removes_short_period_terms():
    """A line plus harmonics of the phase, as osculating elements under J2 look: the fit
    returns the slope to round-off; a plain line through 2.3 periods keeps 8e-4 of it."""
    from webmbs.environment import fitted_secular_rate

    t = np.linspace(0.0, 2.3 * 5600.0, 400)
    phase = 2 * np.pi * t / 5600.0
    angle = 0.3 - 1e-6 * t + 4e-4 * np.sin(2 * phase) + 1e-4 * np.cos(phase)
    assert fitted_secular_rate(t, angle, phase) == pytest.approx(-1e-6, rel=1e-9)
    plain = np.polyfit(t, angle, 1)[0]
    assert abs(plain / -1e-6 - 1) > 1e-4
    with pytest.raises(InputError, match="'t', 'angle' and 'phase'"):
        fitted_secular_rate(t, angle[:-1], phase)
