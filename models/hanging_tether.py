"""A massive tether hanging along the local vertical: tension profile vs the parabola.

A 20 km Dyneema tether (1 mm, 40 segments; 8 with --quick) with 100 kg at each end on a
500 km orbit (orbital frame), started along the local vertical.

python models/hanging_tether.py [--quick] [--out DIR]
webmbs run models/hanging_tether.py [--param n_segments=10 ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import tether_parameters, tether_system
from webmbs.units import km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    **tether_parameters(
        altitude=500 * km,
        length=20 * km,
        diameter=1e-3,
        material="dyneema",
        n_segments=40,
        damping_ratio=0.2,
    ),
    "end_mass": (100.0, "kg", "mass at each end"),
    "orbits": (1.0, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The hanging tether in the orbital frame, and its run length [s]."""
    system = tether_system(
        p, wm.PointMass(p["end_mass"], "lower"), wm.PointMass(p["end_mass"], "upper")
    )
    sim = wm.Simulation(system, frame="orbital")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    params = resolve_parameters(PARAMETERS, ["n_segments=8"] if args.quick else ())
    sim, duration = build(params)
    system = sim.model
    results = sim.run(0.1 * sim.orbit_period if args.quick else duration)

    # Tension at the segment midpoints vs T(s) = 3 n^2 [m L + lambda (L^2 - s^2)/2], s from
    # the CoM.
    n = system.orbit.mean_motion
    x = results["relative_position"].values[-1, :, 0]
    s_mid = 0.5 * (x[1:] + x[:-1])
    arm = 0.5 * system.tether.length
    formula = analytic.massive_tension_profile(
        np.abs(s_mid), 3 * n**2, params["end_mass"], arm, system.tether.mass_per_length
    )
    tension = results["tension"].values[-1]
    print(
        f"peak tension {tension.max():.3f} N (formula {formula.max():.3f} N), "
        f"max rel. difference {np.max(np.abs(tension / formula - 1)):.2e}"
    )
    path = compare_plot(
        args.out / "hanging_tether.png",
        "Hanging massive tether",
        [(s_mid, tension, "Exudyn segments"), (s_mid, formula, "parabolic formula")],
        "s from the centre of mass [m]",
        "tension [N]",
    )
    results.save(args.out / "hanging_tether.npz")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
