"""The accuracy guard: does a run's step resolve the motions it samples?

A fixed-step integrator stepped over a motion it cannot resolve still returns numbers:
generalised-alpha at h = 500 s on a 2 km dumbbell librating 10 deg put psi 236 deg off
with status ``complete``. Before a run, :func:`check_step` compares the step with the
model's time scales (:class:`TimeScales`):

* **slow motions** (orbit, libration, spin): their shortest period P, from the orbit's
  rate at pericentre (libration: twice it, the out-of-plane libration's frequency, which
  bounds the in-plane sqrt(3) n) and the fastest initial rotation of any segment. A
  second-order scheme's period error is about (omega h)^2 / 12 per period, so fewer than
  ``REFUSE_STEPS_PER_PERIOD`` = 6 steps per period (an error above 9 %, and a phase off by
  more than half a radian each period) is refused with a step that works (P / 40); fewer
  than ``WARN_STEPS_PER_PERIOD`` = 16 (above 1.3 %) warns.
* **axial modes** with RK44 (explicit): stable only for omega h < 2.83. The model's bound
  ``omega_b`` (Gershgorin, :meth:`~webmbs.model.network.PointMassNetwork.highest_axial_frequency`)
  is at most sqrt(2) above the true omega_max, so ``omega_b h / sqrt(2) > 2.83`` is
  certainly unstable (refused), ``omega_b h > 2.83`` possibly (warned), and
  ``omega_b h > 1.5`` errs in tension by per cents (warned; the explicit web solver's
  step 1.5 / omega_b).
  Generalised-alpha steps over the axial modes by design (numerical damping).
* **sampling**: samples more than half the shortest slow period apart alias it (warned).

Warnings are :class:`~webmbs.errors.AccuracyWarning` and go into the results'
``metadata["warnings"]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from webmbs.errors import InputError
from webmbs.model.network import PointMassNetwork
from webmbs.solver import SolverSettings

REFUSE_STEPS_PER_PERIOD = 6.0
WARN_STEPS_PER_PERIOD = 16.0
RK44_STABILITY = 2.83  # omega h at the edge of RK4's stability on the imaginary axis
# omega_b h beyond which RK44's tension errs by per cents: the explicit web solver's step
# (WebSystem.solver, 1.5 / omega_b; the measurements are in docs/design/engine.md)
RK44_ACCURATE = 1.5


@dataclass(frozen=True)
class TimeScales:
    """The time scales a run's step must resolve.

    Attributes:
        orbit_rate: the orbit's angular rate at pericentre [rad/s].
        line_rate: the fastest inertial rotation rate of any segment at t = 0 [rad/s].
        axial_frequency: the bound of the highest axial frequency [rad/s].
    """

    orbit_rate: float
    line_rate: float
    axial_frequency: float

    @property
    def slow_rate(self) -> float:
        """The fastest slow motion's rate [rad/s]: libration (twice the orbit's rate) or
        the fastest segment's rotation (a spin)."""
        return max(2.0 * self.orbit_rate, self.line_rate)

    @property
    def slow_period(self) -> float:
        """2 pi / :attr:`slow_rate` [s]."""
        return 2.0 * math.pi / self.slow_rate

    @property
    def slow_motion(self) -> str:
        """What the slow period is (for messages)."""
        return "spin" if self.line_rate > 2.0 * self.orbit_rate else "libration"

    @classmethod
    def of(cls, network: PointMassNetwork, mean_motion: float, eccentricity: float):
        """The time scales of ``network`` on an orbit of mean motion [rad/s] and
        eccentricity [-]."""
        e = float(eccentricity)
        peri = mean_motion * (1.0 + e) ** 2 / (1.0 - e * e) ** 1.5
        return cls(peri, _line_rate(network), network.highest_axial_frequency())


def _line_rate(network: PointMassNetwork) -> float:
    """The fastest inertial rotation rate |d x d'| / |d|^2 of a segment between nodes
    [rad/s] (segments to rigid bodies' attachment points are left out)."""
    seg = network.segments
    nodes = (seg < network.n_nodes).all(axis=1)
    if not nodes.any():
        return 0.0
    i, j = seg[nodes, 0], seg[nodes, 1]
    d = network.positions[j] - network.positions[i]
    dd = network.velocities[j] - network.velocities[i]
    length_sq = np.einsum("ij,ij->i", d, d)
    ok = length_sq > 0.0
    rate = np.linalg.norm(np.cross(d[ok], dd[ok]), axis=1) / length_sq[ok]
    return float(rate.max()) if rate.size else 0.0


