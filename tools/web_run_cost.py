"""Where a long web run's time goes: wall time and thread switches spin by spin.

A benchmark row times a short window (one spin, ten steps) and scales it to an orbit; that
holds only if the window is typical. This runs the reference web
(:func:`webmbs.web.reference.reference_web`) with its default solver for many spins and
prints, for every spin period, the wall time and how many threads its active set switched
(:attr:`webmbs.engine.Trajectory.sample_wall_times`, ``sample_switches``).

python tools/web_run_cost.py --divisions 19 --robots 4 --spins 30      (about 20 min)
python tools/web_run_cost.py --divisions 99 --steps-per-spin 100 --samples-per-spin 4 --orbits 1
python tools/web_run_cost.py --divisions 10 --robots 4 --spins 10 --switch-iterations 3
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np

import webmbs as wm
from webmbs import engine
from webmbs.bench.models import _web
from webmbs.results.files import atomic_write


def per_spin(traj: engine.Trajectory, spin_period: float) -> list[dict[str, float]]:
    """Wall time [s] and thread switches of every spin period of ``traj``."""
    edges = np.arange(0.0, traj.time[-1] + 0.5 * spin_period, spin_period)
    rows = []
    for k in range(len(edges) - 1):
        first = int(np.searchsorted(traj.time, edges[k] - 1e-9))
        last = int(np.searchsorted(traj.time, edges[k + 1] - 1e-9))
        last = min(last, len(traj.time) - 1)
        if last <= first:
            continue
        row = {
            "spin": k,
            "wall_s": float(traj.sample_wall_times[last] - traj.sample_wall_times[first]),
        }
        if traj.sample_switches is not None:
            row["switches"] = int(traj.sample_switches[last] - traj.sample_switches[first])
        rows.append(row)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--divisions", type=int, default=19, help="cells a side (19: 401 nodes)")
    parser.add_argument("--robots", type=int, default=0, help="robots crawling hub -> corners")
    parser.add_argument("--steps-per-spin", type=int, default=None, help="solver default")
    parser.add_argument("--spins", type=float, default=None)
    parser.add_argument("--orbits", type=float, default=None)
    parser.add_argument("--samples-per-spin", type=int, default=100, help="stored samples")
    parser.add_argument("--switch-iterations", type=int, default=None, help="solver default")
    parser.add_argument("--newton-tolerance", type=float, default=None, help="relative")
    parser.add_argument("--json", type=Path, default=None, help="write the figures here")
    args = parser.parse_args()
    if (args.spins is None) == (args.orbits is None):
        parser.error("give one of --spins and --orbits")
    model = _web(args.divisions, args.robots)
    solver = model.solver(
        "orbital",
        args.steps_per_spin,
        slack=bool(args.robots),
        samples_per_spin=args.samples_per_spin,
    )
    if args.switch_iterations is not None:
        solver = dataclasses.replace(solver, switch_iterations=args.switch_iterations)
    if args.newton_tolerance is not None:
        solver = dataclasses.replace(solver, newton_relative_tolerance=args.newton_tolerance)
    sim = wm.Simulation(model, frame="orbital", solver=solver)
    duration = (
        args.spins * model.spin_period if args.spins is not None else args.orbits * sim.orbit_period
    )
    t0 = time.perf_counter()
    built = engine.build(sim.network, sim.engine_frame, thread_law=solver.engine_thread_law)
    build_s = time.perf_counter() - t0
    traj = engine.integrate(built, solver, duration)
    built.release()
    spins = per_spin(traj, model.spin_period)
    for row in spins:
        print(row)
    summary = {
        "nodes": sim.network.n_nodes,
        "robots": args.robots,
        "method": solver.method,
        "step_s": solver.step,
        "co_rotating": solver.co_rotation_rate is not None,
        "build_s": build_s,
        "wall_s": traj.wall_time,
        "sim_time_s": float(traj.time[-1]),
        "wall_per_orbit_s": traj.wall_time * sim.orbit_period / float(traj.time[-1]),
        "steps": traj.steps,
        "jacobians": traj.jacobians,
        "newton_iterations": traj.newton_iterations,
        "status": traj.status,
        "node_0_end_position_m": traj.positions[-1][0].tolist(),
        "spin_period_s": model.spin_period,
    }
    print(summary)
    if args.json is not None:
        text = json.dumps({**summary, "per_spin": spins}, indent=1)
        atomic_write(args.json, lambda f: f.write(text), mode="w")


if __name__ == "__main__":
    main()
