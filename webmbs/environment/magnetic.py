"""The Earth's magnetic field in Earth-fixed axes: a tilted dipole and the IGRF.

- :class:`DipoleField` a centred dipole, B = B0 (R / r)^3 [3 (m . r_hat) r_hat - m], with m
  the unit dipole axis. For ``tilt = 0`` m points to the geographic south, so that at the
  equator B points north (+z) with magnitude B0 (R / r)^3 and at the north pole it points down
  with twice that (environment.md, "Electrodynamic tethers"). Cheap (a few numpy operations):
  fit to be called every time step.
- :class:`IgrfField` the International Geomagnetic Reference Field through the ``ppigrf``
  package (IGRF-14, degrees 1 to 13, dates 1900 to 2030). About 15 ms per call for up to a
  few hundred points (ppigrf re-reads its coefficient file every time): refresh it rarely.
- :func:`dipole_of` the IGRF's own degree-1 dipole at a date, a :class:`DipoleField` of the
  same moment and axis, to carry the field between IGRF refreshes.

Axes. Earth-fixed (rotating) Cartesian axes: x towards longitude 0 on the equator, z along the
spin axis (north). Positions in metres, fields in tesla. The IGRF is evaluated in geocentric
spherical coordinates (radius, colatitude, east longitude), so no ellipsoid enters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime, timezone
from functools import lru_cache
from typing import Any

import numpy as np

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.orbits.constants import R_EARTH

#: IGRF reference radius a = 6371.2 km [m] (the radius the Gauss coefficients refer to).
IGRF_REFERENCE_RADIUS: float = 6371.2e3

#: Smallest radius the IGRF is evaluated at, 0.9 R_EARTH [m] (the model describes the field
#: above the core; nothing in webmbs goes below the surface).
IGRF_MIN_RADIUS: float = 0.9 * R_EARTH

#: Highest degree of the IGRF-14 expansion.
IGRF_MAX_DEGREE: int = 13

_NT = 1.0e-9  # one nanotesla [T]
_INSTALL_HINT = "pip install 'webmbs[environment]'"

Moment = datetime | np.datetime64


# ---------------------------------------------------------------------------------------------
# Shared helpers
# ---------------------------------------------------------------------------------------------


def _positions(r_fixed: Any, min_radius: float) -> tuple[np.ndarray, np.ndarray]:
    """``r_fixed`` as an (n, 3) float array and its radii (n,) [m], refusing other shapes and
    radii below ``min_radius`` (InputError naming the position)."""
    r = np.asarray(r_fixed, dtype=float)
    if r.ndim != 2 or r.shape[1] != 3:
        raise InputError(
            f"'r_fixed' must be an (n, 3) array of positions [m] (got shape {r.shape})"
        )
    radius = np.sqrt(np.einsum("ij,ij->i", r, r))
    bad = ~(radius >= min_radius)  # NaN counts as bad
    if np.any(bad):
        i = int(np.argmax(bad))
        raise InputError(
            f"'r_fixed' position {i} must be finite at a radius >= {min_radius:.6g} [m] "
            f"(got radius {radius[i]!r})"
        )
    return r, radius


def _unit_from_angles(colatitude: float, longitude: float) -> np.ndarray:
    """The unit vector at a colatitude and east longitude [rad] in Earth-fixed axes."""
    s = math.sin(colatitude)
    return np.array([s * math.cos(longitude), s * math.sin(longitude), math.cos(colatitude)])


# ---------------------------------------------------------------------------------------------
# Dipole
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class DipoleField:
    """A centred magnetic dipole in Earth-fixed axes.

    Attributes:
        b0: Field magnitude on the dipole's equator at ``radius`` [T], > 0 (about 3.0e-5 T for
            the Earth: the IGRF's g10 term, about -29 400 nT in 2020).
        tilt: Angle between the dipole axis and the spin axis [rad], in [0, pi]. It is the
            colatitude of the geomagnetic north pole (where the field points down; 9.4 deg in
            2020).
        pole_longitude: East longitude of the geomagnetic north pole in Earth-fixed axes
            [rad] (-72.7 deg in 2020).
        radius: Reference radius the field magnitude ``b0`` refers to [m], > 0.
    """

    b0: float = 3.0e-5
    tilt: float = 0.0
    pole_longitude: float = 0.0
    radius: float = R_EARTH

    def __post_init__(self) -> None:
        object.__setattr__(self, "b0", check.positive("b0", self.b0, "T"))
        object.__setattr__(self, "tilt", check.in_range("tilt", self.tilt, 0.0, math.pi, "rad"))
        object.__setattr__(
            self, "pole_longitude", check.real("pole_longitude", self.pole_longitude, "rad")
        )
        object.__setattr__(self, "radius", check.positive("radius", self.radius, "m"))

    @property
    def axis(self) -> np.ndarray:
        """The unit dipole vector m in Earth-fixed axes: opposite the geomagnetic north pole
        (-z for an untilted dipole)."""
        return -_unit_from_angles(self.tilt, self.pole_longitude)

    def field(self, r_fixed: np.ndarray, moment: Moment | None = None) -> np.ndarray:
        """The field B (n, 3) [T] in Earth-fixed axes at positions ``r_fixed`` (n, 3) [m].

        B = b0 (R / r)^3 [3 (m . r_hat) r_hat - m]. ``moment`` is ignored (the dipole does not
        change with time); it is accepted so that every field has the same call.
        """
        del moment
        r, radius = _positions(r_fixed, min_radius=np.finfo(float).tiny)
        m = self.axis
        r_hat = r / radius[:, None]
        scale = self.b0 * (self.radius / radius) ** 3
        m_r = r_hat @ m
        return scale[:, None] * (3.0 * m_r[:, None] * r_hat - m)


@dataclass(frozen=True)
class UniformField:
    """A uniform field, fixed in Earth-fixed axes (for checks against closed forms such as
    the force I L x B on a straight tether).

    Attributes:
        vector: B in Earth-fixed axes [T].
    """

    vector: tuple[float, float, float]

    def __post_init__(self) -> None:
        vec = check.vector3("vector", self.vector, "T")
        object.__setattr__(self, "vector", tuple(float(x) for x in vec))

    def field(self, r_fixed: np.ndarray, moment: Moment | None = None) -> np.ndarray:
        """B (n, 3) [T] at positions ``r_fixed`` (n, 3) [m]: the same everywhere."""
        del moment
        r = np.asarray(r_fixed, dtype=float)
        return np.broadcast_to(np.array(self.vector), r.shape).copy()


# ---------------------------------------------------------------------------------------------
# IGRF
# ---------------------------------------------------------------------------------------------


def _ppigrf() -> Any:
    """The ``ppigrf`` package, or ImportError saying how to install it."""
    try:
        import ppigrf
        from ppigrf import ppigrf as _impl  # noqa: F401  (the submodule with read_shc)
    except ImportError as exc:
        raise ImportError(f"the IGRF field needs the 'ppigrf' package: {_INSTALL_HINT}") from exc
    return ppigrf


@lru_cache(maxsize=1)
def _coefficients() -> tuple[Any, Any]:
    """The IGRF Gauss coefficients (g, h) of ppigrf's default file as pandas DataFrames
    indexed by date (read once; about 8 ms)."""
    impl = _ppigrf().ppigrf
    return impl.read_shc(impl.shc_fn)


def coefficient_range() -> tuple[datetime, datetime]:
    """The first and last dates of ppigrf's coefficient file (IGRF-14: 1900-01-01 to
    2030-01-01)."""
    g, _ = _coefficients()
    return g.index[0].to_pydatetime(), g.index[-1].to_pydatetime()


def _naive_utc(moment: Any) -> datetime:
    """``moment`` as a naive UTC datetime, or InputError naming 'moment'."""
    if isinstance(moment, np.datetime64):
        value = moment.astype("datetime64[us]").item()
        if isinstance(value, datetime):
            return value
    elif isinstance(moment, datetime):
        if moment.tzinfo is not None:
            return moment.astimezone(timezone.utc).replace(tzinfo=None)
        return moment
    raise InputError(
        f"'moment' must be a datetime or a numpy.datetime64 (got {check.short_value(moment)})"
    )


def igrf_moment(moment: Any) -> datetime:
    """``moment`` as a naive UTC datetime inside the coefficient file's range."""
    when = _naive_utc(moment)
    first, last = coefficient_range()
    if not first <= when <= last:
        raise InputError(
            f"'moment' must be between {first.date()} and {last.date()} (the IGRF coefficient "
            f"file's range) (got {when.isoformat()})"
        )
    return when


