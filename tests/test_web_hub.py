"""A web with a rigid, motor-driven hub (the MMET facility): network, equilibrium, spin-up."""

from __future__ import annotations

import numpy as np
import pytest

import webmbs as wm
from webmbs.model.bodies import RigidBody
from webmbs.model.mmet import ConstantTorque, MotorDrive
from webmbs.model.robots import Robot, with_robots
from webmbs.orbits.constants import CentralBody
from webmbs.units import km
from webmbs.web import WebSystem, graph_route, square_web

HUB = RigidBody.disc(20.0, 0.5)
WEAK = CentralBody("weak", mu=wm.MU_EARTH * 1e-8, radius=1000.0)
FREE = wm.Orbit(7e6, 0.0, 0.0, 0.0, 0.0, 0.0, body=WEAK)  # gravity ~1e-8 of LEO's


def _web(orbit, **kw):
    mesh = square_web(
        10.0,
        kw.pop("divisions", 4),
        material="dyneema",
        thread_diameter=1e-3,
        radials=kw.pop("radials", False),
    )
    args = {"spin_rate": 1.0, "corner_masses": 1.0, "hub": HUB, "hub_radius": 0.5}
    return WebSystem(orbit, mesh, **{**args, **kw})


def test_hub_network_books_masses_and_anchors_threads_on_the_rim():
    """The hub node becomes the body; its threads start on the rim, shorter by r_h."""
    web = _web(wm.Orbit.circular(altitude=500 * km))
    net, mesh = web.network(), web.mesh
    assert net.n_nodes == mesh.n_nodes - 1 and len(net.bodies) == 1
    assert net.total_mass == pytest.approx(web.total_mass, rel=1e-14)
    assert np.allclose(np.linalg.norm(net.attachments, axis=1), 0.5)
    at_rim = net.segments.max(axis=1) >= net.n_nodes
    assert at_rim.sum() == 4
    assert np.allclose(net.rest_lengths[at_rim], mesh.rest_lengths[at_rim] - 0.5)
    body = net.bodies[0]
    com = (net.masses @ net.positions + body.mass * body.position) / net.total_mass
    assert np.allclose(com, web.orbit.state()[0], rtol=0, atol=1e-6)
    assert np.allclose(body.angular_velocity, web.inertial_spin_rate * body.rotation[:, 2])


def test_robot_paths_are_translated_and_may_not_cross_the_hub():
    """Robot paths stay in mesh indices; with_robots maps them past the removed hub node."""
    web = _web(wm.Orbit.circular(altitude=500 * km))
    mesh = web.mesh
    route = graph_route(mesh, mesh.hub + 1, mesh.corners[-1])
    net = with_robots(web, [Robot("r", 0.5, route, 0.1)]).network()
    assert net.robots[0].path == tuple(k - (k > mesh.hub) for k in route)
    assert mesh.node_names[route[0]] == net.node_names[net.robots[0].path[0]]
    with pytest.raises(wm.InputError, match="may not pass the rigid hub"):
        with_robots(web, [Robot("r", 0.5, graph_route(mesh, mesh.hub, 0), 0.1)]).network()


def test_pretensioned_rigid_hub_web_holds_its_equilibrium():
    """Started at the equivalent-mesh equilibrium, spinning with the web, the rim threads
    keep their tension over a spin period (the equivalence is exact for radial hub threads;
    what moves is the orbital frame's tide, n^2/omega^2 ~ 1e-6, and GA's error)."""
    web = _web(wm.Orbit.circular(altitude=500 * km), damping_ratio=0.05)
    res = wm.Simulation(web, frame="orbital", solver=web.solver("orbital")).run(
        duration=web.spin_period
    )
    tension = res["tension"].values
    assert tension.min() > 0.0
    assert np.abs(tension - tension[0]).max() < 1e-4 * tension[0].max()
    hub_rate = res["body_spin_rate"].values[:, 0]
    assert np.abs(hub_rate - web.inertial_spin_rate).max() < 1e-4
    h = res["spin_angular_momentum"].values
    assert np.abs(h - h[0]).max() < 1e-5 * np.linalg.norm(h[0])


