"""One-parameter stability studies of spinning webs (thesis ch. 6).

A study runs a web for each value of one parameter (web mass, robot mass, an asymmetry, a
crawl speed, ...) in Exudyn, judges every run with
:func:`~webmbs.web.stability.web_stability` and keeps one row of metrics per value::

    def build(m_robot: float):  # one model per value
        return with_robots(web, [Robot("r0", m_robot, route, speed=0.2)])

    sweep = stability_sweep("robot mass", "kg", [0.1, 1.0, 5.0], build, duration=50.0)
    print(sweep.table_markdown())
    sweep.write("out/models", "web_stability_robot_mass")  # .png, .md and .csv

Choices made here:

- **Models.** ``build(value)`` returns a web model: a :class:`~webmbs.web.WebSystem`, or
  one wrapped by :func:`~webmbs.model.robots.with_robots`; the hub node and the thread
  areas come from its ``mesh``. The web's centre of mass is that of
  :func:`~webmbs.web.stability.web_stability`: every node but the hub (threads and corner
  masses), robots not included; the robots act through the deformation they cause.
- **Solver.** By default :func:`explicit_solver`: RK44 at three times the threads' axial
  step (h omega_max = 1.5 on the Gershgorin bound; RK4 is stable to 2.83), 100 samples per
  spin: a stability study is about threads going slack, and RK44 resolves their axial
  modes and snap loads (the implicit slack solver damps them; how the two compare is in
  the design note "Webs"). Pass ``solver=lambda model: model.solver(slack=True)`` for fast
  CoM-offset studies. ``solver`` may be fixed settings or a function of the model (the
  step may depend on the value).
- **Runs that stop early** (diverged, over-stretched, solver failure) are kept: their
  metrics are those of the samples up to the stop and their verdict is ``"stopped"``. A
  value whose web has no centrifugal equilibrium (:class:`~webmbs.web.EquilibriumError`
  when the network is built) gives a row with no metrics and the verdict
  ``"no equilibrium"``; every other error propagates.
- **Offsets** are given at the start, their largest and at the end of the run, so a
  statically asymmetric web (its centre of mass off the hub from t = 0) can be told from
  one whose offset grows.
"""

from __future__ import annotations

import csv
import io
import math
import textwrap
import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.network import BREAK_PREFIX
from webmbs.results.files import atomic_write
from webmbs.simulation import Simulation
from webmbs.solver import SolverSettings
from webmbs.web.equilibrium import EquilibriumError
from webmbs.web.stability import OffsetWatch, WebStability, web_stability

FRAMES = ("orbital", "hill", "inertial")
_CASE_KEYS = ("web_mass", "verdict", "wall_time", "broken")  # columns known without a run

# (key, header, unit, markdown format) of every table column; CSV values are in SI units
COLUMNS: tuple[tuple[str, str, str, str], ...] = (
    ("web_mass", "web mass", "kg", ".4g"),
    ("offset_start", "in-plane CoM offset at t=0", "m", ".3g"),
    ("offset_max", "max in-plane CoM offset", "m", ".3g"),
    ("offset_end", "in-plane CoM offset at end", "m", ".3g"),
    ("normal_max", "max normal CoM offset", "m", ".3g"),
    ("flatness_max", "max flatness", "m", ".3g"),
    ("slack_start", "slack fraction at t=0", "-", ".1%"),
    ("slack_max", "max slack fraction", "-", ".1%"),
    ("longest_slack", "longest slack", "s", ".3g"),
    ("spin_start", "spin rate at t=0", "rad/s", ".5f"),
    ("spin_end", "spin rate at end", "rad/s", ".5f"),
    ("peak_tension", "peak tension", "N", ".3g"),
    ("peak_stress", "peak stress", "Pa", ".3g"),
    ("broken", "broken threads", "-", "d"),
    ("verdict", "verdict", "", "s"),
    ("wall_time", "wall time", "s", ".1f"),
)


