"""The checks of a run between and at its samples, and why it ended: divergence,
over-stretch and the surface (the caller's monitor), the implicit solver's step-cut guard,
RK44's watch between samples far apart, and a solver that failed."""

from __future__ import annotations

import collections
import contextlib
import time as _time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from webmbs.engine.builder import BuiltSystem
from webmbs.engine.callbacks import CallbackError
from webmbs.engine.recorder import Recorder, Sample, read_sample
from webmbs.model.network import BREAK_PREFIX
from webmbs.orbits.frames import CoRotatingFrame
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


CHECK_WALL_S = 0.25  # wall time between the state checks inside an output interval [s]
# steps between RK44's state checks: a step past its stability grows the state 3.8 times
# at omega h = 3.5, from round-off to metres in about 28 steps; masses that move (drives,
# robots) change the stability only over many steps, so a check every 256 serves them
CHECK_STEPS = 16
CHECK_STEPS_MOVING_MASS = 256
STALL_WALL_S = 60.0  # wall-time window of the implicit solver's step-cut guard [s]
STALL_MIN_STEPS = 8  # steps that window must hold (over half of it) before it stops a run


@dataclass
class RunState:
    """The mutable state of one integration: samples, the last checked good state, and why
    the run ended (set by the checks, hooks or the solver)."""

    built: BuiltSystem
    solver: SolverSettings
    monitor: Monitor | None
    breaker: Breaker | None
    recorder: Recorder
    cut_times: dict[str, float] = field(default_factory=dict)
    last_good: Sample | None = None
    status: str | None = None
    diverged: bool = False
    failure: BaseException | None = None
    last_check: float = field(default_factory=_time.perf_counter)

    def end(self, status: str, diverged: bool = False, failure: BaseException | None = None):
        """Record why the run ends (the first reason wins) and keep the last good state."""
        if self.status is None:
            self.status, self.diverged, self.failure = status, diverged, failure
        good = self.last_good
        if good is not None and good.time > self.recorder.last_time:
            self.recorder.store(good)

    def check(self, sample: Sample) -> bool:
        """Divergence, over-stretch and surface checks on ``sample``; False ends the run.
        A sample that passes becomes the last good state."""
        self.last_check = _time.perf_counter()
        if not sample.finite:
            last = self.last_good.time if self.last_good else self.recorder.last_time
            self.end(
                f"diverged between t = {last:.6g} s and {sample.time:.6g} s: non-finite state",
                diverged=True,
            )
            return False
        if self.monitor is not None:
            try:
                stop = self._monitor(sample)
            except CallbackError as exc:  # a user callback inside the monitor (progress)
                self.end(f"stopped at t = {sample.time:.6g} s: {exc}", failure=exc)
                return False
            if stop is not None:
                self.end(f"stopped at t = {sample.time:.6g} s: {stop.reason}", stop.diverged)
                return False
        self.last_good = sample
        return True

    def _monitor(self, sample: Sample) -> Stop | None:
        return self.monitor(
            sample.time, sample.positions, sample.velocities, sample.latest_bodies, self.cut_times
        )

    def read(self, t: float) -> Sample | None:
        """The state at ``t`` [s], or None (the run ended) if a user law failed."""
        try:
            return read_sample(self.built, t)
        except CallbackError as exc:
            self.end(f"stopped at t = {t:.6g} s: {exc}", failure=exc)
            return None

    def take_sample(self, t: float) -> bool:
        """Store the state at ``t`` [s] after its checks and breaks; False ends the run."""
        sample = self.read(t)
        if sample is None or not self.check(sample):
            return False
        self.recorder.store(sample)
        if self.breaker is not None:
            p, vv, bodies = sample.positions, sample.velocities, sample.latest_bodies
            for k in self.breaker(t, p, vv, bodies, self.cut_times):
                self.built.mbs.SetObjectParameter(self.built.springs[k], "activeConnector", False)
                self.cut_times[f"{BREAK_PREFIX}{k}"] = t
        return True

    def check_due(self, t: float) -> bool:
        """Between samples: check the state once ``CHECK_WALL_S`` of wall time has passed
        since the last check; False ends the run."""
        if _time.perf_counter() - self.last_check < CHECK_WALL_S:
            return True
        return self.check_now(t)

    def check_now(self, t: float) -> bool:
        """Read and check the state at ``t`` [s] without storing it; False ends the run."""
        sample = self.read(t)
        return sample is not None and self.check(sample)

    def keep_current(self, t: float) -> None:
        """Make the state at ``t`` [s] the last good one (a hook stops a sound run there)."""
        with contextlib.suppress(CallbackError):
            sample = read_sample(self.built, t)
            if sample.finite:
                self.last_good = sample


