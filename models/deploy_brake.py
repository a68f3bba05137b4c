"""Free deployment against a braked reel: a daughter ejected from the mother at 3 m/s.

The cable (Dyneema, 1 mm) leaves a drum on the mother; the drum's brake (viscous plus a
regularised friction preload) slows the payout while the gravity gradient pulls the daughter
out. The free length is a state of the run, not an input.

python models/deploy_brake.py [--quick] [--out DIR]
"""

import numpy as np

import webmbs as wm
from webmbs.plotting import compare_plot
from webmbs.scripting import script_args
from webmbs.units import deg, km

args = script_args(__doc__)

drum = wm.ReelDrum(
    inertia=0.02,  # [kg m^2]
    radius=0.1,  # [m]
    law=wm.ViscousBrake(coefficient=0.4, preload=0.05),
)
system = wm.TetherSystem(
    orbit=wm.Orbit.circular(altitude=400 * km),
    tether=wm.Tether.from_material(
        wm.material("dyneema"), 5 * km, diameter=1e-3, n_segments=4, damping_ratio=0.2
    ),
    end_a=wm.PointMass(200.0, "mother"),
    end_b=wm.PointMass(20.0, "daughter"),
    # the brake only slows the payout, so the free length never falls below its start
    reel=wm.Reel(200.0, drum=drum, initial_rate=3.0, min_length=200.0),
)
sim = wm.Simulation(system, frame="orbital")
results = sim.run(orbits=0.02 if args.quick else 0.25)

free = results["free_length"].values
rate = results["free_length_rate"].values
print(
    f"{sim.solver.method} h = {sim.solver.step:.3g} s, {results.metadata['steps']} steps in "
    f"{results.metadata['wall_time_s']:.1f} s"
)
print(
    f"free length {free[0]:.0f} -> {free[-1]:.1f} m, payout rate {rate[0]:.2f} -> "
    f"{rate[-1]:.3f} m/s, peak reel force {results['reel_force'].values.max():.3f} N, "
    f"psi at the end {results['psi'].values[-1] / deg:.2f} deg"
)
mass = results["total_mass"].values
print(f"total mass {mass[0]:.6f} kg, drift {np.ptp(mass):.1e} kg")
t = results.time
path = compare_plot(
    args.out / "deploy_brake.png",
    "Braked deployment: free length and payout rate",
    [(t, free / 100.0, "free length [100 m]"), (t, rate, "payout rate [m/s]")],
    "time [s]",
    "",
    error=(t, results["reel_force"].values, "reel (brake) force [N]"),
)
results.save(args.out / "deploy_brake.npz")
print(f"wrote {path}")
