"""``webmbs bench`` on both cores: a case rerun on 2 Exudyn threads, and a study
of identical-cost cases on 1 and on 2 Dask worker processes. The row keys are described in
:mod:`webmbs.bench.runner`; these functions are called from it."""

from __future__ import annotations

import dataclasses
import os
import tempfile
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

import webmbs as wm
from webmbs import engine

if TYPE_CHECKING:
    from webmbs.bench.runner import BenchCase


THREAD_KEYS = (
    "wall_1_thread_s",
    "wall_2_threads_s",
    "speedup_2_threads",
    "threads_max_position_diff_m",
    "threads_max_velocity_diff_m_s",
    "threads_identical",
    "cpu_load_1min",
)


def thread_comparison(
    case: BenchCase, sim: wm.Simulation, duration: float, single, repeat: int
) -> dict[str, Any]:
    """The same model and run on 2 Exudyn threads (``SolverSettings(threads=2)``, best of
    ``repeat``) against ``single``, the row's 1-thread trajectory: wall times, speed-up,
    and the largest difference of the end positions [m] and velocities [m/s] (0 and
    ``threads_identical`` if bit for bit the same)."""
    if sim.solver.threads != 1:
        raise wm.InputError(f"benchmark {case.name}: the row must run on 1 thread")
    solver = dataclasses.replace(sim.solver, threads=2)
    load = os.getloadavg()[0]
    best = None
    for _ in range(repeat):
        built = engine.build(
            sim.network,
            sim.engine_frame,
            tension_only=case.tension_only,
            thread_law=solver.engine_thread_law,
        )
        traj = engine.integrate(built, solver, duration)
        built.release()
        if traj.status != "complete":
            raise wm.SimulationError(f"benchmark {case.name} on 2 threads {traj.status}")
        if best is None or traj.wall_time < best.wall_time:
            best = traj
    dx = np.abs(best.positions[-1] - single.positions[-1])
    dv = np.abs(best.velocities[-1] - single.velocities[-1])
    return {
        "wall_1_thread_s": single.wall_time,
        "wall_2_threads_s": best.wall_time,
        "speedup_2_threads": single.wall_time / best.wall_time,
        "threads_max_position_diff_m": float(dx.max()),
        "threads_max_velocity_diff_m_s": float(dv.max()),
        "threads_identical": bool(
            best.steps == single.steps
            and np.array_equal(best.positions[-1], single.positions[-1])
            and np.array_equal(best.velocities[-1], single.velocities[-1])
        ),
        "cpu_load_1min": load,
    }


@dataclass(frozen=True)
class StudyBenchCase:
    """``cases`` identical-cost runs of :func:`webmbs.studies.cases.web_stability_case`
    (the reference web with ``divisions`` cells a side, one 0.5 kg robot, ``spins`` spin
    periods of RK44, :func:`webmbs.web.study.explicit_solver`) through
    :func:`webmbs.studies.run_study` on a LocalCluster of 1 and of ``workers``
    single-threaded worker processes."""

    name: str
    description: str
    cases: int = 4
    workers: int = 2
    divisions: int = 4
    spins: float = 1.0


STUDY_CASES = (
    StudyBenchCase(
        "study_4_cases_2_workers",
        "4 identical-cost web_stability_case runs (4 x 4 reference web, 25 nodes, a 0.5 kg "
        "robot, half a spin of RK44, about 4 s each) through run_study on a Dask "
        "LocalCluster of 1 and of 2 worker processes; wall_s is the 2-worker study, "
        "cluster start included",
        spins=0.5,
    ),
)

# web_stability_case's robot mass [kg]; the cases' masses are distinct (a design's values
# must be) but equal to a few 1e-6, so every case costs the same
_STUDY_ROBOT_MASS = 0.5


def _study_design(case: StudyBenchCase):
    from webmbs.studies import Parameter, grid

    masses = [_STUDY_ROBOT_MASS * (1.0 + 1e-6 * k) for k in range(case.cases)]
    return grid([Parameter("robot_mass", "kg", values=masses)])


def _study_fixed(case: StudyBenchCase) -> dict[str, Any]:
    from webmbs.web.reference import reference_mesh

    return {
        "web_mass": reference_mesh(case.divisions).total_mass,  # the reference threads
        "spin_rate": 0.5,
        "satellite_mass": 2.0,
        "divisions": case.divisions,
        "spins": case.spins,
    }


def _study_model(case: StudyBenchCase):
    """The model web_stability_case runs for the first case (for its step and size)."""
    from webmbs.model.robots import Robot, with_robots
    from webmbs.web.reference import edge_route, reference_web

    fixed = _study_fixed(case)
    web = reference_web(case.divisions, spin_rate=fixed["spin_rate"], corner_masses=2.0)
    mesh = web.mesh
    route = edge_route(mesh, case.divisions)
    robot = Robot("r0", _STUDY_ROBOT_MASS, route, speed=0.5, acceleration=0.5)
    return web, with_robots(web, [robot])


def _run_study_once(case: StudyBenchCase, workers: int):
    """Wall time [s] of one run_study of the case on ``workers`` local workers, and its
    table (in a fresh folder: nothing resumed)."""
    from webmbs.studies import run_study
    from webmbs.studies.cases import web_stability_case

    with tempfile.TemporaryDirectory(prefix="webmbs-bench-study-") as out:
        t0 = time.perf_counter()
        table = run_study(
            web_stability_case,
            _study_design(case),
            out,
            fixed=_study_fixed(case),
            n_workers=workers,
            progress=False,
        )
        wall = time.perf_counter() - t0
    failed = [r for r in table.records if not r.ok]
    if failed:
        raise wm.SimulationError(f"benchmark {case.name}: a case failed: {failed[0].error}")
    return wall, table


