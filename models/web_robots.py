"""Four robots crawling on a spinning square web: symmetric and asymmetric paths.

A 20 m Dyneema web (10 x 10 cells, 121 nodes; 6 x 6 with --quick) with 2 kg corner
satellites and a 10 kg hub spins at 0.5 rad/s. Four 0.5 kg robots start at the hub and
crawl at 0.1 m/s toward the four corners (symmetric), or all four toward one corner
(asymmetric). The robots' inertia
and drive reaction act on the web (``webmbs.engine.robots``); the script writes the
centre-of-mass offset from the hub and the stability verdict of each case. The robots'
loads slacken the light net around their paths, so it runs the slack web's implicit solver
(``WebSystem.solver(slack=True)``).

python models/web_robots.py [--quick] [--out DIR]
"""

import webmbs as wm
from webmbs.model.robots import Robot, with_robots
from webmbs.plotting import compare_plot
from webmbs.scripting import script_args
from webmbs.web import graph_route
from webmbs.web.reference import reference_web
from webmbs.web.stability import web_stability

args = script_args(__doc__)

web = reference_web(6 if args.quick else 10)
mesh = web.mesh
period = web.spin_period
routes = [graph_route(mesh, mesh.hub, corner) for corner in mesh.corners]
cases = {
    "symmetric": [Robot(f"r{k}", 0.5, routes[k], speed=0.1, acceleration=0.02) for k in range(4)],
    "asymmetric": [
        Robot(f"r{k}", 0.5, routes[0], speed=0.1, start_time=5.0 * k, acceleration=0.02)
        for k in range(4)
    ],
}
duration = (0.1 if args.quick else 4.0) * period
curves, rows = [], []
for name, robots in cases.items():
    model = with_robots(web, robots)
    # the robots slacken the light net: the slack solver (WebSystem.solver notes)
    sim = wm.Simulation(model, frame="orbital", solver=web.solver("orbital", slack=True))
    res = sim.run(duration=duration)
    st = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
    rows.append(
        f"| {name} | {st.com_offset_in_plane.max():.3g} | {abs(st.com_offset_normal).max():.3g} "
        f"| {st.slack_fraction.max():.1%} | {st.spin_rate[0]:.4f} -> {st.spin_rate[-1]:.4f} "
        f"| {st.peak_tension.max():.3g} | {'stable' if st.stable else 'unstable'} |"
    )
    curves.append((res.time / period, st.com_offset_in_plane, f"{name}: CoM offset in plane"))
    print(
        f"{name}: {res.metadata['steps']} steps in {res.metadata['wall_time_s']:.1f} s; {st.reason}"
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
