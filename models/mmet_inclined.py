"""MMETs on an inclined orbit: a steady spin with an out-of-plane tilt, and a spin-up by a
solar-powered motor; writes the thesis's figure set (R, theta, inclination; alpha and
alpha-dot; alpha against inclination; phase plots; tip delta-V; tension and stress) for each.

A 500 kg facility (a 3 m disc) spins two 1 km Kevlar tethers with 100 kg payloads on a
500 km orbit inclined at 51.6 deg: ``steady_spin`` tilted 5 deg out of plane at 8 n, free;
``solar_spin_up`` tilted 2 deg at 4 n, driven by a maxon RE 40 against a 500 kg m^2 stator,
off in Earth's shadow. ``webmbs run`` runs one case (the ``case`` parameter).

    python models/mmet_inclined.py [--quick] [--out DIR]
    webmbs run models/mmet_inclined.py [--param case=solar_spin_up ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import webmbs as wm
from webmbs.catalogue.motors import motor
from webmbs.cli.modelscript import resolve_parameters
from webmbs.cli.scripting import script_args
from webmbs.model.bodies import RigidBody
from webmbs.model.mmet import MMET, MotorDrive
from webmbs.orbits.eclipse import Eclipse
from webmbs.units import deg, km
from webmbs.viz.figures import write_figure_set

# name: (default, unit, description), SI
PARAMETERS = {
    "case": ("steady_spin", "-", "steady_spin (free) or solar_spin_up (motor-driven)"),
    "altitude": (500 * km, "m", "altitude of the circular orbit"),
    "inclination": (51.6 * deg, "rad", "orbit inclination"),
    "raan": (30 * deg, "rad", "right ascension of the ascending node"),
    "facility_mass": (500.0, "kg", "facility (rotor disc) mass"),
    "hub_radius": (3.0, "m", "facility radius, where the tethers are tied"),
    "tether_length": (1 * km, "m", "length of each tether"),
    "tether_diameter": (1.5e-3, "m", "tether diameter"),
    "material": ("kevlar", "-", "tether material (webmbs.catalogue.materials)"),
    "n_segments": (2, "-", "segments per tether"),
    "damping_ratio": (0.2, "-", "axial damping ratio of the tethers"),
    "payload_mass": (100.0, "kg", "mass of each payload"),
    "motor": ("re40", "-", "motor of solar_spin_up (webmbs.catalogue.motors)"),
    "counter_inertia": (500.0, "kg m^2", "stator moment of inertia of solar_spin_up"),
    "orbits": (1.0, "-", "default run length in orbit periods"),
}
# case: (out-of-plane tilt alpha [rad], spin rate relative to LVLH [mean motions], motor)
CASES = {"steady_spin": (5 * deg, 8.0, False), "solar_spin_up": (2 * deg, 4.0, True)}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """One case's MMET in the inertial frame, and its run length [s]."""
    if p["case"] not in CASES:
        raise wm.InputError(f"parameter 'case' must be one of {list(CASES)} (got {p['case']!r})")
    alpha, spin, motorised = CASES[p["case"]]
    orbit = wm.Orbit.circular(altitude=p["altitude"], inclination=p["inclination"], raan=p["raan"])
    drive = (
        MotorDrive(
            motor(p["motor"]),
            counter_inertia=p["counter_inertia"],
            eclipse=Eclipse(sun_direction=(0.6, -0.8, 0.0)),
        )
        if motorised
        else None
    )
    system = MMET(
        orbit=orbit,
        facility=RigidBody.disc(p["facility_mass"], p["hub_radius"]),
        tether=wm.Tether.from_material(
            wm.material(p["material"]),
            p["tether_length"],
            diameter=p["tether_diameter"],
            n_segments=p["n_segments"],
            damping_ratio=p["damping_ratio"],
        ),
        payload_a=wm.PointMass(p["payload_mass"], "A"),
        payload_b=wm.PointMass(p["payload_mass"], "B"),
        hub_radius=p["hub_radius"],
        drive=drive,
        attitude=wm.Attitude(alpha=alpha, psi_rate=spin * orbit.mean_motion),
    )
    sim = wm.Simulation(system, frame="inertial")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    for name in CASES:
        sim, duration = build(resolve_parameters(PARAMETERS, [f"case={name}"]))
        res = sim.run(0.02 * sim.orbit_period if args.quick else duration)
        paths = write_figure_set(res, args.out / f"mmet_inclined_{name}", f"{name}:")
        res.save(args.out / f"mmet_inclined_{name}.npz")
        alpha = res["alpha"].values / deg
        d_incl = (res["inclination"].values[-1] - res["inclination"].values[0]) / deg
        print(
            f"{name}: alpha {alpha.min():.2f}..{alpha.max():.2f} deg, inclination change "
            f"{d_incl:.2e} deg, peak stress {res['stress'].values.max() / 1e6:.1f} MPa; "
            f"{len(paths)} figures"
        )


if __name__ == "__main__":
    main()
