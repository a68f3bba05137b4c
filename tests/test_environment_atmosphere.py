"""Atmospheric density: Vallado's exponential table (bases, continuity, monotony, scale), the
WGS 84 geodetic conversion, NRLMSIS through pymsis, and the input checks."""

from __future__ import annotations

import importlib.util
import math
from datetime import datetime, timedelta, timezone

import numpy as np
import pytest

from webmbs.environment.atmosphere import (
    VALLADO_BANDS,
    WGS84_POLAR_RADIUS,
    ExponentialAtmosphere,
    MsisAtmosphere,
    geodetic,
    msis_moment,
)
from webmbs.errors import InputError
from webmbs.orbits.constants import R_EARTH

MOMENT = np.datetime64("2020-03-20T12:00:00")


def _table() -> np.ndarray:
    return np.array(VALLADO_BANDS)


def test_table_is_vallado_in_metres():
    table = _table()
    assert table.shape == (28, 3)
    assert table[0].tolist() == [0.0, 1.225, 7249.0]
    assert table[20].tolist() == [400e3, 3.725e-12, 58515.0]
    assert table[-1].tolist() == [1000e3, 3.019e-15, 268000.0]


def test_band_bases_reproduce_rho0_exactly():
    table = _table()
    rho = ExponentialAtmosphere().density_at_altitude(table[:, 0])
    assert np.array_equal(rho, table[:, 1])


def test_continuity_across_band_edges():
    """The table is not exactly continuous: the density just below a base (the lower band's
    exponential) and at it (the next rho0) differ by 0.136 % at 25 km and by at most 0.0096 %
    (at 80 km) from 30 km up."""
    table = _table()
    atmosphere = ExponentialAtmosphere()
    edges = table[1:, 0]
    below = atmosphere.density_at_altitude(np.nextafter(edges, 0.0))
    jump = table[1:, 1] / below - 1.0
    assert np.max(np.abs(jump)) == pytest.approx(1.362e-3, rel=1e-3)
    assert np.max(np.abs(jump[1:])) < 1e-4
    assert np.max(np.abs(jump)) < 0.02  # "within a few per cent", with a wide margin


def test_density_decreases_with_altitude():
    h = np.linspace(0.0, 1500e3, 30001)
    rho = ExponentialAtmosphere().density_at_altitude(h)
    assert np.all(np.diff(rho) < 0)


def test_above_last_band_the_exponential_continues():
    atmosphere = ExponentialAtmosphere()
    rho = atmosphere.density_at_altitude(np.array([1200e3]))
    assert rho[0] == pytest.approx(3.019e-15 * math.exp(-200.0 / 268.0), rel=1e-14)
    assert atmosphere.scale_height_at(1200e3) == 268e3


def test_scale_height_and_shape():
    atmosphere = ExponentialAtmosphere()
    h = np.array([[0.0, 24.999e3], [25e3, 420e3]])
    assert atmosphere.scale_height_at(h).tolist() == [[7249.0, 7249.0], [6349.0, 58515.0]]
    assert atmosphere.density_at_altitude(h).shape == (2, 2)
    assert np.ndim(atmosphere.density_at_altitude(400e3)) == 0


def test_scale_multiplies_density():
    h = np.array([0.0, 120e3, 400e3, 950e3])
    base = ExponentialAtmosphere().density_at_altitude(h)
    assert np.allclose(ExponentialAtmosphere(scale=2.5).density_at_altitude(h), 2.5 * base)


def test_density_of_positions_uses_the_sphere():
    atmosphere = ExponentialAtmosphere()
    h = 400e3 + np.array([0.0, 10e3, 100e3])
    directions = np.array([[1.0, 0, 0], [0, 0, 1.0], [0.6, 0, 0.8]])
    r = directions * (R_EARTH + h)[:, None]
    assert np.allclose(atmosphere.density(r), atmosphere.density_at_altitude(h), rtol=1e-12)
    assert atmosphere.density(r, MOMENT).shape == (3,)


def test_user_bands():
    atmosphere = ExponentialAtmosphere(bands=[(100e3, 1e-6, 10e3), (200e3, 1e-10, 20e3)])
    assert atmosphere.density_at_altitude(150e3) == pytest.approx(1e-6 * math.exp(-5.0))
    with pytest.raises(InputError, match=r"'altitude' must be >= 100000 \[m\]"):
        atmosphere.density_at_altitude(50e3)


