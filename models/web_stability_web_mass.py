"""Stability of a spinning web against web mass (thesis ch. 6), under one crawling robot.

A 20 m square web (0.5 mm Dyneema threads, 6 x 6 cells, 49 nodes; 4 x 4 with --quick) with
2 kg corner satellites and a 10 kg hub spins at 0.5 rad/s on a 500 km orbit (orbital
frame), pre-tensioned at its centrifugal equilibrium. The mass of its threads is swept from
0.05 kg (Dyneema, 970 kg/m^3) to 2 kg by scaling the threads' density, their section and
stiffness E A kept: the web mass alone changes, as in a mass-point model (a thicker thread
would change its stiffness too). The disturbance is one 0.5 kg robot crawling from the hub
at 0.5 m/s (0.5 m/s^2 ramps) 10 m out to the middle of one edge, where it stops. Three spin
periods; RK44 at three times the threads' axial step (``webmbs.web.study.explicit_solver``).
The script writes the web's centre-of-mass offset from the hub for every web mass and the
table of stability metrics and verdicts (``web_stability``).

python models/web_stability_web_mass.py [--quick] [--out DIR]
"""

import dataclasses
import time

from webmbs.cli.scripting import script_args
from webmbs.model.robots import Robot, with_robots
from webmbs.web.reference import edge_route, reference_mesh, reference_web
from webmbs.web.study import stability_sweep

args = script_args(__doc__)
start = time.perf_counter()

divisions = 4 if args.quick else 6
dyneema = reference_mesh(divisions)
route = edge_route(dyneema, divisions)  # hub to an edge's middle


def web_of_mass(mass: float):
    """The web with threads of total ``mass`` [kg] (density scaled) and the robot."""
    scale = mass / dyneema.total_mass
    mesh = dataclasses.replace(dyneema, thread_density=dyneema.thread_density * scale)
    web = reference_web(divisions, mesh=mesh)
    return with_robots(web, [Robot("r0", 0.5, route, speed=0.5, acceleration=0.5)])


sweep = stability_sweep(
    "web mass",
    "kg",
    [0.05, 1.0] if args.quick else [0.05, 0.2, 0.5, 1.0, 2.0],
    web_of_mass,
    duration=(0.3 if args.quick else 3.0) * web_of_mass(0.05).spin_period,
    progress=lambda case: print(case.summary(), flush=True),
)
paths = sweep.write(args.out, "web_stability_web_mass")
print(sweep.table_markdown())
print(f"wall time {time.perf_counter() - start:.1f} s; wrote {', '.join(map(str, paths.values()))}")
