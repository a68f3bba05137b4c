"""Recovery of a 20 km tether to 2 km along the thesis's two profiles, against the
variable-length Lagrangian reference.

A smooth (quintic: zero rate and acceleration at both ends) and an exponential
(l' = c n l, c = -0.25) retrieval of a 0.5 mm Dyneema tether between a 500 kg station and a
50 kg capsule on a 400 km orbit (orbital frame), started 5 deg off the local vertical;
retrieval pumps the libration up, which the Lagrangian with the length as a coordinate
predicts. ``webmbs run`` runs one profile (the ``profile`` parameter).

python models/recover_profile.py [--quick] [--out DIR]
webmbs run models/recover_profile.py [--param profile=exponential ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import analytic
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import material_tether, tether_parameters, tether_system
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    "profile": ("quintic", "-", "retrieval profile: quintic or exponential"),
    "altitude": (400 * km, "m", "altitude of the circular orbit"),
    "initial_length": (20 * km, "m", "tether length, all of it free at the start"),
    "final_length": (2 * km, "m", "free length at the end of the quintic profile"),
    "retrieval_orbits": (1.47, "-", "duration of the quintic profile in orbit periods"),
    "c": (-0.25, "-", "rate constant of the exponential profile, l' = c n l"),
    "min_length": (1.5 * km, "m", "the run stops below this free length"),
    **tether_parameters(diameter=0.5e-3, material="dyneema", n_segments=5, damping_ratio=0.1),
    "station_mass": (500.0, "kg", "station mass (end A)"),
    "capsule_mass": (50.0, "kg", "capsule mass (end B)"),
    "psi0": (5 * deg, "rad", "initial in-plane angle from the local vertical"),
    # the exponential profile reaches 2 km after 1.47 orbits
    "orbits": (1.47, "-", "default run length in orbit periods"),
}
PROFILES = ("quintic", "exponential")


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The retrieval along one profile in the orbital frame, and its run length [s]."""
    orbit = wm.Orbit.circular(altitude=p["altitude"])
    if p["profile"] == "quintic":
        profile = wm.QuinticLength(
            p["initial_length"], p["final_length"], 0.0, p["retrieval_orbits"] * orbit.period
        )
    elif p["profile"] == "exponential":
        profile = wm.ExponentialLength(length0=p["initial_length"], c=p["c"], n=orbit.mean_motion)
    else:
        raise wm.InputError(
            f"parameter 'profile' must be one of {list(PROFILES)} (got {p['profile']!r})"
        )
    system = tether_system(
        p,
        wm.PointMass(p["station_mass"], "station"),
        wm.PointMass(p["capsule_mass"], "capsule"),
        orbit=orbit,
        tether=material_tether(p, p["initial_length"]),
        attitude=wm.Attitude(psi=p["psi0"]),
        reel=wm.Reel(p["initial_length"], profile=profile, min_length=p["min_length"]),
    )
    sim = wm.Simulation(system, frame="orbital")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    curves, errors = [], []
    for name in PROFILES:
        params = resolve_parameters(PARAMETERS, [f"profile={name}"])
        sim, duration = build(params)
        system = sim.model
        n, period = system.orbit.mean_motion, system.orbit.period
        results = sim.run(0.3 * period if args.quick else duration)
        reference = analytic.integrate_deployment(
            n, params["psi0"], 0.0, results.time, length=system.reel.profile
        )
        psi, psi_ref = results["psi"].values, reference["psi"].values
        print(
            f"{name}: {results['free_length'].values[-1] / km:.2f} km at the end; psi "
            f"{psi[-1] / deg:+.2f} deg (Lagrangian {psi_ref[-1] / deg:+.2f}); max |psi - "
            f"psi_ref| = {np.max(np.abs(psi - psi_ref)) / deg:.3f} deg; peak tension "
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


if __name__ == "__main__":
    main()
