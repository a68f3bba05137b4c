"""Atmospheric density: a piecewise-exponential table and NRLMSIS 2.x.

Both models share one interface, ``density(r_fixed, moment) -> (n,)`` [kg/m^3], taking
Earth-fixed positions (n, 3) [m] and a date and time (ignored by the exponential table).

Sources:
    - Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed. (2013), table 8-4:
      the exponential atmosphere's base altitudes, nominal densities and scale heights.
    - Emmert et al., "NRLMSIS 2.0: A whole-atmosphere empirical model of temperature and
      neutral species densities", *Earth and Space Science* 8 (2021), through the ``pymsis``
      package.
    - NIMA TR8350.2 (WGS 84), table 3.1: the ellipsoid used for geodetic coordinates.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from datetime import date, datetime, timezone
from typing import Any

import numpy as np

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.orbits.constants import R_EARTH

_KM = 1.0e3

# Vallado (4th ed.), table 8-4: base altitude h0 [km], nominal density rho0 [kg/m^3],
# scale height H [km].
_VALLADO_TABLE_KM: tuple[tuple[float, float, float], ...] = (
    (0.0, 1.225, 7.249),
    (25.0, 3.899e-2, 6.349),
    (30.0, 1.774e-2, 6.682),
    (40.0, 3.972e-3, 7.554),
    (50.0, 1.057e-3, 8.382),
    (60.0, 3.206e-4, 7.714),
    (70.0, 8.770e-5, 6.549),
    (80.0, 1.905e-5, 5.799),
    (90.0, 3.396e-6, 5.382),
    (100.0, 5.297e-7, 5.877),
    (110.0, 9.661e-8, 7.263),
    (120.0, 2.438e-8, 9.473),
    (130.0, 8.484e-9, 12.636),
    (140.0, 3.845e-9, 16.149),
    (150.0, 2.070e-9, 22.523),
    (180.0, 5.464e-10, 29.740),
    (200.0, 2.789e-10, 37.105),
    (250.0, 7.248e-11, 45.546),
    (300.0, 2.418e-11, 53.628),
    (350.0, 9.518e-12, 53.298),
    (400.0, 3.725e-12, 58.515),
    (450.0, 1.585e-12, 60.828),
    (500.0, 6.967e-13, 63.822),
    (600.0, 1.454e-13, 71.835),
    (700.0, 3.614e-14, 88.667),
    (800.0, 1.170e-14, 124.64),
    (900.0, 5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
)

#: Vallado's exponential atmosphere (4th ed., table 8-4) in SI units: rows of
#: (base altitude h0 [m], nominal density rho0 [kg/m^3], scale height H [m]), 0 to 1000 km.
VALLADO_BANDS: tuple[tuple[float, float, float], ...] = tuple(
    (h0 * _KM, rho0, scale_height * _KM) for h0, rho0, scale_height in _VALLADO_TABLE_KM
)

#: WGS 84 flattening f [-] (NIMA TR8350.2, table 3.1); the semi-major axis is R_EARTH.
WGS84_FLATTENING: float = 1.0 / 298.257223563

#: WGS 84 semi-minor (polar) axis b = a (1 - f) [m] (6 356 752.3142 m).
WGS84_POLAR_RADIUS: float = R_EARTH * (1.0 - WGS84_FLATTENING)

#: Dates MSIS accepts here: 1950-01-01 to 2100-01-01 (UTC), both included.
MSIS_FIRST_MOMENT = np.datetime64("1950-01-01T00:00:00", "us")
MSIS_LAST_MOMENT = np.datetime64("2100-01-01T00:00:00", "us")

#: Versions of NRLMSIS offered.
MSIS_VERSIONS: tuple[float, ...] = (2.0, 2.1)

_BOWRING_ITERATIONS = 3


@dataclass(frozen=True)
class ExponentialAtmosphere:
    """A piecewise-exponential atmosphere, rho = scale * rho0 exp(-(h - h0) / H) in the band
    h0 <= h < next h0 (Vallado's table 8-4 by default, 0 to 1000 km; above the last base
    the last band's exponential continues).

    The altitude h is measured above a sphere of the Earth's equatorial radius R_EARTH
    (h = |r| - R_EARTH), not the ellipsoid: this matches the analytic circular-orbit decay
    reference, whose density depends on the orbit radius only.

    Attributes:
        scale: Multiplier on the density [-], > 0 (e.g. for solar-activity studies).
        bands: Rows (h0 [m], rho0 [kg/m^3], H [m]) with h0 >= 0 strictly increasing and
            rho0, H > 0. Altitudes below the first base are refused.
    """

    scale: float = 1.0
    bands: tuple[tuple[float, float, float], ...] = VALLADO_BANDS

    def __post_init__(self) -> None:
        object.__setattr__(self, "scale", check.positive("scale", self.scale))
        object.__setattr__(self, "bands", _bands(self.bands))

    def density_at_altitude(self, altitude: np.ndarray) -> np.ndarray:
        """Density at altitudes above the sphere of radius R_EARTH [m] (any shape) [kg/m^3]."""
        altitude, band = self._band("altitude", altitude)
        base, rho0, height = _columns(self.bands)
        return self.scale * rho0[band] * np.exp(-(altitude - base[band]) / height[band])

    def scale_height_at(self, altitude: np.ndarray) -> np.ndarray:
        """Scale height H of the band holding each altitude [m] (same shape)."""
        _, band = self._band("altitude", altitude)
        return _columns(self.bands)[2][band]

    def density(self, r_fixed: np.ndarray, moment: Any = None) -> np.ndarray:
        """Density at Earth-fixed positions ``r_fixed`` (n, 3) [m], shape (n,) [kg/m^3];
        ``moment`` is ignored (the interface of :class:`MsisAtmosphere`)."""
        r_fixed = _positions(r_fixed)
        return self.density_at_altitude(np.sqrt(np.einsum("ij,ij->i", r_fixed, r_fixed)) - R_EARTH)

    def _band(self, name: str, altitude: Any) -> tuple[np.ndarray, np.ndarray]:
        """The altitudes as floats and the index of each one's band."""
        altitude = check.real_array(name, altitude, "m")
        base = _columns(self.bands)[0]
        _at_least(name, altitude, float(base[0]))
        return altitude, np.searchsorted(base, altitude, side="right") - 1


@dataclass(frozen=True)
class MsisAtmosphere:
    """NRLMSIS 2.x total mass density through the ``pymsis`` package, at fixed solar and
    geomagnetic activity.

    Positions are converted to geodetic latitude, longitude and altitude on the WGS 84
    ellipsoid. Altitudes below 0 are refused; above 1000 km (the top of MSIS's fitted data)
    the model's diffusive-equilibrium profiles are used as they continue, which is smooth and
    leaves a drag-negligible density (about 5e-15 kg/m^3 at 1000 km, 3e-17 at 3000 km for
    F10.7 = 150), so a long tether reaching above 1000 km does not stop a run.

    Attributes:
        f107: Daily F10.7 solar radio flux of the previous day [sfu], >= 0.
        f107a: Its 81-day centred mean [sfu], >= 0; ``None`` for ``f107``.
        ap: Daily geomagnetic Ap index [-], >= 0 (used for all seven of MSIS's ap inputs).
        version: NRLMSIS version, 2.0 or 2.1.
    """

    f107: float = 150.0
    f107a: float | None = None
    ap: float = 4.0
    version: float = 2.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "f107", check.non_negative("f107", self.f107, "sfu"))
        if self.f107a is not None:
            object.__setattr__(self, "f107a", check.non_negative("f107a", self.f107a, "sfu"))
        object.__setattr__(self, "ap", check.non_negative("ap", self.ap))
        version = check.real("version", self.version)
        if version not in MSIS_VERSIONS:
            raise InputError(f"'version' must be one of {list(MSIS_VERSIONS)} (got {version!r})")
        object.__setattr__(self, "version", version)

    @property
    def mean_f107(self) -> float:
        """The 81-day mean F10.7 used [sfu]: ``f107a``, or ``f107`` when that is None."""
        return self.f107 if self.f107a is None else self.f107a

    def density(self, r_fixed: np.ndarray, moment: Any) -> np.ndarray:
        """Total mass density at Earth-fixed positions ``r_fixed`` (n, 3) [m] at ``moment``
        (a ``np.datetime64``, ``datetime`` or ``date``; UTC if naive), shape (n,) [kg/m^3].
        One pymsis call serves all n points."""
        when = msis_moment(moment)
        lat, lon, alt = geodetic(r_fixed)
        _at_least("altitude", alt, 0.0)
        n = alt.shape[0]
        if n == 0:
            return np.zeros(0)
        pymsis = _pymsis()
        out = pymsis.calculate(
            np.full(n, when),
            lon,
            lat,
            alt / _KM,
            f107s=np.full(n, self.f107),
            f107as=np.full(n, self.mean_f107),
            aps=np.full((n, 7), self.ap),
            version=self.version,
        )
        return np.asarray(out[:, pymsis.Variable.MASS_DENSITY], dtype=float)


