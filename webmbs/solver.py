"""Integrator settings, and the defaults each formulation uses.

Exudyn integrates every model; these records only choose how. The default rule
(:func:`default_solver`), measured on this project's models (the numbers are in the engine's
design note, ``docs/design/engine.md``):

* **inertial frame:** explicit RK44 always (an implicit second-order scheme in 7e6 m
  coordinates leaks its O(h^2) orbital error into the small libration dynamics), at
  h = 0.5 / omega_max (omega_max the highest axial frequency), capped at T / 2000:
  stability alone would allow 2.8 / omega_max, but the tension is then off by per cents.
* **orbital and Hill frames:** RK44 as above when its step is at least T / 20000; a stiffer
  tether gets generalised-alpha (spectral radius 0.8, modified Newton, sparse solver) with
  h = T / 10000 (about 0.55 s in LEO), which steps over the axial modes with numerical
  damping (validation case libration_psi_vs_lagrangian).
* **eccentric orbits** (e > 0.001), any frame: RK44 as in the inertial frame (in the orbital
  frame the centre of mass moves about a e from the reference point, and generalised-alpha's
  Newton iterations fail).
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass

from webmbs import validators as v
from webmbs.errors import WebmbsWarning

METHODS = ("RK44", "GeneralizedAlpha")
THREAD_LAWS = ("auto", "symbolic", "active_set")


@dataclass(frozen=True)
class SolverSettings:
    """How Exudyn integrates a model.

    Args:
        method: ``"RK44"`` (explicit, fixed step) or ``"GeneralizedAlpha"`` (implicit).
        step: time step h [s].
        output_interval: time between stored samples [s]; rounded to a whole number of
            steps. The run is also checked for divergence at every sample.
        spectral_radius: numerical damping of generalised-alpha at infinite frequency,
            in [0, 1] (1 = no damping).
        newton_relative_tolerance: relative Newton tolerance of the implicit solver [-].
        newton_absolute_tolerance: absolute Newton tolerance of the implicit solver [N].
        threads: Exudyn worker threads (>= 1). More than the cores this process may run
            on (:func:`usable_cores`) is clamped to that number with a
            :class:`~webmbs.errors.WebmbsWarning`: extra threads only contend for the same
            cores, and a settings file written on a larger machine still runs here.
        max_strain: a segment stretched beyond ``(1 + max_strain)`` times its rest length
            is taken as a blow-up and stops the run [-] (default 0.5: no tether fibre
            stretches by half and stays linear; a segment past its breaking strain breaks
            or warns first, :class:`webmbs.Simulation`).
        thread_law: how segments between point masses stay tension-only: ``"symbolic"``
            (a symbolic spring function, exact in every stage; numerically differentiated
            by an implicit solver), ``"active_set"`` (linear springs switched after each
            converged Newton solve, the step repeated when any switched;
            generalised-alpha only, :mod:`webmbs.engine.tension_law`) or ``"auto"`` (the active
            set for generalised-alpha, symbolic for RK44).
        switch_iterations: active set: how many times one step is solved again with the
            switched threads before it is accepted (>= 1).
        jacobian_every_step: generalised-alpha: compute the Newton Jacobian at the start of
            every step (True) instead of keeping it while modified Newton contracts; runs
            with length drives always do. A spinning web needs it: its stiff threads turn by
            omega h per step, and a Jacobian one step old makes modified Newton diverge.
            :meth:`webmbs.web.WebSystem.solver` sets it.
        co_rotation_rate: if given, Exudyn integrates in coordinates turning at this
            inertial rate [rad/s] about ``co_rotation_axis``
            (:class:`webmbs.orbits.frames.CoRotatingFrame`; orbital frame, point masses and robots
            only). A web spinning at that rate is at rest in them, so generalised-alpha can
            keep its Jacobian across steps. Results are still in the simulation's frame.
        co_rotation_axis: the axis of ``co_rotation_rate``, in the simulation frame's axes
            at t = 0 (a non-zero 3-vector) [-].
        max_cut_steps: generalised-alpha halves its step when Newton fails; the run stops
            (results so far kept) once its last ``max_cut_steps`` steps (>= 1) averaged
            less than ``step / 64``: a collapsing net otherwise drives the step towards
            1e-8 s and a run takes hours.
    """

    method: str = "RK44"
    step: float = 1.0
    output_interval: float = 30.0
    spectral_radius: float = 0.8
    newton_relative_tolerance: float = 1e-8
    newton_absolute_tolerance: float = 1e-6
    threads: int = 1
    max_strain: float = 0.5
    thread_law: str = "auto"
    switch_iterations: int = 5
    jacobian_every_step: bool = False
    co_rotation_rate: float | None = None
    co_rotation_axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    max_cut_steps: int = 2000

    def __post_init__(self) -> None:
        v.one_of("method", self.method, METHODS)
        v.one_of("thread_law", self.thread_law, THREAD_LAWS)
        if self.thread_law == "active_set" and self.method != "GeneralizedAlpha":
            raise v.InputError(
                f"'thread_law' 'active_set' needs method 'GeneralizedAlpha', which can repeat "
                f"a step (got method {self.method!r})"
            )
        object.__setattr__(
            self,
            "switch_iterations",
            v.integer_at_least("switch_iterations", self.switch_iterations, 1),
        )
        object.__setattr__(
            self, "max_cut_steps", v.integer_at_least("max_cut_steps", self.max_cut_steps, 1)
        )
        if not isinstance(self.jacobian_every_step, bool):
            raise v.InputError(
                f"'jacobian_every_step' must be True or False (got {self.jacobian_every_step!r})"
            )
        if self.co_rotation_rate is not None:
            object.__setattr__(
                self, "co_rotation_rate", v.real("co_rotation_rate", self.co_rotation_rate, "rad/s")
            )
        axis = v.vector3("co_rotation_axis", self.co_rotation_axis)
        if not float(axis @ axis) > 0.0:
            raise v.InputError(
                f"'co_rotation_axis' must be a non-zero 3-vector (got {axis.tolist()})"
            )
        object.__setattr__(self, "co_rotation_axis", tuple(float(c) for c in axis))
        object.__setattr__(self, "step", v.positive("step", self.step, "s"))
        object.__setattr__(
            self, "output_interval", v.positive("output_interval", self.output_interval, "s")
        )
        if self.output_interval < self.step:
            raise v.InputError(
                f"'output_interval' must be >= 'step' [s] (got {self.output_interval!r} "
                f"< {self.step!r})"
            )
        object.__setattr__(
            self, "spectral_radius", v.in_range("spectral_radius", self.spectral_radius, 0, 1)
        )
        for name in ("newton_relative_tolerance", "newton_absolute_tolerance", "max_strain"):
            object.__setattr__(self, name, v.positive(name, getattr(self, name)))
        object.__setattr__(self, "threads", _clamped_threads(self.threads))

    @property
    def engine_thread_law(self) -> str:
        """The thread law the engine builds: ``"symbolic"`` or ``"active_set"``."""
        if self.thread_law == "auto":
            return "active_set" if self.method == "GeneralizedAlpha" else "symbolic"
        return self.thread_law

    @property
    def steps_per_output(self) -> int:
        """Whole number of steps between samples."""
        return max(1, round(self.output_interval / self.step))


def usable_cores() -> int:
    """Cores this process may run on (its CPU affinity, else ``os.cpu_count()``)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _clamped_threads(threads: object) -> int:
    """``threads`` >= 1, clamped to :func:`usable_cores` with a warning."""
    n = v.integer_at_least("threads", threads, 1)
    cores = usable_cores()
    if n > cores:
        warnings.warn(
            f"'threads' = {v.short_value(n)} is more than the {cores} cores available: "
            f"using {cores}",
            WebmbsWarning,
            stacklevel=4,
        )
        return cores
    return n


