"""The model records: point masses and rigid bodies, tethers and their attitude, the MMET,
reels and length profiles, point-mass networks, robots and events (frozen, validated).

The records are exported by :mod:`webmbs` itself (``wm.PointMass``, ``wm.MMET`` ...); this
package exports the reference builders of :mod:`webmbs.model.reference`: the reference
dumbbell and MMET of the benchmarks and tests, and the parameter tables and builders of
the model scripts.
"""

from webmbs.model.reference import (
    MMET_PARAMETERS,
    REFERENCE_SUN_DIRECTION,
    TETHER_PARAMETERS,
    material_tether,
    mmet_orbit,
    mmet_parameters,
    mmet_system,
    mmet_tether,
    motor_drive,
    reference_dumbbell,
    reference_mmet,
    tether_parameters,
    tether_system,
)

__all__ = [
    "MMET_PARAMETERS",
    "REFERENCE_SUN_DIRECTION",
    "TETHER_PARAMETERS",
    "material_tether",
    "mmet_orbit",
    "mmet_parameters",
    "mmet_system",
    "mmet_tether",
    "motor_drive",
    "reference_dumbbell",
    "reference_mmet",
    "tether_parameters",
    "tether_system",
]