def geodetic(r_fixed: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Geodetic latitude [deg], longitude [deg] in (-180, 180] and altitude [m] on the WGS 84
    ellipsoid of Earth-fixed positions ``r_fixed`` (n, 3) [m], each of shape (n,).

    Bowring's method, iterated a fixed three times (converged to rounding for any altitude a
    spacecraft flies), with the height h = p cos(phi) + z sin(phi) - a sqrt(1 - e^2 sin^2 phi),
    which holds at the poles as well as at the equator.
    """
    r_fixed = _positions(r_fixed)
    a, b, f = R_EARTH, WGS84_POLAR_RADIUS, WGS84_FLATTENING
    e2 = f * (2.0 - f)
    ep2 = e2 / (1.0 - e2)
    x, y, z = r_fixed.T
    p = np.hypot(x, y)
    beta = np.arctan2(z, (1.0 - f) * p)
    for _ in range(_BOWRING_ITERATIONS):
        lat = np.arctan2(z + ep2 * b * np.sin(beta) ** 3, p - e2 * a * np.cos(beta) ** 3)
        beta = np.arctan2((1.0 - f) * np.sin(lat), np.cos(lat))
    sin_lat = np.sin(lat)
    alt = p * np.cos(lat) + z * sin_lat - a * np.sqrt(1.0 - e2 * sin_lat**2)
    return np.degrees(lat), np.degrees(np.arctan2(y, x)), alt


def msis_moment(moment: Any) -> np.datetime64:
    """``moment`` as a ``np.datetime64[us]`` (UTC) within 1950-01-01..2100-01-01, or
    InputError naming 'moment'."""
    if isinstance(moment, datetime) and moment.tzinfo is not None:
        moment = moment.astimezone(timezone.utc).replace(tzinfo=None)
    if not isinstance(moment, (np.datetime64, date)):
        raise InputError(
            "'moment' must be a date and time (np.datetime64 or datetime) for the MSIS "
            f"atmosphere (got {type(moment).__name__} {check.short_value(moment)})"
        )
    when = np.datetime64(moment, "us")
    if np.isnat(when) or not MSIS_FIRST_MOMENT <= when <= MSIS_LAST_MOMENT:
        raise InputError(
            f"'moment' must be between {MSIS_FIRST_MOMENT.astype('datetime64[D]')} and "
            f"{MSIS_LAST_MOMENT.astype('datetime64[D]')} (got {when})"
        )
    return when


def _pymsis() -> Any:
    """The pymsis module, or ImportError saying how to install it."""
    try:
        import pymsis
    except ImportError as exc:
        raise ImportError(
            "the MSIS atmosphere needs the pymsis package: pip install 'webmbs[environment]'"
        ) from exc
    return pymsis


def _bands(value: Any) -> tuple[tuple[float, float, float], ...]:
    """A validated band table: rows (h0 >= 0 increasing [m], rho0 > 0, H > 0 [m])."""
    items = check.records("bands", value, "(h0 [m], rho0 [kg/m^3], H [m]) rows")
    if not items:
        raise InputError("'bands' must hold at least one (h0, rho0, H) row (got none)")
    rows = tuple(_band_row(i, item) for i, item in enumerate(items))
    for i in range(1, len(rows)):
        if rows[i][0] <= rows[i - 1][0]:
            raise InputError(
                f"'bands[{i}]' must have a base altitude > the previous one's "
                f"{rows[i - 1][0]!r} [m] (got {rows[i][0]!r})"
            )
    return rows


@functools.lru_cache(maxsize=32)
def _columns(bands: tuple[tuple[float, float, float], ...]) -> tuple[np.ndarray, ...]:
    """The table's (h0, rho0, H) columns as read-only float arrays, built once per table."""
    columns = tuple(np.ascontiguousarray(c) for c in np.array(bands, dtype=float).T)
    for column in columns:
        column.setflags(write=False)
    return columns