AXIAL_STEP_FACTOR = 0.5  # h * omega_max of the default RK44 step (RK4 is stable to 2.83)


# h * omega of a reel drum's mode, coupled once per step: the largest that stays accurate
# (docs/design/engine.md)
REEL_STEP_FACTOR = 2.0

NEAR_CIRCULAR = 1e-3  # eccentricity up to which the orbital frame may use the implicit solver


def default_solver(
    highest_frequency: float,
    orbit_period: float,
    frame: str,
    samples_per_orbit: int = 200,
    eccentricity: float = 0.0,
    coupling_frequency: float = 0.0,
) -> SolverSettings:
    """The default integrator for a model (the rule is in the module docstring).

    Args:
        highest_frequency: highest axial frequency of the model [rad/s].
        orbit_period: period of the reference orbit [s].
        frame: ``"inertial"``, ``"orbital"`` or ``"hill"``.
        samples_per_orbit: stored samples per orbit.
        eccentricity: eccentricity of the centre of mass's orbit [-].
        coupling_frequency: highest frequency of a mode coupled once per step, outside
            the integrator (a reel drum against its tether) [rad/s]; any method's step is
            kept at or below ``REEL_STEP_FACTOR / coupling_frequency`` so that the coupling
            is stable.

    Returns:
        The settings: method, step [s] and output interval [s] (a whole number of steps).

    Raises:
        InputError: an argument out of range, or a step too small to count an orbit's steps.
    """
    highest_frequency = v.non_negative("highest_frequency", highest_frequency, "rad/s")
    orbit_period = v.positive("orbit_period", orbit_period, "s")
    v.one_of("frame", frame, ("inertial", "orbital", "hill"))
    samples_per_orbit = v.integer_at_least("samples_per_orbit", samples_per_orbit, 1)
    eccentricity = v.in_range("eccentricity", eccentricity, 0.0, 1.0, high_open=True)
    coupling_frequency = v.non_negative("coupling_frequency", coupling_frequency, "rad/s")
    accurate = math.inf if highest_frequency <= 0 else AXIAL_STEP_FACTOR / highest_frequency
    explicit_step = min(accurate, orbit_period / 2000.0)
    explicit_only = frame == "inertial" or eccentricity > NEAR_CIRCULAR
    if explicit_only or explicit_step >= orbit_period / 20000.0:
        method, step = "RK44", explicit_step
    else:
        method, step = "GeneralizedAlpha", orbit_period / 10000.0
    if coupling_frequency > 0.0:
        step = min(step, REEL_STEP_FACTOR / coupling_frequency)
    interval = orbit_period / samples_per_orbit
    if not math.isfinite(interval / step):
        raise v.InputError(
            f"'highest_frequency' {highest_frequency!r} [rad/s] (or 'coupling_frequency' "
            f"{coupling_frequency!r}) needs a step {step!r} s too small to count the steps of "
            f"an orbit of {orbit_period!r} s"
        )
    interval = max(1, round(interval / step)) * step
    return SolverSettings(method=method, step=step, output_interval=interval)
