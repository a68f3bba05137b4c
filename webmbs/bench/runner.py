"""Benchmarks: wall time, steps and real-time factor of the reference models.

Each case runs a model in Exudyn with its default integrator and reports, against a
baseline measured in the same run (scipy's DOP853 integrating the analytic planar
Lagrangian of the same dumbbell over the same simulated time):

    name, wall_s, sim_time_s, steps, real_time_factor, ratio_vs_scipy_analytic, ...

``webmbs bench --json PATH`` writes the list; the keys are a contract (add cases, never
drop one). Every row also holds ``nodes``, ``memory_rss_mb`` (the process's resident
memory after the run) and ``memory_case_mb`` (its growth over the case), and the step
comparison with the compiled floor (:mod:`webmbs.bench.numba_floor`): ``rk44_us_per_step`` (webmbs,
RK44 with the symbolic law) and ``floor_us_per_step`` at the same step over 1000 steps,
and their ratio ``step_ratio_vs_floor`` (None where the floor does not apply: rigid
bodies, motors, reels, robots; ``floor_note`` says why). Cases with an
``accuracy_window`` also get ``ratio_vs_floor``: webmbs's wall per orbit over the floor's at
its largest step that is as accurate (:func:`webmbs.bench.floor.equal_accuracy`); None elsewhere.

Both cores: every row gives the Exudyn ``threads`` its ``wall_s`` ran on (1).
Cases with ``compare_threads`` rerun the same model with ``SolverSettings(threads=2)``
(:func:`webmbs.bench.cores.thread_comparison`): ``wall_1_thread_s`` (the row's ``wall_s``),
``wall_2_threads_s``, ``speedup_2_threads`` and how far the two end states are apart
(``threads_max_position_diff_m``, ``threads_identical``); None on the other rows.
:data:`~webmbs.bench.cores.STUDY_CASES` run identical-cost cases through the study runner
(:func:`webmbs.studies.run_study`, a Dask LocalCluster) on 1 and on 2 worker processes
(:func:`~webmbs.bench.cores.run_study_case`): ``wall_1_worker_s``, ``wall_2_workers_s``,
``speedup_2_workers``.
Those rows carry every key of the other rows, with ``wall_s`` the 2-worker wall time.
``cpu_load_1min`` (the load average before the comparison) flags a busy machine, where
the speed-ups mean little.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import webmbs as wm
from webmbs import analytic, engine
from webmbs.bench.contact import capture_rows, contact_comparison
from webmbs.bench.cores import (
    STUDY_CASES,
    THREAD_KEYS,
    StudyBenchCase,
    run_study_case,
    thread_comparison,
)
from webmbs.bench.environment import ENVIRONMENT_ROWS, unperturbed_comparison
from webmbs.bench.floor import equal_accuracy, floor_comparison
from webmbs.bench.models import (
    _deploy_chain,
    _web,
    chain20,
    conducting_tether,
    dumbbell,
    mmet_spinup,
    stiff_tether,
    web_400,
)
from webmbs.bench.window import WINDOW_KEYS, window_keys, window_wall_per_spin
from webmbs.results.files import atomic_write
from webmbs.units import deg

BASELINE = "scipy_analytic"


@dataclass(frozen=True)
class BenchCase:
    """One benchmark: a model, how long it runs, and which comparisons its row gets."""

    name: str
    description: str
    build: Callable[[], wm.TetherSystem | wm.MMET]
    orbits: float
    frame: str = "orbital"
    tension_only: bool = True
    target_wall_s: float | None = None  # the wall-time target [s] (docs/design/bench.md)
    spins: float | None = None  # a web's run in its spin periods (instead of ``orbits``)
    steps: int | None = None  # a web's run as a fixed number of steps (the scaling cases)
    slack: bool = False  # a web: WebSystem.solver(slack=True) instead of its taut default
    explicit: bool = False  # a web: WebSystem.solver(explicit=True) (RK44)
    repeat: int | None = None  # fewer repeats than the run's for the long cases
    # compare with the floor at equal accuracy over this window (orbits, or spins for a web)
    accuracy_window: float | None = None
    compare_threads: bool = False  # rerun with 2 Exudyn threads (bench_cores)
    steps_per_spin: int | None = None  # a web: WebSystem.solver's steps_per_spin
    co_rotating: bool | None = None  # a web: WebSystem.solver's co_rotating (None: default)
    # a web run as ``steps``: first this many steps (a multiple of ``steps``), untimed in
    # ``us_per_step_after_startup``: the cost per step once the start-up's switches are over
    startup_steps: int = 0
    # a web run in ``spins``: time only the spins after this many (webmbs.bench.window)
    timed_after_spins: float = 0.0
    # the same web without robots, run with its taut default over the same window
    taut_build: Callable[[], Any] | None = None
    # the run's environment (webmbs.bench.environment), compared with the run without
    environment: Callable[[], Any] | None = None
    # a contact row's run (webmbs.bench.contact.CaptureRun), compared with it without contact
    contact: Any = None

    def __post_init__(self) -> None:
        if self.startup_steps and (self.steps is None or self.startup_steps % self.steps):
            raise ValueError(
                f"bench case {self.name!r}: 'startup_steps' must be a multiple of 'steps' "
                f"(got {self.startup_steps!r} and {self.steps!r})"
            )
        if self.timed_after_spins and not (
            self.spins is not None and 0 < self.timed_after_spins < self.spins
        ):
            raise ValueError(
                f"bench case {self.name!r}: 'timed_after_spins' must lie inside a run of "
                f"'spins' (got {self.timed_after_spins!r} and {self.spins!r})"
            )


def _robot_case(n: int, explicit: bool) -> BenchCase:
    """The 121-node web with ``n`` robots: 0.05 spin of RK44 at the threads' step (the cost
    of the robots' pre-step and masses), or one spin of the slack web's implicit solver."""
    if explicit:
        name, spins = f"web_121_nodes_{n}_robots_0.05_spin", 0.05
        how = "RK44 at the threads' step (robots slacken the net), 0.05 spin"
    else:
        name, spins = f"web_121_nodes_{n}_robots_1_spin", 1.0
        how = "one spin of the slack web's implicit solver (generalised-alpha, active set)"
    return BenchCase(
        name,
        f"10 x 10 web (121 nodes) with {n} crawling robots, {how}",
        lambda n=n: _web(10, n),
        0.0,
        spins=spins,
        slack=True,
        explicit=explicit,
        repeat=1,
    )


def _scaling_case(divisions: int, explicit: bool) -> BenchCase:
    """The reference web with ``divisions`` cells a side ((d + 1)^2 + 1 nodes: 101, 1025,
    10 001), spinning taut, for a fixed number of steps: the scaling of the cost per step."""
    nodes = (divisions + 1) ** 2 + 1
    steps, how = (
        (200, "RK44 at the threads' axial step")
        if explicit
        else (
            10,
            "generalised-alpha at 400 steps per spin",
        )
    )
    label = "rk44" if explicit else "implicit"
    return BenchCase(
        f"web_{nodes}_nodes_{steps}_steps_{label}",
        f"{divisions} x {divisions} reference web ({nodes} nodes) spinning taut, {how}, "
        f"{steps} steps: the scaling of the cost per step with the number of nodes",
        lambda d=divisions: _web(d, 0),
        0.0,
        steps=steps,
        explicit=explicit,
        repeat=1,
        compare_threads=True,
    )


def _steady_case(divisions: int) -> BenchCase:
    """The implicit scaling case past its start-up: 100 steps, then 100 timed ones."""
    nodes = (divisions + 1) ** 2 + 1
    return BenchCase(
        f"web_{nodes}_nodes_100_steps_implicit_after_startup",
        f"{divisions} x {divisions} reference web ({nodes} nodes) spinning taut, "
        "generalised-alpha at 400 steps per spin, steps 101-200 "
        "(us_per_step_after_startup, wall_per_orbit_after_startup_s): the cost of a long "
        "run, once the first steps' switches of threads near zero strain are over",
        lambda d=divisions: _web(d, 0),
        0.0,
        steps=100,
        startup_steps=100,
        repeat=1,
    )


CASES = (
    BenchCase(
        "dumbbell_10_orbits",
        "2-mass dumbbell, 10 orbits, orbital frame",
        dumbbell,
        10.0,
        target_wall_s=10 * 0.05,
    ),
    BenchCase(
        "dumbbell_10_orbits_inertial",
        "2-mass dumbbell, 10 orbits, inertial frame",
        dumbbell,
        10.0,
        frame="inertial",
        target_wall_s=10 * 0.05,
    ),
    BenchCase(
        "tether_100_segments_1_orbit",
        "1 km, 100 x 10 m, EA = 1e5 N, 3 g/m, 1 orbit",
        stiff_tether,
        1.0,
        target_wall_s=5.0,
        accuracy_window=0.05,
    ),
    BenchCase(
        "tether_100_segments_1_orbit_linear_springs",
        "as above with Exudyn's linear springs (no tension-only law): the cost of the "
        "symbolic tension-only function",
        stiff_tether,
        1.0,
        tension_only=False,
    ),
    *(
        BenchCase(
            f"tether_100_segments_1_orbit_{suffix}",
            f"the 100-segment tether above as a 1.2 mm aluminium wire, 1 orbit, with {what}",
            conducting_tether,
            1.0,
            environment=env,
        )
        for suffix, what, env in ENVIRONMENT_ROWS
    ),
    BenchCase(
        "chain_20_nodes_1_orbit", "20-node chain, k = 100 N/m, 1 kg nodes, 1 orbit", chain20, 1.0
    ),
    BenchCase(
        "mmet_spinup_0.1_orbit",
        "MMET with a motor, counter-inertia and eclipse switch, rigid facility, inertial "
        "frame, 0.1 orbit",
        mmet_spinup,
        0.1,
        frame="inertial",
    ),
    BenchCase(
        "deploy_5_segments_1_orbit",
        "5-segment chain paid out at l' = 0.25 n l from 1 km (x4.8 in an orbit): length "
        "drive, mass transfer and momentum loads once per step",
        lambda: _deploy_chain(True),
        1.0,
    ),
    BenchCase(
        "fixed_5_segments_1_orbit",
        "the same chain at a fixed 1 km length: the baseline of the drive's cost",
        lambda: _deploy_chain(False),
        1.0,
    ),
    BenchCase(
        "web_400_nodes_1_spin",
        "401-node square web spinning taut at its centrifugal equilibrium, orbital frame, "
        "generalised-alpha at 400 steps per spin in co-rotating coordinates (the default), "
        "one spin period (12.6 s)",
        web_400,
        0.0,
        spins=1.0,
        repeat=1,
        accuracy_window=0.25,
        compare_threads=True,
    ),
    BenchCase(
        "web_400_nodes_1_spin_orbital_frame",
        "the same run integrated in the orbital frame (co_rotating=False, a Jacobian every "
        "step): the baseline of the default's co-rotating coordinates",
        web_400,
        0.0,
        spins=1.0,
        repeat=1,
        accuracy_window=0.25,
        co_rotating=False,
    ),
    BenchCase(
        "web_400_nodes_1_orbit_100_steps_per_spin",
        "the taut 401-node web for one whole orbit (about 450 spins), co-rotating "
        "generalised-alpha at 100 steps per spin (h = 0.125 s; at 25 steps per spin the "
        "net collapsed after 4965 s, a large-step artefact)",
        web_400,
        1.0,
        repeat=1,
        accuracy_window=0.25,
        steps_per_spin=100,
    ),
    BenchCase(
        "web_400_nodes_4_robots_0.02_spin",
        "the same web with 4 robots crawling, RK44 at the threads' step with the symbolic "
        "tension-only law (the explicit reference), 0.02 spin; wall_per_spin_s extrapolates",
        lambda: web_400(4),
        0.0,
        spins=0.02,
        slack=True,
        explicit=True,
        repeat=1,
    ),
    BenchCase(
        "web_400_nodes_4_robots_1_spin",
        "the same web with 4 robots crawling, one spin with the slack web's default solver: "
        "generalised-alpha (spectral radius 0, 800 steps per spin, co-rotating) with the "
        "threads' active set (webmbs.engine.tension_law); the first spin only, so wall_per_orbit_s "
        "is a lower bound: while the robots crawl out a spin costs 10-20 times as much "
        "(python tools/web_run_cost.py --divisions 19 --robots 4 --spins 30: 1131 s)",
        lambda: web_400(4),
        0.0,
        spins=1.0,
        slack=True,
        repeat=1,
    ),
    BenchCase(
        "web_400_nodes_4_robots_1_spin_orbital_frame",
        "the same robot run integrated in the orbital frame (co_rotating=False): the "
        "baseline of the default's co-rotating coordinates",
        lambda: web_400(4),
        0.0,
        spins=1.0,
        slack=True,
        repeat=1,
        co_rotating=False,
    ),
    BenchCase(
        "web_400_nodes_4_robots_1_spin_200_steps",
        "the robot run, co-rotating, at 200 steps per spin (4 times the default's step)",
        lambda: web_400(4),
        0.0,
        spins=1.0,
        slack=True,
        repeat=1,
        steps_per_spin=200,
    ),
    BenchCase(
        "web_400_nodes_4_robots_spins_2_10",
        "the robot run (slack web's default solver) for 10 spins, timed over spins 2 to 10 "
        "while the robots crawl out (wall_per_spin_s), against the taut 401-node web's "
        "default run over the same spins in the same row (ratio_vs_taut; issue 18's goal: "
        "at most 3)",
        lambda: web_400(4),
        0.0,
        spins=10.0,
        slack=True,
        repeat=1,
        timed_after_spins=1.0,
        taut_build=web_400,
    ),
    *(_robot_case(n, explicit=True) for n in (0, 1, 4, 16)),
    *(_robot_case(n, explicit=False) for n in (0, 1, 4, 16)),
    *(_scaling_case(d, explicit) for explicit in (False, True) for d in (9, 31, 99)),
    *(_steady_case(d) for d in (9, 31, 99)),
    *capture_rows(BenchCase),
)


def _scipy_baseline(sim_time: float) -> float:
    """Wall time [s] of scipy integrating the planar Lagrangian dumbbell for ``sim_time``."""
    system = dumbbell()
    net = system.network()
    body = analytic.RigidLineBody.through_points(net.masses, net.positions, net.mu)
    y0 = analytic.circular_orbit_state(body, system.orbit.semi_major_axis, psi0=10 * deg)
    t_eval = np.linspace(0.0, sim_time, 201)
    t0 = time.perf_counter()
    analytic.integrate_planar(body, y0, t_eval, rtol=1e-10)
    return time.perf_counter() - t0


def run_case(case: BenchCase, repeat: int = 3) -> dict[str, Any]:
    """Best of ``repeat`` runs of one case, with the scipy baseline of the same duration.

    Returns:
        The case's row (the keys are described in this module's docstring).
    """
    sim, duration, spin_period = _simulation(case)
    repeat = repeat if case.repeat is None else min(repeat, case.repeat)
    rss_before = _rss_mb()
    build_s, traj = _best_run(case, sim, duration, repeat)
    baseline = min(_scipy_baseline(duration) for _ in range(repeat))
    out = _row(case, sim, traj, build_s, baseline, spin_period, rss_before)
    out.update(after_startup(case, traj, sim.orbit_period, spin_period))
    out.update(dict.fromkeys(WINDOW_KEYS))
    if case.timed_after_spins:
        out.update(spin_window(case, traj, duration, spin_period))
    out.update(floor_comparison(sim))
    out["ratio_vs_floor"] = None  # measured for the cases with an accuracy window
    if case.accuracy_window is not None and out["step_ratio_vs_floor"] is not None:
        period = sim.orbit_period if spin_period is None else spin_period
        out.update(equal_accuracy(sim, case.accuracy_window * period, out["wall_per_orbit_s"]))
    out["threads"] = sim.solver.threads
    out.update(
        unperturbed_comparison(
            case, sim, traj.wall_time, lambda p: _best_run(case, p, duration, repeat)[1].wall_time
        )
    )
    out.update(
        contact_comparison(case, sim, traj, lambda p: _best_run(case, p, duration, repeat)[1])
    )
    out.update(dict.fromkeys(THREAD_KEYS))
    if case.compare_threads:
        out.update(thread_comparison(case, sim, duration, traj, repeat))
    return out


def _simulation(case: BenchCase) -> tuple[wm.Simulation, float, float | None]:
    """The case's simulation, its duration [s] and its spin period [s] (None: a tether).

    A tether runs with its default solver for ``orbits``; a web with its own solver for
    ``steps`` steps, ``spins`` spin periods or ``orbits``.
    """
    if case.contact is not None:  # a contact row: its own simulation and duration
        return case.contact.simulation(), case.contact.duration, None
    model = case.build()
    is_web = case.spins is not None or case.steps is not None or case.steps_per_spin is not None
    if not is_web:  # a tether: default solver, orbits
        env = None if case.environment is None else case.environment()
        sim = wm.Simulation(model, frame=case.frame, environment=env)
        return sim, case.orbits * sim.orbit_period, None
    spin_period = model.spin_period
    solver = model.solver(
        case.frame,
        case.steps_per_spin,
        slack=case.slack,
        explicit=case.explicit,
        co_rotating=case.co_rotating,
    )
    if case.steps is not None:  # a sample every ``steps`` steps
        solver = dataclasses.replace(solver, output_interval=case.steps * solver.step)
    sim = wm.Simulation(model, frame=case.frame, solver=solver)
    if case.steps is not None:
        duration = (case.startup_steps + case.steps) * solver.step
    elif case.spins is not None:
        duration = case.spins * spin_period
    else:
        duration = case.orbits * sim.orbit_period
    return sim, duration, spin_period


def spin_window(
    case: BenchCase, traj: engine.Trajectory, duration: float, spin_period: float
) -> dict[str, Any]:
    """The window keys of a ``timed_after_spins`` case (:mod:`webmbs.bench.window`),
    running its taut baseline over the same ``duration`` [s] if it has one."""
    first = case.timed_after_spins
    wall = window_wall_per_spin(traj, spin_period, first)
    taut = None
    if case.taut_build is not None:
        model = case.taut_build()
        sim = wm.Simulation(model, frame=case.frame, solver=model.solver(case.frame))
        _, taut_traj = _best_run(case, sim, duration, 1)
        taut = window_wall_per_spin(taut_traj, spin_period, first)
    return window_keys(first, float(traj.time[-1]), spin_period, wall, taut)


def _best_run(
    case: BenchCase, sim: wm.Simulation, duration: float, repeat: int
) -> tuple[float, engine.Trajectory]:
    """The build time [s] and the trajectory of the fastest of ``repeat`` runs."""
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        built = engine.build(
            sim.network,
            sim.engine_frame,
            tension_only=case.tension_only,
            thread_law=sim.solver.engine_thread_law,
            environment=sim.environment_forces,
            contact=sim.contact,
        )
        build_s = time.perf_counter() - t0
        traj = engine.integrate(built, sim.solver, duration)
        built.release()
        if traj.status != "complete":
            raise wm.SimulationError(f"benchmark {case.name} {traj.status}")
        if best is None or traj.wall_time < best[1].wall_time:
            best = (build_s, traj)
    return best


def _row(
    case: BenchCase,
    sim: wm.Simulation,
    traj: engine.Trajectory,
    build_s: float,
    baseline: float,
    spin_period: float | None,
    rss_before: float,
) -> dict[str, Any]:
    """The row's timing, size and memory keys, and its target."""
    sim_time = float(traj.time[-1])
    out = {
        "name": case.name,
        "description": case.description,
        "frame": case.frame,
        "method": sim.solver.method,
        "step_s": sim.solver.step,
        "wall_s": traj.wall_time,
        "build_s": build_s,
        "sim_time_s": sim_time,
        "steps": traj.steps,
        "real_time_factor": sim_time / traj.wall_time,
        "wall_per_orbit_s": traj.wall_time * sim.orbit_period / sim_time,
        "us_per_step": 1e6 * traj.wall_time / max(traj.steps, 1),
        f"ratio_vs_{BASELINE}": traj.wall_time / baseline,
        f"{BASELINE}_wall_s": baseline,
        "n_nodes": sim.network.n_nodes,
        "nodes": sim.network.n_nodes,
        "n_segments": sim.network.n_segments,
        # the process's resident memory after the run (the last Exudyn system is still
        # held), and how much it grew over this case's builds and runs
        "memory_rss_mb": _rss_mb(),
        "memory_case_mb": _rss_mb() - rss_before,
        "target_wall_s": case.target_wall_s,
        "spin_period_s": spin_period,
        "wall_per_spin_s": None if spin_period is None else traj.wall_time * spin_period / sim_time,
    }
    out["within_target"] = (
        None if case.target_wall_s is None else traj.wall_time <= case.target_wall_s
    )
    return out


