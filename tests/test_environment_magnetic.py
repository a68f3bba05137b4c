"""The geomagnetic field: the dipole's closed forms at the equator and the pole, its
divergence and curl, tilting as a rotation, the IGRF (through ppigrf) against the dipole and
its own degree-1 part, and input checks."""

from __future__ import annotations

import importlib.util
import math
import sys
from datetime import datetime, timedelta, timezone

import numpy as np
import pytest

from webmbs.environment.magnetic import (
    IGRF_REFERENCE_RADIUS,
    DipoleField,
    IgrfField,
    coefficient_range,
    dipole_of,
)
from webmbs.errors import InputError
from webmbs.orbits.constants import R_EARTH

B0 = 3.0e-5
EPS = np.finfo(float).eps


def _points(n: int = 30, seed: int = 5) -> np.ndarray:
    """Random positions between 6 500 and 42 000 km, all directions."""
    rng = np.random.default_rng(seed)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    return direction * rng.uniform(6.5e6, 4.2e7, size=n)[:, None]


def _rotation(tilt: float, longitude: float) -> np.ndarray:
    """Rz(longitude) Ry(tilt): takes +z to the unit vector at colatitude tilt, longitude."""
    ct, st = math.cos(tilt), math.sin(tilt)
    cl, sl = math.cos(longitude), math.sin(longitude)
    ry = np.array([[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]])
    rz = np.array([[cl, -sl, 0.0], [sl, cl, 0.0], [0.0, 0.0, 1.0]])
    return rz @ ry


# ---------------------------------------------------------------------------------------------
# Dipole
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("radius", [R_EARTH, R_EARTH + 400e3, 4.2e7])
@pytest.mark.parametrize("longitude", [0.0, 1.0, -2.5])
def test_dipole_at_the_equator_points_north(radius, longitude):
    """On the equator B = +z B0 (R / r)^3 (round-off: a few operations on O(1) numbers)."""
    r = radius * np.array([[math.cos(longitude), math.sin(longitude), 0.0]])
    b = DipoleField(b0=B0).field(r)[0]
    expected = B0 * (R_EARTH / radius) ** 3
    np.testing.assert_allclose(b, [0.0, 0.0, expected], rtol=0, atol=8 * EPS * expected)


@pytest.mark.parametrize("radius", [R_EARTH, R_EARTH + 800e3, 2.0e7])
def test_dipole_at_the_north_pole_points_down_twice_as_strong(radius):
    """At the geographic north pole of an aligned dipole B = -r_hat 2 B0 (R / r)^3; at the
    south pole +r_hat (also -z there: field lines leave the southern hemisphere)."""
    field = DipoleField(b0=B0)
    b = field.field(np.array([[0.0, 0.0, radius], [0.0, 0.0, -radius]]))
    expected = 2.0 * B0 * (R_EARTH / radius) ** 3
    np.testing.assert_allclose(b[0], [0.0, 0.0, -expected], rtol=0, atol=8 * EPS * expected)
    np.testing.assert_allclose(b[1], [0.0, 0.0, -expected], rtol=0, atol=8 * EPS * expected)


def test_dipole_axis_opposes_the_geomagnetic_north_pole():
    """m is -z for no tilt; with tilt and pole longitude it points from the geomagnetic north
    pole (colatitude tilt, longitude pole_longitude) through the centre."""
    np.testing.assert_allclose(DipoleField().axis, [0.0, 0.0, -1.0], atol=1e-16)
    field = DipoleField(tilt=0.3, pole_longitude=-1.2)
    pole = _rotation(0.3, -1.2) @ np.array([0.0, 0.0, 1.0])
    np.testing.assert_allclose(field.axis, -pole, atol=4 * EPS)
    # at the geomagnetic north pole the field points straight down
    b = field.field(R_EARTH * pole[None, :])[0]
    np.testing.assert_allclose(b, -2.0 * B0 * pole, atol=16 * EPS * B0)


