"""Tension-only threads under the implicit solver: the active set (webmbs.engine.tension_law).

Sources:

- a slack thread between two free masses m that separate at v catches when it reaches its
  rest length and, being linear and undamped while taut, throws them back elastically:
  the separation rate goes from +v to -v and the largest stretch is v sqrt(mu / k),
  mu = m / 2 (a half-period of the two-mass oscillator sqrt(k / mu));
- the symbolic tension-only law under RK44 at the threads' axial step is the lumped model
  integrated to its stability limit; the slack web's implicit solver
  (``WebSystem.solver(slack=True)``: generalised-alpha, spectral radius 0, 800 steps per
  spin, threads switched by the active set) must reproduce its slow motion: the web's
  centre-of-mass offset and spin rate with four robots crawling.
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import engine
from webmbs.model.robots import Robot, with_robots
from webmbs.orbits.frames import OrbitalFrame
from webmbs.validate.case import CaseResult, Context
from webmbs.web import graph_route
from webmbs.web.reference import reference_web
from webmbs.web.stability import web_stability

MASS, STIFFNESS, REST, GAP, SPEED = 1.0, 1e4, 10.0, 0.1, 0.1  # [kg] [N/m] [m] [m] [m/s]


def snapping_pair() -> tuple[wm.PointMassNetwork, OrbitalFrame]:
    """Two 1 kg masses 9.9 m apart along-track in the Hill frame of a 500 km orbit,
    separating at 0.1 m/s on a slack 10 m thread (k = 1e4 N/m, undamped): it catches at
    t = 1 s and snaps them back."""
    orbit = wm.Orbit.circular(altitude=500e3)
    r0, v0 = orbit.state()
    frame = OrbitalFrame.for_state(r0, v0, orbit.mu, linear=True)
    half = (REST - GAP) / 2
    r, v = frame.to_inertial(
        np.array([0.0]),
        np.array([[[0.0, -half, 0.0], [0.0, half, 0.0]]]),
        np.array([[[0.0, -SPEED / 2, 0.0], [0.0, SPEED / 2, 0.0]]]),
    )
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


def snap(solver: wm.SolverSettings, duration: float = 2.0):
    """Run :func:`snapping_pair`; return times [s], thread length [m], separation rate
    [m/s] and the built system (its ``active_set`` counts the switches)."""
    net, frame = snapping_pair()
    built = engine.build(net, frame, thread_law=solver.engine_thread_law)
    traj = engine.integrate(built, solver, duration)
    chord = traj.positions[:, 1] - traj.positions[:, 0]
    length = np.linalg.norm(chord, axis=1)
    rate = np.einsum("ij,ij->i", traj.velocities[:, 1] - traj.velocities[:, 0], chord) / length
    return traj.time, length, rate, built


def _snap(ctx: Context) -> list[CaseResult]:
    solver = wm.SolverSettings(
        method="GeneralizedAlpha", step=1e-3, output_interval=1e-3, spectral_radius=0.0
    )
    _, length, rate, built = snap(solver)
    stretch = float((length - REST).max())
    expected = SPEED * np.sqrt(MASS / 2 / STIFFNESS)
    detail = (
        f"Hill frame, generalised-alpha rho = 0, h = 1 ms (h omega = 0.14), active set; "
        f"{built.active_set.switches} switches"
    )
    return [
        CaseResult(
            name="active_set_snap_rebound_speed",
            quantity="separation rate after a slack thread snaps two masses back [m/s]",
            measured=float(rate[-1]),
            reference=-SPEED,
            rel_error=abs(rate[-1] + SPEED) / SPEED,
            tolerance=5e-3,
            source="elastic rebound of a linear, undamped thread: +v before, -v after",
            tolerance_reason="generalised-alpha at spectral radius 0 damps the 141 rad/s "
            "snap oscillation and switches at step ends, both O(h): measured 1.3e-3 of the "
            "speed lost at h omega = 0.14",
            detail=detail,
        ),
        CaseResult(
            name="active_set_snap_peak_stretch",
            quantity="largest stretch of the snapping thread [m]",
            measured=stretch,
            reference=float(expected),
            rel_error=abs(stretch - expected) / expected,
            tolerance=0.02,
            source="v sqrt(mu / k): the pair's relative kinetic energy stored in the thread",
            tolerance_reason="the stretch is sampled every step, so the peak of the 22 ms snap "
            "falls between samples by up to (omega h)^2 / 8 = 2.5e-3; with the O(h) damping "
            "and switching measured 9.0e-3",
            detail=detail,
        ),
    ]


def _robots_web(ctx: Context) -> list[CaseResult]:
    web = reference_web(4)
    mesh = web.mesh
    routes = [graph_route(mesh, mesh.hub, c) for c in mesh.corners]
    model = with_robots(
        web, [Robot(f"r{k}", 0.5, routes[k], speed=0.1, acceleration=0.02) for k in range(4)]
    )
    spins = 0.25 if ctx.quick else 1.0
    runs, walls = {}, {}
    for name, solver in (
        ("implicit", web.solver("orbital", slack=True)),
        ("explicit", web.solver("orbital", slack=True, explicit=True)),
    ):
        sim = wm.Simulation(model, frame="orbital", solver=solver)
        res = sim.run(duration=spins * web.spin_period)
        runs[name] = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
        walls[name] = (res.metadata["wall_time_s"], res.metadata["steps"])
    imp, exp = runs["implicit"], runs["explicit"]
    detail = (
        f"4 x 4 reference web, four 0.5 kg robots, {spins:g} spin; implicit "
        f"{walls['implicit'][0]:.2f} s ({walls['implicit'][1]} steps) against RK44 "
        f"{walls['explicit'][0]:.2f} s ({walls['explicit'][1]} steps)"
    )
    com_i, com_e = float(imp.com_offset_in_plane.max()), float(exp.com_offset_in_plane.max())
    spin_i, spin_e = float(imp.spin_rate[-1]), float(exp.spin_rate[-1])
    return [
        CaseResult(
            name="slack_web_implicit_com_offset",
            quantity="largest in-plane CoM offset of the web from the hub [m]",
            measured=com_i,
            reference=com_e,
            rel_error=abs(com_i - com_e) / com_e,
            tolerance=0.02,
            source="RK44 at h omega_max = 1.5 with the symbolic tension-only law",
            tolerance_reason="the active set switches at step ends, a first-order error: "
            "measured 0.14 % over one spin in co-rotating coordinates (the default; 0.15 % in "
            "the orbital frame, 0.45 % over a quarter; 6 x 6 web: 0.33 % at 400, 0.15 % at "
            "800 steps per spin, halving with the step)",
            detail=detail,
        ),
        CaseResult(
            name="slack_web_implicit_spin_rate",
            quantity="spin rate at the end [rad/s]",
            measured=spin_i,
            reference=spin_e,
            rel_error=abs(spin_i - spin_e) / spin_e,
            tolerance=1e-4,
            source="RK44 at h omega_max = 1.5 with the symbolic tension-only law",
            tolerance_reason="generalised-alpha's start-up error on the velocities, O(h^2): "
            "measured 1.9e-6 at 800 steps per spin in co-rotating coordinates (the default, "
            "where the web's velocities are small); in the orbital frame 3.1e-5 (1.1e-4 at "
            "400, 7.8e-6 at 1600)",
            detail=detail,
        ),
    ]


def run(ctx: Context) -> list[CaseResult]:
    return [*_snap(ctx), *_robots_web(ctx)]
