"""Run an assembled Exudyn system in chunks, sampling its state between them.

The solver is initialised once and advanced with ``SolveSteps`` to every output time, which
is a whole number of steps; between chunks the state is read from Exudyn (no sensors, no
Python in the time loop) and handed to a monitor that may stop the run (divergence, a
broken tether, a crash into the Earth). A stopped or failed run returns what it computed so
far, with a status sentence.
"""

from __future__ import annotations

import collections
import contextlib
import io
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from webmbs.engine import drives as drive_engine
from webmbs.engine._exudyn import exu
from webmbs.engine.builder import BuiltSystem
from webmbs.engine.sample_memory import check_sample_memory
from webmbs.frames import CoRotatingFrame
from webmbs.model.network import BREAK_PREFIX
from webmbs.solver import SolverSettings

CUT_STEP_RATIO = 64  # a step below h / 64 counts towards SolverSettings.max_cut_steps

# monitor(t, positions, velocities, latest body samples, cut times so far) -> None, or a
# Stop: why the run must end, and whether that is a divergence (blow-up)
Monitor = Callable[[float, np.ndarray, np.ndarray, dict, dict], "Stop | None"]


@dataclass(frozen=True)
class Stop:
    """A monitor's request to end the run."""

    reason: str
    diverged: bool = False


# breaker(same arguments) -> segments that broke at this sample (they stop carrying load)
Breaker = Callable[[float, np.ndarray, np.ndarray, dict, dict], "list[int]"]


@dataclass(frozen=True)
class Trajectory:
    """Sampled states in the frame's coordinates (co-rotating engine coordinates are
    converted to their base frame's, :class:`webmbs.frames.CoRotatingFrame`).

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


def _cut_hook(built: BuiltSystem, cuts, step: float, cut_times: dict[str, float]):
    """A pre-step hook that deactivates the segments of each cut when it fires; it
    reports itself finished (returns True) once the last cut has fired."""
    mbs = built.mbs
    pending = list(cuts)
    idx, ref = built.ode2_index, built.reference

    def hook(t: float) -> bool:
        state = None
        for cut in list(pending):
            if cut.time is not None:
                fire = t >= cut.time - 1e-9 * step
            else:
                if state is None:
                    q = np.asarray(mbs.systemData.GetODE2Coordinates())
                    qd = np.asarray(mbs.systemData.GetODE2Coordinates_t())
                    state = (ref + q[idx], qd[idx])
                fire = bool(cut.condition(t, *state))
            if fire:
                for k in cut.segments:
                    mbs.SetObjectParameter(built.springs[k], "activeConnector", False)
                cut_times[cut.name] = float(t)
                pending.remove(cut)
        return not pending

    return hook


def _install_pre_step(
    built: BuiltSystem,
    cuts,
    step: float,
    sampler: Callable[[float], bool] | None,
    cut_times: dict[str, float],
) -> None:
    """One Exudyn pre-step function running the sampler (implicit runs), the hooks (motor
    holds, length drives, robots, co-rotation) and the cut checks, with the time at the
    start of the step (Exudyn passes the end); none when nothing needs it. A hook that
    returns a sentence, or a sampler that returns False, stops the run before the step.
    The cuts' times go into ``cut_times``."""
    holds = list(built.pre_step_hooks)
    cut_hook = _cut_hook(built, cuts, step, cut_times) if cuts else None
    if not holds and cut_hook is None and sampler is None:
        return
    mbs = built.mbs
    state = {"cut_hook": cut_hook}

    start_of_step = exu.ConfigurationType.StartOfStep

    def pre_step(mbs_, t_end: float) -> bool:
        # the step's start from Exudyn: after a rejected step it retries a shorter one
        t = mbs_.systemData.GetTime(start_of_step)
        built.step_size = t_end - t
        if sampler is not None and not sampler(t):
            return False
        for hold in holds:
            reason = hold(t)
            if reason:
                built.stop_reason.append(reason)
                return False
        if state["cut_hook"] is not None and state["cut_hook"](t):
            state["cut_hook"] = None
            if not holds and sampler is None:
                mbs.SetPreStepUserFunction(0)
        return True

    mbs.SetPreStepUserFunction(pre_step)


