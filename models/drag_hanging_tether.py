"""A long tether hanging low in the atmosphere: the drag lag angle and the tension profile.

A 20 km Dyneema tether (1.5 mm, 20 segments) hangs between a 200 kg lower end mass (end A,
2 m^2 of drag area) and a 500 kg upper one (end B) on an equatorial circular orbit; the
centre of mass is at 264 km, so the lower end flies at 250 km and the upper one at 270 km.
Drag (``Drag``: the exponential atmosphere turning with the Earth, C_d 2.2) acts on the lower
mass and, cross-flow, on every segment: the tether's 30 m^2 of frontal area takes most of it.
The run starts along the local vertical and lasts 3 orbits (half an orbit with --quick), once
with drag and once without.

Reported: the lag angle, the in-plane angle psi of the chord (end A to end B) from the local
vertical (positive with the upper end ahead, i.e. the lower end trailing), its mean over the
run, and the quasi-static angle of the balance sin 2 psi = 2 tau_drag / (3 n^2 I) of the
run's own drag torque about the centre of mass against the gravity-gradient stiffness
(environment.md; the tether is taken as rigid there, so its bow is left out); the bow, the
largest distance of a node from the chord; the tension at every segment, mean over the last
orbit, with and without drag (with drag the orbit decays, by about 1.3 km an orbit, and 3 n^2
with it; and the mean of (n + psi')^2 over one orbit, not a whole number of libration
periods, adds (2/3) psi'/n: the two account for the difference, and the drag's direct share
is smaller); the total drag force and the decay of the centre of mass's osculating
semi-major axis.

    python models/drag_hanging_tether.py [--quick] [--out DIR]
    webmbs run models/drag_hanging_tether.py [--param drag=false ...] [--orbits N | --t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.environment import Drag, Environment
from webmbs.model import tether_parameters, tether_system
from webmbs.units import deg, km
from webmbs.viz import compare_plot

# name: (default, unit, description), SI
PARAMETERS = {
    **tether_parameters(
        altitude=264 * km,
        length=20 * km,
        diameter=1.5e-3,
        material="dyneema",
        n_segments=20,
        damping_ratio=0.2,
    ),
    "lower_mass": (200.0, "kg", "lower end mass (end A)"),
    "upper_mass": (500.0, "kg", "upper end mass (end B)"),
    "lower_area": (2.0, "m^2", "drag area of the lower end mass"),
    "drag_cd": (2.2, "-", "drag coefficient of the end mass and the tether"),
    "drag": (True, "-", "atmospheric drag on (false: the same run without it)"),
    "orbits": (3.0, "-", "default run length in orbit periods"),
}
DAY = 86400.0


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The hanging tether in the orbital frame, with or without drag, and its run length."""
    system = tether_system(
        p, wm.PointMass(p["lower_mass"], "lower"), wm.PointMass(p["upper_mass"], "upper")
    )
    env = None
    if p["drag"]:
        cd = p["drag_cd"]
        env = Environment(drag=Drag(areas={"lower": p["lower_area"]}, body_cd=cd, tether_cd=cd))
    sim = wm.Simulation(system, frame="orbital", environment=env)
    return sim, p["orbits"] * sim.orbit_period


def quasi_static_lag(sim: wm.Simulation, res: wm.Results) -> float:
    """The in-plane angle [rad] where the mean drag torque about the centre of mass balances
    the gravity-gradient torque 3 n^2 I sin psi cos psi of the (rigid) tether."""
    rho = res["position"].values - res["com_position"].values[:, None]  # inertial
    axes = np.array([sim.frame.axes_to_inertial(t) for t in res.time])
    force = np.einsum("tij,tnj->tni", axes, res["environment_force"].values)  # inertial
    r, v = res["com_position"].values, res["com_velocity"].values
    normal = np.cross(r, v)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    torque = np.einsum("tk,tk->t", np.cross(rho, force).sum(axis=1), normal)
    inertia = np.einsum("n,tn->t", sim.network.masses, np.sum(rho**2, axis=2))
    n_squared = wm.MU_EARTH / np.linalg.norm(r, axis=1) ** 3
    return float(0.5 * np.arcsin(np.mean(2 * torque / (3 * n_squared * inertia))))