def test_motor_spins_the_web_up_and_conserves_angular_momentum():
    """A web spinning slowly (0.3 rad/s, pretensioned) is spun up by the hub motor through
    its rim threads: the hub leads, the threads lean and carry the torque, the web's rate
    rises. Rotor + web + stator is a free system, so the spin angular momentum plus the
    stator's I_s w_s stays what it was (RK44 at the thread step: 1e-6 of the transferred
    I_s w_s). The torque 0.5 N m is below 4 T r_h = 1.3 N m, the most four rim threads at the
    start's tension T can pass on; above it the hub would run away from the web.
    """
    stator, torque = 50.0, 0.5
    drive = MotorDrive(ConstantTorque(torque), counter_inertia=stator, update_interval=0.0)
    web = _web(FREE, divisions=2, radials=True, spin_rate=0.3, damping_ratio=0.2, motor=drive)
    solver = wm.SolverSettings(method="RK44", step=2e-4, output_interval=1.0)
    sim = wm.Simulation(web, frame="inertial", solver=solver)
    res = sim.run(duration=30.0)
    h, transferred = web.motor_momentum(res)
    assert h[0] == pytest.approx(
        res["spin_angular_momentum"].values[0, 2] + stator * res["stator_rate"].values[0, 0]
    )  # the web's normal is inertial z here
    assert transferred == pytest.approx(torque * res.time[-1], rel=1e-9)
    assert np.abs(h - h[0]).max() < 1e-6 * transferred
    # the web itself (nodes) takes the momentum, not just the hub: I_web dw ~ tau t
    web_h = res["spin_angular_momentum"].values[:, 2] - res["body_spin_momentum"].values[:, 0, 2]
    assert web_h[-1] - web_h[0] > 0.8 * transferred
    # threads anchored on the rim carry it: at every sample at least two are taut (under
    # the torque the lagging radials may go slack)
    rim = sim.network.segments.max(axis=1) >= sim.network.n_nodes
    assert ((res["tension"].values[:, rim] > 0.0).sum(axis=1) >= 2).all()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"hub": None, "hub_mass": 5.0}, "'hub_radius' > 0 needs a rigid 'hub'"),
        ({"hub_radius": 3.0}, "'hub_radius' must be shorter than every thread"),
        ({"hub_radius": -1.0}, "'hub_radius' must be >= 0"),
        ({"hub_radius": 0.0, "motor": MotorDrive(ConstantTorque(1.0), 1.0)}, "'motor' drives"),
        ({"motor": 3.0}, "'motor' must be a MotorDrive"),
    ],
)
def test_hub_input_errors_name_the_argument(kwargs, message):
    with pytest.raises(wm.InputError, match=message):
        _web(wm.Orbit.circular(altitude=500 * km), **kwargs)


def _boom_spin_up(boom_length):
    """The validation's web (validation/web_spin_up.py) spun hard from rest: 16 N m for
    10 s, generalised-alpha with the active set, 20 s."""
    from webmbs.validate import load_case_module

    boom_web = load_case_module("web_spin_up").boom_web

    web = boom_web(16.0, 10.0, boom_length=boom_length)
    solver = web.solver("orbital", slack=True, spin_rate=0.6, steps_per_spin=500)
    sim = wm.Simulation(web, frame="orbital", solver=solver)
    return sim, sim.run(duration=20.0)


