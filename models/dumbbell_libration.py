"""Pitch libration of a tethered dumbbell, compared with the analytic Lagrangian.

python models/dumbbell_libration.py [--quick] [--out DIR]
webmbs run models/dumbbell_libration.py [--param psi0=0.2 ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import tether_parameters, tether_system
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    **tether_parameters(
        altitude=400 * km, length=5 * km, diameter=1.5e-3, material="kevlar", n_segments=1
    ),
    "mass_a": (800.0, "kg", "station mass (end A)"),
    "mass_b": (200.0, "kg", "capsule mass (end B)"),
    "psi0": (30 * deg, "rad", "initial in-plane angle from the local vertical"),
    "orbits": (3.0, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The dumbbell in the orbital frame, and its run length [s]."""
    system = tether_system(
        p,
        wm.PointMass(p["mass_a"], "station"),
        wm.PointMass(p["mass_b"], "capsule"),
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
