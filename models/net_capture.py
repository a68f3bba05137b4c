"""Net capture of a tumbling target: a folded net shot by four corner bullets from a chaser.

A 5 m square Dyneema net (1 mm threads, 10 x 10 cells, 121 nodes) starts folded in a 0.3 m
canister in front of a 500 kg chaser on a 700 km circular orbit. Its four corners are 0.25 kg
bullets, shot at 4 m/s, 20 deg off the flight axis out along the net's diagonals; the chaser
recoils. The target, a 200 kg box of 1 x 1 x 1.5 m (a spent stage's adapter, say), floats
6 m ahead on the same orbit, tumbling at 0.1 rad/s about an axis tilted 30 deg from the
orbit normal. Contact (``webmbs.contact``): every node is a sphere of half a cell against the
target's and the chaser's box meshes, 200 N/m, 0.5 N s/m, Coulomb friction 0.3; the run is in
the Hill frame, RK44 at the threads' step (1.4e-5 s).

Reported: the time to first contact, the mouth area (the corners' quadrilateral) over time
against the target's silhouette along the flight axis, the closure (all corners past the
target's centre and the mouth smaller than its silhouette), the target's tumble rate before
and after, the peak thread tension and contact forces. Written: the capture plots, a ParaView
series of the net with the target's and the chaser's meshes, a GLB of the last frame, the
results and a JSON summary.

With ``--param drawstring=true`` a winch on the first bullet reels in a drawstring threaded
round the net's edge (a length drive, ``NetCapture(drawstring_time=...)``) from 2.8 s,
to a quarter of its length in 1.5 s; its per-step hook makes the run several times slower.

What the model leaves out: contact between threads and between nodes (the net passes
through itself), the canister's ejection, the threads' bending; with friction, the couple
of a friction force about a node's sphere (a point mass cannot spin), so angular momentum
is kept only without friction (``webmbs validate -k capture``).

    python models/net_capture.py [--quick] [--out DIR]
    webmbs run models/net_capture.py [--param distance=8 --param launch_speed=5 ...] [--t-end S]
"""

