"""Exponential deployment (l' = c n l, c = 0.25) on an eccentric orbit (e = 0.1).

A 20 kg daughter is deployed from a 200 kg mother from 200 m along a massless 10 km tether
(E A = 2e4 N), from perigee at 400 km altitude (orbital frame), started at the circular
orbit's steady angle sin 2psi = -4c/3. The in-plane angle no longer settles there: the
orbit's eccentricity forces it once per orbit. The centre of mass's drift from the
Keplerian reference orbit is written too.

python models/deploy_elliptic.py [--quick] [--out DIR]
webmbs run models/deploy_elliptic.py [--param eccentricity=0.05 ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.cli import resolve_parameters, script_args
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    "perigee_altitude": (400 * km, "m", "perigee altitude of the orbit (the start)"),
    "eccentricity": (0.1, "-", "orbit eccentricity"),
    "tether_length": (10 * km, "m", "whole tether, free plus stored"),
    "axial_stiffness": (2e4, "N", "axial stiffness E A of the tether"),
    "mass_per_length": (0.0, "kg/m", "tether mass per length"),
    "initial_length": (200.0, "m", "free length at the start"),
    "c": (0.25, "-", "rate constant of the exponential deployment, l' = c n l"),
    "mother_mass": (200.0, "kg", "mother mass (end A)"),
    "daughter_mass": (20.0, "kg", "daughter mass (end B)"),
    "orbits": (1.5, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The deployment in the orbital frame from perigee, and its run length [s]."""
    perigee = wm.R_EARTH + p["perigee_altitude"]
    orbit = wm.Orbit(
        semi_major_axis=perigee / (1 - p["eccentricity"]),
        eccentricity=p["eccentricity"],
        inclination=0.0,
        raan=0.0,
        arg_perigee=0.0,
        true_anomaly=0.0,
    )
    profile = wm.ExponentialLength(length0=p["initial_length"], c=p["c"], n=orbit.mean_motion)
    system = wm.TetherSystem(
        orbit=orbit,
        tether=wm.Tether(
            length=p["tether_length"],
            axial_stiffness=p["axial_stiffness"],
            mass_per_length=p["mass_per_length"],
        ),
        end_a=wm.PointMass(p["mother_mass"], "mother"),
        end_b=wm.PointMass(p["daughter_mass"], "daughter"),
        # started at the circular orbit's steady angle of the deployment
        attitude=wm.Attitude(psi=analytic.exponential_deployment_angle(p["c"])),
        reel=wm.Reel(p["initial_length"], profile=profile),
    )
    sim = wm.Simulation(system, frame="orbital")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    params = resolve_parameters(PARAMETERS)
    sim, duration = build(params)
    results = sim.run(0.2 * sim.orbit_period if args.quick else duration)
    psi = results["psi"].values
    steady = analytic.exponential_deployment_angle(params["c"])
    offset = results["com_offset"].values
    print(
        f"free length {results['free_length'].values[-1] / km:.2f} km; psi between "
        f"{psi.min() / deg:.2f} and {psi.max() / deg:.2f} deg (circular-orbit steady angle "
        f"{steady / deg:.2f}); centre of mass off the Kepler orbit by up to "
        f"{np.max(np.linalg.norm(offset, axis=1)):.2f} m"
    )
    x = results.time / sim.orbit_period
    path = compare_plot(
        args.out / "deploy_elliptic.png",
        f"Exponential deployment on an e = {params['eccentricity']:g} orbit",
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


if __name__ == "__main__":
    main()
