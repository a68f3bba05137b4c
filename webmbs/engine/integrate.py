"""Run an assembled Exudyn system in chunks, sampling its state between them.

The solver is initialised once and advanced with ``SolveSteps`` to every output time, which
is a whole number of steps; between chunks the state is read from Exudyn (no sensors, no
Python in the time loop) and handed to a monitor that may stop the run (divergence, a
broken tether, a crash into the Earth). A stopped or failed run returns what it computed so
far, with a status sentence.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu
from webmbs.engine.builder import BuiltSystem
from webmbs.engine.callbacks import CallbackError
from webmbs.engine.checks import (
    Breaker,
    Monitor,
    RunState,
    explicit_watch,
    in_step_sampler,
    solver_failed,
)
from webmbs.engine.cuts import cut_hook
from webmbs.engine.recorder import Recorder, read_sample
from webmbs.engine.sample_memory import check_sample_memory
from webmbs.errors import SimulationError
from webmbs.solver import SolverSettings


@dataclass(frozen=True)
class Trajectory:
    """Sampled states in the frame's coordinates (co-rotating engine coordinates are
    converted to their base frame's, :class:`webmbs.orbits.frames.CoRotatingFrame`).

    Attributes:
        time: sample times [s], shape (nt,).
        positions: node positions in frame coordinates [m], shape (nt, n, 3).
        velocities: node velocities relative to the frame [m/s], shape (nt, n, 3).
        steps: time steps taken.
        newton_iterations: Newton iterations (implicit solver; 0 for explicit).
        jacobians: Newton Jacobians computed and factorised (implicit solver).
        wall_time: wall-clock time of the integration [s].
        status: ``"complete"`` or why the run stopped.
        diverged: True if it stopped because the state blew up (non-finite, or a monitor's
            divergence check).
        bodies: rigid-body samples: ``position``, ``velocity`` (nt, b, 3), ``rotation``
            (nt, b, 3, 3) body-to-frame, ``angular_velocity`` (nt, b, 3) in frame axes.
        torques: per motor, ``torque`` [N m] and ``stator_rate`` [rad/s], shape (nt, k).
        cut_times: time [s] of every segment cut that happened, by name.
        drives: per length drive (by name), ``length`` [m], ``rate`` [m/s],
            ``acceleration`` [m/s^2], ``exit_tension`` [N] and ``reel_force`` [N], (nt,).
        masses: node masses [kg] read back from Exudyn at every sample, (nt, n) (only
            with drives; constant otherwise).
        body_masses: rigid-body masses [kg] at every sample, (nt, b) (only with drives).
        sample_wall_times: wall-clock time since the integration started at every sample
            [s], (nt,): where a long run's time went (a start-up transient, a slack phase).
        sample_switches: the threads' active set (:mod:`webmbs.engine.slack`): threads
            switched since the start, at every sample, (nt,); None without an active set.
        failure: the :class:`~webmbs.engine.callbacks.CallbackError` that stopped the
            run (a user law raised or returned NaN), or None.
        interrupted: True if a KeyboardInterrupt (Ctrl-C, or SIGTERM made one) stopped it.
    """

    time: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    steps: int
    newton_iterations: int
    wall_time: float
    status: str
    diverged: bool = False
    bodies: dict[str, np.ndarray] = field(default_factory=dict)
    torques: dict[str, np.ndarray] = field(default_factory=dict)
    cut_times: dict[str, float] = field(default_factory=dict)
    drives: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    masses: np.ndarray | None = None
    body_masses: np.ndarray | None = None
    jacobians: int = 0
    sample_wall_times: np.ndarray | None = None
    sample_switches: np.ndarray | None = None
    failure: BaseException | None = None
    interrupted: bool = False


def _settings(
    solver: SolverSettings,
    end_time: float,
    n_steps: int,
    has_stator: bool = False,
    varying_mass: bool = False,
    has_drives: bool = False,
) -> exu.SimulationSettings:
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.startTime = 0.0
    ti.endTime = end_time
    ti.numberOfSteps = n_steps
    ti.verboseMode = 0
    ti.explicit.computeEndOfStepAccelerations = False
    # per-body inversion skips the mass of ObjectGenericODE2 (the motor stator node)
    ti.explicit.computeMassMatrixInversePerBody = not has_stator
    ti.newton.useModifiedNewton = True
    # length drives and robots change the masses between steps; Exudyn must rebuild its
    # mass matrix
    ti.reuseConstantMassMatrix = not varying_mass
    # a Jacobian at every step: with length drives, and when the
    # solver asks for it (spinning webs, SolverSettings.jacobian_every_step). Exudyn's
    # residual recomputes the mass matrix, so a stale Jacobian only slows Newton down; but
    # measured (issue 7): on the taut 401-node web, one spin, a Jacobian kept from the step
    # before diverged on every step, and per step cut Newton iterations 2070 -> 526,
    # Jacobians 736 -> 400 and the CPU time 2.9 -> 1.6 s, results equal to 2e-8. The
    # 5-segment deployment keeps it: without, 206 instead of 10006 Jacobians, but 40 % more
    # iterations and no faster (its cost is the drive's pre-step)
    # Robots no longer force it: co-rotating (no jacobian_every_step), the 10 x 10 web with
    # four robots, half a spin: 445 -> 46 Jacobians, 0.70 -> 0.45 s, end positions 1.23e-4 m
    # from RK44 either way
    ti.newton.modifiedNewtonJacUpdatePerStep = has_drives or solver.jacobian_every_step
    ti.newton.relativeTolerance = solver.newton_relative_tolerance
    ti.newton.absoluteTolerance = solver.newton_absolute_tolerance
    ti.generalizedAlpha.spectralRadius = solver.spectral_radius
    ti.generalizedAlpha.computeInitialAccelerations = True
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    # the Jacobian's sparsity pattern is fixed for a run (the active set zeroes threads'
    # coefficients instead of removing them, webmbs.engine.slack; robots' objects sit on
    # threads' own node pairs; a cut changes the number of nonzeros, which makes Exudyn
    # analyse it again), so Eigen's SparseLU analyses it once instead of at every
    # factorisation (measured, issue 7, bit for bit the same results: the taut 401-node
    # web, one spin, 1.33-1.39 -> 1.14-1.31 s; 10 steps of the 10 001-node web 24.6-26.2 ->
    # 23.2-24.1 s; the 4-robot web within its noise)
    s.linearSolver.reuseAnalyzedPattern = True
    s.solution.file.write = False
    s.solution.sensors.active = False
    s.parallel.numberOfThreads = solver.threads
    if solver.method == "RK44":
        ti.solverType = exu.DynamicSolverType.RK44
    else:
        ti.solverType = exu.DynamicSolverType.GeneralizedAlpha
    return s


def _install_pre_step(
    run: RunState, cuts, step: float, sampler: Callable[[float], bool] | None
) -> None:
    """One Exudyn pre-step function running the sampler (implicit runs), the hooks (motor
    holds, length drives, robots, co-rotation) and the cut checks, with the time at the
    start of the step (Exudyn passes the end); none when nothing needs it. A hook that
    returns a sentence, a sampler that returns False, a user callback that fails or a
    KeyboardInterrupt stops the run before the step. The cuts' times go into
    ``run.cut_times``."""
    built = run.built
    holds = list(built.pre_step_hooks)
    hooks = {"cuts": cut_hook(built, cuts, step, run.cut_times) if cuts else None}
    if not holds and hooks["cuts"] is None and sampler is None:
        return
    start_of_step = exu.ConfigurationType.StartOfStep

    def steps(t: float) -> bool:
        if sampler is not None and not sampler(t):
            return False
        for hold in holds:
            reason = hold(t)
            if reason:
                run.keep_current(t)
                run.end(f"stopped at t = {t:.6g} s: {reason}")
                return False
        if hooks["cuts"] is not None and hooks["cuts"](t):
            hooks["cuts"] = None
            if not holds and sampler is None:
                built.mbs.SetPreStepUserFunction(0)
        return True

    def pre_step(mbs_, t_end: float) -> bool:
        # the step's start from Exudyn: after a rejected step it retries a shorter one
        t = mbs_.systemData.GetTime(start_of_step)
        built.step_size = t_end - t
        try:
            return steps(t)
        except CallbackError as exc:
            run.keep_current(t)
            run.end(f"stopped at t = {t:.6g} s: {exc}", failure=exc)
        except KeyboardInterrupt:
            run.keep_current(t)
            run.end(f"interrupted at t = {t:.6g} s")
        except Exception as exc:  # a webmbs hook failed: stop with the cause, not in Exudyn
            failure = CallbackError("webmbs's pre-step hooks", t, exc)
            run.end(f"stopped at t = {t:.6g} s: {failure}", failure=failure)
        return False

    built.mbs.SetPreStepUserFunction(pre_step)


def _solve(engine: Any, run: RunState, settings: Any, to_step: int, h: float) -> tuple[bool, str]:
    """Advance to step ``to_step``; (ok, why not)."""
    engine.it.endTime = to_step * h
    try:
        ok = engine.SolveSteps(run.built.mbs, settings)
    except Exception as exc:  # Exudyn raises RuntimeError/SolverError on failure
        if isinstance(exc.__cause__ or exc.__context__, KeyboardInterrupt):
            # a signal that landed in Exudyn's C++ comes back as "SolveSteps returned a
            # result with an exception set"
            raise KeyboardInterrupt from exc
        return False, str(exc) or type(exc).__name__
    return bool(ok), "the solver did not converge"


def _explicit_loop(
    engine: Any, run: RunState, settings: Any, n_steps: int, per_chunk: int, h: float
):
    """RK44: one SolveSteps chunk to every output time (checked between them by
    :func:`~webmbs.engine.checks.explicit_watch`). Returns the steps taken."""
    steps = 0
    # the chunks end at whole multiples of the output interval, and the last at n_steps,
    # whatever steps Exudyn took in each (its clock is a sum of steps, and a chunk may take
    # one step fewer or more than the count says)
    for to in itertools.chain(range(per_chunk, n_steps, per_chunk), (n_steps,)):
        ok, reason = _solve(engine, run, settings, to, h)
        # Exudyn's step index after a chunk is one past the steps it took
        steps += int(engine.it.currentStepIndex) - 1
        if run.status is not None:  # the pre-step refused the next step, which Exudyn counted
            steps -= 1
            break
        if not ok:
            solver_failed(run, reason)
            break
        if not run.take_sample(float(engine.it.currentTime)):
            break
    return steps


def _implicit_loop(engine: Any, run: RunState, settings: Any, n_steps: int, h: float) -> int:
    """Generalised-alpha: one SolveSteps call, sampled from the pre-step function. Returns
    the steps taken."""
    ok, reason = _solve(engine, run, settings, n_steps, h)
    steps = int(engine.it.currentStepIndex) - 1
    if run.status is not None:  # the pre-step refused the next step
        # Exudyn has already advanced its clock to the end of the step it refused; the
        # state is still the one at that step's start
        return steps - 1
    if not ok:
        solver_failed(run, reason)
    else:
        run.take_sample(float(engine.it.currentTime))
    return steps


def integrate(
    built: BuiltSystem,
    solver: SolverSettings,
    duration: float,
    monitor: Monitor | None = None,
    cuts=(),
    breaker: Breaker | None = None,
    watch: int = 0,
) -> Trajectory:
    """Integrate ``built`` for ``duration`` [s] with ``solver``; sample every output interval.

    The implicit solver's state is also checked between samples, every ``CHECK_WALL_S``
    of wall time, and with ``watch`` > 0 RK44's every ``watch`` steps (a Python call a
    step: for steps that may be past RK44's stability, or masses that move, which the
    caller knows), so a blow-up between samples far apart stops the run with the last
    good state kept. Without it an RK44 run has no Python in its time loop. A user
    law that fails stops the run (``Trajectory.failure``); so does a KeyboardInterrupt
    (status ``"interrupted at t = ..."``). If the very first sample fails, raises
    :class:`~webmbs.errors.SimulationError` with nothing computed.
    """
    h = solver.step
    per_chunk = solver.steps_per_output
    n_steps = max(1, int(np.ceil(duration / h - 1e-9)))
    end_time = n_steps * h
    interval = per_chunk * h  # between samples [s]
    check_sample_memory(-(-n_steps // per_chunk) + 1, built.network.n_nodes, interval)
    settings = _settings(
        solver,
        end_time,
        n_steps,
        # motor stators, reel drums and robots are ObjectGenericODE2 masses
        any(n is not None for n in built.stator_nodes)
        or any(rt.reel_node is not None for rt in built.drives)
        or bool(built.robots),
        # length drives move node masses between steps, robots move along segments
        varying_mass=bool(built.drives) or bool(built.robots),
        has_drives=bool(built.drives),
    )
    built.step_size = h
    mbs = built.mbs
    if built.active_set is not None:
        # repeat a step whenever a thread switched (webmbs.engine.slack)
        settings.timeIntegration.discontinuous.iterationTolerance = 0.5
        settings.timeIntegration.discontinuous.maxIterations = solver.switch_iterations
        mbs.SetPostNewtonUserFunction(built.active_set)
    run = RunState(built, solver, monitor, breaker, Recorder(built))
    try:
        first = read_sample(built, 0.0)
    except CallbackError as exc:
        raise SimulationError(f"simulation stopped at t = 0 s: {exc}") from exc.cause
    run.recorder.store(first)
    run.last_good = first

    # The implicit solver samples inside one SolveSteps call, from the pre-step function:
    # Exudyn takes a fresh Jacobian at the start of every SolveSteps call, so chunks of one
    # output interval each cost a Jacobian that modified Newton would otherwise keep
    # (measured, issue 7: co-rotating 401-node web, one spin of 400 steps, 100 -> 1
    # Jacobians, 0.72 -> 0.30 s). RK44 has no Jacobian and keeps its chunks (no Python call
    # per step). A sample is the state at the start of the first step at or after its
    # output time (the same grid, unless Newton halved a step).
    in_step = solver.method != "RK44"
    sampler = in_step_sampler(run, h, interval, end_time) if in_step else None
    if not in_step and watch > 0:
        sampler = explicit_watch(run, watch)
    _install_pre_step(run, cuts, h, sampler)
    engine = exu.MainSolverExplicit() if not in_step else exu.MainSolverImplicitSecondOrder()
    log = io.StringIO()
    with contextlib.redirect_stdout(log):
        engine.InitializeSolver(mbs, settings)
        try:
            if in_step:
                steps = _implicit_loop(engine, run, settings, n_steps, h)
            else:
                steps = _explicit_loop(engine, run, settings, n_steps, per_chunk, h)
        except KeyboardInterrupt:  # between chunks (inside one, the pre-step catches it)
            steps = max(int(engine.it.currentStepIndex) - 1, 0)
            run.end(f"interrupted at t = {run.recorder.last_time:.6g} s")
        with contextlib.suppress(Exception):
            engine.FinalizeSolver(mbs, settings)
    last = run.recorder.last_time
    if run.status is None and abs(last - end_time) > 0.5 * h:  # never "complete" short of it
        run.end(
            f"stopped at t = {last:.6g} s: the solver ended {end_time - last:.6g} s before the "
            f"run's end ({end_time:.6g} s)"
        )
    return Trajectory(
        **run.recorder.series(),
        steps=steps,
        newton_iterations=int(getattr(engine.it, "newtonStepsCount", 0)),
        jacobians=int(getattr(engine.it, "newtonJacobiCount", 0)),
        wall_time=_time.perf_counter() - run.recorder.wall0,
        status=run.status or "complete",
        diverged=run.diverged,
        cut_times=dict(run.cut_times),
        failure=run.failure,
        interrupted=(run.status or "").startswith("interrupted"),
    )
