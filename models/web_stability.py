"""Stability of a spinning web against one parameter at a time (thesis ch. 6): four sweeps.

The reference web (``webmbs.web.reference``: 20 m square, 0.5 mm Dyneema threads, 6 x 6
cells, 49 nodes, 4 x 4 with --quick; 2 kg corner satellites, a 10 kg hub, 0.5 rad/s on a
500 km orbit, orbital frame, pre-tensioned at its centrifugal equilibrium) is run for every
value of one parameter and judged by ``web_stability``; RK44 at three times the threads'
axial step (``webmbs.web.study.explicit_solver``). Each sweep writes the web's
centre-of-mass offset from the hub (in plane and along the normal) for every value, and the
table of stability metrics and verdicts (``web_stability_<sweep>.png``, ``.md``, ``.csv``).

- ``robot_mass``: one robot crawls at 0.5 m/s (0.5 m/s^2 ramps) from the hub 10 m out to
  the middle of one edge, where it stops (a load on one side of the web only); its mass
  from 0.1 to 5 kg (the Furoshiki robot had at most 0.5 kg), over three spin periods.
- ``web_mass``: the threads' mass from 0.05 kg (Dyneema, 970 kg/m^3) to 2 kg by scaling
  their density, section and stiffness E A kept (the web mass alone changes, as in a
  mass-point model), under the same robot of 0.5 kg; three spin periods.
- ``crawl_speed``: the 0.5 kg robot's commanded speed from 0.25 to 2 m/s, the same ramps,
  over 4.5 spin periods (the slowest robot has arrived by then).
- ``asymmetry``: uneven corners and threads, no robot, three spin periods, three tables
  (``web_stability_asymmetry_<case>``): ``corners``, corner 0's satellite from 2 kg
  (balanced) to 4 kg on a web braced by corner tethers; ``threads``, the threads of the
  x < 0 half thicker than the other half's 0.5 mm by a diameter ratio of 1 to 3 (braced);
  ``unbraced``, corner 0 from 2 to 4 kg on the plain grid, started unstretched (a plain
  grid with uneven masses has no spin equilibrium).

Why the sweeps are built so, and what the full runs showed: docs/design/studies.md.

python models/web_stability.py [--sweep NAME ...] [--quick] [--out DIR]

(``--sweep`` may be repeated; default: every sweep, in the order above.)
"""

import argparse
import dataclasses
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import webmbs as wm
from webmbs.cli import script_args
from webmbs.web import edge_route, reference_mesh, reference_web, square_web, stability_sweep


@dataclasses.dataclass(frozen=True)
class Sweep:
    """One table: ``build(value)`` gives the web model of a value, run for ``duration`` [s]."""

    stem: str
    parameter: str
    unit: str
    values: list[float]
    build: Callable[[float], object]
    duration: float


def robot_mass(quick: bool) -> list[Sweep]:
    """One robot of 0.1 to 5 kg crawling from the hub to an edge at 0.5 m/s."""
    divisions = 4 if quick else 6
    mesh = reference_mesh(divisions)
    web = reference_web(divisions, mesh=mesh)
    route = edge_route(mesh, divisions)  # hub to the middle of an edge

    def build(mass: float):
        return wm.with_robots(web, [wm.Robot("r0", mass, route, speed=0.5, acceleration=0.5)])

    values = [0.1, 2.0] if quick else [0.1, 0.25, 0.5, 1.0, 2.0, 5.0]
    duration = (0.3 if quick else 3.0) * web.spin_period
    return [Sweep("web_stability_robot_mass", "robot mass", "kg", values, build, duration)]


def web_mass(quick: bool) -> list[Sweep]:
    """Threads of 0.05 to 2 kg in all (density scaled), under one 0.5 kg robot."""
    divisions = 4 if quick else 6
    dyneema = reference_mesh(divisions)
    route = edge_route(dyneema, divisions)  # hub to an edge's middle

    def build(mass: float):
        scale = mass / dyneema.total_mass
        mesh = dataclasses.replace(dyneema, thread_density=dyneema.thread_density * scale)
        web = reference_web(divisions, mesh=mesh)
        return wm.with_robots(web, [wm.Robot("r0", 0.5, route, speed=0.5, acceleration=0.5)])

    values = [0.05, 1.0] if quick else [0.05, 0.2, 0.5, 1.0, 2.0]
    duration = (0.3 if quick else 3.0) * build(0.05).spin_period
    return [Sweep("web_stability_web_mass", "web mass", "kg", values, build, duration)]