def check_step(solver: SolverSettings, scales: TimeScales) -> list[str]:
    """Refuse a step that cannot resolve the model (:class:`~webmbs.errors.InputError`
    naming ``step`` and a step that works); return the warnings for a marginal one."""
    h = solver.step
    period = scales.slow_period
    per_period = period / h
    what = f"the {scales.slow_motion} (period {period:.4g} s)"
    if per_period < REFUSE_STEPS_PER_PERIOD:
        raise InputError(
            f"'step' must resolve {what} with at least {REFUSE_STEPS_PER_PERIOD:g} steps "
            f"per period (got step = {h:.6g} s, {per_period:.3g} steps per period); give "
            f"step <= {period / 40:.4g} s"
        )
    warnings = _co_rotation(solver, scales)
    if per_period < WARN_STEPS_PER_PERIOD:
        warnings.append(
            f"step = {h:.6g} s resolves {what} with only {per_period:.3g} steps per period "
            f"(the period errs by about {(2 * math.pi / per_period) ** 2 / 12:.1%}); "
            f"step <= {period / 40:.4g} s is accurate"
        )
    if solver.method == "RK44":
        warnings += _explicit_axial(h, scales.axial_frequency)
    if solver.output_interval > 0.5 * period:
        warnings.append(
            f"output_interval = {solver.output_interval:.6g} s is more than half {what}: "
            "the stored samples alias it"
        )
    return warnings


def _co_rotation(solver: SolverSettings, scales: TimeScales) -> list[str]:
    """Co-rotating coordinates turning at W: the structure turns in them at about
    |W - omega_line| (omega_line its fastest inertial rotation), which the step must
    resolve as any slow motion (refused naming ``co_rotation_rate``, warned)."""
    rate = solver.co_rotation_rate
    if rate is None or rate == 0.0:
        return []
    relative = abs(abs(rate) - scales.line_rate)
    if relative <= scales.slow_rate:
        return []
    period = 2.0 * math.pi / relative
    per_period = period / solver.step
    what = (
        f"'co_rotation_rate' {rate:.6g} rad/s turns the coordinates {relative:.4g} rad/s away "
        f"from the structure's fastest rotation ({scales.line_rate:.4g} rad/s)"
    )
    if per_period < REFUSE_STEPS_PER_PERIOD:
        raise InputError(
            f"{what}: step = {solver.step:.6g} s takes {per_period:.3g} steps a turn of that; "
            f"give a co_rotation_rate near {scales.line_rate:.4g} rad/s (the structure's "
            f"inertial spin) or step <= {period / 40:.4g} s"
        )
    if per_period < WARN_STEPS_PER_PERIOD:
        return [f"{what}: only {per_period:.3g} steps a turn of it"]
    return []


def _explicit_axial(h: float, omega: float) -> list[str]:
    """RK44 against the axial modes (module docstring)."""
    wh = omega * h
    good = 0.5 / omega if omega > 0 else math.inf
    if wh / math.sqrt(2.0) > RK44_STABILITY:
        raise InputError(
            f"'step' = {h:.6g} s is beyond RK44's stability for the axial modes (omega_max "
            f"h >= {wh / math.sqrt(2.0):.3g} > {RK44_STABILITY}); give step <= {good:.4g} s, "
            "or method 'GeneralizedAlpha'"
        )
    if wh > RK44_STABILITY:
        return [
            f"step = {h:.6g} s may be beyond RK44's stability for the axial modes "
            f"(omega_max h up to {wh:.3g} > {RK44_STABILITY}); step <= {good:.4g} s is safe"
        ]
    if wh > RK44_ACCURATE * (1.0 + 1e-9):  # the web solver's own 1.5 / omega_b passes
        return [
            f"step = {h:.6g} s: RK44 at omega_max h up to {wh:.3g} > {RK44_ACCURATE:g} errs in "
            f"tension by per cents; step <= {good:.4g} s is accurate"
        ]
    return []


