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
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import mmet_orbit, mmet_parameters, mmet_system, motor_drive
from webmbs.units import deg, km
from webmbs.viz import write_figure_set

# name: (default, unit, description), SI
PARAMETERS = {
    "case": ("steady_spin", "-", "steady_spin (free) or solar_spin_up (motor-driven)"),
    **mmet_parameters(
        altitude=500 * km,
        inclination=51.6 * deg,
        raan=30 * deg,
        facility_mass=500.0,
        hub_radius=3.0,
        tether_length=1 * km,
        tether_diameter=1.5e-3,
        material="kevlar",
        n_segments=2,
        damping_ratio=0.2,
        payload_mass=100.0,
        motor=("re40", "-", "motor of solar_spin_up (webmbs.catalogue.motors)"),
        counter_inertia=(500.0, "kg m^2", "stator moment of inertia of solar_spin_up"),
    ),
    "orbits": (1.0, "-", "default run length in orbit periods"),
}
# case: (out-of-plane tilt alpha [rad], spin rate relative to LVLH [mean motions], motor)
CASES = {"steady_spin": (5 * deg, 8.0, False), "solar_spin_up": (2 * deg, 4.0, True)}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """One case's MMET in the inertial frame, and its run length [s]."""
    if p["case"] not in CASES:
        raise wm.InputError(f"parameter 'case' must be one of {list(CASES)} (got {p['case']!r})")
    alpha, spin, motorised = CASES[p["case"]]
    orbit = mmet_orbit(p)
    system = mmet_system(
        p,
        names=("A", "B"),
        orbit=orbit,
        drive=motor_drive(p, sun_direction=(0.6, -0.8, 0.0)) if motorised else None,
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