def _band_row(i: int, item: Any) -> tuple[float, float, float]:
    name = f"bands[{i}]"
    row = check.records(name, item, "three numbers (h0 [m], rho0 [kg/m^3], H [m])")
    if len(row) != 3:
        raise InputError(
            f"'{name}' must be three numbers (h0 [m], rho0 [kg/m^3], H [m]) (got {len(row)} values)"
        )
    return (
        check.non_negative(f"{name}[0] (h0)", row[0], "m"),
        check.positive(f"{name}[1] (rho0)", row[1], "kg/m^3"),
        check.positive(f"{name}[2] (H)", row[2], "m"),
    )


def _positions(r_fixed: Any) -> np.ndarray:
    """``r_fixed`` as a finite float (n, 3) array, or InputError."""
    arr = check.numeric_array("r_fixed", r_fixed, "an (n, 3) array of positions", "m")
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(
            f"'r_fixed' must be an (n, 3) array of positions [m] (got shape {arr.shape})"
        )
    if not np.all(np.isfinite(arr)):
        raise InputError(f"'r_fixed' must be finite [m] (got {check.short_repr(arr)})")
    return arr


def _at_least(name: str, values: np.ndarray, low: float) -> None:
    """InputError naming ``name`` if any value is below ``low`` [m]."""
    if values.size and float(np.min(values)) < low:
        raise InputError(f"'{name}' must be >= {low:g} [m] (got {float(np.min(values))!r})")