@dataclass(frozen=True)
class StabilityCase:
    """The outcome of one value of a sweep.

    Attributes:
        value: the swept parameter's value (in the sweep's ``unit``).
        label: its legend and table label.
        web_mass: mass of the web's threads [kg].
        spin_period: the model's spin period [s] (the plot's time unit).
        stability: the metrics and verdict of the run (None: no run, see ``verdict``).
        verdict: ``"stable"``, ``"unstable"``, ``"stopped"`` (the run stopped early) or
            ``"no equilibrium"`` (the network could not be built).
        reason: why (the first violated criteria, the run's status or the error).
        steps: integration steps taken.
        wall_time: build, run and evaluation [s].
        broken: threads that broke (tension past strength times area) during the run.
    """

    value: float
    label: str
    web_mass: float
    spin_period: float
    stability: WebStability | None
    verdict: str
    reason: str
    steps: int
    wall_time: float
    broken: int = 0

    def row(self) -> dict[str, Any]:
        """The table row: the columns of :data:`COLUMNS` in SI units (NaN: no run)."""
        st = self.stability
        nan = math.nan
        if st is None:
            metrics = dict.fromkeys(
                [key for key, *_ in COLUMNS if key not in _CASE_KEYS],
                nan,
            )
        else:
            metrics = {
                "offset_start": float(st.com_offset_in_plane[0]),
                "offset_max": float(st.com_offset_in_plane.max()),
                "offset_end": float(st.com_offset_in_plane[-1]),
                "normal_max": float(np.abs(st.com_offset_normal).max()),
                "flatness_max": float(st.flatness.max()),
                "slack_start": float(st.slack_fraction[0]),
                "slack_max": float(st.slack_fraction.max()),
                "longest_slack": st.longest_slack,
                "spin_start": float(st.spin_rate[0]),
                "spin_end": float(st.spin_rate[-1]),
                "peak_tension": float(st.peak_tension.max()),
                "peak_stress": nan if st.peak_stress is None else float(st.peak_stress.max()),
            }
        return {
            "value": self.value,
            "label": self.label,
            "web_mass": self.web_mass,
            **metrics,
            "verdict": self.verdict,
            "reason": self.reason,
            "steps": self.steps,
            "wall_time": self.wall_time,
            "broken": self.broken,
        }

    def summary(self) -> str:
        """One line: label, verdict, reason and cost."""
        return (
            f"{self.label}: {self.verdict} ({self.reason}); {self.steps} steps in "
            f"{self.wall_time:.1f} s"
        )


