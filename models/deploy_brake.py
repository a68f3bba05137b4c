"""Free deployment against a braked reel: a daughter ejected from the mother at 3 m/s.

The cable (5 km of Dyneema, 1 mm) leaves a drum on the 200 kg mother; the drum's brake
(viscous plus a regularised friction preload) slows the payout while the gravity gradient
pulls the 20 kg daughter out, from 200 m free on a 400 km orbit (orbital frame). The free
length is a state of the run, not an input.

python models/deploy_brake.py [--quick] [--out DIR]
webmbs run models/deploy_brake.py [--param brake_coefficient=0.8 ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import material_tether, tether_system
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    "altitude": (400 * km, "m", "altitude of the circular orbit"),
    "cable_length": (5 * km, "m", "whole cable, free plus stored on the drum"),
    "diameter": (1e-3, "m", "cable diameter"),
    "material": ("dyneema", "-", "cable material (webmbs.catalogue.materials)"),
    "n_segments": (4, "-", "cable segments"),
    "damping_ratio": (0.2, "-", "axial damping ratio of the cable"),
    "mother_mass": (200.0, "kg", "mother mass (end A, carries the drum)"),
    "daughter_mass": (20.0, "kg", "daughter mass (end B)"),
    "initial_length": (200.0, "m", "free length at the start (and its lower bound)"),
    "ejection_speed": (3.0, "m/s", "payout rate at the start"),
    "drum_inertia": (0.02, "kg m^2", "drum moment of inertia"),
    "drum_radius": (0.1, "m", "drum radius"),
    "brake_coefficient": (0.4, "N s/m", "viscous coefficient of the brake"),
    "brake_preload": (0.05, "N", "friction preload of the brake"),
    "orbits": (0.25, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The braked deployment in the orbital frame, and its run length [s]."""
    drum = wm.ReelDrum(
        inertia=p["drum_inertia"],
        radius=p["drum_radius"],
        law=wm.ViscousBrake(coefficient=p["brake_coefficient"], preload=p["brake_preload"]),
    )
    system = tether_system(
        p,
        wm.PointMass(p["mother_mass"], "mother"),
        wm.PointMass(p["daughter_mass"], "daughter"),
        tether=material_tether(p, p["cable_length"]),
        # the brake only slows the payout, so the free length never falls below its start
        reel=wm.Reel(
            p["initial_length"],
            drum=drum,
            initial_rate=p["ejection_speed"],
            min_length=p["initial_length"],
        ),
    )
    sim = wm.Simulation(system, frame="orbital")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    sim, duration = build(resolve_parameters(PARAMETERS))
    results = sim.run(0.02 * sim.orbit_period if args.quick else duration)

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


if __name__ == "__main__":
    main()
