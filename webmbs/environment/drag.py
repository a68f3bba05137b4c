"""Aerodynamic drag forces, vectorised over bodies and tether segments.

Pure functions of arrays in inertial axes whose z is the Earth's spin axis:

- relative wind v_rel = v - omega_E e_z x r (an atmosphere turning with the Earth);
- compact body: F = -(1/2) rho (C_d A) |v_rel| v_rel;
- cylindrical segment (cross-flow principle): only the wind normal to the chord acts,
  v_n = v_rel - (v_rel . u) u, F = -(1/2) rho C_d d l |v_n| v_n, shared equally by the
  segment's two nodes.

The shapes are checked (cheaply, these run every step); the values are not.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs import validators as check
from webmbs.errors import InputError


def relative_wind(r: np.ndarray, v: np.ndarray, omega_earth: float) -> np.ndarray:
    """Velocity relative to the co-rotating atmosphere, v - omega_E e_z x r [m/s], (n, 3),
    for positions ``r`` (n, 3) [m], velocities ``v`` (n, 3) [m/s] and the Earth's rotation
    rate ``omega_earth`` [rad/s]."""
    r = _vectors("r", r, "m")
    return wind_kernel(r, _vectors("v", v, "m/s", r.shape[0]), omega_earth)


def wind_kernel(r: np.ndarray, v: np.ndarray, omega_earth: float) -> np.ndarray:
    """:func:`relative_wind` without the checks (float (n, 3) arrays; the time loop's)."""
    out = v.copy()
    out[:, 0] += omega_earth * r[:, 1]
    out[:, 1] -= omega_earth * r[:, 0]
    return out


def compact_drag(rho: np.ndarray, v_rel: np.ndarray, cd_area: np.ndarray) -> np.ndarray:
    """Drag on compact bodies, -(1/2) rho (C_d A) |v_rel| v_rel [N], (n, 3): densities ``rho``
    (n,) [kg/m^3], relative winds ``v_rel`` (n, 3) [m/s], drag areas ``cd_area`` = C_d A (n,)
    [m^2] (scalars broadcast)."""
    v_rel = _vectors("v_rel", v_rel, "m/s")
    n = v_rel.shape[0]
    return compact_kernel(_per_item("rho", rho, n), v_rel, _per_item("cd_area", cd_area, n))


def compact_kernel(rho: np.ndarray, v_rel: np.ndarray, cd_area: np.ndarray) -> np.ndarray:
    """:func:`compact_drag` without the checks (float arrays of matching length)."""
    return (-0.5 * rho * cd_area * _norm(v_rel))[:, None] * v_rel


def segment_drag(
    rho: np.ndarray,
    v_rel: np.ndarray,
    chord: np.ndarray,
    diameter: np.ndarray,
    cd: float | np.ndarray,
) -> np.ndarray:
    """Cross-flow drag on cylindrical segments [N], (m, 3): densities ``rho`` (m,) [kg/m^3],
    relative winds ``v_rel`` (m, 3) [m/s] (at the segments' midpoints), chords ``chord``
    (m, 3) = node j - node i [m], diameters ``diameter`` (m,) [m], drag coefficients ``cd``
    (scalar or (m,)) [-]. A zero-length chord carries no force."""
    v_rel = _vectors("v_rel", v_rel, "m/s")
    m = v_rel.shape[0]
    chord = _vectors("chord", chord, "m", m)
    return segment_kernel(
        _per_item("rho", rho, m),
        v_rel,
        chord,
        _per_item("diameter", diameter, m),
        _per_item("cd", cd, m),
    )


def segment_kernel(
    rho: np.ndarray, v_rel: np.ndarray, chord: np.ndarray, diameter: np.ndarray, cd: Any
) -> np.ndarray:
    """:func:`segment_drag` without the checks (float arrays of matching length; ``cd`` a
    number or an array)."""
    length = _norm(chord)
    u = chord / np.where(length > 0.0, length, 1.0)[:, None]
    v_n = v_rel - np.einsum("ij,ij->i", v_rel, u)[:, None] * u
    return (-0.5 * rho * cd * diameter * length * _norm(v_n))[:, None] * v_n


def spread_to_nodes(segment_force: np.ndarray, segments: np.ndarray, n_nodes: int) -> np.ndarray:
    """Nodal forces (n_nodes, 3) [N] from segment forces (m, 3) [N], half of each to each of
    the segment's two nodes ``segments`` (m, 2) (integer node indices in [0, n_nodes))."""
    segment_force = _vectors("segment_force", segment_force, "N")
    pairs = _segments(segments, segment_force.shape[0], n_nodes)
    return spread_kernel(segment_force, pairs, n_nodes)


def spread_kernel(segment_force: np.ndarray, pairs: np.ndarray, n_nodes: int) -> np.ndarray:
    """:func:`spread_to_nodes` without the checks (``pairs`` an int (m, 2) array)."""
    index = pairs.ravel()
    half = np.repeat(0.5 * segment_force, 2, axis=0)
    return np.stack(
        [np.bincount(index, weights=half[:, c], minlength=n_nodes) for c in range(3)], axis=1
    )


def _norm(vectors: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("ij,ij->i", vectors, vectors))


def _vectors(name: str, value: Any, unit: str, rows: int | None = None) -> np.ndarray:
    """``value`` as a float (n, 3) array (with ``rows`` rows when given), or InputError."""
    arr = check.numeric_array(name, value, "an (n, 3) array", unit)
    if arr.ndim != 2 or arr.shape[1] != 3 or (rows is not None and arr.shape[0] != rows):
        wanted = "(n, 3)" if rows is None else f"({rows}, 3)"
        raise InputError(f"'{name}' must be a {wanted} array [{unit}] (got shape {arr.shape})")
    return arr


def _per_item(name: str, value: Any, rows: int) -> np.ndarray:
    """A scalar or a length-``rows`` array as a float (rows,) array, or InputError."""
    arr = check.numeric_array(name, value, f"a number or a ({rows},) array")
    if arr.ndim == 0:
        return np.full(rows, float(arr))
    if arr.shape != (rows,):
        raise InputError(f"'{name}' must be a number or a ({rows},) array (got shape {arr.shape})")
    return arr


def _segments(value: Any, rows: int, n_nodes: int) -> np.ndarray:
    """Segment node pairs as an int (rows, 2) array of indices in [0, n_nodes)."""
    n_nodes = check.integer_at_least("n_nodes", n_nodes, 0)
    arr = np.asarray(value)
    if arr.size == 0 and rows == 0:
        return np.zeros((0, 2), dtype=np.intp)
    if arr.dtype.kind not in "iu" or arr.shape != (rows, 2):
        raise InputError(
            f"'segments' must be a ({rows}, 2) array of integer node indices "
            f"(got {arr.dtype} of shape {arr.shape})"
        )
    if arr.size and (arr.min() < 0 or arr.max() >= n_nodes):
        raise InputError(
            f"'segments' must hold node indices in [0, {n_nodes - 1}] "
            f"(got {int(arr.min())}..{int(arr.max())})"
        )
    return arr.astype(np.intp, copy=False)