@dataclass(frozen=True)
class StabilitySweep:
    """The cases of a one-parameter stability sweep, in the order of its values.

    Attributes:
        parameter: the swept parameter's name, e.g. ``"robot mass"``.
        unit: its unit, e.g. ``"kg"`` (``""``: dimensionless).
        cases: one :class:`StabilityCase` per value.
        duration: simulated time of every run [s].
        frame: the simulation frame.
        rule: the stability rule (of the first case that ran).
    """

    parameter: str
    unit: str
    cases: tuple[StabilityCase, ...]
    duration: float
    frame: str
    rule: str

    @property
    def header(self) -> str:
        """The parameter column's header, ``name [unit]``."""
        return f"{self.parameter}{v.unit_suffix(self.unit)}"

    @property
    def wall_time(self) -> float:
        """Wall time of all cases [s]."""
        return float(sum(c.wall_time for c in self.cases))

    def rows(self) -> list[dict[str, Any]]:
        """One :meth:`StabilityCase.row` per case."""
        return [c.row() for c in self.cases]

    def table_markdown(self) -> str:
        """The table as Markdown, the rule and the reasons below it (stress in MPa)."""
        heads = [self.header, *(_heading(head, unit) for _, head, unit, _ in COLUMNS)]
        lines = ["| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
        for row in self.rows():
            cells = [row["label"]] + [_cell(row[key], key, fmt) for key, _, _, fmt in COLUMNS]
            lines.append("| " + " | ".join(cells) + " |")
        lines += ["", f"Rule: {self.rule}.", ""]
        lines += [f"- {c.label}: {c.verdict}: {c.reason}" for c in self.cases]
        return "\n".join(lines) + "\n"

    def table_csv(self) -> str:
        """The table as CSV, SI units in the headers."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        keys = ["value", "label", *(key for key, *_ in COLUMNS), "reason", "steps"]
        units = {key: unit for key, _, unit, _ in COLUMNS}
        writer.writerow(
            [self.header, "label"]
            + [f"{key}{v.unit_suffix(units[key])}" for key, *_ in COLUMNS]
            + ["reason", "steps"]
        )
        for row in self.rows():
            writer.writerow([_csv_value(row[key]) for key in keys])
        return buffer.getvalue()

    def plot(self, path: str | Path, title: str | None = None) -> Path:
        """In-plane and normal centre-of-mass offsets from the hub against time in spin
        periods, one curve per value that ran; written atomically as PNG."""
        from webmbs.viz.plotting import plt, save_figure  # matplotlib only when plotting

        fig, axes = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True)
        styles = ["-", "--", ":", "-."]
        ran = [c for c in self.cases if c.stability is not None]
        for k, case in enumerate(ran):
            st = case.stability
            t = st.time / case.spin_period
            style = styles[(k // 10) % len(styles)]
            axes[0].plot(t, st.com_offset_in_plane, style, lw=1.3, label=case.label)
            axes[1].plot(t, st.com_offset_normal, style, lw=1.3, label=case.label)
        axes[0].set_ylabel("in-plane CoM offset [m]")
        axes[1].set_ylabel("normal CoM offset [m]")
        axes[1].set_xlabel("time [spin periods]")
        axes[0].set_title(
            title or f"Web centre of mass off the hub against {self.parameter}", fontsize=10
        )
        for ax in axes:
            ax.grid(alpha=0.3)
        if ran:
            axes[0].legend(fontsize=7, title=self.header, title_fontsize=7)
        fig.text(0.01, -0.01, textwrap.fill(f"Rule: {self.rule}.", 110), fontsize=7, va="top")
        return save_figure(fig, path)

    def write(self, out_dir: str | Path, stem: str) -> dict[str, Path]:
        """Write ``stem.png`` (the offsets), ``stem.md`` and ``stem.csv`` (the table) into
        ``out_dir``, each atomically; returns their paths by kind."""
        if not isinstance(stem, str) or not stem or any(c in stem for c in "/\\"):
            raise InputError(
                f"'stem' must be a non-empty file name without a folder (got {stem!r})"
            )
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = {
            "plot": out / f"{stem}.png",
            "markdown": out / f"{stem}.md",
            "csv": out / f"{stem}.csv",
        }
        self.plot(paths["plot"])
        markdown, table = self.table_markdown(), self.table_csv()
        atomic_write(paths["markdown"], lambda fh: fh.write(markdown), mode="w")
        atomic_write(paths["csv"], lambda fh: fh.write(table), mode="w")
        return paths


def _heading(head: str, unit: str) -> str:
    unit = "MPa" if unit == "Pa" else unit
    return f"{head}{v.unit_suffix(unit)}" if unit and unit != "-" else head


def _cell(value: Any, key: str, fmt: str) -> str:
    if isinstance(value, str):
        return value
    if not math.isfinite(value):
        return "-"
    if key == "peak_stress":
        value = value / 1e6
    return format(value, fmt)


def _csv_value(value: Any) -> Any:
    return "" if isinstance(value, float) and not math.isfinite(value) else value


def explicit_solver(
    model: Any, *, step_factor: float = 3.0, samples_per_spin: int = 100
) -> SolverSettings:
    """RK44 settings for a web model: ``step_factor`` times the axial step of
    :func:`webmbs.solver.default_solver` (``0.5 / omega_max``, omega_max the Gershgorin
    bound of the threads' axial frequencies), shortened to a whole number of steps per
    sample, and ``samples_per_spin`` samples per spin period.

    Args:
        model: a web model with ``network()`` and ``spin_period`` (a WebSystem, with or
            without robots).
        step_factor: the step over the axial step, in (0, 5.6]: RK4 is stable up to
            h omega = 2.83 (default 3: h omega_max = 1.5).
        samples_per_spin: stored samples per spin period, >= 4.
    """
    return model.solver(
        slack=True, explicit=True, step_factor=step_factor, samples_per_spin=samples_per_spin
    )


def stability_sweep(
    parameter: str,
    unit: str,
    values: Sequence[float],
    build: Callable[[float], Any],
    duration: float,
    *,
    labels: Sequence[str] | None = None,
    frame: str = "orbital",
    solver: SolverSettings | Callable[[Any], SolverSettings] | None = None,
    offset_fraction: float = 0.1,
    max_slack_time: float | None = None,
    progress: Callable[[StabilityCase], None] | None = None,
    stop_at_verdict: bool = False,
) -> StabilitySweep:
    """Run ``build(value)`` for every value in Exudyn and judge its stability.

    Args:
        parameter: name of the swept parameter, e.g. ``"robot mass"``.
        unit: its unit, e.g. ``"kg"``, ``"m/s"`` or ``""`` (dimensionless).
        values: the values, at least one, finite.
        build: ``build(value)`` returns the web model for one value (a ``WebSystem`` or
            ``with_robots(web_system, robots)``).
        duration: simulated time of every run [s].
        labels: a label per value for the legend and the table (default
            ``"{value:g} {unit}"``).
        frame: ``"orbital"``, ``"hill"`` or ``"inertial"``.
        solver: integrator settings, or a function of the model giving them; None:
            :func:`explicit_solver` (see the module notes).
        offset_fraction: largest centre-of-mass offset, as a fraction of the web's size
            (:func:`~webmbs.web.stability.web_stability`).
        max_slack_time: longest time a thread may stay slack [s]; None: a quarter of the
            initial spin period.
        progress: called with every case as soon as it is done (e.g. to print it).
        stop_at_verdict: end a run as soon as its centre-of-mass offset breaks the limit
            (:class:`~webmbs.web.OffsetWatch`): the verdict is then "unstable"
            whatever follows, and the run's cost after the web has failed (a flailing,
            partly slack net) is saved; its metrics are those up to the stop. A web with a
            rigid hub runs to the end.
    """
    vals = _values(parameter, unit, values)
    if not callable(build):
        raise InputError(
            f"'build' must be a function of the value returning a web model (got "
            f"{type(build).__name__} {build!r})"
        )
    duration = v.positive("duration", duration, "s")
    names = _labels(labels, vals, unit)
    v.one_of("frame", frame, FRAMES)
    if solver is not None and not (isinstance(solver, SolverSettings) or callable(solver)):
        raise InputError(
            "'solver' must be a SolverSettings, a function of the model giving one, or None "
            f"(got {type(solver).__name__} {solver!r})"
        )
    offset_fraction = v.positive("offset_fraction", offset_fraction)
    if max_slack_time is not None:
        max_slack_time = v.positive("max_slack_time", max_slack_time, "s")
    if progress is not None and not callable(progress):
        raise InputError(f"'progress' must be a function or None (got {progress!r})")
    judge = _Judge(offset_fraction, max_slack_time, v.flag("stop_at_verdict", stop_at_verdict))
    cases = []
    for value, label in zip(vals, names, strict=True):
        case = _run_case(value, label, build, duration, frame, solver, judge)
        cases.append(case)
        if progress is not None:
            progress(case)
    rule = next((c.stability.rule for c in cases if c.stability is not None), "no case ran")
    return StabilitySweep(parameter.strip(), unit, tuple(cases), duration, frame, rule)


def _values(parameter: Any, unit: Any, values: Any) -> list[float]:
    """The sweep's values, finite and at least one, checked by name with its name and unit."""
    if not isinstance(parameter, str) or not parameter.strip():
        raise InputError(f"'parameter' must be a non-empty name (got {parameter!r})")
    if not isinstance(unit, str):
        raise InputError(f"'unit' must be a string, '' if dimensionless (got {unit!r})")
    if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
        raise InputError(
            f"'values' must be a sequence of numbers [{unit or '-'}] (got "
            f"{type(values).__name__} {values!r})"
        )
    vals = [v.real(f"values[{k}]", x, unit) for k, x in enumerate(values)]
    if not vals:
        raise InputError("'values' must hold at least one value (got an empty sequence)")
    return vals


def _labels(labels: Sequence[str] | None, vals: list[float], unit: str) -> list[str]:
    """One label per value: ``labels``, or ``"{value:g} {unit}"``."""
    if labels is None:
        return [f"{x:g}{' ' + unit if unit else ''}" for x in vals]
    names = list(labels)
    if len(names) != len(vals) or not all(isinstance(x, str) for x in names):
        raise InputError(f"'labels' must be {len(vals)} strings, one per value (got {labels!r})")
    return names


@dataclass(frozen=True)
class _Judge:
    """How a sweep's runs are judged: :func:`~webmbs.web.stability.web_stability`'s limits,
    and whether a run stops once its offset has broken them."""

    offset_fraction: float
    max_slack_time: float | None
    stop_at_verdict: bool

    def watch(self, model: Any, masses: np.ndarray) -> OffsetWatch | None:
        """The run's ``stop_when`` (None: run to the end; a rigid hub has no hub node)."""
        hub = model.mesh.hub
        if not self.stop_at_verdict or isinstance(hub, str) or getattr(model, "hub", None):
            return None
        return OffsetWatch(masses, hub, self.offset_fraction)


def _run_case(
    value: float,
    label: str,
    build: Callable[[float], Any],
    duration: float,
    frame: str,
    solver: SolverSettings | Callable[[Any], SolverSettings] | None,
    judge: _Judge,
) -> StabilityCase:
    """Build, run and judge one value."""
    start = _time.perf_counter()
    model = build(value)
    mesh = getattr(model, "mesh", None)
    if getattr(mesh, "hub", None) is None or not hasattr(model, "spin_period"):
        raise InputError(
            f"'build' must return a web model with a mesh that has a hub (a WebSystem, or "
            f"with_robots(WebSystem, ...)) (got {type(model).__name__} for value {value!r})"
        )
    period = float(model.spin_period)

    def case(
        st: WebStability | None, verdict: str, reason: str, steps: int, broken: int = 0
    ) -> StabilityCase:
        wall = _time.perf_counter() - start
        return StabilityCase(
            value, label, mesh.total_mass, period, st, verdict, reason, steps, wall, broken
        )

    try:  # the network (and an inertial solver's step) needs the equilibrium
        settings = explicit_solver(model) if solver is None else solver
        if not isinstance(settings, SolverSettings):
            settings = settings(model)
        sim = Simulation(model, frame=frame, solver=settings)
    except EquilibriumError as exc:
        return case(None, "no equilibrium", str(exc), 0)
    watch = judge.watch(model, sim.network.masses)
    res = sim.run(duration=duration, raise_on_failure=False, stop_when=watch)
    steps = int(res.metadata["steps"])
    if len(res.time) < 2:
        return case(None, "stopped", res.status, steps)
    st = web_stability(
        res,
        sim.network.masses,
        mesh.hub,
        areas=mesh.thread_area,
        offset_fraction=judge.offset_fraction,
        max_slack_time=judge.max_slack_time,
    )
    broken = sum(name.startswith(BREAK_PREFIX) for name in res.metadata["cut_times_s"])
    verdict, reason = _verdict(res, st, watch)
    if broken:
        reason += f"; {broken} threads broke"
    return case(st, verdict, reason, steps, broken)


def _verdict(res: Any, st: WebStability, watch: OffsetWatch | None) -> tuple[str, str]:
    """The verdict and its reason: a complete run's, or "unstable" for a run the offset
    watch ended (its last state broke the limit), else "stopped" with the run's status."""
    if res.complete:
        return ("stable" if st.stable else "unstable"), st.reason
    if watch is not None and watch.reason is not None and not st.stable:
        return "unstable", f"{st.reason} (run stopped at the verdict: {res.status})"
    return "stopped", f"{res.status}; {st.reason}"


__all__ = ["COLUMNS", "StabilityCase", "StabilitySweep", "explicit_solver", "stability_sweep"]