def integrate(
    built: BuiltSystem,
    solver: SolverSettings,
    duration: float,
    monitor: Monitor | None = None,
    cuts=(),
    breaker: Breaker | None = None,
) -> Trajectory:
    """Integrate ``built`` for ``duration`` [s] with ``solver``; sample every output interval."""
    h = solver.step
    per_chunk = solver.steps_per_output
    n_steps = max(1, int(np.ceil(duration / h - 1e-9)))
    # chunk ends: every output interval, and the last one at the final step
    ends = [*range(per_chunk, n_steps, per_chunk), n_steps]
    end_time = n_steps * h
    interval = per_chunk * h  # between samples [s]
    check_sample_memory(len(ends) + 1, built.network.n_nodes, interval)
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
    idx = built.ode2_index
    ref = built.reference
    co_rotating = built.frame if isinstance(built.frame, CoRotatingFrame) else None

    out = exu.OutputVariableType
    body_samples: dict[str, list[np.ndarray]] = {
        "position": [],
        "velocity": [],
        "rotation": [],
        "angular_velocity": [],
    }
    torque_samples: dict[str, list[np.ndarray]] = {"torque": [], "stator_rate": []}
    drive_samples: dict[str, list] = {rt.drive.name: [] for rt in built.drives}
    mass_samples: list[tuple[np.ndarray, np.ndarray]] = []

    def sample(t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        q = np.asarray(mbs.systemData.GetODE2Coordinates())
        qd = np.asarray(mbs.systemData.GetODE2Coordinates_t())
        if built.body_nodes:
            nodes = built.body_nodes
            body_samples["position"].append(
                np.array([mbs.GetNodeOutput(b, out.Position) for b in nodes])
            )
            body_samples["velocity"].append(
                np.array([mbs.GetNodeOutput(b, out.Velocity) for b in nodes])
            )
            body_samples["rotation"].append(
                np.array(
                    [np.reshape(mbs.GetNodeOutput(b, out.RotationMatrix), (3, 3)) for b in nodes]
                )
            )
            body_samples["angular_velocity"].append(
                np.array([mbs.GetNodeOutput(b, out.AngularVelocity) for b in nodes])
            )
        if built.torque_value:
            torque_samples["torque"].append(np.array([f(t) for f in built.torque_value]))
            torque_samples["stator_rate"].append(
                np.array(
                    [
                        0.0
                        if n is None
                        else float(np.ravel(mbs.GetNodeOutput(n, out.Coordinates_t))[0])
                        for n in built.stator_nodes
                    ]
                )
            )
        if built.drives:
            anchors_r, anchors_v = drive_engine.anchor_kinematics(built, built.network)
            for rt in built.drives:
                chain = list(rt.drive.anchors)
                drive_samples[rt.drive.name].append(
                    rt.sample(t, anchors_r[chain], anchors_v[chain])
                )
            mass_samples.append(drive_engine.engine_masses(built))
        if co_rotating is not None:  # the simulation's frame, never the engine's
            return co_rotating.to_base(t, ref + q[idx], qd[idx])
        return ref + q[idx], qd[idx]

    if solver.method == "RK44":
        engine = exu.MainSolverExplicit()
    else:
        engine = exu.MainSolverImplicitSecondOrder()
    times, pos, vel = [0.0], [], []
    walls: list[float] = [0.0]  # wall-clock time [s] since wall0 at every sample
    switches = [0] if built.active_set is not None else None
    p0, v0 = sample()
    pos.append(p0)
    vel.append(v0)
    status = "complete"
    diverged = False
    steps = 0
    ended: dict[str, object] = {}  # set when a sample's checks end the run
    cut_times: dict[str, float] = {}

    def store(t: float, p: np.ndarray, vv: np.ndarray) -> None:
        """Keep a sample, with the wall time and the switches so far."""
        times.append(t)
        pos.append(p)
        vel.append(vv)
        walls.append(_time.perf_counter() - wall0)
        if switches is not None:
            switches.append(built.active_set.switches)

    def take_sample(t: float) -> bool:
        """Store the state at ``t`` [s] and run the checks on it; False ends the run."""
        p, vv = sample(t)
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(vv))):
            ended["diverged"] = True
            ended["status"] = (
                f"diverged between t = {times[-1]:.6g} s and {t:.6g} s: non-finite state"
            )
            return False
        store(t, p, vv)
        latest = {k: np.array(v[-1:]) for k, v in body_samples.items() if v}
        if breaker is not None:
            for k in breaker(t, p, vv, latest, cut_times):
                mbs.SetObjectParameter(built.springs[k], "activeConnector", False)
                cut_times[f"{BREAK_PREFIX}{k}"] = t
        if monitor is not None:
            stop = monitor(t, p, vv, latest, cut_times)
            if stop is not None:
                ended["diverged"] = stop.diverged
                ended["status"] = f"stopped at t = {t:.6g} s: {stop.reason}"
                return False
        return True

    # The implicit solver samples inside one SolveSteps call, from the pre-step function:
    # Exudyn takes a fresh Jacobian at the start of every SolveSteps call, so chunks of one
    # output interval each cost a Jacobian that modified Newton would otherwise keep
    # (measured, issue 7: co-rotating 401-node web, one spin of 400 steps, 100 -> 1
    # Jacobians, 0.72 -> 0.30 s). RK44 has no Jacobian and keeps its chunks (no Python call
    # per step). A sample is the state at the start of the first step at or after its
    # output time (the same grid, unless Newton halved a step).
    in_step = solver.method != "RK44"
    next_sample = [interval]

    recent = collections.deque(maxlen=solver.max_cut_steps)  # the last steps' sizes [s]
    recent_sum = [0.0]  # their sum, kept as it goes (no O(max_cut_steps) work per step)

    def sampler(t: float) -> bool:
        if len(recent) == recent.maxlen:
            recent_sum[0] -= recent[0]  # the step the deque is about to drop
        recent.append(built.step_size)
        recent_sum[0] += built.step_size
        n_recent = len(recent)
        if n_recent == recent.maxlen and recent_sum[0] < n_recent * h / CUT_STEP_RATIO:
            ended["diverged"] = False
            ended["status"] = (
                f"stopped at t = {t:.6g} s: the implicit solver's last {n_recent} steps "
                f"averaged {recent_sum[0] / n_recent:.3g} s, below h / {CUT_STEP_RATIO} = "
                f"{h / CUT_STEP_RATIO:.3g} s: Newton keeps failing and the step keeps being "
                "cut; the structure is collapsing or the step is too large for it "
                "(max_cut_steps)"
            )
            return False
        # half a step of slack: Exudyn's clock is a sum of steps and drifts from k h by
        # round-off (5e-9 s after 10 000 steps of 0.55 s)
        if t < next_sample[0] - 0.5 * h or t > end_time - 0.5 * h:
            return True  # not due, or the end's sample, taken after the run
        while next_sample[0] < t + 0.5 * h:
            next_sample[0] += interval
        return take_sample(t)

    _install_pre_step(built, cuts, h, sampler if in_step else None, cut_times)
    wall0 = _time.perf_counter()
    log = io.StringIO()
    with contextlib.redirect_stdout(log):
        engine.InitializeSolver(mbs, settings)
        for end_step in [n_steps] if in_step else ends:
            t_end = end_step * h
            engine.it.endTime = t_end
            try:
                ok = engine.SolveSteps(mbs, settings)
            except Exception as exc:  # Exudyn raises RuntimeError/SolverError on failure
                ok = False
                reason = str(exc) or type(exc).__name__
            else:
                reason = "the solver did not converge"
            # Exudyn's step index after a chunk is one past the steps it took
            steps += int(engine.it.currentStepIndex) - 1
            if ended:  # a sample's checks (in the pre-step) refused the next step
                steps -= 1
                status, diverged = str(ended["status"]), bool(ended["diverged"])
                break
            if built.stop_reason:  # a hook stopped the run before its next step
                # Exudyn has already advanced its clock to the end of the step it refused;
                # the state is still the one at that step's start
                t_stop = float(engine.it.currentTime) - h
                steps -= 1
                if t_stop > times[-1]:
                    p, vv = sample(t_stop)
                    store(t_stop, p, vv)
                status = f"stopped at t = {t_stop:.6g} s: {built.stop_reason[0]}"
                break
            if not ok:
                status = f"stopped at t = {times[-1]:.6g} s: {reason}"
                break
            if not take_sample(float(engine.it.currentTime)):
                status, diverged = str(ended["status"]), bool(ended["diverged"])
                break
        with contextlib.suppress(Exception):
            engine.FinalizeSolver(mbs, settings)
    wall = _time.perf_counter() - wall0
    n_good = len(times)  # a sample that failed its checks is not kept
    return Trajectory(
        time=np.array(times),
        positions=np.array(pos),
        velocities=np.array(vel),
        steps=steps,
        newton_iterations=int(getattr(engine.it, "newtonStepsCount", 0)),
        jacobians=int(getattr(engine.it, "newtonJacobiCount", 0)),
        wall_time=wall,
        status=status,
        diverged=diverged,
        bodies={k: np.array(v[:n_good]) for k, v in body_samples.items() if v},
        torques={k: np.array(v[:n_good]) for k, v in torque_samples.items() if v},
        cut_times=dict(cut_times),
        drives={
            name: {
                key: np.array([getattr(s, key) for s in samples[:n_good]])
                for key in ("length", "rate", "acceleration", "exit_tension", "reel_force")
            }
            for name, samples in drive_samples.items()
        },
        masses=np.array([m for m, _ in mass_samples[:n_good]]) if mass_samples else None,
        body_masses=np.array([b for _, b in mass_samples[:n_good]]) if mass_samples else None,
        sample_wall_times=np.array(walls[:n_good]),
        sample_switches=None if switches is None else np.array(switches[:n_good]),
    )