def crawl_speed(quick: bool) -> list[Sweep]:
    """One 0.5 kg robot crawling from the hub to an edge at 0.25 to 2 m/s."""
    divisions = 4 if quick else 6
    mesh = reference_mesh(divisions)
    web = reference_web(divisions, mesh=mesh)
    route = edge_route(mesh, divisions)  # hub to the middle of an edge

    def build(speed: float):
        return wm.with_robots(web, [wm.Robot("r0", 0.5, route, speed=speed, acceleration=0.5)])

    values = [0.5, 2.0] if quick else [0.25, 0.5, 1.0, 2.0]
    duration = (0.3 if quick else 4.5) * web.spin_period
    return [Sweep("web_stability_crawl_speed", "crawl speed", "m/s", values, build, duration)]


def asymmetry(quick: bool) -> list[Sweep]:
    """Uneven corners (braced and plain grid) and uneven threads (braced), no robot."""
    divisions = 4 if quick else 6
    plain = reference_mesh(divisions)
    braced = square_web(
        20.0, divisions, material="dyneema", thread_diameter=0.5e-3, corner_tethers=True
    )
    left = braced.positions[braced.threads].mean(axis=1)[:, 0] < 0.0  # threads at x < 0

    def web(mesh, corner0: float = 2.0, pretension: bool = True):
        return reference_web(
            divisions, mesh=mesh, corner_masses=(corner0, 2.0, 2.0, 2.0), pretension=pretension
        )

    def uneven_threads(ratio: float):
        area = braced.thread_area * np.where(left, ratio**2, 1.0)
        return web(dataclasses.replace(braced, thread_area=area))

    duration = (0.3 if quick else 3.0) * web(braced).spin_period
    stem = "web_stability_asymmetry"
    return [
        Sweep(
            f"{stem}_corners",
            "corner 0 mass",
            "kg",
            [2.0, 3.0] if quick else [2.0, 2.2, 2.5, 3.0, 4.0],
            lambda m: web(braced, corner0=m),
            duration,
        ),
        Sweep(
            f"{stem}_threads",
            "diameter ratio x<0 : x>0",
            "",
            [1.0, 2.0] if quick else [1.0, 1.5, 2.0, 3.0],
            uneven_threads,
            duration,
        ),
        Sweep(
            f"{stem}_unbraced",
            "corner 0 mass (plain grid, no pretension)",
            "kg",
            [2.0, 3.0] if quick else [2.0, 2.5, 4.0],
            lambda m: web(plain, corner0=m, pretension=False),
            duration,
        ),
    ]


SWEEPS = {f.__name__: f for f in (robot_mass, web_mass, crawl_speed, asymmetry)}


def run(sweep: Sweep, out: Path) -> None:
    """Run one sweep, print its cases and table, write its plot and tables into ``out``."""
    result = stability_sweep(
        sweep.parameter,
        sweep.unit,
        sweep.values,
        sweep.build,
        duration=sweep.duration,
        progress=lambda case: print(case.summary(), flush=True),
    )
    paths = result.write(out, sweep.stem)
    print(f"\n{sweep.stem}:\n{result.table_markdown()}")
    print(f"wrote {', '.join(map(str, paths.values()))}\n")


def _sweep_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--sweep", action="append", choices=list(SWEEPS), help="a sweep to run (repeatable)"
    )


if __name__ == "__main__":
    args = script_args(__doc__, add_arguments=_sweep_argument)
    start = time.perf_counter()
    for name in args.sweep or list(SWEEPS):
        for sweep in SWEEPS[name](args.quick):
            run(sweep, args.out)
    print(f"wall time {time.perf_counter() - start:.1f} s")