def _jacobian(field: DipoleField, r: np.ndarray, h: float) -> np.ndarray:
    """dB_i / dx_j (n, 3, 3) by central differences of step h [m]."""
    out = np.empty((r.shape[0], 3, 3))
    for j in range(3):
        step = np.zeros(3)
        step[j] = h
        out[:, :, j] = (field.field(r + step) - field.field(r - step)) / (2.0 * h)
    return out


@pytest.mark.parametrize("tilt", [0.0, 0.2, 2.0])
def test_dipole_is_divergence_and_curl_free(tilt):
    """div B = 0 and curl B = 0 away from the origin, by central differences.

    Tolerance: relative to the size of the gradient, |B| / r (3 B / r for a dipole). With a
    step h = 10 m at r >= 6 500 km the truncation error is about (h / r)^2 = 2e-12 of it and
    the round-off about eps |B| / (h |dB/dx|) = eps r / (3 h) = 5e-11; 1e-8 bounds both with
    room."""
    field = DipoleField(b0=B0, tilt=tilt, pole_longitude=0.7)
    r = _points()
    jac = _jacobian(field, r, h=10.0)
    scale = np.linalg.norm(field.field(r), axis=1) / np.linalg.norm(r, axis=1)
    divergence = np.trace(jac, axis1=1, axis2=2)
    curl = np.stack(
        (
            jac[:, 2, 1] - jac[:, 1, 2],
            jac[:, 0, 2] - jac[:, 2, 0],
            jac[:, 1, 0] - jac[:, 0, 1],
        ),
        axis=1,
    )
    assert np.all(np.abs(divergence) <= 1e-8 * scale)
    assert np.all(np.linalg.norm(curl, axis=1) <= 1e-8 * scale)


@pytest.mark.parametrize(("tilt", "longitude"), [(0.2, -1.27), (1.0, 2.0), (math.pi, 0.5)])
def test_tilted_dipole_is_the_aligned_one_rotated(tilt, longitude):
    """B_tilted(Q r) = Q B_aligned(r), Q the rotation taking +z to the geomagnetic north pole
    (round-off relative to the field's size)."""
    aligned = DipoleField(b0=B0)
    tilted = DipoleField(b0=B0, tilt=tilt, pole_longitude=longitude)
    q = _rotation(tilt, longitude)
    r = _points()
    expected = aligned.field(r) @ q.T
    got = tilted.field(r @ q.T)
    scale = np.linalg.norm(expected, axis=1)[:, None]
    assert np.all(np.abs(got - expected) <= 32 * EPS * scale)


def test_dipole_ignores_the_date_and_scales_with_its_radius():
    """The dipole takes an optional moment and the field scales as radius^3."""
    r = np.array([[7.0e6, 0.0, 0.0]])
    a = DipoleField(b0=B0, radius=6.0e6).field(r)
    b = DipoleField(b0=B0, radius=6.0e6).field(r, datetime(2020, 1, 1))
    np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(a[0, 2], B0 * (6.0 / 7.0) ** 3, rtol=4 * EPS)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"b0": -1.0}, "b0"),
        ({"b0": 0.0}, "b0"),
        ({"tilt": -0.1}, "tilt"),
        ({"tilt": 4.0}, "tilt"),
        ({"pole_longitude": float("nan")}, "pole_longitude"),
        ({"radius": 0.0}, "radius"),
    ],
)
def test_dipole_refuses_bad_parameters(kwargs, name):
    with pytest.raises(InputError, match=f"'{name}'"):
        DipoleField(**kwargs)


@pytest.mark.parametrize(
    "positions", [np.zeros((2, 3)), np.ones(3), np.ones((2, 2)), [[np.nan, 7e6, 0.0]]]
)
def test_dipole_refuses_bad_positions(positions):
    with pytest.raises(InputError, match="'r_fixed'"):
        DipoleField().field(positions)


# ---------------------------------------------------------------------------------------------
# IGRF
# ---------------------------------------------------------------------------------------------

