"""Stability of a spinning web against robot mass (thesis ch. 6): one robot crawls off-centre.

A 20 m square Dyneema web (0.5 mm threads, 6 x 6 cells, 49 nodes; 4 x 4 with --quick) with
2 kg corner satellites and a 10 kg hub spins at 0.5 rad/s on a 500 km orbit (orbital
frame), pre-tensioned at its centrifugal equilibrium. One robot starts at the hub and crawls
at 0.5 m/s (0.5 m/s^2 ramps) 10 m out to the middle of one edge, where it stops: a load on
one side of the web only. Its mass is swept from 0.1 to 5 kg (the Furoshiki robot had at
most 0.5 kg) over three spin periods; RK44 at three times the threads' axial step
(``webmbs.web.study.explicit_solver``). The script writes the web's centre-of-mass offset
from the hub (in plane and along the normal) for every mass, and the table of stability
metrics and verdicts (``web_stability``).

python models/web_stability_robot_mass.py [--quick] [--out DIR]
"""

import time

from webmbs.cli.scripting import script_args
from webmbs.model.robots import Robot, with_robots
from webmbs.web.reference import edge_route, reference_mesh, reference_web
from webmbs.web.study import stability_sweep

args = script_args(__doc__)
start = time.perf_counter()

divisions = 4 if args.quick else 6
mesh = reference_mesh(divisions)
web = reference_web(divisions, mesh=mesh)
route = edge_route(mesh, divisions)  # hub to the middle of an edge


def robot_of_mass(mass: float):
    """The web with one robot of ``mass`` [kg] crawling from the hub to the edge."""
    return with_robots(web, [Robot("r0", mass, route, speed=0.5, acceleration=0.5)])


sweep = stability_sweep(
    "robot mass",
    "kg",
    [0.1, 2.0] if args.quick else [0.1, 0.25, 0.5, 1.0, 2.0, 5.0],
    robot_of_mass,
    duration=(0.3 if args.quick else 3.0) * web.spin_period,
    progress=lambda case: print(case.summary(), flush=True),
)
paths = sweep.write(args.out, "web_stability_robot_mass")
print(sweep.table_markdown())
print(f"wall time {time.perf_counter() - start:.1f} s; wrote {', '.join(map(str, paths.values()))}")