def _index(record) -> int:
    return record.index


def run_study_case(case: StudyBenchCase, repeat: int = 1) -> dict[str, Any]:
    """Best of ``repeat`` studies on 1 worker and on ``case.workers`` (alternating).

    Returns:
        The row: wall times (cluster start included), ``speedup_2_workers``, the mean time
        of one case in its worker (``case_wall_1_worker_s``, ``case_wall_2_workers_s``), and
        whether both gave the same metrics (``workers_identical``). The row holds every key
        of :func:`~webmbs.bench.runner.run_case`'s rows (``wall_s``: the
        ``workers``-worker study; the floor and thread comparisons None).
    """
    from webmbs.bench.runner import _rss_mb, _scipy_baseline
    from webmbs.web.study import explicit_solver

    web, model = _study_model(case)
    solver = explicit_solver(model)
    duration = case.spins * web.spin_period
    steps_per_case = max(1, int(np.ceil(duration / solver.step - 1e-9)))
    import distributed  # noqa: F401  (its import is not the first study's cost)

    import webmbs.studies.cases  # noqa: F401

    rss_before = _rss_mb()
    load = os.getloadavg()[0]
    walls, tables = _best_studies(case, repeat)
    sim_time = case.cases * steps_per_case * solver.step
    steps = case.cases * steps_per_case
    baseline = min(_scipy_baseline(sim_time) for _ in range(repeat))
    timing = {"sim_time_s": sim_time, "steps": steps, "baseline": baseline}
    out = _study_row(case, web, model, solver, walls[case.workers], timing, rss_before)
    out.update(_workers_keys(case, walls, tables))
    out["cpu_load_1min"] = load
    return out


def _best_studies(case: StudyBenchCase, repeat: int) -> tuple[dict[int, float], dict[int, Any]]:
    """The best wall time [s] of ``repeat`` studies on 1 and on ``case.workers`` workers, and
    the table of that study, by number of workers."""
    walls: dict[int, float] = {}
    tables: dict[int, Any] = {}
    for _ in range(repeat):
        for workers in (1, case.workers):
            wall, table = _run_study_once(case, workers)
            if workers not in walls or wall < walls[workers]:
                walls[workers], tables[workers] = wall, table
    return walls, tables


def _study_row(
    case: StudyBenchCase,
    web: Any,
    model: Any,
    solver: Any,
    many: float,
    timing: dict[str, float],
    rss_before: float,
) -> dict[str, Any]:
    """The keys every benchmark row has, for the study of ``many`` [s] on ``case.workers``."""
    from webmbs.bench.contact import CONTACT_KEYS
    from webmbs.bench.environment import ENVIRONMENT_KEYS
    from webmbs.bench.runner import AFTER_STARTUP_KEYS, BASELINE, _rss_mb
    from webmbs.bench.window import WINDOW_KEYS

    sim_time, steps, baseline = timing["sim_time_s"], timing["steps"], timing["baseline"]
    net = model.network()
    orbit_period = web.orbit.period
    return {
        "name": case.name,
        "description": case.description,
        "frame": "orbital",
        "method": solver.method,
        "step_s": solver.step,
        "wall_s": many,
        "build_s": None,
        "sim_time_s": sim_time,
        "steps": steps,
        "real_time_factor": sim_time / many,
        "wall_per_orbit_s": many * orbit_period / sim_time,
        "us_per_step": 1e6 * many / steps,
        f"ratio_vs_{BASELINE}": many / baseline,
        f"{BASELINE}_wall_s": baseline,
        "n_nodes": net.n_nodes,
        "nodes": net.n_nodes,
        "n_segments": net.n_segments,
        "memory_rss_mb": _rss_mb(),
        "memory_case_mb": _rss_mb() - rss_before,
        "target_wall_s": None,
        "spin_period_s": web.spin_period,
        "wall_per_spin_s": many * web.spin_period / sim_time,
        "within_target": None,
        "rk44_us_per_step": None,
        "floor_us_per_step": None,
        "step_ratio_vs_floor": None,
        "floor_note": "a study of whole runs on Dask workers: no floor comparison",
        "ratio_vs_floor": None,
        "threads": 1,
        **dict.fromkeys(THREAD_KEYS),
        **dict.fromkeys(AFTER_STARTUP_KEYS),
        **dict.fromkeys(WINDOW_KEYS),
        **dict.fromkeys(ENVIRONMENT_KEYS),
        **dict.fromkeys(CONTACT_KEYS),
    }


def _workers_keys(
    case: StudyBenchCase, walls: dict[int, float], tables: dict[int, Any]
) -> dict[str, Any]:
    """The comparison of 1 and ``case.workers`` workers: walls, speed-up, time per case."""
    one, many = walls[1], walls[case.workers]

    def metrics(table) -> str:  # repr: NaN metrics compare equal
        return repr([sorted(r.metrics.items()) for r in sorted(table.records, key=_index)])

    def case_wall(workers: int) -> float:  # mean time in the case function on a worker
        return float(np.mean([r.wall_time for r in tables[workers].records]))

    return {
        "cases": case.cases,
        "workers": case.workers,
        "wall_1_worker_s": one,
        f"wall_{case.workers}_workers_s": many,
        f"speedup_{case.workers}_workers": one / many,
        "case_wall_1_worker_s": case_wall(1),
        f"case_wall_{case.workers}_workers_s": case_wall(case.workers),
        "workers_identical": metrics(tables[1]) == metrics(tables[case.workers]),
    }


__all__ = ["STUDY_CASES", "THREAD_KEYS", "StudyBenchCase", "run_study_case", "thread_comparison"]