def _spherical_to_cartesian(
    colatitude: np.ndarray,
    longitude: np.ndarray,
    b_r: np.ndarray,
    b_t: np.ndarray,
    b_p: np.ndarray,
) -> np.ndarray:
    """(n, 3) Cartesian components of a field given radial, south (theta) and east (phi)
    components at colatitudes and longitudes [rad]."""
    st, ct = np.sin(colatitude), np.cos(colatitude)
    sp, cp = np.sin(longitude), np.cos(longitude)
    bx = (b_r * st + b_t * ct) * cp - b_p * sp
    by = (b_r * st + b_t * ct) * sp + b_p * cp
    bz = b_r * ct - b_t * st
    return np.column_stack((bx, by, bz))


@dataclass(frozen=True)
class IgrfField:
    """The International Geomagnetic Reference Field (IGRF-14) through ``ppigrf``.

    Needs the optional ``ppigrf`` package (``pip install 'webmbs[environment]'``), imported
    when the field is first evaluated.

    Cost: about 15 ms per call of :meth:`field` for 1 to 100 points, 46 ms for 1000 (ppigrf
    re-reads and interpolates its coefficient file every call). Evaluate it rarely
    (e.g. every few minutes of simulated time) and carry the field in between, for example
    with :func:`dipole_of` or by interpolation.

    Attributes:
        max_degree: Highest spherical-harmonic degree kept, 1 to 13 (1 = the dipole only).
    """

    max_degree: int = IGRF_MAX_DEGREE

    def __post_init__(self) -> None:
        degree = check.integer_at_least("max_degree", self.max_degree, 1)
        if degree > IGRF_MAX_DEGREE:
            raise InputError(
                f"'max_degree' must be an integer in [1, {IGRF_MAX_DEGREE}] (got {degree!r})"
            )
        object.__setattr__(self, "max_degree", degree)

    def field(self, r_fixed: np.ndarray, moment: Moment) -> np.ndarray:
        """The field B (n, 3) [T] in Earth-fixed axes at positions ``r_fixed`` (n, 3) [m] and
        date ``moment`` (a datetime, naive = UTC, or a numpy.datetime64).

        Raises InputError naming 'moment' outside the coefficient file's dates and naming the
        position below 0.9 R_EARTH.
        """
        ppigrf = _ppigrf()
        when = igrf_moment(moment)
        r, radius = _positions(r_fixed, IGRF_MIN_RADIUS)
        colatitude = np.arccos(np.clip(r[:, 2] / radius, -1.0, 1.0))
        longitude = np.arctan2(r[:, 1], r[:, 0])
        b_r, b_t, b_p = ppigrf.igrf_gc(
            radius / 1e3,
            np.degrees(colatitude),
            np.degrees(longitude),
            when,
            max_degree=self.max_degree,
        )
        return _NT * _spherical_to_cartesian(colatitude, longitude, b_r[0], b_t[0], b_p[0])


