"""Momentum-exchange throws: payload release, aiming, error analysis (sensitivities of
uncertain inputs), Gaussian Monte Carlo dispersion and tether sizing."""

from webmbs.throw.aiming import (
    AIM_QUANTITIES,
    AimResult,
    SpinRateAim,
    aim_release,
    aim_spin_rate,
)
from webmbs.throw.error_analysis import (
    DEFAULT_RELATIVE_STEP,
    ModelFn,
    SensitivityRow,
    SensitivityTable,
    UncertainInput,
    sensitivities,
)
from webmbs.throw.montecarlo import (
    ColumnSummary,
    DispersionResult,
    SampleColumn,
    gaussian_dispersion,
)
from webmbs.throw.release import (
    QUANTITY_UNITS,
    HangingRelease,
    ReleaseOutcome,
    hanging_release,
    hanging_release_apogee_rise,
    interpolated_tip_state,
    release_outcome,
    rigid_tip_state,
    spinning_tip_speed,
)
from webmbs.throw.sizing import (
    TetherSizing,
    TransferRequirement,
    lunar_transfer_requirement,
    perigee_speed_for_apogee,
    size_tether,
    tip_speed_limit,
)

__all__ = [
    "AIM_QUANTITIES",
    "DEFAULT_RELATIVE_STEP",
    "QUANTITY_UNITS",
    "AimResult",
    "ColumnSummary",
    "DispersionResult",
    "HangingRelease",
    "ModelFn",
    "ReleaseOutcome",
    "SampleColumn",
    "SensitivityRow",
    "SensitivityTable",
    "SpinRateAim",
    "TetherSizing",
    "TransferRequirement",
    "UncertainInput",
    "aim_release",
    "aim_spin_rate",
    "gaussian_dispersion",
    "hanging_release",
    "hanging_release_apogee_rise",
    "interpolated_tip_state",
    "lunar_transfer_requirement",
    "perigee_speed_for_apogee",
    "release_outcome",
    "rigid_tip_state",
    "sensitivities",
    "size_tether",
    "spinning_tip_speed",
    "tip_speed_limit",
]
