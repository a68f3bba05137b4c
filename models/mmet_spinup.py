"""Spin-up of a motorised momentum-exchange tether by a solar-powered DC motor.

A 1000 kg facility spins two 500 m tethers with 50 kg payloads; a maxon RE 40 motor reacts
against a 2000 kg m^2 stator and is off in Earth's shadow. Writes the thesis's figure set.

    python models/mmet_spinup.py [--quick] [--out DIR]
    webmbs run models/mmet_spinup.py [--param payload_mass=80 ...] [--orbits N | --t-end S]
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
from webmbs.units import km
from webmbs.viz.figures import write_figure_set

# name: (default, unit, description), SI
PARAMETERS = {
    "altitude": (400 * km, "m", "altitude of the circular orbit"),
    "facility_mass": (1000.0, "kg", "facility (rotor disc) mass"),
    "hub_radius": (5.0, "m", "facility radius, where the tethers are tied"),
    "tether_length": (500.0, "m", "length of each tether"),
    "tether_diameter": (1.5e-3, "m", "tether diameter"),
    "n_segments": (2, "-", "segments per tether"),
    "payload_mass": (50.0, "kg", "mass of each payload"),
    "motor": ("re40", "-", "motor (webmbs.catalogue.motors)"),
    "counter_inertia": (2000.0, "kg m^2", "stator (counter-inertia) moment of inertia"),
    "spin_orbits": (5.0, "-", "initial spin rate in units of the orbit's mean motion"),
    "orbits": (1.0, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The MMET in the inertial frame, and its run length [s]."""
    orbit = wm.Orbit.circular(altitude=p["altitude"])
    system = MMET(
        orbit=orbit,
        facility=RigidBody.disc(p["facility_mass"], p["hub_radius"]),
        tether=wm.Tether.from_material(
            wm.material("dyneema"),
            p["tether_length"],
            diameter=p["tether_diameter"],
            n_segments=p["n_segments"],
            damping_ratio=0.1,
        ),
        payload_a=wm.PointMass(p["payload_mass"], "payload A"),
        payload_b=wm.PointMass(p["payload_mass"], "payload B"),
        hub_radius=p["hub_radius"],
        # the tethers start taut, spinning at 5 n: the root tension on the 5 m hub then
        # passes the motor's torque (a slack tether would wind round the rotor)
        drive=MotorDrive(
            motor(p["motor"]),
            counter_inertia=p["counter_inertia"],
            eclipse=Eclipse(sun_direction=(-1.0, 0.2, 0.1)),
        ),
        attitude=wm.Attitude(psi_rate=p["spin_orbits"] * orbit.mean_motion),
    )
    sim = wm.Simulation(system, frame="inertial")
    return sim, p["orbits"] * sim.orbit_period


def main() -> None:
    args = script_args(__doc__)
    sim, duration = build(resolve_parameters(PARAMETERS))
    results = sim.run(0.03 * sim.orbit_period if args.quick else duration)
    spin = results["body_spin_rate"].values[:, 0]
    print(
        f"spin rate {spin[0]:.5f} -> {spin[-1]:.5f} rad/s; motor on "
        f"{results['motor_powered'].values.mean():.0%} of the time; peak tension "
        f"{results['tension'].values.max():.2f} N, lowest safety factor "
        f"{results['safety_factor'].values.min():.3g}"
    )
    paths = write_figure_set(results, args.out / "mmet_spinup", "MMET spin-up:")
    results.save(args.out / "mmet_spinup.npz")
    print(f"wrote {len(paths)} figures to {paths[0].parent}")


if __name__ == "__main__":
    main()
