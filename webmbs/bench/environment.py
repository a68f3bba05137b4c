"""The environment's benchmark rows: the 100-segment tether for one orbit with each
perturbation on, and all of them together, against the same run without (measured in the
same row: ``unperturbed_wall_s`` and ``ratio_vs_unperturbed``, the issue's goal at most 1.5
with everything on). Every other row carries the keys as None."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import webmbs as wm
from webmbs.environment import (
    BareTether,
    ChapmanIonosphere,
    Drag,
    Electrodynamic,
    Environment,
    SolarPressure,
    ZonalGravity,
)

ENVIRONMENT_KEYS = ("environment_parts", "unperturbed_wall_s", "ratio_vs_unperturbed")

#: the bench tether's ends (webmbs.bench.models.stiff_tether), 0.5 m^2 each
_ENDS = {"lower": 0.5, "upper": 0.5}


def _zonal() -> Environment:
    return Environment(gravity=ZonalGravity(j_max=6))


def _drag() -> Environment:
    return Environment(drag=Drag(areas=_ENDS))


#: the EDT's switch-on [s]: four transverse periods of the wire (2 L / sqrt(T / lambda),
#: about 250 s); switched on at once it rings for the whole orbit and the implicit solver
#: needs twice the Newton iterations (docs/guide/environment.md)
SWITCH_ON = 1000.0


def _edt() -> Environment:
    bare = BareTether(plasma=ChapmanIonosphere(), material=wm.material("aluminium"))
    return Environment(electrodynamic=Electrodynamic(current=bare, switch_on=SWITCH_ON))


def _srp() -> Environment:
    return Environment(solar_pressure=SolarPressure(areas=_ENDS))


def _everything() -> Environment:
    return Environment(
        gravity=_zonal().gravity,
        drag=_drag().drag,
        electrodynamic=_edt().electrodynamic,
        solar_pressure=_srp().solar_pressure,
    )


#: (row suffix, what is on, the environment)
ENVIRONMENT_ROWS: tuple[tuple[str, str, Callable[[], Environment]], ...] = (
    ("zonal_j6", "zonal gravity J2..J6", _zonal),
    ("drag", "drag on the ends (0.5 m^2) and the 1.2 mm wire, exponential atmosphere", _drag),
    (
        "edt_oml",
        "a bare aluminium EDT under OML in a Chapman layer, aligned dipole, switched on over "
        "1000 s",
        _edt,
    ),
    ("srp", "solar pressure on the ends", _srp),
    ("environment_all", "all four together", _everything),
)


def unperturbed_comparison(
    case: Any, sim: wm.Simulation, wall_s: float, wall_of: Callable[[wm.Simulation], float]
) -> dict[str, Any]:
    """The environment keys of ``case``'s row: the same model without its environment,
    timed by ``wall_of`` (the runner's best of its repeats) [s], against the row's
    ``wall_s`` [s]."""
    if case.environment is None:
        return dict.fromkeys(ENVIRONMENT_KEYS)
    best = wall_of(wm.Simulation(sim.model, frame=case.frame))
    return {
        "environment_parts": list(sim.environment.parts),
        "unperturbed_wall_s": best,
        "ratio_vs_unperturbed": wall_s / best,
    }
