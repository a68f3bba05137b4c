"""Run an assembled Exudyn system in chunks, sampling its state between them.

The solver is initialised once and advanced with ``SolveSteps``: RK44 in one chunk to every
output time (a whole number of steps), the implicit solver in one call sampled from its
pre-step function (:class:`PreStep`). Each sample is read from Exudyn (no sensors) and
handed to a monitor that may stop the run (divergence, a broken tether, a crash into the
Earth). A stopped or failed run returns what it computed so far, with a status sentence.
"""

from __future__ import annotations

import contextlib
import io
import itertools
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu
from webmbs.engine.builder import BuiltSystem
from webmbs.engine.callbacks import CallbackError
from webmbs.engine.checks import (
    Breaker,
    ExplicitWatch,
    InStepSampler,
    Monitor,
    RunState,
    solver_failed,
)
from webmbs.engine.cuts import cut_hook
from webmbs.engine.recorder import Recorder, read_sample
from webmbs.engine.sample_memory import check_sample_memory
from webmbs.errors import SimulationError
from webmbs.model.events import SegmentCut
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
        sample_switches: the threads' active set (:mod:`webmbs.engine.tension_law`): threads
            switched since the start, at every sample, (nt,); None without an active set.
        failure: the :class:`~webmbs.engine.callbacks.CallbackError` that stopped the
            run (a user law raised or returned NaN), or None.
        interrupted: True if a KeyboardInterrupt (Ctrl-C, or SIGTERM made one) stopped it.
        contact_forces: with contact, the contact force on every node at every sample,
            in the frame's axes [N], (nt, n, 3); None without.
        contact_body_forces: and on every rigid body's centre of mass [N], (nt, b, 3).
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
    contact_forces: np.ndarray | None = None
    contact_body_forces: np.ndarray | None = None

    @classmethod
    def of_run(cls, run: RunState, engine: Any, steps: int) -> Trajectory:
        """The trajectory of a finished ``run`` on Exudyn's solver ``engine`` after
        ``steps`` steps (its counters give the Newton iterations and Jacobians)."""
        return cls(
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


def _settings(
    solver: SolverSettings,
    end_time: float,
    n_steps: int,
    has_stator: bool = False,
    varying_mass: bool = False,
    has_drives: bool = False,
) -> exu.SimulationSettings:
    """Exudyn's settings for a run of ``n_steps`` steps to ``end_time`` [s] with ``solver``.

    Args:
        solver: the integrator settings.
        end_time: the run's end [s], a whole number of steps.
        n_steps: the steps of the run.
        has_stator: the system has ``ObjectGenericODE2`` masses (motor stators, reel drums,
            robots), whose mass Exudyn's per-body inversion would skip.
        varying_mass: masses change between steps (length drives, robots): the mass
            matrix is rebuilt.
        has_drives: length drives: a Newton Jacobian at every step.

    Returns:
        The settings (no solution file, no sensors; ``docs/design/engine.md`` has the
        measurements behind the Jacobian and sparse-solver choices).
    """
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.startTime = 0.0
    ti.endTime = end_time
    ti.numberOfSteps = n_steps
    ti.verboseMode = 0
    ti.explicit.computeEndOfStepAccelerations = False
    ti.explicit.computeMassMatrixInversePerBody = not has_stator
    ti.newton.useModifiedNewton = True
    ti.reuseConstantMassMatrix = not varying_mass
    # a stale Jacobian only slows Newton down (the residual recomputes the mass matrix),
    # but a spinning web's diverges at every step
    ti.newton.modifiedNewtonJacUpdatePerStep = has_drives or solver.jacobian_every_step
    ti.newton.relativeTolerance = solver.newton_relative_tolerance
    ti.newton.absoluteTolerance = solver.newton_absolute_tolerance
    ti.generalizedAlpha.spectralRadius = solver.spectral_radius
    ti.generalizedAlpha.computeInitialAccelerations = True
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    # the Jacobian's sparsity pattern is fixed for a run (the active set zeroes threads'
    # coefficients instead of removing them; a cut changes the number of nonzeros, which
    # makes Exudyn analyse it again), so SparseLU analyses it once
    s.linearSolver.reuseAnalyzedPattern = True
    s.solution.file.write = False
    s.solution.sensors.active = False
    s.parallel.numberOfThreads = solver.threads
    if solver.method == "RK44":
        ti.solverType = exu.DynamicSolverType.RK44
    else:
        ti.solverType = exu.DynamicSolverType.GeneralizedAlpha
    return s


def _run_settings(
    built: BuiltSystem, solver: SolverSettings, end_time: float, n_steps: int
) -> exu.SimulationSettings:
    """:func:`_settings` for ``built``, with the active set's step repetition."""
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
    if built.active_set is not None:
        # repeat a step whenever a thread switched (webmbs.engine.tension_law)
        settings.timeIntegration.discontinuous.iterationTolerance = 0.5
        settings.timeIntegration.discontinuous.maxIterations = solver.switch_iterations
    return settings


class PreStep:
    """The one Exudyn pre-step function of a run.

    It runs, with the time at the start of the step (Exudyn passes the end), the sampler
    (implicit runs) or RK44's watch, the hooks (motor holds, length drives, robots,
    co-rotation) and the cut checks (their times go into ``run.cut_times``). A hook that
    returns a sentence, a sampler that returns False, a user callback that fails or a
    KeyboardInterrupt stops the run before the step.
    """

    def __init__(
        self, run: RunState, cuts: Any, step: float, sampler: Callable[[float], bool] | None
    ) -> None:
        self.run = run
        self.built = run.built
        self.holds = list(run.built.pre_step_hooks)
        self.cuts = cut_hook(run.built, cuts, step, run.cut_times) if cuts else None
        self.sampler = sampler
        self.start_of_step = exu.ConfigurationType.StartOfStep

    def install(self) -> None:
        """Give Exudyn the pre-step function; none when nothing needs it."""
        if not self.holds and self.cuts is None and self.sampler is None:
            return
        self.built.mbs.SetPreStepUserFunction(self.pre_step)

    def steps(self, t: float) -> bool:
        """Everything due at the start ``t`` [s] of a step; False stops the run."""
        if self.sampler is not None and not self.sampler(t):
            return False
        for hold in self.holds:
            reason = hold(t)
            if reason:
                self.run.keep_current(t)
                self.run.end(f"stopped at t = {t:.6g} s: {reason}")
                return False
        if self.cuts is not None and self.cuts(t):
            self.cuts = None
            if not self.holds and self.sampler is None:
                self.built.mbs.SetPreStepUserFunction(0)
        return True

    def pre_step(self, mbs_: Any, t_end: float) -> bool:
        """Exudyn's pre-step function: True lets the step go ahead."""
        run = self.run
        # the step's start from Exudyn: after a rejected step it retries a shorter one
        t = mbs_.systemData.GetTime(self.start_of_step)
        self.built.step_size = t_end - t
        try:
            return self.steps(t)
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
    :class:`~webmbs.engine.checks.ExplicitWatch`). Returns the steps taken."""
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
    cuts: tuple[SegmentCut, ...] = (),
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
    (status ``"interrupted at t = ..."``).

    Args:
        built: the assembled system (:func:`webmbs.engine.build`).
        solver: the integrator settings.
        duration: the run's length [s], rounded up to a whole number of steps.
        monitor: the checks at every sample and between samples.
        cuts: the segment cuts of the run.
        breaker: the segments that break at a sample.
        watch: RK44: steps between the checks between samples (0: none).

    Returns:
        The sampled states and why the run ended.

    Raises:
        SimulationError: the very first sample failed (nothing computed).
    """
    h = solver.step
    per_chunk = solver.steps_per_output
    n_steps = max(1, int(np.ceil(duration / h - 1e-9)))
    end_time = n_steps * h
    interval = per_chunk * h  # between samples [s]
    check_sample_memory(-(-n_steps // per_chunk) + 1, built.network.n_nodes, interval)
    settings = _run_settings(built, solver, end_time, n_steps)
    built.step_size = h
    if built.active_set is not None:
        built.mbs.SetPostNewtonUserFunction(built.active_set)
    run = _start(built, solver, monitor, breaker)
    # the implicit solver samples inside one SolveSteps call, from the pre-step function
    # (every call costs a fresh Jacobian); RK44 keeps one chunk per sample
    in_step = solver.method != "RK44"
    sampler = InStepSampler(run, h, interval, end_time) if in_step else None
    if not in_step and watch > 0:
        sampler = ExplicitWatch(run, watch)
    PreStep(run, cuts, h, sampler).install()
    engine = exu.MainSolverExplicit() if not in_step else exu.MainSolverImplicitSecondOrder()
    steps = _run(engine, run, settings, n_steps, per_chunk, h, in_step)
    last = run.recorder.last_time
    if run.status is None and abs(last - end_time) > 0.5 * h:  # never "complete" short of it
        run.end(
            f"stopped at t = {last:.6g} s: the solver ended {end_time - last:.6g} s before the "
            f"run's end ({end_time:.6g} s)"
        )
    return Trajectory.of_run(run, engine, steps)


def _start(
    built: BuiltSystem, solver: SolverSettings, monitor: Monitor | None, breaker: Breaker | None
) -> RunState:
    """The run's state with its first sample (t = 0) stored as the last good state."""
    run = RunState(built, solver, monitor, breaker, Recorder(built))
    try:
        first = read_sample(built, 0.0)
    except CallbackError as exc:
        raise SimulationError(f"simulation stopped at t = 0 s: {exc}") from exc.cause
    run.recorder.store(first)
    run.last_good = first
    return run


def _attach_contact(run: RunState, engine: Any) -> None:
    """Give the contact the initialised solver (a sample's forces are evaluated with it)
    and read the first sample's contact forces again, now that they can be."""
    runtime = run.built.contact
    if runtime is None:
        return
    runtime.solver = engine
    first = run.recorder.samples[0]
    forces = runtime.forces(run.built.mbs, len(run.built.nodes))
    run.recorder.samples[0] = replace(first, contact=forces)
    if run.last_good is first:
        run.last_good = run.recorder.samples[0]


def _run(
    engine: Any, run: RunState, settings: Any, n_steps: int, per_chunk: int, h: float, in_step: bool
) -> int:
    """Initialise ``engine``, run its time loop (``in_step``: the implicit one) and
    finalise it, with Exudyn's console output captured; returns the steps taken."""
    mbs = run.built.mbs
    log = io.StringIO()
    with contextlib.redirect_stdout(log):
        engine.InitializeSolver(mbs, settings)
        _attach_contact(run, engine)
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
    return steps
