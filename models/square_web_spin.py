"""A square space-web spinning about its hub, pre-tensioned at its centrifugal equilibrium.

A 20 m Dyneema web (8 x 8 cells) with four 2 kg corner satellites and a 10 kg hub spins at
0.5 rad/s on a 500 km orbit (orbital frame). The script writes the stability metrics
(centre-of-mass offset from the hub, flatness, slack threads, spin rate, peak tension) and
their verdict, the deformed web as PLY (faces) for visual inspection, and the results.

python models/square_web_spin.py [--quick] [--out DIR]
"""


import webmbs as wm
from webmbs.plotting import compare_plot
from webmbs.results import atomic_write
from webmbs.scripting import script_args
from webmbs.units import km
from webmbs.web import WebSystem, square_web, to_trimesh
from webmbs.web.stability import web_stability

args = script_args(__doc__)

mesh = square_web(20.0, 8, material="dyneema", thread_diameter=0.5e-3)
system = WebSystem(
    wm.Orbit.circular(altitude=500 * km),
    mesh,
    spin_rate=0.5,  # [rad/s] relative to the orbital frame, about the web's normal
    corner_masses=2.0,
    hub_mass=10.0,
    damping_ratio=0.05,
)
period = system.spin_period
# generalised-alpha at 400 steps per spin in the orbital frame (WebSystem.solver)
sim = wm.Simulation(system, frame="orbital", solver=system.solver("orbital"))
results = sim.run(duration=(0.5 if args.quick else 3.0) * period)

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
