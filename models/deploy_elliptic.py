"""Exponential deployment (l' = c n l, c = 0.25) on an eccentric orbit (e = 0.1).

The in-plane angle no longer settles at sin 2psi = -4c/3: the orbit's eccentricity forces
it once per orbit. The centre of mass's drift from the Keplerian reference orbit is written
too.

python models/deploy_elliptic.py [--quick] [--out DIR]
"""

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.plotting import compare_plot
from webmbs.scripting import script_args
from webmbs.units import deg, km

args = script_args(__doc__)

perigee = wm.R_EARTH + 400 * km
orbit = wm.Orbit(
    semi_major_axis=perigee / 0.9,
    eccentricity=0.1,
    inclination=0.0,
    raan=0.0,
    arg_perigee=0.0,
    true_anomaly=0.0,
)
n = orbit.mean_motion
profile = wm.ExponentialLength(length0=200.0, c=0.25, n=n)
system = wm.TetherSystem(
    orbit=orbit,
    tether=wm.Tether(length=10 * km, axial_stiffness=2e4, mass_per_length=0.0),
    end_a=wm.PointMass(200.0, "mother"),
    end_b=wm.PointMass(20.0, "daughter"),
    attitude=wm.Attitude(psi=analytic.exponential_deployment_angle(0.25)),
    reel=wm.Reel(200.0, profile=profile),
)
results = wm.Simulation(system, frame="orbital").run(orbits=0.2 if args.quick else 1.5)
psi = results["psi"].values
steady = analytic.exponential_deployment_angle(0.25)
offset = results["com_offset"].values
print(
    f"free length {results['free_length'].values[-1] / km:.2f} km; psi between "
    f"{psi.min() / deg:.2f} and {psi.max() / deg:.2f} deg (circular-orbit steady angle "
    f"{steady / deg:.2f}); centre of mass off the Kepler orbit by up to "
    f"{np.max(np.linalg.norm(offset, axis=1)):.2f} m"
)
x = results.time / orbit.period
path = compare_plot(
    args.out / "deploy_elliptic.png",
    "Exponential deployment on an e = 0.1 orbit",
    [
        (x, psi / deg, "Exudyn (orbital frame, RK44)"),
        (x, np.full_like(x, steady / deg), "circular-orbit steady angle"),
    ],
    "time [orbits]",
    "psi [deg]",
    error=(x, np.linalg.norm(offset, axis=1), "centre of mass off the Kepler orbit [m]"),
)
results.save(args.out / "deploy_elliptic.npz")
print(f"wrote {path}")