def test_booms_spin_a_web_up_from_rest_and_a_rim_does_not():
    """From rest the motor spins the net up through booms: it stays at its size and turns
    at impulse / inertia; tied to the 0.5 m rim instead, the same net is pulled onto the hub
    (docs/guide/webs.md: the tension that turns a corner pulls it inward R / r times harder)."""
    sim, res = _boom_spin_up(6.5)
    net = sim.network
    rel = res["position"].values - res["com_position"].values[:, None, :]
    radius = np.linalg.norm(rel[..., :2], axis=2)
    corners = [net.node_names.index(f"corner {k}") for k in range(4)]
    # the corners hang on 0.57 m ties from the 6.5 m boom tips: never inside 5.9 m
    assert radius[:, corners].min() > 5.9
    _, impulse = sim.model.motor_momentum(res)
    assert impulse == pytest.approx(160.0, rel=5e-3)  # 16 N m x 10 s, held per 0.01 s
    inertia = sim.model.spin_inertia()
    offsets = net.positions - net.masses @ net.positions / net.masses.sum()
    direct = net.masses @ (offsets[:, :2] ** 2).sum(axis=1) + net.bodies[0].inertia[2]
    assert inertia == pytest.approx(direct, rel=1e-12)  # the network's start is the rest shape
    late = res.time >= 15.0
    angle = sim.model.spin_angles(res)  # the corners' (web axes = inertial x, y here)
    raw = np.unwrap(np.arctan2(rel[:, corners, 1], rel[:, corners, 0]), axis=0)
    assert np.allclose(angle, raw, rtol=0.0, atol=1e-12)
    i0 = int(np.argmax(late))
    rate = (angle[-1] - angle[i0]).mean() / (res.time[-1] - res.time[i0])
    # 5 s after a hard stop the net still sloshes against the hub (+-5 % in rate);
    # the validation case coasts 30 s and meets 2e-3
    assert rate == pytest.approx(impulse / inertia, rel=5e-2)

    _, rim = _boom_spin_up(0.0)
    rim_rel = rim["position"].values - rim["com_position"].values[:, None, :]
    # measured: a node passes within 0.13 m of the centre, corners end 1-2.3 m in
    assert np.linalg.norm(rim_rel[..., :2], axis=2).min() < 1.0


def test_boom_input_errors_name_the_argument():
    mesh = square_web(10.0, 4, material="dyneema", thread_diameter=1e-3, corner_tethers=True)
    orbit = wm.Orbit.circular(altitude=500 * km)
    base = {
        "spin_rate": 0.0,
        "corner_masses": 1.0,
        "hub": HUB,
        "hub_radius": 0.5,
        "pretension": False,
    }
    for kwargs, message in [
        ({"boom_length": 6.5, "hub": None, "hub_radius": 0.0, "hub_mass": 5.0}, "needs a rigid"),
        ({"boom_length": 0.3}, "'boom_length' must be longer than 'hub_radius'"),
        ({"boom_length": 7.5}, "'boom_length' must be shorter than every tie"),
        ({"boom_length": -1.0}, "'boom_length' must be >= 0"),
    ]:
        with pytest.raises(wm.InputError, match=message):
            WebSystem(orbit, mesh, **{**base, **kwargs})
    with pytest.raises(wm.InputError, match="give pretension=False"):
        WebSystem(orbit, mesh, **{**base, "boom_length": 6.5, "pretension": True})
    plain = square_web(10.0, 4, material="dyneema", thread_diameter=1e-3)
    with pytest.raises(wm.InputError, match="needs threads from the hub node to the corners"):
        WebSystem(orbit, plain, **{**base, "boom_length": 6.5})
    web = WebSystem(orbit, mesh, **{**base, "boom_length": 6.5})
    with pytest.raises(wm.InputError, match="give 'spin_rate', the rate"):
        web.solver("orbital")
    with pytest.raises(wm.InputError, match="'motor_momentum' needs a web with a hub 'motor'"):
        web.motor_momentum(None)
    net = web.network()
    tips = np.linalg.norm(net.attachments, axis=1)
    assert sorted(np.round(tips, 12)) == [0.5] * 4 + [6.5] * 4  # 4 grid threads, 4 ties


def test_disc_with_booms_inertia():
    hub = RigidBody.disc_with_booms(20.0, 0.5, 1.0, 6.0, n_booms=4)
    assert hub.mass == 24.0
    assert hub.inertia[2] == pytest.approx(0.5 * 20 * 0.25 + 4 * 36 / 3)
    assert hub.inertia[0] == pytest.approx(hub.inertia[2] / 2)  # a flat body: Ixx + Iyy = Izz
    with pytest.raises(wm.InputError, match="'n_booms' must be"):
        RigidBody.disc_with_booms(20.0, 0.5, 1.0, 6.0, n_booms=2)
