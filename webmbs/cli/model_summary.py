"""The model part of ``webmbs info``: kind, counts, masses, lengths and orbit, from the
metadata of a results file (its ``network``, ``topology`` and ``parameters`` records).

Every reader here tolerates a hand-edited header: a record that is missing or of the
wrong type drops its line instead of failing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any


def model_lines(meta: dict) -> list[str]:
    """The ``model:``, ``counts:``, ``masses:``, ``lengths:`` and ``orbit:`` lines.

    Args:
        meta: The ``metadata`` record of a results file.

    Returns:
        The lines that the metadata has the numbers for.
    """
    lines = [f"model: {meta['model']}"] if "model" in meta else []
    params = _record(meta.get("parameters"))
    network, topology = _record(meta.get("network")), _record(meta.get("topology"))
    lines += _counts_line(network, topology, params)
    lines += _masses_line(network, topology, params)
    lines += _lengths_line(topology)
    lines += _orbit_line(params, meta.get("orbit_period_s"))
    return lines


def pack(prefix: str, items: Sequence[str], width: int, indent: str = "  ") -> list[str]:
    """``items`` joined by ``", "`` on lines of at most ``width`` characters.

    An item is never split (a line holding one longer item is longer); the first line
    starts with ``prefix``, the others with ``indent``.
    """
    lines: list[str] = []
    line, empty = prefix, True
    for k, item in enumerate(items):
        piece = item + ("," if k < len(items) - 1 else "")
        if not empty and len(line) + 1 + len(piece) > width:
            lines.append(line)
            line, empty = indent, True
        line += piece if empty else " " + piece
        empty = False
    if not empty:
        lines.append(line)
    return lines


def _counts_line(network: dict, topology: dict, params: dict) -> list[str]:
    """``counts: N nodes, N segments, N rigid bodies, N robots``."""
    nodes = network.get("n_nodes", topology.get("n_nodes"))
    segments = network.get("n_segments", _length(topology.get("segments")))
    if not (_is_count(nodes) or _is_count(segments)):
        return []
    bodies = _length(network.get("body_names", topology.get("body_names")))
    robots = _length(params.get("robots")) or 0
    parts = [_count(nodes, "node"), _count(segments, "segment")]
    if bodies is not None:
        parts.append(_count(bodies, "rigid body", "rigid bodies"))
    parts.append(_count(robots, "robot"))
    return ["counts: " + ", ".join(parts)]


def _masses_line(network: dict, topology: dict, params: dict) -> list[str]:
    """``masses: M kg in all; nodes ...; bodies NAME M kg; robots ...`` [kg]."""
    parts = []
    if _is_number(network.get("total_mass_kg")):
        parts.append(f"{network['total_mass_kg']:.6g} kg in all")
    node_masses = _numbers(topology.get("node_masses_kg"))
    if node_masses:
        parts.append("nodes " + _spread(node_masses, "kg"))
    names = topology.get("body_names")
    body_masses = _numbers(topology.get("body_masses_kg"))
    if body_masses and isinstance(names, list) and len(names) == len(body_masses):
        pairs = zip(names, body_masses, strict=True)
        parts.append("bodies " + ", ".join(f"{n} {m:.6g} kg" for n, m in pairs))
    robots = params.get("robots")
    if isinstance(robots, list):
        robot_masses = _numbers([r.get("mass") for r in robots if isinstance(r, dict)])
        if robot_masses:
            parts.append("robots " + _spread(robot_masses, "kg"))
    return ["masses: " + "; ".join(parts)] if parts else []


def _lengths_line(topology: dict) -> list[str]:
    """``lengths: N segments of L to L m at rest, L m in all`` [m]."""
    lengths = _numbers(topology.get("rest_lengths_m"))
    if not lengths:
        return []
    return [
        f"lengths: {_count(len(lengths), 'segment')} of {_spread(lengths, 'm', counted=False)} "
        f"at rest, {math.fsum(lengths):.6g} m in all"
    ]


def _orbit_line(params: dict, period: Any) -> list[str]:
    """``orbit: a = ... km, e = ..., i = ... deg, perigee altitude ... km over BODY, period``."""
    orbit = _find_orbit(params)
    a, e = orbit.get("semi_major_axis"), orbit.get("eccentricity")
    if not (_is_number(a) and _is_number(e)):
        return []
    parts = [f"a = {a / 1e3:.6g} km", f"e = {e:.6g}"]
    if _is_number(orbit.get("inclination")):
        parts.append(f"i = {math.degrees(orbit['inclination']):.6g} deg")
    body = _record(orbit.get("body"))
    if _is_number(body.get("radius")):
        altitude = a * (1.0 - e) - body["radius"]
        parts.append(f"perigee altitude {altitude / 1e3:.6g} km over {body.get('name', 'it')}")
    if _is_number(period):
        parts.append(f"period {period:.6g} s")
    return ["orbit: " + ", ".join(parts)]


def _find_orbit(params: dict) -> dict:
    """The ``orbit`` record of a model, or of the model it wraps (robots on a web)."""
    for record in (params, _record(params.get("model"))):
        orbit = _record(record.get("orbit"))
        if orbit:
            return orbit
    return {}


def _spread(values: list[float], unit: str, counted: bool = True) -> str:
    """``N x V unit`` if all equal to 6 digits (``V unit`` without ``counted``), else
    ``LO to HI unit``."""
    lo, hi = min(values), max(values)
    if f"{lo:.6g}" == f"{hi:.6g}":
        return f"{len(values)} x {lo:.6g} {unit}" if counted else f"{lo:.6g} {unit}"
    return f"{lo:.6g} to {hi:.6g} {unit}"


def _count(n: Any, one: str, many: str = "") -> str:
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _record(value: Any) -> dict:
    return value if isinstance(value, dict) else {}


def _length(value: Any) -> int | None:
    return len(value) if isinstance(value, list) else None


def _numbers(value: Any) -> list[float] | None:
    """``value`` if it is a non-empty list of finite numbers, else None."""
    if not isinstance(value, list) or not value:
        return None
    if not all(_is_number(v) and math.isfinite(v) for v in value):
        return None
    return [float(v) for v in value]


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _is_count(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


__all__ = ["model_lines", "pack"]
