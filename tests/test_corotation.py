"""Co-rotating engine coordinates (webmbs.orbits.frames.CoRotatingFrame, issue 7): the transforms,
the input errors, and runs that must reproduce the orbital frame's."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import webmbs as wm
from webmbs import engine
from webmbs.errors import InputError
from webmbs.model.robots import Robot, with_robots
from webmbs.orbits.frames import CoRotatingFrame, OrbitalFrame
from webmbs.web import graph_route
from webmbs.web.reference import reference_web

BASE = OrbitalFrame(mu=wm.MU_EARTH, radius=6.878e6, basis=np.eye(3))


def test_transforms_round_trip_and_differentiate():
    """to_base inverts from_base; its velocity is the time derivative of its position
    (central difference, dt = 1e-6 s: error ~ dt^2 |x'''| plus rounding); the Earth's
    centre is (-R0, 0, 0) in the base frame at every time."""
    frame = CoRotatingFrame.about(BASE, [0.3, 0.1, 1.0], 0.5)
    rng = np.random.default_rng(1)
    x, xd = rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
    for t in (0.0, 3.7):
        q, qd = frame.from_base(t, x, xd)
        x2, xd2 = frame.to_base(np.array([t]), q[None], qd[None])
        assert np.allclose(x2[0], x, rtol=0, atol=1e-14)
        assert np.allclose(xd2[0], xd, rtol=0, atol=1e-14)
    t, dt = 2.0, 1e-6
    q, qd = rng.normal(size=(1, 3)), rng.normal(size=(1, 3))
    _, v = frame.to_base(np.array([t]), q[None], qd[None])
    xp, _ = frame.to_base(np.array([t + dt]), (q + qd * dt)[None], qd[None])
    xm, _ = frame.to_base(np.array([t - dt]), (q - qd * dt)[None], qd[None])
    assert np.allclose((xp - xm) / (2 * dt), v, rtol=0, atol=1e-8)
    earth, _ = frame.to_base(5.0, frame.earth_position(5.0)[None], np.zeros((1, 3)))
    assert np.allclose(earth[0], [-BASE.radius, 0.0, 0.0], rtol=0, atol=1e-6)


def test_bad_co_rotation_is_refused_by_name():
    web = reference_web(4)
    with pytest.raises(InputError, match="'co_rotating' needs frame 'orbital'"):
        web.solver("hill", co_rotating=True)
    assert web.solver("hill").co_rotation_rate is None
    assert web.solver("orbital").co_rotation_rate == web.inertial_spin_rate
    with pytest.raises(InputError, match="co_rotation_axis"):
        wm.SolverSettings(co_rotation_rate=0.5, co_rotation_axis=(0.0, 0.0, 0.0))
    with pytest.raises(InputError, match="co_rotation_rate"):
        wm.SolverSettings(co_rotation_rate=float("nan"))
    with pytest.raises(InputError, match="orbital"):
        CoRotatingFrame.about(dataclasses.replace(BASE, linear=True), [0, 0, 1], 0.5)
    web = reference_web(4)
    solver = dataclasses.replace(web.solver("inertial"), co_rotation_rate=0.5)
    with pytest.raises(InputError, match="needs frame 'orbital'"):
        wm.Simulation(web, frame="inertial", solver=solver)


def test_rigid_bodies_are_refused(orbit):
    """A rigid hub's frame torque and attitude are not written for co-rotating axes."""
    from webmbs.model.bodies import RigidBody
    from webmbs.web import WebSystem, square_web

    mesh = square_web(10.0, 4, material="dyneema", thread_diameter=1e-3)
    web = WebSystem(
        orbit,
        mesh,
        spin_rate=1.0,
        corner_masses=1.0,
        hub=RigidBody.disc(20.0, 0.5),
        hub_radius=0.5,
    )
    solver = dataclasses.replace(web.solver("orbital"), co_rotation_rate=1.0)
    with pytest.raises(InputError, match="point masses and robots only"):
        wm.Simulation(web, frame="orbital", solver=solver).run(duration=0.1)


def _run(web, solver, duration):
    sim = wm.Simulation(web, frame="orbital", solver=solver)
    built = engine.build(sim.network, sim.engine_frame, thread_law=solver.engine_thread_law)
    traj = engine.integrate(built, solver, duration)
    built.release()
    assert traj.status == "complete"
    return traj


def test_co_rotating_at_the_orbit_rate_is_the_orbital_frame():
    """At W = n the co-rotating axes are the orbital frame's: the Earth stands still and the
    far source stands for the offset origin's centrifugal load. The taut 4 x 4 web, RK44,
    0.05 spin: the two runs agree to 1e-9 m (round-off of the far source's 1e14 m lever
    arm, and its gradient, 1e-7 of the tide; measured 8e-14 m)."""
    web = reference_web(4)
    solver = web.solver("orbital", explicit=True)
    n = OrbitalFrame.for_state(*web.orbit.state(), web.orbit.mu).mean_motion
    duration = 0.05 * web.spin_period
    orbital = _run(web, solver, duration)
    co = _run(web, dataclasses.replace(solver, co_rotation_rate=n), duration)
    assert np.array_equal(orbital.time, co.time)
    assert np.abs(co.positions - orbital.positions).max() < 1e-9


def test_co_rotating_web_reproduces_the_orbital_frame_under_rk44():
    """Spinning with the web (W = its inertial rate), RK44 at the threads' step, 0.1 spin:
    the same motion as in the orbital frame. Tolerance 1e-8 m: the Earth and the far source
    are held at each step's midpoint, a second-order error on the tide (1e-5 m/s^2 here)
    over h = 7e-5 s steps; measured 7e-12 m and 4e-10 m/s."""
    web = reference_web(4)
    solver = web.solver("orbital", explicit=True)
    duration = 0.1 * web.spin_period
    orbital = _run(web, solver, duration)
    co = _run(web, dataclasses.replace(solver, co_rotation_rate=web.inertial_spin_rate), duration)
    assert np.abs(co.positions - orbital.positions).max() < 1e-8
    assert np.abs(co.velocities - orbital.velocities).max() < 1e-8


def test_co_rotating_robot_web_converges_to_the_orbital_frame_under_rk44():
    """A robot crawling from the hub toward a corner, RK44, 0.1 spin: its weight, frame
    terms and drive reaction in co-rotating coordinates give the orbital frame's motion in
    the limit of small steps. The two runs differ at first order in h (the jump of the
    crawl speed at the start is spread over one step as a force, in either frame, and acts
    on differently moving nodes): measured 4.9e-7, 2.4e-7, 1.2e-7 m at h, h/2, h/4. So the
    difference must halve with the step (0.4-0.6), and be below 1e-6 m at h."""
    web = reference_web(4)
    mesh = web.mesh
    robot = Robot("r", 0.5, graph_route(mesh, mesh.hub, mesh.corners[0]), speed=0.1)
    web = with_robots(web, [robot])
    solver = web.solver("orbital", slack=True, explicit=True)
    duration = 0.1 * web.spin_period
    diffs = []
    for step in (solver.step, solver.step / 2):
        fine = dataclasses.replace(solver, step=step)
        orbital = _run(web, fine, duration)
        co = _run(web, dataclasses.replace(fine, co_rotation_rate=web.inertial_spin_rate), duration)
        diffs.append(np.abs(co.positions - orbital.positions).max())
    assert diffs[0] < 1e-6
    assert 0.4 < diffs[1] / diffs[0] < 0.6


def test_co_rotating_implicit_run_keeps_its_jacobian():
    """The point of co-rotation: generalised-alpha on the spinning web keeps one Jacobian
    for the run instead of one per step, and is far closer to RK44 than the same solver in
    the orbital frame (whose spin phase lags by O((omega h)^2)). Measured on the 6 x 6 web
    over a quarter spin: 1 Jacobian against 100, end error 6e-7 m against 3.6e-4 m."""
    web = reference_web(6)
    explicit = web.solver("orbital", explicit=True)
    duration = 0.25 * web.spin_period
    reference = _run(web, explicit, duration)
    orbital = _run(web, web.solver("orbital", co_rotating=False), duration)
    co = _run(web, web.solver("orbital"), duration)  # co-rotating by default
    assert co.jacobians <= 3 < orbital.jacobians
    err_co = np.abs(co.positions[-1] - reference.positions[-1]).max()
    err_orbital = np.abs(orbital.positions[-1] - reference.positions[-1]).max()
    assert err_co < 0.1 * err_orbital
