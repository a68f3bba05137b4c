"""Named tables of tether materials and tether motors, looked up by name
(case- and punctuation-insensitive, with aliases)."""

from webmbs.catalogue.materials import (
    MATERIALS,
    Material,
    circular_area,
    material,
)
from webmbs.catalogue.motors import (
    MOTORS,
    POWER_TOLERANCE,
    RPM,
    Motor,
    SpinUpEnergy,
    motor,
)

__all__ = [
    "MATERIALS",
    "MOTORS",
    "POWER_TOLERANCE",
    "RPM",
    "Material",
    "Motor",
    "SpinUpEnergy",
    "circular_area",
    "material",
    "motor",
]
