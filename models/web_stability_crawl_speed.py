"""Stability of a spinning web against robot crawl speed (thesis ch. 6).

A 20 m square Dyneema web (0.5 mm threads, 6 x 6 cells, 49 nodes; 4 x 4 with --quick) with
2 kg corner satellites and a 10 kg hub spins at 0.5 rad/s on a 500 km orbit (orbital
frame), pre-tensioned at its centrifugal equilibrium. One 0.5 kg robot (the Furoshiki
robot's mass) crawls from the hub 10 m out to the middle of one edge and stops there; its
commanded speed is swept from 0.25 to 2 m/s, with the same 0.5 m/s^2 drive ramps. Every run
lasts 4.5 spin periods, so the slowest robot (40.5 s on the way) has arrived and the final
positions are the same: the speeds differ in the transient they excite (the Coriolis load
2 m omega v is 0.25 to 1 N against the robot's 1.25 N centrifugal load at the edge). RK44 at
three times the threads' axial step (``webmbs.web.study.explicit_solver``). The script
writes the web's centre-of-mass offset from the hub for every speed and the table of
stability metrics and verdicts (``web_stability``).

python models/web_stability_crawl_speed.py [--quick] [--out DIR]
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


def robot_at_speed(speed: float):
    """The web with one 0.5 kg robot crawling from the hub to the edge at ``speed`` [m/s]."""
    return with_robots(web, [Robot("r0", 0.5, route, speed=speed, acceleration=0.5)])


sweep = stability_sweep(
    "crawl speed",
    "m/s",
    [0.5, 2.0] if args.quick else [0.25, 0.5, 1.0, 2.0],
    robot_at_speed,
    duration=(0.3 if args.quick else 4.5) * web.spin_period,
    progress=lambda case: print(case.summary(), flush=True),
)
paths = sweep.write(args.out, "web_stability_crawl_speed")
print(sweep.table_markdown())
print(f"wall time {time.perf_counter() - start:.1f} s; wrote {', '.join(map(str, paths.values()))}")
