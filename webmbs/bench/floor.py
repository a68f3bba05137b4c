"""``webmbs bench`` against the compiled floor (:mod:`webmbs.bench.numba_floor`): the
cost per RK44 step of webmbs and of the floor at the same step, and the wall time per orbit of
both at equal accuracy. The row keys are described in :mod:`webmbs.bench.runner`, which calls
these."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import engine
from webmbs.solver import AXIAL_STEP_FACTOR

FLOOR_STEPS = 1000  # RK44 steps of webmbs and of the compiled floor in the step comparison
FLOOR_NODE_STEPS = 400_000  # ... at most this many node-steps (50 steps at 10 000 nodes)


def floor_comparison(sim: wm.Simulation) -> dict[str, Any]:
    """Cost per step of webmbs's RK44 (symbolic law) and of the compiled floor
    (:mod:`webmbs.bench.numba_floor`), same step and model; Nones where the floor does not apply
    (rigid bodies, motors, reels, robots) or numba is missing, with the reason."""
    from webmbs.bench.numba_floor import FloorModel, floor_cost_per_step

    none = {"rk44_us_per_step": None, "floor_us_per_step": None, "step_ratio_vs_floor": None}
    try:
        floor = FloorModel.from_simulation(sim)
    except wm.InputError as exc:
        return {**none, "floor_note": str(exc)}
    if sim.solver.method == "RK44":
        step = sim.solver.step
    else:  # the axial step of the default explicit solver
        step = AXIAL_STEP_FACTOR / sim.network.highest_axial_frequency()
    n_steps = max(50, min(FLOOR_STEPS, FLOOR_NODE_STEPS // sim.network.n_nodes))
    try:
        floor_us = floor_cost_per_step(floor, step, n_steps)
    except ImportError as exc:
        return {**none, "floor_note": f"numba is not installed ({exc})"}
    settings = wm.SolverSettings(
        method="RK44", step=step, output_interval=n_steps * step, thread_law="symbolic"
    )
    built = engine.build(sim.network, sim.frame, thread_law="symbolic")
    traj = engine.integrate(built, settings, n_steps * step)
    built.release()
    rk44_us = 1e6 * traj.wall_time / max(traj.steps, 1)
    return {
        "rk44_us_per_step": rk44_us,
        "floor_us_per_step": floor_us,
        "step_ratio_vs_floor": rk44_us / floor_us,
        "floor_note": f"RK44 at h = {step:.3g} s, {n_steps} steps, symbolic law",
    }


FLOOR_STEP_FACTORS = (1.0, 1.5, 2.0, 2.4, 2.8, 3.2, 3.6, 4.0, 5.0, 6.0)  # h omega_max tried


def equal_accuracy(sim: wm.Simulation, window: float, wall_per_orbit: float) -> dict[str, Any]:
    """``ratio_vs_floor``: webmbs's wall time per orbit with its default settings over the
    floor's at the largest step whose error is no larger than webmbs's.

    Both run ``window`` [s] (a whole number of webmbs steps) from the same state; the
    error is the largest node position error at its end [m] against the floor at a
    quarter of its RK4 stability step (2.8 / omega_max / 4: RK4's error falls as h^4, so
    256 times below the floor's own at 2.8 / omega_max). The floor tries
    ``FLOOR_STEP_FACTORS / omega_max`` and keeps the largest step that is stable and at
    least as accurate as webmbs; its wall per orbit is its cost per step times the steps
    of an orbit."""
    from webmbs.bench.numba_floor import FloorModel, floor_cost_per_step, floor_integrate

    solver = sim.solver
    window = max(1, round(window / solver.step)) * solver.step
    omega = sim.network.highest_axial_frequency()
    floor = FloorModel.from_simulation(sim)

    def floor_end(step: float) -> tuple[np.ndarray, float]:
        n = int(np.ceil(window / step - 1e-9))
        return floor_integrate(floor, window / n, n).positions[-1], window / n

    once = dataclasses.replace(solver, output_interval=window)
    built = engine.build(sim.network, sim.engine_frame, thread_law=once.engine_thread_law)
    mine = engine.integrate(built, once, window).positions[-1]
    built.release()
    reference, _ = floor_end(2.8 / omega / 4.0)
    error = float(np.abs(mine - reference).max())
    best = None
    for factor in FLOOR_STEP_FACTORS:
        end, step = floor_end(factor / omega)
        floor_error = float(np.abs(end - reference).max())
        if np.isfinite(floor_error) and floor_error <= error:
            best = (step, floor_error)
    if best is None:
        return {"ratio_vs_floor": None, "floor_note": "the floor never reached webmbs's error"}
    step, floor_error = best
    floor_per_orbit = (
        1e-6 * floor_cost_per_step(floor, step, FLOOR_STEPS) * (sim.orbit_period / step)
    )
    return {
        "ratio_vs_floor": wall_per_orbit / floor_per_orbit,
        "floor_step_s": step,
        "floor_wall_per_orbit_s": floor_per_orbit,
        "accuracy_window_s": window,
        "webmbs_error_m": error,
        "floor_error_m": floor_error,
    }


__all__ = [
    "FLOOR_NODE_STEPS",
    "FLOOR_STEPS",
    "FLOOR_STEP_FACTORS",
    "equal_accuracy",
    "floor_comparison",
]
