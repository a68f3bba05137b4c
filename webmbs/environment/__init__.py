"""The orbital environment beyond a point-mass Earth: zonal gravity, atmospheric drag,
electrodynamic tethers and solar radiation pressure.

    env = Environment(gravity=ZonalGravity(j_max=6), drag=Drag(areas={"capsule": 1.0}))
    sim = webmbs.Simulation(system, environment=env)

The density, field and plasma models are here too: :class:`ExponentialAtmosphere` (the
default) and :class:`MsisAtmosphere` (NRLMSIS 2.x, ``pip install 'webmbs[environment]'``),
:class:`DipoleField` and :class:`IgrfField` (IGRF through ``ppigrf``, the same extra),
:class:`ChapmanIonosphere`, :class:`UniformPlasma` and :class:`PlasmaFunction`. The guide:
``docs/guide/environment.md``.
"""

from webmbs.environment.atmosphere import ExponentialAtmosphere, MsisAtmosphere
from webmbs.environment.gravity import (
    JGM3_ZONALS,
    ZonalGravity,
    fitted_secular_rate,
    secular_rates,
)
from webmbs.environment.magnetic import DipoleField, IgrfField, UniformField
from webmbs.environment.model import (
    BareTether,
    ConstantCurrent,
    Drag,
    Electrodynamic,
    Environment,
    SolarPressure,
    UniformAcceleration,
)
from webmbs.environment.oml import oml_closed_form, oml_current, short_circuit_current
from webmbs.environment.plasma import ChapmanIonosphere, PlasmaFunction, UniformPlasma

__all__ = [
    "JGM3_ZONALS",
    "BareTether",
    "ChapmanIonosphere",
    "ConstantCurrent",
    "DipoleField",
    "Drag",
    "Electrodynamic",
    "Environment",
    "ExponentialAtmosphere",
    "IgrfField",
    "MsisAtmosphere",
    "PlasmaFunction",
    "SolarPressure",
    "UniformAcceleration",
    "UniformField",
    "UniformPlasma",
    "ZonalGravity",
    "fitted_secular_rate",
    "oml_closed_form",
    "oml_current",
    "secular_rates",
    "short_circuit_current",
]
