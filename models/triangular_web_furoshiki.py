"""A Furoshiki-sized triangular web: a mother hub, three daughter satellites, one robot.

JAXA/ISAS's Furoshiki experiment (sounding rocket S-310-36, 2006) spread a triangular net
from a mother spacecraft with three daughters on its corners, and a crawling robot ("Roby",
at most 0.5 kg) moved on it. This model: a 14 m equilateral Dyneema net (0.5 mm threads,
6 divisions per edge, radial threads from the hub to every edge node), three 1 kg daughters, a
20 kg mother as a rigid hub (a 0.3 m disc with the hub threads on its rim), spinning at
1 rad/s on a 350 km orbit (orbital frame), pretensioned at its centrifugal equilibrium.
The 0.5 kg robot crawls at 0.05 m/s from the hub's neighbour nearest corner 0 to that
corner: with the radial threads that neighbour is the edge node beside the corner.

The triangular lattice does not pretension cleanly by spinning (McKenzie 2010, ch. 6): the
threads across the corners' load go slack, so the run uses the slack web's implicit solver
(``WebSystem.solver(slack=True)``). The script writes the stability metrics and verdict,
the web as PLY, and the results.

python models/triangular_web_furoshiki.py [--quick] [--out DIR]
webmbs run models/triangular_web_furoshiki.py [--param robot_mass=0.2 ...] [--t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.results import atomic_write
from webmbs.units import km
from webmbs.viz import compare_plot
from webmbs.web import graph_route, to_trimesh, triangular_web, web_stability

# name: (default, unit, description), SI
PARAMETERS = {
    "altitude": (350 * km, "m", "altitude of the circular orbit"),
    "side": (14.0, "m", "edge of the equilateral net"),
    "divisions": (6, "-", "divisions per edge"),
    "material": ("dyneema", "-", "thread material (webmbs.catalogue.materials)"),
    "thread_diameter": (0.5e-3, "m", "thread diameter"),
    "radials": (True, "-", "radial threads from the hub to every edge node"),
    "spin_rate": (1.0, "rad/s", "spin rate relative to the orbital frame, about the normal"),
    "daughter_mass": (1.0, "kg", "mass of each corner daughter"),
    "mother_mass": (20.0, "kg", "mother (rigid hub disc) mass"),
    "mother_radius": (0.3, "m", "mother's radius, where the hub threads are tied"),
    "damping_ratio": (0.05, "-", "axial damping ratio of the threads"),
    "robot_mass": (0.5, "kg", "robot mass"),
    "robot_speed": (0.05, "m/s", "crawl speed"),
    "robot_acceleration": (0.05, "m/s^2", "speed ramp at start and stop"),
    "robot_start": (1.0, "s", "when the robot starts to crawl"),
    "spins": (2.0, "-", "default run length in spin periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The web, its mother and the robot in the orbital frame, and the run length [s]."""
    mesh = triangular_web(
        p["side"],
        p["divisions"],
        material=p["material"],
        thread_diameter=p["thread_diameter"],
        radials=p["radials"],
    )
    web = wm.WebSystem(
        wm.Orbit.circular(altitude=p["altitude"]),
        mesh,
        spin_rate=p["spin_rate"],
        corner_masses=p["daughter_mass"],
        hub=wm.RigidBody.disc(p["mother_mass"], p["mother_radius"], name="mother"),
        hub_radius=p["mother_radius"],
        damping_ratio=p["damping_ratio"],
    )
    # the robot starts on the hub's neighbour nearest corner 0 (the hub node is the
    # mother's body; with radials, the edge node beside the corner) and crawls to the corner
    corner = mesh.positions[mesh.corners[0]]
    around = {int(j) for pair in mesh.threads for j in pair if mesh.hub in pair} - {mesh.hub}
    start = min(
        around - set(mesh.corners), key=lambda j: np.linalg.norm(mesh.positions[j] - corner)
    )
    robot = wm.Robot(
        "roby",
        p["robot_mass"],
        graph_route(mesh, start, mesh.corners[0]),
        speed=p["robot_speed"],
        acceleration=p["robot_acceleration"],
        start_time=p["robot_start"],
    )
    sim = wm.Simulation(
        wm.with_robots(web, [robot]), frame="orbital", solver=web.solver("orbital", slack=True)
    )
    return sim, p["spins"] * web.spin_period


def main() -> None:
    args = script_args(__doc__)
    sim, duration = build(resolve_parameters(PARAMETERS))
    mesh, period = sim.model.mesh, sim.model.spin_period
    results = sim.run(duration=0.1 * period if args.quick else duration)
    # the lattice leaves threads slack at its equilibrium: judge the threads taut at t = 0
    stability = web_stability(
        results, sim.network.masses, "mother", areas=mesh.thread_area, taut_at_start_only=True
    )
    print(
        f"{mesh.n_nodes} mesh nodes, {mesh.n_threads} threads; {results.metadata['steps']} "
        f"steps in {results.metadata['wall_time_s']:.1f} s"
    )
    print(
        f"spin {stability.spin_rate[0]:.4f} -> {stability.spin_rate[-1]:.4f} rad/s; CoM offset "
        f"{stability.com_offset_in_plane.max():.3g} m in plane, slack "
        f"{stability.slack_fraction.max():.1%}, peak tension {stability.peak_tension.max():.3g} N"
    )
    print(f"verdict: {'stable' if stability.stable else 'unstable'} ({stability.reason})")
    t = results.time / period
    path = compare_plot(
        args.out / "triangular_web_furoshiki.png",
        "Furoshiki-sized triangular web with a crawling robot",
        [
            (t, stability.com_offset_in_plane, "CoM offset from the mother, in plane [m]"),
            (t, stability.slack_fraction, "fraction of slack threads"),
        ],
        "time [spin periods]",
        "",
    )
    hub = results["body_position"].values[-1, 0]
    nodes = results["position"].values[-1] - hub
    positions = [*nodes[: mesh.hub], [0.0, 0.0, 0.0], *nodes[mesh.hub :]]  # mesh order
    ply = to_trimesh(mesh, positions).export(file_type="ply")
    atomic_write(args.out / "triangular_web_furoshiki.ply", lambda fh: fh.write(ply))
    results.save(args.out / "triangular_web_furoshiki.npz")
    print(f"wrote {path}, {args.out / 'triangular_web_furoshiki.ply'}")


if __name__ == "__main__":
    main()
