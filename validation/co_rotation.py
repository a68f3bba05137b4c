"""Co-rotating engine coordinates (webmbs.orbits.frames.CoRotatingFrame): a web's default implicit
solver, integrating in axes that turn with the web, against tight explicit references.

Sources:

- the same lumped model (point masses, tension-only threads, exact gravity, the orbital
  frame's terms) integrated by the compiled floor's classic RK4 at a quarter of its
  stability step (``webmbs.bench.numba_floor``; RK4's error falls as h^4, 256 times below its own at
  the stability step): the taut reference web after a quarter spin;
- the symbolic tension-only law under RK44 at the threads' step (the explicit reference of
  ``slack_threads``): the 10 x 10 web with four robots crawling from the hub, after half a
  spin.

Each case also runs the same solver in the orbital frame (``co_rotating=False``, the default
before issue 7) and reports its error and wall time in the detail.
"""

from __future__ import annotations

import numpy as np

import webmbs as wm
from webmbs import engine
from webmbs.bench.numba_floor import FloorModel, floor_integrate
from webmbs.model.robots import Robot, with_robots
from webmbs.validate.case import CaseResult, Context
from webmbs.web import graph_route
from webmbs.web.reference import reference_web

ENGINE = "webmbs.engine with CoRotatingFrame (WebSystem.solver's default)"


def _end(web, solver, duration: float) -> tuple[np.ndarray, float]:
    """End positions in the orbital frame [m] and the wall time [s] of one run."""
    sim = wm.Simulation(web, frame="orbital", solver=solver)
    built = engine.build(sim.network, sim.engine_frame, thread_law=solver.engine_thread_law)
    traj = engine.integrate(built, solver, duration)
    built.release()
    if traj.status != "complete":
        raise wm.SimulationError(f"co-rotation validation run {traj.status}")
    return traj.positions[-1], traj.wall_time


def _taut(ctx: Context) -> list[CaseResult]:
    divisions = 6 if ctx.quick else 19
    web = reference_web(divisions)
    co_solver = web.solver("orbital")
    duration = round(0.25 * web.spin_period / co_solver.step) * co_solver.step
    sim = wm.Simulation(web, frame="orbital", solver=co_solver)
    omega = sim.network.highest_axial_frequency()
    n_floor = int(np.ceil(duration / (2.8 / omega / 4.0)))  # ends exactly at `duration`
    reference = floor_integrate(FloorModel.from_simulation(sim), duration / n_floor, n_floor)
    reference = reference.positions[-1]
    co, co_wall = _end(web, co_solver, duration)
    orbital, orbital_wall = _end(web, web.solver("orbital", co_rotating=False), duration)
    size = float(np.abs(reference).max())
    err_co = float(np.abs(co - reference).max())
    err_orbital = float(np.abs(orbital - reference).max())
    return [
        CaseResult(
            name="co_rotating_taut_web_position_error",
            quantity="largest node position error after a quarter spin, over the web's "
            "half-width [-]",
            measured=err_co,
            reference=0.0,
            rel_error=err_co / size,
            tolerance=1e-6,
            source="compiled floor, classic RK4 at a quarter of its stability step, the same "
            "lumped model in the orbital frame",
            tolerance_reason="the web stands still in co-rotating axes, so generalised-alpha's "
            "O(h^2) error acts only on its slow tidal and elastic motion: measured 6e-8 of "
            "the half-width (6e-7 m) on the 401-node web at 400 steps per spin; 1e-6 leaves "
            "x16 for the quick 6 x 6 web and the start-up transient",
            detail=f"{sim.network.n_nodes} nodes, generalised-alpha at 400 steps per spin; "
            f"co-rotating {err_co:.2e} m in {co_wall:.2f} s, the orbital frame "
            f"{err_orbital:.2e} m in {orbital_wall:.2f} s",
            unit="m",
        )
    ]


def _robots(ctx: Context) -> list[CaseResult]:
    divisions, spins = (4, 0.25) if ctx.quick else (10, 0.5)
    web = reference_web(divisions)
    mesh = web.mesh
    routes = [graph_route(mesh, mesh.hub, c) for c in mesh.corners]
    web = with_robots(
        web, [Robot(f"r{k}", 0.5, routes[k], speed=0.1, acceleration=0.02) for k in range(4)]
    )
    co_solver = web.solver("orbital", slack=True)
    duration = round(spins * web.spin_period / co_solver.step) * co_solver.step
    explicit = web.solver("orbital", slack=True, explicit=True)
    reference, rk_wall = _end(web, explicit, duration)
    co, co_wall = _end(web, co_solver, duration)
    orbital, orbital_wall = _end(
        web, web.solver("orbital", slack=True, co_rotating=False), duration
    )
    size = float(np.abs(reference).max())
    err_co = float(np.abs(co - reference).max())
    err_orbital = float(np.abs(orbital - reference).max())
    return [
        CaseResult(
            name="co_rotating_robot_web_position_error",
            quantity=f"largest node position error after {spins:g} spin with four robots "
            "crawling, over the web's half-width [-]",
            measured=err_co,
            reference=0.0,
            rel_error=err_co / size,
            tolerance=1e-4,
            source="RK44 at h omega_max = 1.5 with the symbolic tension-only law",
            tolerance_reason="the active set switches threads at step ends, a first-order "
            "error (slack_threads), and the robots' loads are held over a step: measured "
            "1.2e-4 m (1.2e-5 of the half-width) on the 10 x 10 web over half a spin at 800 "
            "steps per spin, where the orbital frame errs by 1.7e-3 m; 1e-4 leaves x8",
            detail=f"{web.network().n_nodes} nodes, four 0.5 kg robots; co-rotating "
            f"{err_co:.2e} m in {co_wall:.2f} s, the orbital frame {err_orbital:.2e} m in "
            f"{orbital_wall:.2f} s, RK44 {rk_wall:.1f} s",
            unit="m",
        )
    ]


def run(ctx: Context) -> list[CaseResult]:
    return [*_taut(ctx), *_robots(ctx)]
