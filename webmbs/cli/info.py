"""``webmbs info RESULT.npz``: what a results file holds, read from its headers alone.

The default is a short summary (the model's kind, counts, masses, lengths and orbit; the
run's frame, duration, samples, status, warnings and drift; the series' names and shapes),
lines wrapped at :data:`WIDTH` characters. ``--full`` adds the integrator's settings, the
model's parameters (every coordinate of a mesh) and the series table with descriptions.
Every text from the file is escaped (:func:`~webmbs.cli.guard.printable`), and the
summary reads a hand-edited header without failing.
"""

from __future__ import annotations

import argparse
import json
import textwrap
from pathlib import Path
from typing import Any

from webmbs.cli.guard import printable
from webmbs.cli.model_summary import model_lines, pack

#: the longest line of the summary (``--full`` lines are not cut)
WIDTH = 120


def info_command(args: argparse.Namespace) -> int:
    """Print :func:`describe_file` of ``args.result``; the exit status (0)."""
    print(describe_file(args.result, full=args.full))
    return 0


def describe_file(path: str | Path, full: bool = False) -> str:
    """What ``webmbs info`` prints about a results file.

    Args:
        path: A results file (``.npz``) written by webmbs.
        full: Add the integrator's settings, the model's parameters and the series table.

    Returns:
        The text, control characters from the file escaped; without ``full`` the lines
        are wrapped at :data:`WIDTH`.

    Raises:
        InputError: If ``path`` is not a readable webmbs results file.
    """
    from webmbs.results.files import summarize

    summary = summarize(path)
    header = summary.header
    meta = header["metadata"]
    lines = [
        f"{path}: webmbs results, format version {header['version']}, status: {header['status']}"
    ]
    lines += _pairs("written by: ", header.get("written_by"))
    lines += _pairs("run with:   ", meta.get("versions"))
    lines += model_lines(meta)
    lines += _run_lines(meta, full)
    lines += _script_lines(meta.get("script"), full)
    if full and "parameters" in meta:
        lines.append("model parameters: " + json.dumps(meta["parameters"]))
    if meta.get("cut_times_s"):
        lines.append(f"cuts: {meta['cut_times_s']}")
    lines += _trust_lines(meta)
    lines += summary.lines() if full else _series_lines(summary)
    text = [printable(line) for line in lines]
    if not full:
        text = [piece for line in text for piece in _fit(line)]
        text.append("(webmbs info --full: the integrator, the model's parameters, the series)")
    return "\n".join(text)


def _run_lines(meta: dict, full: bool) -> list[str]:
    """The frame and the integrator (with ``full`` also units, steps, wall time, period)."""
    keys = ("frame", "units", "steps", "wall_time_s", "orbit_period_s")
    lines = [f"{key}: {meta[key]}" for key in keys if key in meta and (full or key == "frame")]
    solver = meta.get("solver")
    if full and "solver" in meta:
        lines.append("integrator: " + json.dumps(solver))
    elif isinstance(solver, dict):
        lines.append("integrator: " + _integrator_text(solver, meta))
    return lines


def _integrator_text(solver: dict, meta: dict) -> str:
    """``METHOD, h = ... s, output every ... s, N steps in ... s wall`` (what is known)."""
    parts = [str(solver.get("method"))]
    for key, label in (("step", "h = "), ("output_interval", "output every ")):
        if _is_number(solver.get(key)):
            parts.append(f"{label}{solver[key]:.6g} s")
    steps, wall = meta.get("steps"), meta.get("wall_time_s")
    if _is_number(steps):
        parts.append(f"{steps} steps" + (f" in {wall:.3g} s wall" if _is_number(wall) else ""))
    return ", ".join(parts)


def _trust_lines(meta: dict) -> list[str]:
    """The run's accuracy warnings and its conservation drift."""
    lines = [f"warning: {w}" for w in meta.get("warnings") or [] if isinstance(w, str)]
    drift = meta.get("conservation")
    numbers = isinstance(drift, dict) and all(
        isinstance(drift.get(k), (int, float)) for k in ("per_orbit", "bound")
    )
    if numbers and "quantity" in drift:
        lines.append(
            f"conservation: {drift['quantity']} drifts {drift['per_orbit']:.3g} of its scale "
            f"per orbit (bound {drift['bound']:.3g})"
        )
    return lines


def _pairs(prefix: str, entries: Any) -> list[str]:
    if not isinstance(entries, dict) or not entries:
        return []
    return [prefix + ", ".join(f"{k} {v}" for k, v in entries.items())]


def _script_lines(script: Any, full: bool) -> list[str]:
    """The ``script:`` block: its path, duration and parameters (one a line with ``full``)."""
    if not isinstance(script, dict) or not script:
        return []
    duration = script.get("duration_s")
    shown = f"{duration:.6g}" if isinstance(duration, (int, float)) else repr(duration)
    lines = [f"script: {script.get('path')} (duration {shown} s)"]
    parameters = script.get("parameters")
    items = []
    for key, entry in (parameters if isinstance(parameters, dict) else {}).items():
        entry = entry if isinstance(entry, dict) else {}
        item = f"{key} = {entry.get('value')!r} [{entry.get('unit')}]"
        if full:
            lines.append(f"  {item}  {entry.get('description')}")
        items.append(item)
    return lines if full else lines + pack("  ", items, WIDTH)


def _series_lines(summary: Any) -> list[str]:
    """The samples line and the series' names, units and shapes, packed."""
    items = []
    for name, info in summary.header["series"].items():
        unit = info.get("unit") if isinstance(info, dict) else None
        label = f"{name} [{unit}]" if unit else str(name)
        items.append(f"{label} {summary.shapes[name]}")
    return [summary.lines()[0], *pack("series: ", items, WIDTH)]


def _fit(line: str) -> list[str]:
    """``line``, wrapped to :data:`WIDTH` if it is longer."""
    if len(line) <= WIDTH:
        return [line]
    return textwrap.wrap(line, WIDTH, subsequent_indent="    ", break_on_hyphens=False)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


__all__ = ["WIDTH", "describe_file", "info_command"]
