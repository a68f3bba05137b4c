"""Recovery of a 20 km tether to 2 km along the thesis's two profiles, against the
variable-length Lagrangian reference.

A smooth (quintic: zero rate and acceleration at both ends) and an exponential
(l' = c n l, c = -0.25) retrieval; retrieval pumps the libration up, which the Lagrangian
with the length as a coordinate predicts.

python models/recover_profile.py [--quick] [--out DIR]
"""

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.plotting import compare_plot
from webmbs.scripting import script_args
from webmbs.units import deg, km

args = script_args(__doc__)

orbit = wm.Orbit.circular(altitude=400 * km)
n, period = orbit.mean_motion, orbit.period
duration = 1.47  # orbits: the exponential profile reaches 2 km then
orbits = 0.3 if args.quick else duration
profiles = {
    "quintic": wm.QuinticLength(20 * km, 2 * km, 0.0, duration * period),
    "exponential": wm.ExponentialLength(length0=20 * km, c=-0.25, n=n),
}
curves, errors = [], []
for name, profile in profiles.items():
    system = wm.TetherSystem(
        orbit=orbit,
        tether=wm.Tether.from_material(
            wm.material("dyneema"), 20 * km, diameter=0.5e-3, n_segments=5, damping_ratio=0.1
        ),
        end_a=wm.PointMass(500.0, "station"),
        end_b=wm.PointMass(50.0, "capsule"),
        attitude=wm.Attitude(psi=5 * deg),
        reel=wm.Reel(20 * km, profile=profile, min_length=1.5 * km),
    )
    results = wm.Simulation(system, frame="orbital").run(orbits=orbits)
    reference = analytic.integrate_deployment(n, 5 * deg, 0.0, results.time, length=profile)
    psi, psi_ref = results["psi"].values, reference["psi"].values
    print(
        f"{name}: {results['free_length'].values[-1] / km:.2f} km at the end; psi "
        f"{psi[-1] / deg:+.2f} deg (Lagrangian {psi_ref[-1] / deg:+.2f}); max |psi - psi_ref| "
        f"= {np.max(np.abs(psi - psi_ref)) / deg:.3f} deg; peak tension "
        f"{results['tension'].values.max():.3f} N"
    )
    x = results.time / period
    curves += [(x, psi / deg, f"{name}: Exudyn"), (x, psi_ref / deg, f"{name}: Lagrangian")]
    errors.append((x, np.abs(psi - psi_ref) / deg))
    results.save(args.out / f"recover_{name}.npz")
path = compare_plot(
    args.out / "recover_profile.png",
    "Recovery 20 -> 2 km: in-plane angle",
    curves,
    "time [orbits]",
    "psi [deg]",
    error=(errors[0][0], errors[0][1], "|error| quintic [deg]"),
)
print(f"wrote {path}")
