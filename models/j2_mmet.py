"""The reference MMET on an inclined orbit precessing under J2: the node's drift against the
first-order secular rate, and what the harmonics do to the spin.

The reference MMET (``webmbs.model``: a 1000 kg facility, a 5 m disc, spins two 500 m
Dyneema tethers of 1.5 mm, two segments each, with 50 kg payloads at 5 mean motions; here
free, without its motor, so that the spin is left to gravity) on an orbit inclined at
51.6 deg, semi-major axis 500 km up, eccentricity 0.02 (perigee 362 km: a perigee to take
the argument of), in the inertial frame, with the Earth's zonal harmonics
(``ZonalGravity(j_max=2)``; ``--param j_max=6`` adds J3..J6). It runs 5 orbits (2 with
--quick, each tether then in one segment), and again on the point-mass Earth.

Reported: the centre of mass's osculating RAAN and argument of perigee over time, their
secular rates (a line fitted with 4 harmonics of the mean anomaly removed, as
``webmbs.environment.fitted_secular_rate`` does) against the first-order secular theory
of J2 (``webmbs.environment.secular_rates``; Vallado ch. 9, environment.md: dRAAN/dt =
-(3/2) n J2 (R/p)^2 cos i), with the relative difference; the same fit on the point-mass
Earth (the extended body's own coupling, zero for a point); and the facility's spin rate and
the payloads' speed relative to the centre of mass at the end, with and without J2.

    python models/j2_mmet.py [--quick] [--out DIR]
    webmbs run models/j2_mmet.py [--param j_max=6 ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.environment import Environment, ZonalGravity, fitted_secular_rate, secular_rates
from webmbs.model import mmet_parameters, mmet_system
from webmbs.orbits import mean_from_true
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI: the reference MMET's, on an inclined orbit
PARAMETERS = {
    **mmet_parameters(
        altitude=(500 * km, "m", "altitude of the semi-major axis, a - R"),
        inclination=51.6 * deg,
        raan=30 * deg,
        facility_mass=1000.0,
        hub_radius=5.0,
        tether_length=500.0,
        tether_diameter=1.5e-3,
        material="dyneema",
        n_segments=2,
        damping_ratio=0.1,
        payload_mass=50.0,
        spin_orbits=5.0,
    ),
    "eccentricity": (0.02, "-", "orbit eccentricity"),
    "arg_perigee": (40 * deg, "rad", "argument of perigee at the start"),
    "j_max": (2, "-", "highest zonal harmonic, 2 (J2) to 6; 0: the point-mass Earth"),
    "orbits": (5.0, "-", "default run length in orbit periods"),
}


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The free reference MMET on the inclined, eccentric orbit in the inertial frame, with
    zonal gravity up to ``j_max``, and its run length [s]."""
    orbit = wm.Orbit(
        semi_major_axis=wm.R_EARTH + p["altitude"],
        eccentricity=p["eccentricity"],
        inclination=p["inclination"],
        raan=p["raan"],
        arg_perigee=p["arg_perigee"],
        true_anomaly=0.0,
    )
    env = None if p["j_max"] == 0 else Environment(gravity=ZonalGravity(j_max=p["j_max"]))
    sim = wm.Simulation(mmet_system(p, orbit=orbit), frame="inertial", environment=env)
    return sim, p["orbits"] * sim.orbit_period


def node_and_perigee(res: wm.Results) -> dict[str, np.ndarray]:
    """The centre of mass's osculating RAAN, argument of perigee and mean anomaly [rad],
    unwrapped."""
    elements = [
        wm.elements_from_state(r, v)
        for r, v in zip(res["com_position"].values, res["com_velocity"].values, strict=True)
    ]
    return {
        "raan": np.unwrap([el.raan for el in elements]),
        "argp": np.unwrap([el.arg_perigee for el in elements]),
        "mean": np.unwrap([mean_from_true(el.true_anomaly, el.eccentricity) for el in elements]),
    }


def rates(res: wm.Results) -> tuple[dict[str, np.ndarray], dict[str, float]]:
    """The elements over time and the fitted secular rates of RAAN and perigee [rad/s]."""
    el = node_and_perigee(res)
    return el, {k: fitted_secular_rate(res.time, el[k], el["mean"]) for k in ("raan", "argp")}


def spin_text(res: wm.Results) -> str:
    """The facility's spin rate and the payloads' mean speed about the centre of mass at
    the end."""
    return (
        f"spin {res['body_spin_rate'].values[-1, 0]:.6e} rad/s, "
        f"tip speed {res['tip_delta_v'].values[-1].mean():.5f} m/s"
    )


def main() -> None:
    args = script_args(__doc__)
    quick = ["n_segments=1", "orbits=2"] if args.quick else []
    p = resolve_parameters(PARAMETERS, quick)
    sim, duration = build(p)
    res = sim.run(duration)
    base = build(resolve_parameters(PARAMETERS, [*quick, "j_max=0"]))[0].run(duration)
    orbit = sim.model.orbit
    j2 = ZonalGravity().coefficients[0]
    reference = secular_rates(
        orbit.semi_major_axis, orbit.eccentricity, orbit.inclination, orbit.mu, wm.R_EARTH, j2
    )
    el, fitted = rates(res)
    _, point_mass = rates(base)
    per_day = 86400.0 / deg
    zonals = {0: "point-mass Earth", 2: "J2"}.get(p["j_max"], f"J2..J{p['j_max']}")
    print(f"{zonals}, {res.time[-1] / sim.orbit_period:.3g} orbits, inertial frame")
    angles = (("raan", "RAAN", reference[0]), ("argp", "argument of perigee", reference[1]))
    for key, name, ref in angles:
        print(
            f"{name} rate: fitted {fitted[key] * per_day:.5f} deg/day, first-order J2 "
            f"{ref * per_day:.5f} deg/day, relative difference {fitted[key] / ref - 1:+.2e}; "
            f"point-mass Earth {point_mass[key] * per_day:+.1e} deg/day"
        )
    spin = res["body_spin_rate"].values[-1, 0], base["body_spin_rate"].values[-1, 0]
    tip = res["tip_delta_v"].values[-1].mean(), base["tip_delta_v"].values[-1].mean()
    print(f"at the end with J2:    {spin_text(res)}")
    print(f"at the end without J2: {spin_text(base)}")
    print(
        f"J2's effect at the end: spin {spin[0] / spin[1] - 1:+.2e}, "
        f"tip speed {tip[0] / tip[1] - 1:+.2e} (relative)"
    )
    days = res.time / 86400.0
    paths = [
        compare_plot(
            args.out / f"j2_mmet_{key}.png",
            f"MMET at i = {orbit.inclination / deg:.1f} deg, {zonals}: {name}",
            [
                (days, el[key] / deg, "osculating (Exudyn)"),
                (days, (el[key][0] + ref * res.time) / deg, "first-order secular J2"),
            ],
            "time [days]",
            f"{name} [deg]",
            error=(days, (el[key] - el[key][0] - ref * res.time) / deg, "difference [deg]"),
        )
        for key, name, ref in angles
    ]
    res.save(args.out / "j2_mmet.npz")
    print(f"wrote {', '.join(str(path) for path in paths)}")


if __name__ == "__main__":
    main()
