"""Pitch libration of a tethered dumbbell, compared with the analytic Lagrangian.

python models/dumbbell_libration.py [--quick] [--out DIR]
webmbs run models/dumbbell_libration.py [--param psi0=0.2 ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.cli.modelscript import resolve_parameters
from webmbs.cli.scripting import script_args
from webmbs.units import deg, km
from webmbs.viz.plotting import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    "altitude": (400 * km, "m", "altitude of the circular orbit"),
    "length": (5 * km, "m", "tether length"),
    "diameter": (1.5e-3, "m", "tether diameter"),
    "material": ("kevlar", "-", "tether material (webmbs.catalogue.materials)"),
    "n_segments": (1, "-", "tether segments"),
    "mass_a": (800.0, "kg", "station mass (end A)"),
    "mass_b": (200.0, "kg", "capsule mass (end B)"),
    "psi0": (30 * deg, "rad", "initial in-plane angle from the local vertical"),
    "orbits": (3.0, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The dumbbell in the orbital frame, and its run length [s]."""
    system = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=p["altitude"]),
        tether=wm.Tether.from_material(
            wm.material(p["material"]),
            p["length"],
            diameter=p["diameter"],
            n_segments=p["n_segments"],
        ),
        end_a=wm.PointMass(p["mass_a"], "station"),
        end_b=wm.PointMass(p["mass_b"], "capsule"),
        attitude=wm.Attitude(psi=p["psi0"]),
    )
    sim = wm.Simulation(system, frame="orbital")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    params = resolve_parameters(PARAMETERS)
    sim, duration = build(params)
    system = sim.model
    results = sim.run(0.5 * sim.orbit_period if args.quick else duration)

    # The analytic reference: a rigid line with the same point masses, exact gravity.
    net = system.network()
    body = analytic.RigidLineBody.through_points(net.masses, net.positions, net.mu)
    y0 = analytic.circular_orbit_state(body, system.orbit.semi_major_axis, psi0=params["psi0"])
    reference = analytic.integrate_planar(body, y0, results.time)

    error = np.abs(results["psi"].values - reference["psi"].values)
    print(f"max |psi - psi_Lagrange| = {error.max() / deg:.2e} deg over {results.time[-1]:.0f} s")
    path = compare_plot(
        args.out / "dumbbell_libration.png",
        f"Dumbbell libration, {params['psi0'] / deg:g} deg",
        [
            (results.time, results["psi"].values / deg, "Exudyn"),
            (results.time, reference["psi"].values / deg, "Lagrangian"),
        ],
        "time [s]",
        "psi [deg]",
        error=(results.time, error / deg, "|error| [deg]"),
    )
    results.save(args.out / "dumbbell_libration.npz")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
