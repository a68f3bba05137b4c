"""Throw a payload from a spinning MMET: release when the tether passes the local vertical,
aim the release for a target apogee, and report the payload's orbit.

A 2000 kg facility (a 5 m disc) spins two 2 km Zylon tethers (2 mm) with a 100 kg ballast
and a 100 kg payload at 0.01 rad/s relative to the orbital frame, on a 400 km orbit
inclined at 28.5 deg; the payload is released at the upper vertical. ``webmbs run`` runs
the release; the script also aims one from an unreleased run.

    python models/mmet_release.py [--quick] [--out DIR]
    webmbs run models/mmet_release.py [--param spin_rate=0.012 ...] [--t-end S]
"""

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.model import mmet_parameters, mmet_system
from webmbs.throw import aim_release, interpolated_tip_state, release_outcome
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    **mmet_parameters(
        altitude=400 * km,
        inclination=28.5 * deg,
        facility_mass=2000.0,
        hub_radius=5.0,
        tether_length=2 * km,
        tether_diameter=2e-3,
        material="zylon",
        n_segments=2,
        damping_ratio=0.2,
    ),
    "ballast_mass": (100.0, "kg", "mass at tip A (ballast)"),
    "payload_mass": (100.0, "kg", "mass at tip B (the payload thrown)"),
    "psi0": (-90 * deg, "rad", "initial in-plane angle from the local vertical"),
    "spin_rate": (0.01, "rad/s", "spin rate relative to the orbital frame"),
    "release_angle": (0.0, "rad", "in-plane angle from the local vertical at the release"),
    "duration": (700.0, "s", "default run length"),
}
TARGET_APOGEE = 460 * km  # [m] of the aimed release


def mmet(p: Mapping[str, Any], releases: Sequence[wm.Release] = ()) -> wm.MMET:
    """The spinning MMET of parameters ``p``, with ``releases``."""
    return mmet_system(
        p,
        payload_a=wm.PointMass(p["ballast_mass"], "ballast"),
        payload_b=wm.PointMass(p["payload_mass"], "payload"),
        attitude=wm.Attitude(psi=p["psi0"], psi_rate=p["spin_rate"]),
        releases=tuple(releases),
    )


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The MMET releasing its payload, in the inertial frame, and its run length [s]."""
    system = mmet(p, (wm.Release("payload_b", angle=p["release_angle"]),))
    return wm.Simulation(system, frame="inertial"), p["duration"]


def main() -> None:
    args = script_args(__doc__)
    params = resolve_parameters(PARAMETERS)
    sim, duration = build(params)
    duration = 200.0 if args.quick else duration
    # 1. the release at the upper vertical, an event inside the run
    res = sim.run(duration=duration)
    t_cut = res.metadata["cut_times_s"]["release payload_b"]
    r, v = res["position"].values[:, -1], res["velocity"].values[:, -1]
    flown = release_outcome(res.time[-1], r[-1], v[-1])
    psi_cut = np.interp(t_cut, res.time, res["psi"].values)
    print(
        f"released at t = {t_cut:.2f} s at psi = {psi_cut / deg:.2f}"
        f" deg; payload orbit: apogee {flown.apogee_altitude / km:.1f} km, perigee "
        f"{flown.perigee_altitude / km:.1f} km, inclination {flown.inclination / deg:.3f} deg"
    )

    # 2. aiming: from an unreleased run, the release time that reaches the target apogee
    free = wm.Simulation(mmet(params), frame="inertial").run(duration=duration)
    tip = interpolated_tip_state(
        free.time, free["position"].values[:, -1], free["velocity"].values[:, -1]
    )
    aim = aim_release(
        tip, (free.time[0], free.time[-1]), target=TARGET_APOGEE, quantity="apogee_altitude"
    )
    print(
        f"aimed release for a {TARGET_APOGEE / km:.0f} km apogee: t = {aim.time:.2f} s "
        f"(apogee {aim.outcome.apogee_altitude / km:.3f} km)"
    )
    apogee = [release_outcome(t, *tip(t)).apogee_altitude / km for t in free.time]
    path = compare_plot(
        args.out / "mmet_release.png",
        "Apogee if released at time t",
        [(free.time, apogee, "payload apogee altitude")],
        "release time [s]",
        "apogee altitude [km]",
    )
    res.save(args.out / "mmet_release.npz")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