def dipole_of(field: IgrfField, moment: Moment) -> DipoleField:
    """The IGRF's degree-1 (centred dipole) part at ``moment`` as a :class:`DipoleField`.

    With the Gauss coefficients g10, g11, h11 interpolated linearly in time (as ppigrf does):
    b0 = sqrt(g10^2 + g11^2 + h11^2) at the IGRF reference radius 6371.2 km, the dipole vector
    along (g11, h11, g10), the geomagnetic north pole opposite it (colatitude
    arccos(-g10 / b0), longitude atan2(-h11, -g11)). In 2020 (IGRF-14): b0 = 29 805 nT,
    tilt 9.41 deg, pole longitude -72.68 deg. ``field`` only states which model; the dipole is
    the same for any ``max_degree``. Costs about 0.3 ms (the coefficients are read once).
    """
    if not isinstance(field, IgrfField):
        raise InputError(f"'field' must be an IgrfField (got {check.short_value(field)})")
    when = igrf_moment(moment)
    g, h = _coefficients()
    g10, g11, h11 = (
        _interpolate_in_time(series, when) for series in (g[(1, 0)], g[(1, 1)], h[(1, 1)])
    )
    b0 = math.sqrt(g10 * g10 + g11 * g11 + h11 * h11)
    return DipoleField(
        b0=b0 * _NT,
        tilt=math.acos(-g10 / b0),
        pole_longitude=math.atan2(-h11, -g11),
        radius=IGRF_REFERENCE_RADIUS,
    )


def _interpolate_in_time(series: Any, when: datetime) -> float:
    """A coefficient series (pandas, indexed by date) interpolated linearly at ``when``."""
    times = series.index.values.astype("datetime64[us]").astype(np.int64).astype(float)
    target = float(np.datetime64(when, "us").astype(np.int64))
    return float(np.interp(target, times, series.to_numpy(dtype=float)))


__all__ = [
    "IGRF_MAX_DEGREE",
    "IGRF_MIN_RADIUS",
    "IGRF_REFERENCE_RADIUS",
    "DipoleField",
    "IgrfField",
    "coefficient_range",
    "dipole_of",
]
