"""Stability maps: a study's cases over each pair of its parameters.

One PNG per pair (x, y): every parameter point of the pair is a marker coloured by the
chosen metric, averaged over the cases at that point (a grid repeats each point for every
level of the other parameters; random designs do not): for a verdict such as ``stable``
the colour is the fraction of those cases that are True (red 0 to green 1), for any other
metric its mean on a colour bar. Cases that failed are drawn apart as black crosses.
Axes are logarithmic for log-scale parameters. Written with
:func:`webmbs.viz.plotting.save_figure` (atomic).
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from webmbs.errors import InputError
from webmbs.studies.checks import unknown_name
from webmbs.studies.design import Parameter
from webmbs.studies.table import StudyTable


def check_pairs(
    pairs: Sequence[Sequence[str]] | None, names: Sequence[str], *, where: str = "pairs"
) -> list[tuple[str, str]]:
    """The pairs to map: each two distinct parameter names; None: every pair. ``where``
    names the argument (or spec key) in the errors."""
    if pairs is None:
        return list(itertools.combinations(names, 2))
    if isinstance(pairs, (str, bytes)) or not isinstance(pairs, Sequence):
        raise InputError(f"'{where}' must be a list of [x, y] parameter-name pairs (got {pairs!r})")
    out = []
    for pair in pairs:
        if (
            isinstance(pair, (str, bytes))
            or not isinstance(pair, Sequence)
            or len(pair) != 2
            or not all(isinstance(name, str) for name in pair)
            or pair[0] == pair[1]
        ):
            raise InputError(
                f"each pair in '{where}' must be two distinct parameter names (got {pair!r})"
            )
        for name in pair:
            if name not in names:
                raise unknown_name(f"parameter in a '{where}' map pair", name, names)
        out.append((str(pair[0]), str(pair[1])))
    return out


def _file_name(x: str, y: str, metric: str) -> str:
    safe = re.sub(r"[^A-Za-z0-9_]+", "_", f"map_{metric}_{y}_vs_{x}")
    return f"{safe}.png"


def _points(
    table: StudyTable, x: str, y: str, metric: str
) -> dict[tuple[float, float], list[float]]:
    """The finite ``metric`` values of the ok cases at each ``(x, y)`` point."""
    xs, ys, vals = table.column(x), table.column(y), table.column(metric)
    ok = np.array([r.ok for r in table.records], dtype=bool)
    points: dict[tuple[float, float], list[float]] = {}
    for xi, yi, vi, good in zip(xs, ys, vals, ok, strict=True):
        if good and math.isfinite(vi):
            points.setdefault((xi, yi), []).append(vi)
    return points


def _draw_points(fig: Any, ax: Any, table: StudyTable, x: str, y: str, metric: str) -> None:
    """The mean of ``metric`` at each point, coloured (a verdict: the fraction true)."""
    verdict = all(isinstance(r.metrics.get(metric), bool) for r in table.ok) and bool(table.ok)
    points = _points(table, x, y, metric)
    if not points:
        return
    keys = list(points)
    mean = np.array([np.mean(points[k]) for k in keys])
    pts = np.array(keys)
    if verdict:
        sc = ax.scatter(
            pts[:, 0],
            pts[:, 1],
            c=mean,
            cmap="RdYlGn",
            vmin=0.0,
            vmax=1.0,
            s=60,
            edgecolors="k",
            linewidths=0.4,
        )
        label = f"fraction {metric}"
    else:
        sc = ax.scatter(
            pts[:, 0], pts[:, 1], c=mean, cmap="viridis", s=60, edgecolors="k", linewidths=0.4
        )
        unit = table.metrics[metric].unit
        label = f"{metric} [{unit}]" if unit else metric
    fig.colorbar(sc, ax=ax, label=label)


def _draw_failed(ax: Any, table: StudyTable, x: str, y: str) -> None:
    """A cross at each failed case, counted in the legend."""
    xs, ys = table.column(x), table.column(y)
    ok = np.array([r.ok for r in table.records], dtype=bool)
    if (~ok).any():
        ax.scatter(
            xs[~ok],
            ys[~ok],
            marker="x",
            c="k",
            s=50,
            linewidths=1.5,
            label=f"failed ({int((~ok).sum())})",
        )
        ax.legend(fontsize=8, loc="best")


def _set_axes(ax: Any, px: Parameter, py: Parameter) -> None:
    """Scales, limits (the ranges padded by 5 %) and labels of the parameters' axes."""
    for axis, p in (("x", px), ("y", py)):
        if p.log:
            getattr(ax, f"set_{axis}scale")("log")
        low, high = p.bounds
        pad = (high / low) ** 0.05 if p.log else 0.05 * (high - low or 1.0)
        lim = (low / pad, high * pad) if p.log else (low - pad, high + pad)
        getattr(ax, f"set_{axis}lim")(*lim)
    ax.set_xlabel(px.header)
    ax.set_ylabel(py.header)
    ax.grid(alpha=0.3)


def stability_map(
    table: StudyTable,
    x: str,
    y: str,
    path: str | Path,
    *,
    metric: str = "stable",
    title: str | None = None,
) -> Path:
    """Map ``metric`` over parameters ``x`` and ``y`` (module notes).

    Args:
        table: the study's table.
        x: the parameter along the horizontal axis.
        y: the parameter along the vertical axis.
        path: the PNG file to write (atomically).
        metric: the metric the points are coloured by.
        title: the plot's title (default: the metric, the pair and the case counts).

    Returns:
        The path written.

    Raises:
        InputError: ``x``, ``y`` or ``metric`` not in the study.
    """
    from webmbs.viz.plotting import plt, save_figure  # matplotlib only when plotting

    check_pairs([(x, y)], table.design.names)
    if metric not in table.metrics:
        raise unknown_name("metric", metric, table.metrics)
    px, py = table.design.parameter(x), table.design.parameter(y)
    fig, ax = plt.subplots(figsize=(6.0, 4.8))
    _draw_points(fig, ax, table, x, y, metric)
    _draw_failed(ax, table, x, y)
    _set_axes(ax, px, py)
    ax.set_title(
        title
        or f"{metric}: {py.name} against {px.name} ({len(table.ok)} ok, "
        f"{len(table.failed)} failed)",
        fontsize=10,
    )
    return save_figure(fig, path)


def stability_maps(
    table: StudyTable,
    out_dir: str | Path,
    *,
    pairs: Sequence[Sequence[str]] | None = None,
    metric: str = "stable",
) -> list[Path]:
    """One :func:`stability_map` per pair (default every pair of parameters), written to
    ``out_dir/map_<metric>_<y>_vs_<x>.png``; returns the paths."""
    if not isinstance(table, StudyTable):
        raise InputError(f"'table' must be a StudyTable (got {type(table).__name__})")
    out = Path(out_dir)
    return [
        stability_map(table, x, y, out / _file_name(x, y, metric), metric=metric)
        for x, y in check_pairs(pairs, table.design.names)
    ]


__all__ = ["check_pairs", "stability_map", "stability_maps"]
