"""A symmetric tether spinning in the orbit plane: tension vs m L [(psidot + n)^2 + ...].

A 2 km Zylon tether (1 mm, one segment) with 250 kg at each tip spins in the orbit plane at
ten times the mean motion of a 400 km orbit (relative to the orbital frame).

python models/spinning_tether.py [--quick] [--out DIR]
webmbs run models/spinning_tether.py [--param spin_orbits=20 ...] [--orbits N | --t-end S]
"""

import math
from collections.abc import Mapping
from typing import Any

import webmbs as wm
from webmbs import analytic
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import tether_parameters, tether_system
from webmbs.units import km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    **tether_parameters(
        altitude=400 * km, length=2 * km, diameter=1e-3, material="zylon", n_segments=1
    ),
    "tip_mass": (250.0, "kg", "mass at each tip"),
    "spin_orbits": (10.0, "-", "spin rate relative to the orbital frame, in mean motions"),
    "orbits": (1.0, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The spinning tether in the orbital frame, and its run length [s]."""
    orbit = wm.Orbit.circular(altitude=p["altitude"])
    system = tether_system(
        p,
        wm.PointMass(p["tip_mass"], "tip A"),
        wm.PointMass(p["tip_mass"], "tip B"),
        orbit=orbit,
        attitude=wm.Attitude(psi_rate=p["spin_orbits"] * orbit.mean_motion),
    )
    sim = wm.Simulation(system, frame="orbital")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    sim, duration = build(resolve_parameters(PARAMETERS))
    system = sim.model
    results = sim.run(0.2 * sim.orbit_period if args.quick else duration)

    n = system.orbit.mean_motion
    spin = system.attitude.psi_rate  # [rad/s] relative to the LVLH frame
    m_tip = system.node_masses()[0]
    arm = 0.5 * results["span"].values  # [m], stretched
    formula = (
        m_tip
        * arm
        * analytic.effective_spin_sq(results["psi"].values, results["psi_rate"].values, n)
    )
    tension = results["tension"].values[:, 0]
    print(
        f"spin period {2 * math.pi / (spin + n):.0f} s; tension {tension.min():.2f}.."
        f"{tension.max():.2f} N; max rel. difference to the formula "
        f"{abs(tension / formula - 1).max():.2e}"
    )
    path = compare_plot(
        args.out / "spinning_tether.png",
        "Spinning tether tension",
        [(results.time, tension, "Exudyn"), (results.time, formula, "formula")],
        "time [s]",
        "tension [N]",
    )
    results.save(args.out / "spinning_tether.npz")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
