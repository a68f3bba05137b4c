"""Sensitivity of a study's metrics to its parameters, from the finished cases.

- **Rank correlation**: Spearman's rho of every metric against every parameter over the
  cases that ran (and whose metric is finite): +1 when the metric rises monotonically with
  the parameter, -1 when it falls, near 0 when the parameter does not order it (across the
  variation of the others). NaN where a column is constant or fewer than 3 cases remain.
- **Stable fraction per bin**: for a verdict metric (a bool such as ``stable``), the
  fraction of the cases in each bin of each parameter that are True; bins are the distinct
  values when there are at most ``bins`` of them (a grid, a value list), else ``bins``
  equal-count quantile bins. Failed cases are counted apart, not as unstable.

Written as Markdown and CSV (:func:`write_sensitivity`), atomically.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.results.files import atomic_write
from webmbs.studies.table import StudyTable


@dataclass(frozen=True)
class Correlation:
    """Spearman's rho of ``metric`` against ``parameter`` over ``n`` cases."""

    parameter: str
    metric: str
    rho: float
    n: int


@dataclass(frozen=True)
class BinFraction:
    """The verdict's True fraction among the ok cases whose ``parameter`` is in [low, high]."""

    parameter: str
    unit: str
    low: float
    high: float
    cases: int
    failed: int
    fraction: float


@dataclass(frozen=True)
class Sensitivity:
    """Rank correlations and per-bin verdict fractions of a study."""

    correlations: tuple[Correlation, ...]
    fractions: tuple[BinFraction, ...]
    verdict: str | None
    parameters: tuple[str, ...]
    metrics: tuple[str, ...]

    def rho(self, parameter: str, metric: str) -> float:
        """Spearman's rho of ``metric`` against ``parameter``."""
        for c in self.correlations:
            if c.parameter == parameter and c.metric == metric:
                return c.rho
        raise InputError(
            f"no correlation of {metric!r} against {parameter!r}; parameters: "
            f"{list(self.parameters)}, metrics: {list(self.metrics)}"
        )

    def to_markdown(self) -> str:
        """The correlation matrix (parameters down, metrics across) and the bin table."""
        lines = ["Spearman rank correlation of each metric with each parameter (ok cases):", ""]
        lines.append("| parameter | " + " | ".join(self.metrics) + " |")
        lines.append("|---|" + "---|" * len(self.metrics))
        for p in self.parameters:
            cells = [_fmt(self.rho(p, m), "+.2f") for m in self.metrics]
            lines.append(f"| {p} | " + " | ".join(cells) + " |")
        if self.verdict is not None:
            lines += [
                "",
                f"Fraction of ok cases with {self.verdict} = True, per parameter bin:",
                "",
                "| parameter | bin | cases | failed | fraction |",
                "|---|---|---|---|---|",
            ]
            for b in self.fractions:
                unit = f" {b.unit}" if b.unit else ""
                span = (
                    f"{b.low:.4g}{unit}"
                    if b.low == b.high
                    else (f"{b.low:.4g} - {b.high:.4g}{unit}")
                )
                lines.append(
                    f"| {b.parameter} | {span} | {b.cases} | {b.failed} | "
                    f"{_fmt(b.fraction, '.0%')} |"
                )
        return "\n".join(lines) + "\n"

    def correlations_csv(self) -> str:
        """``parameter, metric, spearman_rho, n`` rows."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(["parameter", "metric", "spearman_rho", "n"])
        for c in self.correlations:
            writer.writerow([c.parameter, c.metric, c.rho, c.n])
        return buffer.getvalue()

    def fractions_csv(self) -> str:
        """``parameter, unit, low, high, cases, failed, fraction`` rows."""
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(
            ["parameter", "unit", "low", "high", "cases", "failed", f"{self.verdict}_fraction"]
        )
        for b in self.fractions:
            writer.writerow([b.parameter, b.unit, b.low, b.high, b.cases, b.failed, b.fraction])
        return buffer.getvalue()


def _fmt(x: float, spec: str) -> str:
    return "-" if not math.isfinite(x) else format(x, spec)


def _spearman(x: np.ndarray, y: np.ndarray) -> tuple[float, int]:
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan, len(x)
    from scipy.stats import spearmanr

    return float(spearmanr(x, y).statistic), len(x)


def _bins(x: np.ndarray, bins: int) -> list[tuple[float, float, np.ndarray]]:
    distinct = np.unique(x)
    if len(distinct) <= bins:
        return [(float(u), float(u), x == u) for u in distinct]
    edges = np.quantile(x, np.linspace(0.0, 1.0, bins + 1))
    out = []
    for k in range(bins):
        inside = (x >= edges[k]) & ((x <= edges[k + 1]) if k == bins - 1 else (x < edges[k + 1]))
        if inside.any():
            out.append((float(x[inside].min()), float(x[inside].max()), inside))
    return out


def sensitivity(table: StudyTable, *, verdict: str | None = "stable", bins: int = 4) -> Sensitivity:
    """Rank correlations and per-bin verdict fractions of ``table`` (module notes).

    Args:
        table: a finished (or partly finished) study.
        verdict: the bool metric whose True fraction is given per bin; None for none
            (also when the study has no such metric).
        bins: the number of quantile bins of a parameter with more distinct values, >= 1.
    """
    if not isinstance(table, StudyTable):
        raise InputError(f"'table' must be a StudyTable (got {type(table).__name__})")
    bins = v.integer_at_least("bins", bins, 1)
    params = table.design.names
    ok = np.array([r.ok for r in table.records], dtype=bool)
    metrics = tuple(table.metrics)
    correlations = []
    for p in params:
        x = table.column(p)[ok]
        for m in metrics:
            rho, n = _spearman(x, table.column(m)[ok])
            correlations.append(Correlation(p, m, rho, n))
    if verdict is not None and verdict not in table.metrics:
        verdict = None
    fractions = []
    if verdict is not None:
        flag = table.column(verdict)
        for p in table.design.parameters:
            x = table.column(p.name)
            for low, high, inside in _bins(x, bins):
                good = inside & ok & np.isfinite(flag)
                frac = float(flag[good].mean()) if good.any() else math.nan
                fractions.append(
                    BinFraction(
                        p.name, p.unit, low, high, int(good.sum()), int((inside & ~ok).sum()), frac
                    )
                )
    return Sensitivity(tuple(correlations), tuple(fractions), verdict, params, metrics)


def write_sensitivity(
    table: StudyTable, out_dir: str | Path, *, verdict: str | None = "stable", bins: int = 4
) -> dict[str, Path]:
    """Write ``sensitivity.md``, ``sensitivity.csv`` (correlations) and, with a verdict,
    ``stable_fraction.csv`` into ``out_dir`` atomically; returns their paths by kind."""
    result = sensitivity(table, verdict=verdict, bins=bins)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    texts = {
        "markdown": ("sensitivity.md", "# Sensitivity\n\n" + result.to_markdown()),
        "correlations": ("sensitivity.csv", result.correlations_csv()),
    }
    if result.verdict is not None:
        texts["fractions"] = (f"{result.verdict}_fraction.csv", result.fractions_csv())
    paths = {}
    for kind, (name, text) in texts.items():
        paths[kind] = out / name
        atomic_write(paths[kind], lambda fh, text=text: fh.write(text), mode="w")
    return paths


__all__ = ["BinFraction", "Correlation", "Sensitivity", "sensitivity", "write_sensitivity"]