needs_ppigrf = pytest.mark.skipif(
    importlib.util.find_spec("ppigrf") is None, reason="ppigrf is the 'environment' extra"
)

EPOCH = datetime(2020, 1, 1)


def test_igrf_without_ppigrf_says_how_to_install(monkeypatch):
    """With ppigrf missing, evaluating the field raises ImportError naming the extra."""
    monkeypatch.setitem(sys.modules, "ppigrf", None)
    with pytest.raises(ImportError, match=r"pip install 'webmbs\[environment\]'"):
        IgrfField().field(np.array([[7e6, 0.0, 0.0]]), EPOCH)


@needs_ppigrf
def test_igrf_at_the_equator_is_a_dipole_like_field():
    """At (0 N, 0 E): on the surface |B| is between 20 and 45 microtesla (the Earth's surface
    field is 22 to 67 microtesla; on the equator far from the South Atlantic anomaly about 30);
    at 800 km it is within 25 % of an aligned 3.0e-5 T dipole (the non-dipole part, a few
    per cent of the field at the surface, falls faster with height than the dipole, and the
    dipole's tilt changes |B| at the equator by less than 2 (sin 9.4 deg)^2 = 5 %)."""
    field = IgrfField()
    surface = field.field(np.array([[R_EARTH, 0.0, 0.0]]), EPOCH)[0]
    assert 20e-6 <= np.linalg.norm(surface) <= 45e-6
    r = np.array([[R_EARTH + 800e3, 0.0, 0.0]])
    igrf = np.linalg.norm(field.field(r, EPOCH)[0])
    dipole = np.linalg.norm(DipoleField(b0=B0).field(r)[0])
    assert abs(igrf / dipole - 1.0) <= 0.25
    # and it points mostly north there
    b = field.field(r, EPOCH)[0]
    assert b[2] > 0.8 * np.linalg.norm(b)


@needs_ppigrf
def test_igrf_degree_one_is_dipole_of():
    """IGRF truncated to degree 1 equals dipole_of at the same date (both from g10, g11, h11;
    round-off of ppigrf's Legendre functions and our frame conversion, 1e-12 of |B|)."""
    moment = datetime(2022, 7, 1)
    r = _points(seed=11)
    igrf = IgrfField(max_degree=1).field(r, moment)
    dipole = dipole_of(IgrfField(), moment).field(r)
    scale = np.linalg.norm(igrf, axis=1)[:, None]
    assert np.all(np.abs(igrf - dipole) <= 1e-12 * scale)


@needs_ppigrf
def test_igrf_cartesian_conversion_matches_ppigrf_components():
    """The Cartesian field's radial, south and east parts are ppigrf's Br, Btheta, Bphi [nT]
    at the geocentric colatitude and longitude of each point."""
    r = _points(n=12, seed=2)
    b = IgrfField().field(r, EPOCH)
    radius = np.linalg.norm(r, axis=1)
    theta = np.arccos(r[:, 2] / radius)
    phi = np.arctan2(r[:, 1], r[:, 0])
    import ppigrf

    br, bt, bp = ppigrf.igrf_gc(radius / 1e3, np.degrees(theta), np.degrees(phi), EPOCH)
    r_hat = r / radius[:, None]
    t_hat = np.stack(
        (np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi), -np.sin(theta)), axis=1
    )
    p_hat = np.stack((-np.sin(phi), np.cos(phi), np.zeros_like(phi)), axis=1)
    for unit, component in ((r_hat, br[0]), (t_hat, bt[0]), (p_hat, bp[0])):
        np.testing.assert_allclose(
            np.einsum("ij,ij->i", b, unit) * 1e9, component, rtol=0, atol=1e-9 * 6e4
        )


