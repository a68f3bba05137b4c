"""Spin-up of a motorised momentum-exchange tether by a solar-powered DC motor.

A 1000 kg facility spins two 500 m tethers with 50 kg payloads; a maxon RE 40 motor reacts
against a 2000 kg m^2 stator and is off in Earth's shadow. Writes the thesis's figure set.

    python models/mmet_spinup.py [--quick] [--out DIR]
    webmbs run models/mmet_spinup.py [--param payload_mass=80 ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import mmet_parameters, mmet_system, motor_drive
from webmbs.units import km
from webmbs.viz import write_figure_set

# name: (default, unit, description), SI: the reference MMET's
PARAMETERS = {
    **mmet_parameters(
        altitude=400 * km,
        facility_mass=1000.0,
        hub_radius=5.0,
        tether_length=500.0,
        tether_diameter=1.5e-3,
        n_segments=2,
        payload_mass=50.0,
        motor="re40",
        counter_inertia=2000.0,
        spin_orbits=5.0,
    ),
    "orbits": (1.0, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The MMET in the inertial frame, and its run length [s]."""
    # the tethers start taut, spinning at 5 n: the root tension on the 5 m hub then passes
    # the motor's torque (a slack tether would wind round the rotor)
    system = mmet_system(p, drive=motor_drive(p, sun_direction=(-1.0, 0.2, 0.1)))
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