def bow(res: wm.Results) -> np.ndarray:
    """The largest distance [m] of a node from the chord end A - end B, at every sample."""
    x = res["relative_position"].values
    chord = x[:, -1] - x[:, 0]
    unit = chord / np.linalg.norm(chord, axis=1)[:, None]
    off = x - x[:, :1]
    off -= np.einsum("tnk,tk->tn", off, unit)[..., None] * unit[:, None]
    return np.linalg.norm(off, axis=2).max(axis=1)


def decay_rate(res: wm.Results) -> float:
    """The slope [m/s] of the centre of mass's osculating semi-major axis."""
    a = [
        wm.elements_from_state(r, v).semi_major_axis
        for r, v in zip(res["com_position"].values, res["com_velocity"].values, strict=True)
    ]
    return float(np.polyfit(res.time, a, 1)[0])


def last_orbit(res: wm.Results, period: float) -> np.ndarray:
    """The samples of the last orbit (all of a shorter run)."""
    return res.time >= res.time[-1] - period - 1e-9


def main() -> None:
    args = script_args(__doc__)
    quick = ["orbits=0.5"] if args.quick else []
    runs = {}
    for drag in (True, False):
        sim, duration = build(resolve_parameters(PARAMETERS, [*quick, f"drag={drag}"]))
        runs[drag] = (sim, sim.run(duration))
    sim, res = runs[True]
    base = runs[False][1]
    period = sim.orbit_period
    psi = res["psi"].values
    print(
        f"lag angle over {res.time[-1] / period:.2g} orbits: mean {psi.mean() / deg:.4f} deg "
        f"({psi.min() / deg:.4f} .. {psi.max() / deg:.4f}); quasi-static balance "
        f"{quasi_static_lag(sim, res) / deg:.4f} deg; without drag mean "
        f"{base['psi'].values.mean() / deg:.2e} deg"
    )
    last = last_orbit(res, period)
    print(
        f"bow (largest node offset from the chord), last orbit: {bow(res)[last].mean():.2f} m "
        f"with drag, {bow(base)[last_orbit(base, period)].mean():.2f} m without"
    )
    drag_total = res["drag_force_total"].values
    print(
        f"drag force total: mean |F| {np.linalg.norm(drag_total, axis=1).mean() * 1e3:.1f} mN "
        f"(along-track {drag_total[:, 1].mean() * 1e3:.1f} mN); semi-major axis "
        f"{decay_rate(res) * DAY / km:.2f} km/day"
    )
    tension = res["tension"].values[last].mean(axis=0)
    tension_base = base["tension"].values[last_orbit(base, period)].mean(axis=0)
    n_seg = sim.model.tether.n_segments
    s_mid = (np.arange(n_seg) + 0.5) * sim.model.tether.length / n_seg  # from end A
    change = tension / tension_base - 1.0
    print("tension by segment, last orbit mean [N] (s from the lower end): drag / none / change")
    for k in range(n_seg):
        print(
            f"  s = {s_mid[k] / km:5.1f} km: {tension[k]:8.4f} {tension_base[k]:8.4f} "
            f"{change[k]:+.2e}"
        )
    radius = res["R"].values[last].mean(), base["R"].values[last_orbit(base, period)].mean()
    libration = 2 / 3 * res["psi_rate"].values[last].mean() / sim.model.orbit.mean_motion
    print(
        f"peak tension {tension.max():.4f} N with drag, {tension_base.max():.4f} N without; "
        f"the orbit's decay raises 3 n^2 by {(radius[1] / radius[0]) ** 3 - 1:+.2e}, the "
        f"libration's mean rate in (n + psi')^2 adds {libration:+.2e}"
    )
    paths = [
        compare_plot(
            args.out / "drag_hanging_tether_lag.png",
            "Hanging tether at 250-270 km: in-plane angle of the chord",
            [
                (res.time / period, psi / deg, "with drag"),
                (base.time / period, base["psi"].values / deg, "without drag"),
                (res.time / period, np.full_like(psi, psi.mean()) / deg, "mean with drag"),
            ],
            "time [orbits]",
            "psi [deg] (+: lower end trailing)",
        ),
        compare_plot(
            args.out / "drag_hanging_tether_tension.png",
            "Tension along the tether, mean over the last orbit",
            [(s_mid / km, tension, "with drag"), (s_mid / km, tension_base, "without drag")],
            "s from the lower end [km]",
            "tension [N]",
            error=(s_mid / km, change, "relative change"),
        ),
    ]
    res.save(args.out / "drag_hanging_tether.npz")
    print(f"wrote {', '.join(str(p) for p in paths)}")


if __name__ == "__main__":
    main()