import json
from collections.abc import Mapping
from dataclasses import asdict
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.contact import NetCapture, TriangleMesh, capture_summary
from webmbs.exports import write_geometry, write_pvd
from webmbs.results import atomic_write
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    "altitude": (700 * km, "m", "altitude of the chaser's circular orbit"),
    "side": (5.0, "m", "side of the open net"),
    "divisions": (10, "-", "cells along each side"),
    "material": ("dyneema", "-", "thread material (webmbs.catalogue.materials)"),
    "thread_diameter": (1e-3, "m", "thread diameter"),
    "bullet_mass": (0.25, "kg", "mass of each corner bullet"),
    "launch_speed": (4.0, "m/s", "bullets' speed relative to the chaser"),
    "launch_angle": (20 * deg, "rad", "bullets' angle off the flight axis"),
    "distance": (6.0, "m", "target's centre ahead of the chaser's (along-track)"),
    "target_mass": (200.0, "kg", "target's mass"),
    "target_x": (1.0, "m", "target box's edge along x"),
    "target_y": (1.0, "m", "target box's edge along y"),
    "target_z": (1.5, "m", "target box's edge along z"),
    "tumble_rate": (0.1, "rad/s", "target's tumble rate"),
    "tumble_tilt": (30 * deg, "rad", "tumble axis's tilt from the orbit normal, in x-z"),
    "contact_stiffness": (200.0, "N/m", "node-face contact stiffness"),
    "contact_damping": (0.5, "N s/m", "node-face contact damping"),
    "friction": (0.3, "-", "Coulomb friction coefficient, net on bodies"),
    "drawstring": (False, "-", "close the mouth with a drawstring reeled in by a corner winch"),
    "drawstring_time": (2.8, "s", "when the winch starts"),
    "drawstring_duration": (1.5, "s", "how long it takes to reel the drawstring in"),
    "drawstring_fraction": (0.25, "-", "the drawstring's final length over its start"),
    "duration": (5.0, "s", "simulated time from the shot"),
    "samples": (250, "-", "stored samples over the run"),
}
QUICK = ["divisions=4", "distance=4", "duration=1.5", "samples=60"]


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The capture in the Hill frame with contact, and its duration [s]."""
    tilt = p["tumble_tilt"]
    axis = np.array([np.sin(tilt), 0.0, np.cos(tilt)])
    capture = NetCapture(
        wm.Orbit.circular(altitude=p["altitude"]),
        side=p["side"],
        divisions=int(p["divisions"]),
        net_material=p["material"],
        thread_diameter=p["thread_diameter"],
        bullet_mass=p["bullet_mass"],
        launch_speed=p["launch_speed"],
        launch_angle=p["launch_angle"],
        target_mesh=TriangleMesh.box((p["target_x"], p["target_y"], p["target_z"]), "target"),
        target_mass=p["target_mass"],
        distance=p["distance"],
        tumble=tuple(p["tumble_rate"] * axis),
        contact_stiffness=p["contact_stiffness"],
        contact_damping=p["contact_damping"],
        friction=p["friction"],
        drawstring_time=p["drawstring_time"] if p["drawstring"] else None,
        drawstring_duration=p["drawstring_duration"],
        drawstring_fraction=p["drawstring_fraction"],
    )
    solver = capture.solver(p["duration"], int(p["samples"]))
    sim = wm.Simulation(capture, frame="hill", contact=capture.contact(), solver=solver)
    return sim, p["duration"]


def plots(res: wm.Results, out: Any) -> list:
    """The mouth against the silhouette, the contacts, and the target's tumble."""
    t = res.time
    closed = res["closed"].values.astype(float)
    return [
        compare_plot(
            out / "net_capture_mouth.png",
            "Net capture: the mouth (corner bullets' quadrilateral) and the target",
            [
                (t, res["mouth_area"].values, "mouth area"),
                (t, res["target_silhouette"].values, "target's silhouette along the axis"),
                (t, closed * res["target_silhouette"].values, "closed (criterion met)"),
            ],
            "time from the shot [s]",
            "area [m^2]",
        ),
        compare_plot(
            out / "net_capture_contact.png",
            "Net capture: nodes touching a body, and the peak thread tension",
            [
                (t, res["contact_count"].values, "nodes in contact"),
                (t, res["tension"].values.max(axis=1), "largest tension [N]"),
            ],
            "time from the shot [s]",
            "count / tension [N]",
        ),
        compare_plot(
            out / "net_capture_tumble.png",
            "Net capture: the target's tumble rate",
            [(t, res["target_tumble_rate"].values, "|omega| relative to the frame")],
            "time from the shot [s]",
            "tumble rate [rad/s]",
        ),
    ]


def report(summary: Any) -> None:
    """Print the capture's summary."""
    s = summary
    closed = "never" if np.isnan(s.closed_at) else f"at {s.closed_at:.3f} s"
    print(
        f"first contact with the target at {s.time_to_contact:.3f} s; largest mouth "
        f"{s.largest_mouth:.2f} m^2; closed around the target {closed}, "
        f"{'still closed' if s.closed_at_end else 'open'} at the end"
    )
    print(
        f"target's tumble {s.tumble_start:.4f} -> {s.tumble_end:.4f} rad/s; peak thread tension "
        f"{s.peak_tension:.2f} N; peak node contact force {s.peak_contact_force:.2f} N; peak "
        f"force on the target {s.peak_target_force:.2f} N"
    )


def main() -> None:
    args = script_args(__doc__)
    sim, duration = build(resolve_parameters(PARAMETERS, QUICK if args.quick else []))
    res = sim.run(duration)
    summary = capture_summary(res)
    report(summary)
    print(
        f"{sim.network.n_nodes} nodes, {res.metadata['steps']} steps of "
        f"{sim.solver.step:.3g} s in {res.metadata['wall_time_s']:.1f} s"
    )
    paths = plots(res, args.out)
    frames = np.unique(np.linspace(0, len(res.time) - 1, 50).astype(int))
    paths.append(write_pvd(res, args.out / "pvd", name="net_capture", frames=frames))
    paths.append(write_geometry(res, args.out / "net_capture_end.glb"))
    res.save(args.out / "net_capture.npz")
    text = json.dumps(asdict(summary), indent=2, allow_nan=True)
    atomic_write(args.out / "net_capture.json", lambda fh: fh.write(text), mode="w")
    print(f"wrote {', '.join(str(p) for p in paths)}")


if __name__ == "__main__":
    main()
