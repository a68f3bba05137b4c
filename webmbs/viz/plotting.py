"""Figures: headless matplotlib, written atomically."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from webmbs.results.files import atomic_write
from webmbs.results.series import Series


def save_figure(fig: Any, path: str | Path) -> Path:
    """Save ``fig`` as PNG at ``path`` without ever leaving a half-written file; close it.

    Args:
        fig: a matplotlib figure.
        path: the PNG file; its folder is created.

    Returns:
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=110, bbox_inches="tight"))
    plt.close(fig)
    return path


def compare_plot(
    path: str | Path,
    title: str,
    curves: Sequence[tuple[Any, Any, str]],
    xlabel: str,
    ylabel: str,
    error: tuple[Any, Any, str] | None = None,
) -> Path:
    """One panel of curves, and an optional error panel below it, saved as PNG.

    Args:
        path: the PNG file.
        title: the figure's title.
        curves: ``(x, y, label)`` of every curve.
        xlabel: label of the x axis.
        ylabel: label of the curves' y axis.
        error: ``(x, y, label)`` of the error panel, if any.

    Returns:
        ``path``.
    """
    rows = 2 if error is not None else 1
    fig, axes = plt.subplots(rows, 1, figsize=(7.5, 3.2 * rows), sharex=True, squeeze=False)
    ax = axes[0, 0]
    styles = ["-", "--", ":", "-."]
    for k, (x, y, label) in enumerate(curves):
        ax.plot(x, y, styles[k % len(styles)], label=label, lw=1.4)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if error is not None:
        ex, ey, elabel = error
        axes[1, 0].plot(ex, ey, "k-", lw=1.0)
        axes[1, 0].set_ylabel(elabel)
        axes[1, 0].grid(alpha=0.3)
    axes[-1, 0].set_xlabel(xlabel)
    return save_figure(fig, path)


def series_plot(path: str | Path, series: Sequence[Series], title: str = "") -> Path:
    """Stacked panels of scalar or multi-column series against time [s], saved as PNG.

    Args:
        path: the PNG file.
        series: one panel per series, labelled with its name and unit.
        title: the figure's title.

    Returns:
        ``path``.
    """
    fig, axes = plt.subplots(
        len(series), 1, figsize=(7.5, 2.3 * len(series)), sharex=True, squeeze=False
    )
    for ax, s in zip(axes[:, 0], series, strict=True):
        values = s.values.reshape(len(s.time), -1)
        ax.plot(s.time, values, lw=1.0)
        ax.set_ylabel(s.label)
        ax.grid(alpha=0.3)
    axes[0, 0].set_title(title)
    axes[-1, 0].set_xlabel("time [s]")
    return save_figure(fig, path)