def stall_guard(run: RunState, h: float) -> Callable[[float], bool]:
    """The implicit solver's step-cut guard, called with every step's start: False (the run
    ends) once the last ``max_cut_steps`` steps, or the steps of the last ``STALL_WALL_S``
    of wall time (at least ``STALL_MIN_STEPS``), averaged below h / ``CUT_STEP_RATIO``."""
    recent = collections.deque(maxlen=run.solver.max_cut_steps)  # the last steps' sizes
    recent_sum = [0.0]  # their sum, kept as it goes (no O(max_cut_steps) work per step)
    window: collections.deque = collections.deque()  # (wall time, step size) of recent steps
    window_sum = [0.0]
    floor = h / CUT_STEP_RATIO

    def guard(t: float) -> bool:
        step = run.built.step_size
        if len(recent) == recent.maxlen:
            recent_sum[0] -= recent[0]  # the step the deque is about to drop
        recent.append(step)
        recent_sum[0] += step
        now = _time.perf_counter()
        window.append((now, step))
        window_sum[0] += step
        while window and now - window[0][0] > STALL_WALL_S:
            window_sum[0] -= window.popleft()[1]
        by_count = len(recent) == recent.maxlen and recent_sum[0] < len(recent) * floor
        by_wall = (
            len(window) >= STALL_MIN_STEPS
            and now - window[0][0] > 0.5 * STALL_WALL_S
            and window_sum[0] < len(window) * floor
        )
        if not (by_count or by_wall):
            return True
        n = len(recent) if by_count else len(window)
        mean = (recent_sum[0] if by_count else window_sum[0]) / n
        run.end(
            f"stopped at t = {t:.6g} s: the implicit solver's last {n} steps averaged "
            f"{mean:.3g} s, below h / {CUT_STEP_RATIO} = {floor:.3g} s: Newton keeps failing "
            "and the step keeps being cut; the structure is collapsing or the step is too "
            "large for it (give a smaller 'step', or method 'RK44'; max_cut_steps)"
        )
        return False

    return guard


def in_step_sampler(run: RunState, h: float, interval: float, end_time: float):
    """The implicit solver's sampler, called from the pre-step function with every step's
    start: the step-cut guard, the samples (the state at the start of the first step at or
    after each output time) and the checks between them; False ends the run."""
    guard = stall_guard(run, h)
    next_sample = [interval]

    def sampler(t: float) -> bool:
        if not guard(t):
            return False
        # half a step of slack: Exudyn's clock is a sum of steps and drifts from k h by
        # round-off (5e-9 s after 10 000 steps of 0.55 s)
        if t > end_time - 0.5 * h:
            return True  # the end's sample, taken after the run
        if t < next_sample[0] - 0.5 * h:
            return run.check_due(t)
        while next_sample[0] < t + 0.5 * h:
            next_sample[0] += interval
        return run.take_sample(t)

    return sampler


def solver_failed(run: RunState, reason: str) -> None:
    """Exudyn raised or did not converge: a blow-up if the state it left is non-finite or
    has a node at the Earth's centre (its gravity connectors then report "length = 0")."""
    built = run.built
    frame = built.frame.base if isinstance(built.frame, CoRotatingFrame) else built.frame
    t_now = float(built.mbs.systemData.GetTime())
    t = run.last_good.time if run.last_good is not None else run.recorder.last_time
    try:
        now = read_sample(built, t_now)
    except CallbackError:
        now = None
    broken = now is not None and not now.finite
    if now is not None and now.finite:
        r, _ = frame.to_inertial(np.array([t_now]), now.positions[None], now.velocities[None])
        broken = bool(np.min(np.linalg.norm(r[0], axis=-1)) < 1.0)
    if broken:
        run.end(f"diverged after t = {t:.6g} s: {reason}", diverged=True)
    else:
        run.end(f"stopped at t = {t:.6g} s: {reason}")


def explicit_watch(run: RunState, every: int) -> Callable[[float], bool]:
    """RK44's check between samples, called from the pre-step function with every step's
    start: the state is read and checked every ``every`` steps, and whenever
    ``CHECK_WALL_S`` of wall time has passed; False ends the run. It only reads the state,
    so a run's results do not depend on it (splitting the SolveSteps chunks instead moved
    an inertial run by 5e-7 m, Exudyn's clock being a sum of steps). It costs a Python
    call a step (measured on the 10-segment demo tether, inertial: 6.0 -> 11.2 s with a
    check every 16 steps), so only runs that need it have it."""
    count = [0]

    def watch(t: float) -> bool:
        count[0] += 1
        if count[0] < every:
            return run.check_due(t)
        count[0] = 0
        return run.check_now(t)

    return watch