DRIFT_BOUND = 1e-3  # per orbit, of the structure's energy scale (drift_per_orbit)
EPS = float(np.finfo(float).eps)


@dataclass(frozen=True)
class Drift:
    """The secular drift of a conserved quantity over an unforced run.

    Attributes:
        quantity: ``"jacobi"`` (circular reference orbit) or ``"energy"``.
        per_orbit: least-squares slope times one orbit period, over ``scale`` [-].
        scale: the structure's energy scale I (3/2 n^2 + omega^2 / 2) [J], I the inertia
            about the centre of mass, omega the fastest segment rotation.
        bound: the bound above which a run warns [-]: ``DRIFT_BOUND``, or ten times the
            rounding floor of the orbit's own energy if that is larger.
    """

    quantity: str
    per_orbit: float
    scale: float
    bound: float


def energy_scale(network: PointMassNetwork, scales: TimeScales, mean_motion: float) -> float:
    """I (3/2 n^2 + omega_line^2 / 2) [J]: the gravity-gradient well and the spin energy
    of the point masses about their centre of mass (I their inertia [kg m^2])."""
    m = network.masses
    com = m @ network.positions / m.sum()
    inertia = float(m @ np.einsum("ij,ij->i", network.positions - com, network.positions - com))
    return inertia * (1.5 * mean_motion**2 + 0.5 * scales.line_rate**2)


def drift(
    time: np.ndarray, values: np.ndarray, quantity: str, scale: float, period: float, steps: int
) -> Drift | None:
    """The drift of ``values`` [J] sampled at ``time`` [s] per orbit ``period`` [s], or
    None when it cannot be measured (fewer than three samples, no scale)."""
    from webmbs.results.analysis import drift_per_period

    if len(time) < 3 or not scale > 0.0 or not np.all(np.isfinite(values)):
        return None
    per_orbit = drift_per_period(time, values, period) / scale
    # the orbit's energy is rounded to about 2 eps |E| a step, a random walk (validation
    # case energy_drift_inertial)
    orbits = max((time[-1] - time[0]) / period, 1e-300)
    floor = 2 * EPS * abs(float(values[0])) * math.sqrt(max(steps, 1) / orbits) / scale
    return Drift(quantity, float(per_orbit), float(scale), max(DRIFT_BOUND, 10.0 * floor))


ROBOT_WARN_STEPS = 4.0  # steps per segment a robot's crawl should take, at least


def check_robot_speeds(solver: SolverSettings, network: PointMassNetwork) -> list[str]:
    """Refuse a robot that crosses a segment of its path in less than one step (its mass
    would skip nodes between the engine's per-step updates), naming ``speed`` and the
    limit; warn below ``ROBOT_WARN_STEPS`` steps per segment."""
    from webmbs.model.robots import segment_lookup

    lookup = segment_lookup(network.segments)
    h = solver.step
    warnings = []
    for robot in network.robots:
        pairs = zip(robot.path[:-1], robot.path[1:], strict=True)
        shortest = min(float(network.rest_lengths[lookup[(int(p[0]), int(p[1]))]]) for p in pairs)
        if robot.speed <= 0.0:
            continue
        per_segment = shortest / (robot.speed * h)
        if per_segment < 1.0:
            raise InputError(
                f"robot {robot.name!r}: 'speed' must let the step resolve its crawl, at most "
                f"one {shortest:.4g} m segment a step of {h:.4g} s (<= {shortest / h:.4g} m/s; "
                f"got {robot.speed!r} m/s); or give step <= "
                f"{shortest / (ROBOT_WARN_STEPS * robot.speed):.4g} s"
            )
        if per_segment < ROBOT_WARN_STEPS:
            warnings.append(
                f"robot {robot.name!r} crosses its shortest segment ({shortest:.4g} m) in "
                f"{per_segment:.3g} steps; speed <= {shortest / (ROBOT_WARN_STEPS * h):.4g} "
                f"m/s or step <= {shortest / (ROBOT_WARN_STEPS * robot.speed):.4g} s "
                "resolves it"
            )
    return warnings