@needs_ppigrf
def test_dipole_of_2020_matches_the_published_coefficients():
    """IGRF-13/14 2020: g10 = -29404.8, g11 = -1450.9, h11 = 4652.5 nT, so b0 =
    sqrt(g10^2 + g11^2 + h11^2) = 29 806 nT (2.98e-5 T; IGRF-14 revised the 2020 values by
    about 1 nT, hence 1e-4), the geomagnetic north pole at 80.6 N, 72.7 W."""
    g10, g11, h11 = -29404.8, -1450.9, 4652.5
    published = math.sqrt(g10 * g10 + g11 * g11 + h11 * h11) * 1e-9
    dipole = dipole_of(IgrfField(), EPOCH)
    assert dipole.b0 == pytest.approx(published, rel=1e-4)
    assert dipole.b0 == pytest.approx(2.98e-5, rel=2e-3)
    assert dipole.radius == IGRF_REFERENCE_RADIUS
    assert math.degrees(dipole.tilt) == pytest.approx(
        math.degrees(math.acos(-g10 / 29805.9)), abs=0.01
    )
    assert math.degrees(dipole.pole_longitude) == pytest.approx(
        math.degrees(math.atan2(-h11, -g11)), abs=0.01
    )


@needs_ppigrf
def test_igrf_accepts_aware_datetimes_and_datetime64():
    """A time-zone aware datetime is converted to UTC; numpy.datetime64 works too."""
    r = np.array([[R_EARTH + 500e3, 1e6, 2e6]])
    field = IgrfField()
    naive = field.field(r, datetime(2021, 3, 28, 12))
    aware = field.field(r, datetime(2021, 3, 28, 14, tzinfo=timezone(timedelta(hours=2))))
    dt64 = field.field(r, np.datetime64("2021-03-28T12:00"))
    np.testing.assert_array_equal(naive, aware)
    np.testing.assert_array_equal(naive, dt64)


@needs_ppigrf
@pytest.mark.parametrize(
    "moment",
    [datetime(1899, 12, 31), datetime(2030, 1, 2), np.datetime64("2031-01-01"), "2020-01-01", None],
)
def test_igrf_refuses_dates_outside_its_coefficients(moment, capsys):
    """Outside 1900-01-01 .. 2030-01-01 (IGRF-14) an InputError names 'moment' and the range;
    nothing is printed (ppigrf itself would only print a warning)."""
    first, last = coefficient_range()
    assert (first, last) == (datetime(1900, 1, 1), datetime(2030, 1, 1))
    with pytest.raises(InputError, match="'moment'") as info:
        IgrfField().field(np.array([[7e6, 0.0, 0.0]]), moment)
    if not isinstance(moment, (str, type(None))):
        assert "1900-01-01" in str(info.value) and "2030-01-01" in str(info.value)
    with pytest.raises(InputError, match="'moment'"):
        dipole_of(IgrfField(), moment)
    assert capsys.readouterr().out == ""


@needs_ppigrf
@pytest.mark.parametrize("radius", [0.0, 0.5 * R_EARTH, 0.89 * R_EARTH])
def test_igrf_refuses_positions_deep_inside_the_earth(radius):
    r = np.array([[7e6, 0.0, 0.0], [radius, 0.0, 0.0]])
    with pytest.raises(InputError, match="position 1"):
        IgrfField().field(r, EPOCH)


@pytest.mark.parametrize("degree", [0, 14, 2.0, True])
def test_igrf_refuses_bad_degrees(degree):
    with pytest.raises(InputError, match="'max_degree'"):
        IgrfField(max_degree=degree)


def test_dipole_of_refuses_other_fields():
    with pytest.raises(InputError, match="'field'"):
        dipole_of(DipoleField(), EPOCH)


@needs_ppigrf
def test_igrf_cost(capsys):
    """Print the cost of one IGRF evaluation for 100 points (not asserted)."""
    import time

    field = IgrfField()
    r = _points(n=100)
    field.field(r, EPOCH)
    start = time.perf_counter()
    for _ in range(5):
        field.field(r, EPOCH)
    cost = (time.perf_counter() - start) / 5
    with capsys.disabled():
        print(f"\nIgrfField.field, 100 points: {cost * 1e3:.1f} ms")