@pytest.mark.parametrize(
    ("bands", "pattern"),
    [
        ((), "'bands' must hold at least one"),
        ([(0.0, 1.0, 1e3), (0.0, 1.0, 1e3)], r"'bands\[1\]' must have a base altitude >"),
        ([(0.0, -1.0, 1e3)], r"'bands\[0\]\[1\] \(rho0\)' must be > 0"),
        ([(0.0, 1.0, 0.0)], r"'bands\[0\]\[2\] \(H\)' must be > 0"),
        ([(-1.0, 1.0, 1e3)], r"'bands\[0\]\[0\] \(h0\)' must be >= 0"),
        ([(0.0, 1.0)], r"'bands\[0\]' must be three numbers"),
        ("table", "'bands' must be a list"),
    ],
)
def test_bad_bands(bands, pattern):
    with pytest.raises(InputError, match=pattern):
        ExponentialAtmosphere(bands=bands)


def test_bad_exponential_inputs():
    with pytest.raises(InputError, match="'scale' must be > 0"):
        ExponentialAtmosphere(scale=0.0)
    atmosphere = ExponentialAtmosphere()
    with pytest.raises(InputError, match=r"'altitude' must be >= 0 \[m\] \(got -3.0\)"):
        atmosphere.density_at_altitude(np.array([10.0, -3.0]))
    with pytest.raises(InputError, match="'altitude' must be finite"):
        atmosphere.density_at_altitude(math.nan)
    with pytest.raises(InputError, match="'altitude' must be >= 0"):
        atmosphere.density(np.array([[R_EARTH - 1.0, 0.0, 0.0]]))
    with pytest.raises(InputError, match=r"'r_fixed' must be an \(n, 3\) array"):
        atmosphere.density(np.zeros(3))


# --- geodetic coordinates ---------------------------------------------------------------


def test_geodetic_equator_and_poles():
    h = np.array([0.0, 400e3, 1000e3])
    equator = np.stack([R_EARTH + h, np.zeros(3), np.zeros(3)], axis=1)
    lat, lon, alt = geodetic(equator)
    assert np.allclose(alt, h, rtol=0, atol=1e-3)
    assert np.allclose(lat, 0.0, atol=1e-12) and np.allclose(lon, 0.0)
    # b = a (1 - f) = 6 356 752.3142 m (the rounded 6 356 752.3 would be 1.4 cm short)
    for sign in (1.0, -1.0):
        pole = np.stack([np.zeros(3), np.zeros(3), sign * (WGS84_POLAR_RADIUS + h)], axis=1)
        lat, _, alt = geodetic(pole)
        assert np.allclose(alt, h, rtol=0, atol=1e-3)
        assert np.allclose(lat, sign * 90.0)


def test_geodetic_round_trip():
    """From geodetic coordinates to Earth-fixed (the exact forward formulas) and back."""
    rng = np.random.default_rng(7)
    n = 500
    lat = np.radians(rng.uniform(-90, 90, n))
    lon = np.radians(rng.uniform(-180, 180, n))
    h = rng.uniform(0.0, 3000e3, n)
    f = 1 / 298.257223563
    e2 = f * (2 - f)
    big_n = R_EARTH / np.sqrt(1 - e2 * np.sin(lat) ** 2)
    r = np.stack(
        [
            (big_n + h) * np.cos(lat) * np.cos(lon),
            (big_n + h) * np.cos(lat) * np.sin(lon),
            (big_n * (1 - e2) + h) * np.sin(lat),
        ],
        axis=1,
    )
    lat_deg, lon_deg, alt = geodetic(r)
    assert np.max(np.abs(alt - h)) < 1e-6
    assert np.max(np.abs(np.radians(lat_deg) - lat)) < 1e-12
    assert np.max(np.abs(np.radians(lon_deg) - lon)) < 1e-12


# --- NRLMSIS ------------------------------------------------------------------------------

needs_pymsis = pytest.mark.skipif(
    importlib.util.find_spec("pymsis") is None, reason="pymsis is the environment extra"
)


def _circle(h: float, n: int = 8) -> np.ndarray:
    """n points at altitude h over the equator (sphere and ellipsoid agree there)."""
    angle = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return (R_EARTH + h) * np.stack([np.cos(angle), np.sin(angle), np.zeros(n)], axis=1)


