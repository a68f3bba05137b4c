"""Four robots crawling on a spinning square web: symmetric and asymmetric paths.

A 20 m Dyneema web (10 x 10 cells, 121 nodes; 6 x 6 with --quick) with 2 kg corner
satellites and a 10 kg hub spins at 0.5 rad/s on a 500 km orbit. Four 0.5 kg robots start
at the hub and crawl at 0.1 m/s toward the four corners (symmetric), or all four toward one
corner, 5 s apart (asymmetric). The robots' inertia and drive reaction act on the web
(``webmbs.engine.robots``); the script writes the centre-of-mass offset from the hub and the
stability verdict of each case. The robots' loads slacken the light net around their
paths, so it runs the slack web's implicit solver (``WebSystem.solver(slack=True)``).
``webmbs run`` runs one case (the ``case`` parameter).

python models/web_robots.py [--quick] [--out DIR]
webmbs run models/web_robots.py [--param case=asymmetric --param divisions=6 ...] [--t-end S]
"""

from collections.abc import Mapping
from typing import Any

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.viz import compare_plot
from webmbs.web import REFERENCE_PARAMETERS, graph_route, square_web_system, web_stability

# name: (default, unit, description), SI
PARAMETERS = {
    **REFERENCE_PARAMETERS,
    "case": ("symmetric", "-", "symmetric (one robot per corner) or asymmetric (all to one)"),
    "divisions": (10, "-", "cells along each side"),
    "robot_mass": (0.5, "kg", "mass of each of the four robots"),
    "robot_speed": (0.1, "m/s", "crawl speed"),
    "robot_acceleration": (0.02, "m/s^2", "speed ramp at start and stop"),
    "start_interval": (5.0, "s", "asymmetric case: time between the robots' starts"),
    "spins": (4.0, "-", "default run length in spin periods"),
}
CASES = ("symmetric", "asymmetric")


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """One case's web with its robots in the orbital frame, and its run length [s]."""
    if p["case"] not in CASES:
        raise wm.InputError(f"parameter 'case' must be one of {list(CASES)} (got {p['case']!r})")
    web = square_web_system(p)
    mesh = web.mesh
    routes = [graph_route(mesh, mesh.hub, corner) for corner in mesh.corners]
    if p["case"] == "symmetric":
        paths, starts = routes, [0.0] * 4
    else:
        paths, starts = [routes[0]] * 4, [p["start_interval"] * k for k in range(4)]
    robots = [
        wm.Robot(
            f"r{k}",
            p["robot_mass"],
            paths[k],
            speed=p["robot_speed"],
            start_time=starts[k],
            acceleration=p["robot_acceleration"],
        )
        for k in range(4)
    ]
    # the robots slacken the light net: the slack solver (WebSystem.solver notes)
    sim = wm.Simulation(
        wm.with_robots(web, robots), frame="orbital", solver=web.solver("orbital", slack=True)
    )
    return sim, p["spins"] * web.spin_period


def main() -> None:
    args = script_args(__doc__)
    curves, rows = [], []
    for name in CASES:
        assignments = [f"case={name}", *(["divisions=6"] if args.quick else [])]
        sim, duration = build(resolve_parameters(PARAMETERS, assignments))
        mesh, period = sim.model.mesh, sim.model.spin_period
        res = sim.run(duration=0.1 * period if args.quick else duration)
        st = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
        rows.append(
            f"| {name} | {st.com_offset_in_plane.max():.3g} | "
            f"{abs(st.com_offset_normal).max():.3g} | {st.slack_fraction.max():.1%} | "
            f"{st.spin_rate[0]:.4f} -> {st.spin_rate[-1]:.4f} | {st.peak_tension.max():.3g} | "
            f"{'stable' if st.stable else 'unstable'} |"
        )
        curves.append((res.time / period, st.com_offset_in_plane, f"{name}: CoM offset in plane"))
        print(
            f"{name}: {res.metadata['steps']} steps in {res.metadata['wall_time_s']:.1f} s; "
            f"{st.reason}"
        )
        res.save(args.out / f"web_robots_{name}.npz")
    path = compare_plot(
        args.out / "web_robots.png",
        "Robots on a spinning web: web centre of mass off the hub",
        curves,
        "time [spin periods]",
        "offset [m]",
    )
    table = [
        "| case | max in-plane CoM offset [m] | max normal offset [m] | max slack | spin rate "
        "[rad/s] | peak tension [N] | verdict |",
        "|---|---|---|---|---|---|---|",
        *rows,
    ]
    (args.out / "web_robots.md").write_text("\n".join(table) + "\n")
    print("\n".join(table))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
