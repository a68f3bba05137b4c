"""A square space-web spinning about its hub, pre-tensioned at its centrifugal equilibrium.

A 20 m Dyneema web (8 x 8 cells) with four 2 kg corner satellites and a 10 kg hub spins at
0.5 rad/s on a 500 km orbit (orbital frame). The script writes the stability metrics
(centre-of-mass offset from the hub, flatness, slack threads, spin rate, peak tension) and
their verdict, the deformed web as PLY (faces) for visual inspection, and the results.

python models/square_web_spin.py [--quick] [--out DIR]
webmbs run models/square_web_spin.py [--param divisions=4 ...] [--t-end S]
"""

from collections.abc import Mapping
from typing import Any

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.results import atomic_write
from webmbs.viz import compare_plot
from webmbs.web import REFERENCE_PARAMETERS, square_web_system, to_trimesh, web_stability

# name: (default, unit, description), SI
PARAMETERS = {
    **REFERENCE_PARAMETERS,
    "divisions": (8, "-", "cells along each side"),
    "spins": (3.0, "-", "default run length in spin periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The spinning web in the orbital frame, and its run length [s]."""
    system = square_web_system(p)
    # generalised-alpha at 400 steps per spin in the orbital frame (WebSystem.solver)
    sim = wm.Simulation(system, frame="orbital", solver=system.solver("orbital"))
    return sim, p["spins"] * system.spin_period


def main() -> None:
    args = script_args(__doc__)
    sim, duration = build(resolve_parameters(PARAMETERS))
    system = sim.model
    mesh = system.mesh
    period = system.spin_period
    results = sim.run(duration=0.5 * period if args.quick else duration)

    net = system.network()
    stability = web_stability(results, net.masses, mesh.hub, areas=mesh.thread_area)
    print(
        f"{mesh.n_nodes} nodes, {mesh.n_threads} threads; {results.metadata['steps']} steps "
        f"in {results.metadata['wall_time_s']:.1f} s"
    )
    print(
        f"spin {stability.spin_rate[0]:.4f} -> {stability.spin_rate[-1]:.4f} rad/s; CoM offset "
        f"{stability.com_offset_in_plane.max():.2e} m in plane, flatness "
        f"{stability.flatness.max():.2e} m, slack {stability.slack_fraction.max():.1%}, peak "
        f"tension {stability.peak_tension.max():.3f} N"
    )
    print(
        f"verdict: {'stable' if stability.stable else 'unstable'} ({stability.reason}); rule: "
        f"{stability.rule}"
    )
    t = results.time / period
    path = compare_plot(
        args.out / "square_web_spin.png",
        "Spinning square web: spin rate and peak tension",
        [
            (t, stability.spin_rate, "spin rate [rad/s]"),
            (t, stability.peak_tension / 10, "peak T [10 N]"),
        ],
        "time [spin periods]",
        "",
        error=(t, stability.com_offset_in_plane, "CoM offset from the hub, in plane [m]"),
    )
    # the web as the hub sees it at the end (positions relative to the hub, inertial axes)
    final = results["position"].values[-1] - results["position"].values[-1][mesh.hub]
    ply = to_trimesh(mesh, final).export(file_type="ply")
    atomic_write(args.out / "square_web_spin.ply", lambda fh: fh.write(ply))
    results.save(args.out / "square_web_spin.npz")
    print(f"wrote {path}, {args.out / 'square_web_spin.ply'}")


if __name__ == "__main__":
    main()
