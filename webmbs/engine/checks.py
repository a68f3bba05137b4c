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
    """A monitor's request to end the run; with ``keep`` the sample that asked is stored
    (a criterion met, not a failed state)."""

    reason: str
    diverged: bool = False
    keep: bool = False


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
                if stop.keep:
                    self.last_good = sample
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


class StallGuard:
    """The implicit solver's step-cut guard, called with every step's start.

    It returns False (and ends the run) once the last ``max_cut_steps`` steps, or the steps
    of the last ``STALL_WALL_S`` of wall time (at least ``STALL_MIN_STEPS``), averaged below
    h / ``CUT_STEP_RATIO``: Newton keeps failing and the step keeps being cut.
    """

    def __init__(self, run: RunState, h: float) -> None:
        self.run = run
        self.recent: collections.deque = collections.deque(maxlen=run.solver.max_cut_steps)
        self.recent_sum = 0.0  # their sum, kept as it goes (no O(max_cut_steps) work a step)
        self.window: collections.deque = collections.deque()  # (wall time, step size)
        self.window_sum = 0.0
        self.floor = h / CUT_STEP_RATIO

    def __call__(self, t: float) -> bool:
        step = self.run.built.step_size
        recent, window = self.recent, self.window
        if len(recent) == recent.maxlen:
            self.recent_sum -= recent[0]  # the step the deque is about to drop
        recent.append(step)
        self.recent_sum += step
        now = _time.perf_counter()
        window.append((now, step))
        self.window_sum += step
        while window and now - window[0][0] > STALL_WALL_S:
            self.window_sum -= window.popleft()[1]
        by_count = len(recent) == recent.maxlen and self.recent_sum < len(recent) * self.floor
        by_wall = (
            len(window) >= STALL_MIN_STEPS
            and now - window[0][0] > 0.5 * STALL_WALL_S
            and self.window_sum < len(window) * self.floor
        )
        if not (by_count or by_wall):
            return True
        n = len(recent) if by_count else len(window)
        self._stop(t, n, (self.recent_sum if by_count else self.window_sum) / n)
        return False

    def _stop(self, t: float, n: int, mean: float) -> None:
        self.run.end(
            f"stopped at t = {t:.6g} s: the implicit solver's last {n} steps averaged "
            f"{mean:.3g} s, below h / {CUT_STEP_RATIO} = {self.floor:.3g} s: Newton keeps "
            "failing and the step keeps being cut; the structure is collapsing or the step is "
            "too large for it (give a smaller 'step', or method 'RK44'; max_cut_steps)"
        )


class InStepSampler:
    """The implicit solver's sampler, called from the pre-step function with every step's
    start ``t`` [s]: the step-cut guard (:class:`StallGuard`), the samples (the state at the
    start of the first step at or after each output time, every ``interval`` [s]) and the
    checks between them; False ends the run."""

    def __init__(self, run: RunState, h: float, interval: float, end_time: float) -> None:
        self.run = run
        self.h = h
        self.interval = interval
        self.end_time = end_time
        self.guard = StallGuard(run, h)
        self.next_sample = interval  # the next output time [s]

    def __call__(self, t: float) -> bool:
        if not self.guard(t):
            return False
        h = self.h
        # half a step of slack: Exudyn's clock is a sum of steps and drifts from k h by
        # round-off (5e-9 s after 10 000 steps of 0.55 s)
        if t > self.end_time - 0.5 * h:
            return True  # the end's sample, taken after the run
        if t < self.next_sample - 0.5 * h:
            return self.run.check_due(t)
        while self.next_sample < t + 0.5 * h:
            self.next_sample += self.interval
        return self.run.take_sample(t)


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


class ExplicitWatch:
    """RK44's check between samples, called from the pre-step function with every step's
    start ``t`` [s]: the state is read and checked every ``every`` steps, and whenever
    ``CHECK_WALL_S`` of wall time has passed; False ends the run.

    It only reads the state, so a run's results do not depend on it (splitting the
    SolveSteps chunks instead would move them: Exudyn's clock is a sum of steps). It costs
    a Python call a step, so only runs that need it have it (``docs/design/engine.md``).
    """

    def __init__(self, run: RunState, every: int) -> None:
        self.run = run
        self.every = every
        self.count = 0  # steps since the last check

    def __call__(self, t: float) -> bool:
        self.count += 1
        if self.count < self.every:
            return self.run.check_due(t)
        self.count = 0
        return self.run.check_now(t)
