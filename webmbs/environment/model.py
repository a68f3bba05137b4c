"""The environment's records: what perturbs a run beyond the point-mass Earth.

An :class:`Environment` goes to :class:`webmbs.Simulation` (``environment=``) and applies
to every model (tethers, MMETs, webs with robots): its parts are evaluated once per step for
all anchors at once and held over the step (:mod:`webmbs.engine.environment`). Every part
is optional; an environment with none of them leaves a run exactly as it was without one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from datetime import datetime
from types import MappingProxyType
from typing import Any

from webmbs import validators as check
from webmbs.catalogue.materials import Material
from webmbs.environment.atmosphere import ExponentialAtmosphere, MsisAtmosphere
from webmbs.environment.gravity import ZonalGravity
from webmbs.environment.magnetic import DipoleField, IgrfField, UniformField
from webmbs.environment.plasma import ChapmanIonosphere, PlasmaFunction, UniformPlasma
from webmbs.errors import InputError

#: The default epoch of a run's t = 0 (UTC): the Earth's rotation angle, the Sun's
#: direction, and the date of NRLMSIS and IGRF follow from it.
DEFAULT_EPOCH = datetime(2020, 1, 1)

#: The default update interval of the forces, as a fraction of the orbit period [-].
UPDATE_FRACTION = 2e-3

#: The solar radiation pressure at 1 AU, Phi / c with Phi = 1361 W/m^2 [N/m^2].
SOLAR_PRESSURE_1AU = 1361.0 / 299_792_458.0


def _areas(name: str, value: Any) -> Mapping[str, float]:
    """A read-only name -> area [m^2] mapping, every area >= 0."""
    if not isinstance(value, Mapping):
        raise InputError(
            f"'{name}' must map point-mass or body names to areas [m^2] (got {value!r})"
        )
    out = {}
    for key, area in value.items():
        if not isinstance(key, str):
            raise InputError(f"'{name}' keys must be names (got {key!r})")
        out[key] = check.non_negative(f"{name}[{key!r}]", area, "m^2")
    return MappingProxyType(out)


def _is(name: str, value: Any, kinds: tuple[type, ...], expected: str) -> None:
    if not isinstance(value, kinds):
        raise InputError(f"'{name}' must be {expected} (got {type(value).__name__} {value!r})")


@dataclass(frozen=True)
class Drag:
    """Atmospheric drag in an atmosphere that turns with the Earth.

    Attributes:
        atmosphere: the density model: :class:`ExponentialAtmosphere` (default, fast) or
            :class:`MsisAtmosphere` (NRLMSIS 2.x, needs the ``environment`` extra).
        areas: frontal area [m^2] of end masses by name (point masses or rigid bodies, as
            named in the model); a compact body feels -rho C_d A |v_rel| v_rel / 2.
        body_cd: the compact bodies' drag coefficient [-] (free-molecular, about 2.2).
        tether_cd: the segments' drag coefficient [-] on the wind normal to the segment
            (cross-flow; about 2.2 for a free-molecular cylinder).
        tether_diameter: the segments' diameter [m]; None takes each segment's cross-section
            as a round wire (d = sqrt(4 A / pi)); 0 leaves the segments without drag.
    """

    atmosphere: ExponentialAtmosphere | MsisAtmosphere = field(
        default_factory=ExponentialAtmosphere
    )
    areas: Mapping[str, float] = field(default_factory=dict)
    body_cd: float = 2.2
    tether_cd: float = 2.2
    tether_diameter: float | None = None

    def __post_init__(self) -> None:
        _is(
            "atmosphere",
            self.atmosphere,
            (ExponentialAtmosphere, MsisAtmosphere),
            "an ExponentialAtmosphere or an MsisAtmosphere",
        )
        object.__setattr__(self, "areas", _areas("areas", self.areas))
        object.__setattr__(self, "body_cd", check.non_negative("body_cd", self.body_cd))
        object.__setattr__(self, "tether_cd", check.non_negative("tether_cd", self.tether_cd))
        if self.tether_diameter is not None:
            d = check.non_negative("tether_diameter", self.tether_diameter, "m")
            object.__setattr__(self, "tether_diameter", d)


@dataclass(frozen=True)
class ConstantCurrent:
    """A prescribed current in the conducting tether: a number [A] or a function of time
    ``current(t [s]) -> [A]``; positive flows from the chain's first anchor to its last
    (the same along the whole tether: an insulated tether with end contactors)."""

    current: float | Callable[[float], float]

    def __post_init__(self) -> None:
        if not callable(self.current):
            object.__setattr__(self, "current", check.real("current", self.current, "A"))

    def at(self, t: float) -> float:
        """The current [A] at ``t`` [s] (a function's value is checked to be finite)."""
        if callable(self.current):
            return check.callback_value("current", self.current, t, unit="A")
        return float(self.current)


@dataclass(frozen=True)
class BareTether:
    """A bare tether collecting electrons from the ionosphere under orbital-motion-limited
    (OML) theory, with an ideal hollow cathode at its other end
    (:func:`webmbs.environment.oml.oml_current`).

    Attributes:
        plasma: the electron density: :class:`ChapmanIonosphere` (default, one layer),
            :class:`UniformPlasma` or :class:`PlasmaFunction` (a user's function).
        material: the conductor; its ``conductivity`` is used unless ``conductivity`` is given.
        conductivity: the conductor's conductivity [S/m]; None takes the material's.
        perimeter: the cross-section's perimeter [m] (2 (w + t) for a tape); None takes
            each segment's cross-section as a round wire (pi d).
        cathode_bias: the cathode's voltage drop [V], >= 0: the tether sits this far below
            the plasma at the cathode end (0: an ideal hollow cathode).
    """

    plasma: ChapmanIonosphere | UniformPlasma | PlasmaFunction = field(
        default_factory=ChapmanIonosphere
    )
    material: Material | None = None
    conductivity: float | None = None
    perimeter: float | None = None
    cathode_bias: float = 0.0

    def __post_init__(self) -> None:
        _is(
            "plasma",
            self.plasma,
            (ChapmanIonosphere, UniformPlasma, PlasmaFunction),
            "a ChapmanIonosphere, UniformPlasma or PlasmaFunction",
        )
        if self.material is not None:
            _is("material", self.material, (Material,), "a Material or None")
        sigma = self.conductivity
        if sigma is None and self.material is not None:
            sigma = self.material.conductivity
        if sigma is None:
            what = "no material" if self.material is None else f"{self.material.name!r}"
            raise InputError(
                "'conductivity' of a conducting tether must be given [S/m], or a 'material' "
                f"with one (got {what} and conductivity=None)"
            )
        object.__setattr__(self, "conductivity", check.positive("conductivity", sigma, "S/m"))
        if self.perimeter is not None:
            object.__setattr__(self, "perimeter", check.positive("perimeter", self.perimeter, "m"))
        bias = check.non_negative("cathode_bias", self.cathode_bias, "V")
        object.__setattr__(self, "cathode_bias", bias)


@dataclass(frozen=True)
class Electrodynamic:
    """An electrodynamic tether: the Lorentz force I(s) ds x B on every segment of a chain.

    Attributes:
        current: :class:`ConstantCurrent` (prescribed) or :class:`BareTether` (OML).
        field: the geomagnetic field: :class:`DipoleField` (default; aligned, 3.0e-5 T) or
            :class:`IgrfField` (through ``ppigrf``).
        chain: the model's chain that conducts (``"tether"`` for a tether or an MMET).
        field_refresh: how often an IGRF field is evaluated [s]; between evaluations the
            field moves with a dipole of the same moment (an IGRF evaluation costs about
            14 ms; the dipole follows the motion, IGRF's non-dipole part is held).
        switch_on: the current rises from 0 at t = 0 to its value at ``switch_on`` [s] as
            (1 - cos(pi t / switch_on)) / 2 (a soft start; 0: on at once). A tether that
            starts straight and feels its whole Lorentz load at once rings transversely,
            undamped, for the rest of the run; a switch-on over a few of its transverse
            periods (2 L / sqrt(T / lambda)) does not.
    """

    current: ConstantCurrent | BareTether
    field: DipoleField | IgrfField | UniformField = field(default_factory=DipoleField)
    chain: str = "tether"
    field_refresh: float = 30.0
    switch_on: float = 0.0

    def __post_init__(self) -> None:
        _is(
            "current",
            self.current,
            (ConstantCurrent, BareTether),
            "a ConstantCurrent or a BareTether",
        )
        _is(
            "field",
            self.field,
            (DipoleField, IgrfField, UniformField),
            "a DipoleField, an IgrfField or a UniformField",
        )
        if not isinstance(self.chain, str):
            raise InputError(f"'chain' must be a chain name (got {self.chain!r})")
        refresh = check.positive("field_refresh", self.field_refresh, "s")
        object.__setattr__(self, "field_refresh", refresh)
        object.__setattr__(self, "switch_on", check.non_negative("switch_on", self.switch_on, "s"))

    def ramp(self, t: float) -> float:
        """The switch-on's factor on the current at ``t`` [s], 0 to 1."""
        if t >= self.switch_on:
            return 1.0
        return 0.5 * (1.0 - math.cos(math.pi * max(t, 0.0) / self.switch_on))


@dataclass(frozen=True)
class SolarPressure:
    """Solar radiation pressure P C_r A (1 AU / d)^2 on named end masses, away from the Sun,
    and none in the Earth's cylindrical shadow (:func:`webmbs.orbits.eclipse.in_shadow`).

    Attributes:
        areas: area facing the Sun [m^2] by point-mass or body name.
        reflectivity: C_r [-], 1 (black) to 2 (mirror).
        pressure: P at 1 AU [N/m^2] (default 1361 W/m^2 over c).
    """

    areas: Mapping[str, float]
    reflectivity: float = 1.3
    pressure: float = SOLAR_PRESSURE_1AU

    def __post_init__(self) -> None:
        object.__setattr__(self, "areas", _areas("areas", self.areas))
        cr = check.in_range("reflectivity", self.reflectivity, 1.0, 2.0)
        object.__setattr__(self, "reflectivity", cr)
        object.__setattr__(self, "pressure", check.positive("pressure", self.pressure, "N/m^2"))


@dataclass(frozen=True)
class UniformAcceleration:
    """A uniform acceleration field, constant in the simulation frame's axes: the gravity
    of a drop tower or a parabolic flight's residual, or the apparent field of a chaser
    that thrusts. It acts on every node and rigid body in C++ (``LoadMassProportional``),
    not held like the other parts; not in co-rotating coordinates, not on robots.

    Args:
        vector: the acceleration (x, y, z) in the frame's axes [m/s^2], finite.
    """

    vector: tuple[float, float, float]

    def __post_init__(self) -> None:
        value = check.vector3("vector", self.vector, "m/s^2")
        object.__setattr__(self, "vector", tuple(float(x) for x in value))


@dataclass(frozen=True)
class Environment:
    """The perturbations of a run beyond the point-mass Earth; each part optional.

    Attributes:
        gravity: zonal harmonics J2..J6 on every node and body (not in the Hill frame,
            whose linearised field has no room for them).
        drag: atmospheric drag.
        electrodynamic: the Lorentz force on a conducting tether.
        solar_pressure: solar radiation pressure.
        acceleration: a uniform acceleration field in the frame's axes (a ground or
            parabolic-flight test).
        epoch: the date and time (UTC) of the run's t = 0.
        update_interval: the forces are evaluated at the first step start at least this
            long after the last evaluation [s], at the middle of that interval (the state
            predicted there under point-mass gravity), and held in the engine's axes until
            the next; 0: every step, at its midpoint; None (the default): a five-hundredth
            of the orbit period (11 s in low orbit), since one evaluation of every part
            costs about 1 ms, four implicit steps of a 100-segment tether, and the
            perturbations vary over the orbit (``docs/guide/environment.md`` measures the
            difference).
    """

    gravity: ZonalGravity | None = None
    drag: Drag | None = None
    electrodynamic: Electrodynamic | None = None
    solar_pressure: SolarPressure | None = None
    acceleration: UniformAcceleration | None = None
    epoch: datetime = DEFAULT_EPOCH
    update_interval: float | None = None

    def __post_init__(self) -> None:
        for name, kind in (
            ("gravity", ZonalGravity),
            ("drag", Drag),
            ("electrodynamic", Electrodynamic),
            ("solar_pressure", SolarPressure),
            ("acceleration", UniformAcceleration),
        ):
            value = getattr(self, name)
            if value is not None:
                _is(name, value, (kind,), f"a {kind.__name__} or None")
        _is("epoch", self.epoch, (datetime,), "a datetime (UTC)")
        if self.update_interval is not None:
            interval = check.non_negative("update_interval", self.update_interval, "s")
            object.__setattr__(self, "update_interval", interval)

    @property
    def parts(self) -> tuple[str, ...]:
        """The names of the held parts that are on (all but ``acceleration``)."""
        names = ("gravity", "drag", "electrodynamic", "solar_pressure")
        return tuple(n for n in names if getattr(self, n) is not None)

    @property
    def empty(self) -> bool:
        """True when no part is on (the run is then exactly the unperturbed one)."""
        return not self.parts and self.acceleration is None


def wire_diameter(area: float) -> float:
    """The diameter [m] of a round wire of cross-section ``area`` [m^2]."""
    return math.sqrt(4.0 * area / math.pi)
