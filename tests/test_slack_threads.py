"""Tension-only threads under generalised-alpha: the active set (webmbs.engine.slack)
against the symbolic law under RK44, on a snapping thread and on a web with robots."""

from __future__ import annotations

import numpy as np
import pytest

import webmbs as wm
from webmbs import engine
from webmbs.errors import InputError
from webmbs.frames import OrbitalFrame
from webmbs.model.robots import Robot, with_robots
from webmbs.web import graph_route
from webmbs.web.reference import reference_web
from webmbs.web.stability import web_stability

MASS, STIFFNESS, REST, GAP, SPEED = 1.0, 1e4, 10.0, 0.1, 0.1  # [kg] [N/m] [m] [m] [m/s]


def _snapping_pair(orbit: wm.Orbit) -> tuple[wm.PointMassNetwork, OrbitalFrame]:
    """Two 1 kg masses 9.9 m apart along-track in the Hill frame, separating at 0.1 m/s
    on a slack 10 m thread (k = 1e4 N/m): it catches at t = 1 s and snaps them back."""
    r0, v0 = orbit.state()
    frame = OrbitalFrame.for_state(r0, v0, orbit.mu, linear=True)
    half = (REST - GAP) / 2
    x = np.array([[[0.0, -half, 0.0], [0.0, half, 0.0]]])
    xd = np.array([[[0.0, -SPEED / 2, 0.0], [0.0, SPEED / 2, 0.0]]])
    r, v = frame.to_inertial(np.array([0.0]), x, xd)
    net = wm.PointMassNetwork(
        masses=np.full(2, MASS),
        positions=r[0],
        velocities=v[0],
        segments=np.array([[0, 1]]),
        rest_lengths=np.array([REST]),
        stiffness=np.array([STIFFNESS]),
        damping=np.zeros(1),
        areas=np.full(1, np.nan),
        strengths=np.full(1, np.nan),
        mu=orbit.mu,
    )
    return net, frame


def _snap(orbit: wm.Orbit, solver: wm.SolverSettings):
    net, frame = _snapping_pair(orbit)
    built = engine.build(net, frame, thread_law=solver.engine_thread_law)
    traj = engine.integrate(built, solver, 2.0)
    chord = traj.positions[:, 1] - traj.positions[:, 0]
    length = np.linalg.norm(chord, axis=1)
    rate = np.einsum("ij,ij->i", traj.velocities[:, 1] - traj.velocities[:, 0], chord) / length
    return traj.time, length, rate, built


def test_active_set_snap_matches_an_elastic_rebound(orbit):
    """A slack thread carries nothing until it is stretched, then snaps the pair back.

    Analytic (elastic, undamped): the separation rate stays +0.1 m/s until the catch at
    t = 1 s and is -0.1 m/s after the snap (0.022 s); the largest stretch is
    v sqrt(mu / k) = 0.71 mm. Generalised-alpha at spectral radius 0 and h = 1 ms
    (h omega = 0.14) keeps 99.87 % of the speed (measured; its high-frequency damping
    and the step-boundary switching are both O(h)); 0.5 % is the tolerance. Before the
    catch no force acts but the Hill frame's Coriolis term, which turns the separating
    pair a little (2e-7 m/s off the rate by t = 0.95 s, measured): 1e-6 m/s there.
    """
    solver = wm.SolverSettings(
        method="GeneralizedAlpha", step=1e-3, output_interval=0.01, spectral_radius=0.0
    )
    assert solver.engine_thread_law == "active_set"
    t, length, rate, built = _snap(orbit, solver)
    before, after = t < 0.95, t > 1.1
    assert np.allclose(rate[before], SPEED, rtol=0, atol=1e-6)
    assert rate[after] == pytest.approx(-SPEED, rel=5e-3)
    assert np.all(np.abs(rate[after]) <= SPEED * (1 + 1e-9))  # the scheme only dissipates
    assert np.all(length[after] < REST)  # slack again once it has snapped back
    assert (length - REST).max() == pytest.approx(SPEED * np.sqrt(MASS / 2 / STIFFNESS), rel=0.1)
    assert built.active_set.switches == 3  # off at the start, on at the catch, off again


def test_active_set_agrees_with_symbolic_law_under_rk44(orbit):
    """The same snap with the symbolic law under RK44 at h = 0.1 ms (h omega = 0.014):
    the two end states agree to 0.2 % of the speed (the active set's O(h) error above)."""
    ga = wm.SolverSettings(
        method="GeneralizedAlpha", step=1e-3, output_interval=0.01, spectral_radius=0.0
    )
    rk = wm.SolverSettings(method="RK44", step=1e-4, output_interval=0.01)
    assert rk.engine_thread_law == "symbolic"
    _, length_ga, rate_ga, _ = _snap(orbit, ga)
    _, length_rk, rate_rk, _ = _snap(orbit, rk)
    assert rate_ga[-1] == pytest.approx(rate_rk[-1], rel=2e-3)
    assert length_ga[-1] == pytest.approx(length_rk[-1], abs=2e-3 * SPEED * 1.0)


def test_active_set_web_with_robots_matches_rk44():
    """A 4 x 4 reference web with four 0.5 kg robots over a quarter spin: the implicit
    slack solver (WebSystem.solver(slack=True): generalised-alpha, spectral radius 0,
    800 steps per spin, active set) against RK44 at h omega_max = 1.5 with the symbolic
    law. Measured: spin rate 3.1e-5 apart (the implicit scheme's O(h^2) start-up error,
    1.1e-4 at 400 steps per spin), peak tension 1.7e-5, CoM offset 0.45 % (first order
    in the step, from the switching). Tolerances: 1e-4, 1e-4 and 3 %.
    """
    web = reference_web(4)
    mesh = web.mesh
    routes = [graph_route(mesh, mesh.hub, c) for c in mesh.corners]
    model = with_robots(
        web, [Robot(f"r{k}", 0.5, routes[k], speed=0.1, acceleration=0.02) for k in range(4)]
    )
    runs = {}
    for name, solver in (
        ("implicit", web.solver("orbital", slack=True)),
        ("explicit", web.solver("orbital", slack=True, explicit=True)),
    ):
        sim = wm.Simulation(model, frame="orbital", solver=solver)
        res = sim.run(duration=0.25 * web.spin_period)
        runs[name] = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
    imp, exp = runs["implicit"], runs["explicit"]
    assert imp.spin_rate[-1] == pytest.approx(exp.spin_rate[-1], rel=1e-4)
    assert imp.peak_tension.max() == pytest.approx(exp.peak_tension.max(), rel=1e-4)
    assert imp.com_offset_in_plane.max() == pytest.approx(exp.com_offset_in_plane.max(), rel=0.03)


def test_active_set_needs_an_implicit_solver():
    with pytest.raises(InputError, match="'thread_law' 'active_set' needs method"):
        wm.SolverSettings(method="RK44", thread_law="active_set")
    with pytest.raises(InputError, match="thread_law"):
        wm.SolverSettings(thread_law="clipped")