AFTER_STARTUP_KEYS = (
    "us_per_step_after_startup",
    "wall_per_orbit_after_startup_s",
    "wall_per_spin_after_startup_s",
)


def after_startup(
    case: BenchCase, traj: engine.Trajectory, orbit_period: float, spin_period: float | None
) -> dict[str, float | None]:
    """The cost of the last ``case.steps`` steps of a run with ``startup_steps`` before them:
    per nominal step [us], and that cost times an orbit's and a spin's steps [s]; None for
    the other cases."""
    if not case.startup_steps or len(traj.sample_wall_times) < 3:
        return dict.fromkeys(AFTER_STARTUP_KEYS)
    per_step = float(traj.sample_wall_times[-1] - traj.sample_wall_times[-2]) / case.steps
    step = float(traj.time[-1] - traj.time[-2]) / case.steps
    return dict(
        zip(
            AFTER_STARTUP_KEYS,
            (
                1e6 * per_step,
                per_step * orbit_period / step,
                None if spin_period is None else per_step * spin_period / step,
            ),
            strict=True,
        )
    )


def _rss_mb() -> float:
    """Resident memory of this process [MB]."""
    import psutil

    return psutil.Process().memory_info().rss / 2**20


def run_all(
    names: list[str] | None = None, repeat: int = 3, progress=print
) -> list[dict[str, Any]]:
    """Run every case (or those whose name contains one of ``names``), one line each.

    Args:
        names: Parts of case names to run (None: all).
        repeat: Best of this many runs (a case may allow fewer).
        progress: Called with each case's one-line summary (None: quiet).

    Returns:
        The rows, in the order of :data:`CASES` then the study cases.
    """
    rows = []
    for case in (*CASES, *STUDY_CASES):
        if names and not any(n in case.name for n in names):
            continue
        if isinstance(case, StudyBenchCase):
            row = run_study_case(case, 1)  # one study on each: about 30 s
        else:
            row = run_case(case, repeat)
        rows.append(row)
        if progress:
            progress(
                f"{row['name']:<46} wall {row['wall_s']:8.3f} s  steps {row['steps']:>8d}  "
                f"RTF {row['real_time_factor']:10.0f}  x scipy {row[f'ratio_vs_{BASELINE}']:7.2f}  "
                f"({row['method']}, h = {row['step_s']:.3g} s){_cores_note(row)}"
            )
    return rows


def _cores_note(row: dict[str, Any]) -> str:
    """The progress line's speed-up on 2 threads or 2 workers, if measured."""
    if row.get("speedup_2_threads") is not None:
        return f"  2 threads x{row['speedup_2_threads']:.2f}"
    if row.get("speedup_2_workers") is not None:
        return f"  2 workers x{row['speedup_2_workers']:.2f}"
    return ""


def write_json(rows: list[dict[str, Any]], path: Path) -> Path:
    """Write the rows as a JSON list to ``path`` (atomically); the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, lambda fh: fh.write(json.dumps(rows, indent=2)), mode="w")
    return path