@needs_pymsis
def test_msis_matches_exponential_within_a_factor_of_three():
    """At 400 km and F10.7 = 150 the two must agree in order of magnitude: Vallado's table
    is a mean atmosphere (roughly moderate solar activity), MSIS varies with local time by a
    factor of about 2 around its mean, so a factor of 3 either way catches unit or column
    errors (a km-for-m mistake or the wrong output column is orders of magnitude off)
    without testing MSIS itself."""
    r = _circle(400e3)
    msis = MsisAtmosphere(f107=150.0, ap=4.0).density(r, MOMENT)
    exponential = ExponentialAtmosphere().density(r)
    ratio = msis / exponential
    assert msis.shape == (8,) and msis.dtype == float
    assert np.all((ratio > 1 / 3) & (ratio < 3)), ratio


@needs_pymsis
def test_msis_depends_on_solar_activity_and_altitude():
    r = _circle(400e3, 1)
    quiet = MsisAtmosphere(f107=70.0).density(r, MOMENT)
    active = MsisAtmosphere(f107=250.0).density(r, MOMENT)
    assert active[0] > 2 * quiet[0]
    low = MsisAtmosphere().density(_circle(300e3, 1), MOMENT)
    high = MsisAtmosphere().density(_circle(1200e3, 1), MOMENT)
    assert low[0] > MsisAtmosphere().density(r, MOMENT)[0] > high[0] > 0


@needs_pymsis
def test_msis_moment_forms_agree():
    r = _circle(400e3, 3)
    atmosphere = MsisAtmosphere(version=2.0)
    naive = atmosphere.density(r, datetime(2020, 3, 20, 12))
    aware = atmosphere.density(r, datetime(2020, 3, 20, 14, tzinfo=timezone(timedelta(hours=2))))
    numpy_moment = atmosphere.density(r, MOMENT)
    assert np.array_equal(naive, numpy_moment) and np.array_equal(aware, numpy_moment)
    assert atmosphere.density(np.zeros((0, 3)), MOMENT).shape == (0,)


def test_msis_f107a_defaults_to_f107():
    assert MsisAtmosphere(f107=120.0).mean_f107 == 120.0
    assert MsisAtmosphere(f107=120.0, f107a=90.0).mean_f107 == 90.0


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"f107": -1.0}, "'f107' must be >= 0"),
        ({"f107": math.nan}, "'f107' must be finite"),
        ({"f107a": -5.0}, "'f107a' must be >= 0"),
        ({"ap": -1.0}, "'ap' must be >= 0"),
        ({"ap": "4"}, "'ap' must be a real number"),
        ({"version": 0.0}, r"'version' must be one of \[2.0, 2.1\]"),
    ],
)
def test_msis_bad_parameters(kwargs, name):
    with pytest.raises(InputError, match=name):
        MsisAtmosphere(**kwargs)


@pytest.mark.parametrize(
    "moment",
    [
        np.datetime64("1949-12-31T23:59"),
        np.datetime64("2100-01-01T00:00:01"),
        np.datetime64("NaT"),
        None,
        "2020-01-01",
        1.6e9,
    ],
)
def test_msis_bad_moment(moment):
    with pytest.raises(InputError, match="'moment' must be"):
        MsisAtmosphere().density(_circle(400e3, 2), moment)


def test_msis_moment_range_in_message_and_edges():
    with pytest.raises(InputError, match="between 1950-01-01 and 2100-01-01"):
        msis_moment(datetime(2200, 1, 1))
    assert msis_moment(datetime(1950, 1, 1)) == np.datetime64("1950-01-01", "us")
    assert msis_moment(np.datetime64("2100-01-01")) == np.datetime64("2100-01-01", "us")


def test_msis_refuses_negative_altitude():
    with pytest.raises(InputError, match=r"'altitude' must be >= 0 \[m\]"):
        MsisAtmosphere().density(_circle(-10.0, 2), MOMENT)


def test_msis_import_error_says_how_to_install(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_pymsis(name, *args, **kwargs):
        if name == "pymsis":
            raise ImportError("No module named 'pymsis'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pymsis)
    with pytest.raises(ImportError, match=r"pip install 'webmbs\[environment\]'"):
        MsisAtmosphere().density(_circle(400e3, 1), MOMENT)


def test_msis_without_pymsis_says_how_to_install(monkeypatch):
    """With pymsis missing, a density query raises ImportError naming the extra."""
    import sys

    monkeypatch.setitem(sys.modules, "pymsis", None)
    with pytest.raises(ImportError, match=r"pip install 'webmbs\[environment\]'"):
        MsisAtmosphere().density(np.array([[7e6, 0.0, 0.0]]), np.datetime64("2020-01-01"))
