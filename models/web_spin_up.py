"""A square space-web spun up from rest by its hub's motor, through rigid booms.

A 10 m Dyneema net with four 1 kg corner satellites starts at rest in the orbital frame
(500 km), its threads at rest length. The hub (a 20 kg disc of 0.5 m radius) carries four
1 kg booms out to 6.5 m, where the corner ties are anchored; its motor drives it with a
constant torque against a 200 kg m^2 stator for ``motor_time``, then stops, and the web
coasts. Set ``boom_length=0`` to tie the corners to the rim instead: the net is then
pulled onto the hub (design note "Webs", docs/design/webs.md).

The script prints the spin rate reached against impulse / inertia and the net's size, and
writes the spin-up plot (hub rate, the corners' rate, slack threads), the web's figure
set, the final web as PLY and the results.

python models/web_spin_up.py [--quick] [--out DIR]
webmbs run models/web_spin_up.py [--param torque=4 --param motor_time=40 ...] [--t-end S]
"""

from collections.abc import Mapping
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.cli import resolve_parameters, script_args
from webmbs.results import atomic_write
from webmbs.units import km
from webmbs.viz import compare_plot, write_standard_figures
from webmbs.web import square_web, to_trimesh

# name: (default, unit, description), SI
PARAMETERS = {
    "altitude": (500 * km, "m", "altitude of the circular orbit"),
    "side": (10.0, "m", "side of the square web"),
    "divisions": (6, "-", "cells along each side"),
    "material": ("dyneema", "-", "thread material (webmbs.catalogue.materials)"),
    "thread_diameter": (1e-3, "m", "thread diameter"),
    "corner_masses": (1.0, "kg", "mass of each corner satellite"),
    "hub_mass": (20.0, "kg", "mass of the hub disc"),
    "hub_radius": (0.5, "m", "radius of the hub disc (the grid threads' anchors)"),
    "boom_length": (6.5, "m", "length of the four booms (the ties' anchors); 0: no booms"),
    "boom_mass": (1.0, "kg", "mass of each boom"),
    "torque": (2.0, "N m", "motor torque"),
    "motor_time": (80.0, "s", "the motor runs from t = 0 for this long"),
    "stator": (200.0, "kg m^2", "moment of inertia of the motor's stator"),
    "damping_ratio": (0.2, "-", "axial damping ratio of the threads"),
    "duration": (160.0, "s", "default run length"),
}
QUICK = {"divisions": 4, "torque": 16.0, "motor_time": 10.0, "duration": 20.0}


def spin_up_web(p: Mapping[str, Any]) -> wm.WebSystem:
    """The web of the parameters ``p``, at rest."""
    mesh = square_web(
        p["side"],
        p["divisions"],
        material=p["material"],
        thread_diameter=p["thread_diameter"],
        corner_tethers=True,
    )
    if p["boom_length"] > 0.0:
        hub = wm.RigidBody.disc_with_booms(
            p["hub_mass"], p["hub_radius"], p["boom_mass"], p["boom_length"]
        )
    else:  # the disc alone, the ties on its rim
        hub = wm.RigidBody.disc(p["hub_mass"], p["hub_radius"], name="hub")
    drive = wm.MotorDrive(
        wm.ConstantTorque(p["torque"]),
        counter_inertia=p["stator"],
        off_time=p["motor_time"],
        update_interval=0.01,
    )
    return wm.WebSystem(
        wm.Orbit.circular(altitude=p["altitude"]),
        mesh,
        spin_rate=0.0,
        corner_masses=p["corner_masses"],
        hub=hub,
        hub_radius=p["hub_radius"],
        boom_length=p["boom_length"],
        damping_ratio=p["damping_ratio"],
        motor=drive,
        pretension=False,
    )


def build(p: Mapping[str, Any]) -> tuple[wm.Simulation, float]:
    """The spin-up in the orbital frame, and its run length [s]."""
    web = spin_up_web(p)
    final_rate = p["torque"] * p["motor_time"] / web.spin_inertia()
    # the slack web's solver (generalised-alpha, active set), its steps sized by the
    # rate the motor's impulse gives the whole at the rest shape
    solver = web.solver("orbital", slack=True, spin_rate=final_rate, samples_per_spin=50)
    return wm.Simulation(web, frame="orbital", solver=solver), p["duration"]


def main() -> None:
    args = script_args(__doc__)
    p = resolve_parameters(PARAMETERS)
    if args.quick:
        p = {**p, **QUICK}
    sim, duration = build(p)
    web = sim.model
    res = sim.run(duration=duration)
    t = res.time
    _, impulse = web.motor_momentum(res)
    rigid = impulse / web.spin_inertia()
    plane = web.plane_offsets(res)  # [m], web-plane components about the centre of mass
    corners = list(web.robot_nodes(tuple(web.mesh.corners)))
    angle = web.spin_angles(res, corners)
    corner_rate = np.gradient(angle.mean(axis=1), t)
    hub_rate = res["body_spin_rate"].values[:, 0]
    slack = (res["tension"].values <= 0.0).mean(axis=1)
    radius = np.linalg.norm(plane, axis=2)
    late = t >= t[-1] - 0.25 * (t[-1] - t[0])
    mean_rate = float((angle[-1] - angle[late][0]).mean() / (t[-1] - t[late][0]))
    print(
        f"{web.mesh.n_nodes} nodes, {web.mesh.n_threads} threads, booms "
        f"{p['boom_length']:g} m; {res.metadata['steps']} steps in "
        f"{res.metadata['wall_time_s']:.1f} s"
    )
    print(
        f"impulse {impulse:.2f} N m s: rigid rate {rigid:.4f} rad/s; the corners turn at "
        f"{mean_rate:.4f} rad/s over the last quarter; corners {radius[-1, corners].min():.3f}"
        f"-{radius[-1, corners].max():.3f} m from the centre (rest "
        f"{np.linalg.norm(web.mesh.positions[web.mesh.corners[0]]):.3f} m), nearest node "
        f"{radius.min():.3f} m; slack threads at the end {slack[-1]:.0%}, over the last "
        f"quarter {slack[late].mean():.0%}"
    )
    path = compare_plot(
        args.out / "web_spin_up.png",
        "Web spun up from rest by the hub's motor",
        [
            (t, hub_rate, "hub rate [rad/s]"),
            (t, corner_rate, "corners' rate [rad/s]"),
            (t, np.full_like(t, rigid), "impulse / inertia [rad/s]"),
        ],
        "time [s]",
        "",
        error=(t, slack, "slack threads [-]"),
    )
    figures = write_standard_figures(res, args.out / "web_spin_up_figures", "web spin-up:")
    # the final web in its own axes about the centre of mass, the hub node at the body
    axes, com = web.plane_basis(), res["com_position"].values[-1]
    hub_at = (res["body_position"].values[-1, 0] - com) @ axes
    final = np.insert((res["position"].values[-1] - com) @ axes, web.mesh.hub, hub_at, axis=0)
    ply = to_trimesh(web.mesh, final).export(file_type="ply")
    atomic_write(args.out / "web_spin_up.ply", lambda fh: fh.write(ply))
    res.save(args.out / "web_spin_up.npz")
    print(f"wrote {path}, {len(figures)} figures, {args.out / 'web_spin_up.ply'}")


if __name__ == "__main__":
    main()
