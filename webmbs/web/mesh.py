"""The web record: a planar cable net of nodes and threads, in its own plane coordinates.

A :class:`WebMesh` lies in its x-y plane with the normal along +z and the origin at the hub
centre. Threads are straight, uniform, linearly elastic cables between two nodes, each with
its own section (area, Young's modulus, density, strength); their rest lengths are the
distances between their nodes in ``positions``. The thread mass is lumped half-and-half onto
the two end nodes, as for tether segments (:mod:`webmbs.model.network`).

Build one with the generators (:mod:`webmbs.web.generators`) or directly; it is checked when
built (shapes, values and the topology of :func:`webmbs.web.topology.check_topology`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.web.topology import check_topology

#: Thread kinds: the net itself, hub spokes, cell diagonals, and ties to the hub.
THREAD_KINDS = ("mesh", "radial", "diagonal", "tie")


def frozen(arr: Any, dtype: type = float) -> np.ndarray:
    """A read-only copy of ``arr`` as ``dtype``."""
    out = np.array(arr, dtype=dtype, copy=True)
    out.setflags(write=False)
    return out


def _node_tuple(name: str, values: Any, n: int) -> tuple[int, ...]:
    out = tuple(v.integer_at_least(name, x, 0) for x in values)
    bad = [x for x in out if x >= n]
    if bad:
        raise InputError(f"'{name}' must index the {n} nodes (0 to {n - 1}) (got {bad[0]})")
    return out


MAX_SIZE = 1e12  # [m]: a web far larger than any orbit is a unit mix-up


@dataclass(frozen=True, eq=False)
class WebMesh:
    """A cable net (compared by identity: it holds arrays).

    Attributes:
        positions: node positions in the web's plane coordinates [m], shape (n, 3), n >= 2.
        threads: node index pairs (i, j) of every thread, shape (s, 2), s >= 1.
        thread_area: cross-section areas [m^2], shape (s,), > 0.
        thread_modulus: Young's moduli E [Pa], shape (s,), > 0.
        thread_density: densities [kg/m^3], shape (s,), >= 0.
        thread_strength: ultimate strengths [Pa], shape (s,), > 0 or NaN (unknown).
        thread_kind: one of :data:`THREAD_KINDS` per thread.
        cells: polygons (node index tuples, >= 3 nodes, in order round the polygon) for faces.
        corners: the nodes where daughter satellites sit.
        hub: the node tied to the hub body/facility (it must be at the origin), or None.
        node_names: a unique label per node; empty: ``"n0"``, ``"n1"``, ...
    """

    positions: np.ndarray
    threads: np.ndarray
    thread_area: np.ndarray
    thread_modulus: np.ndarray
    thread_density: np.ndarray
    thread_strength: np.ndarray
    thread_kind: tuple[str, ...]
    cells: tuple[tuple[int, ...], ...] = ()
    corners: tuple[int, ...] = ()
    hub: int | None = None
    node_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        pos = frozen(v.real_array("positions", self.positions, "m"))
        if pos.ndim != 2 or pos.shape[1] != 3 or len(pos) < 2:
            raise InputError(f"'positions' must have shape (n, 3) with n >= 2 (got {pos.shape})")
        if np.abs(pos).max() > MAX_SIZE:  # lengths and areas of the net stay finite
            raise InputError(
                f"'positions' must lie within {MAX_SIZE:g} m of the origin "
                f"(got {float(np.abs(pos).max())!r})"
            )
        n = len(pos)
        raw = np.asarray(self.threads)
        if raw.ndim != 2 or raw.shape[1] != 2 or len(raw) < 1:
            raise InputError(f"'threads' must have shape (s, 2) with s >= 1 (got {raw.shape})")
        if raw.dtype.kind not in "iu":
            raise InputError(f"'threads' must hold integer node indices (got dtype {raw.dtype})")
        threads = frozen(raw, int)
        s = len(threads)
        names = tuple(self.node_names) or tuple(f"n{i}" for i in range(n))
        if len(names) != n or len(set(names)) != n or not all(isinstance(x, str) for x in names):
            raise InputError(f"'node_names' must be {n} unique strings (got {len(names)} names)")
        object.__setattr__(self, "positions", pos)
        object.__setattr__(self, "threads", threads)
        object.__setattr__(self, "node_names", names)
        check_topology(pos, threads, names)
        self._per_thread("thread_area", "m^2", s, strict=True)
        self._per_thread("thread_modulus", "Pa", s, strict=True)
        self._per_thread("thread_density", "kg/m^3", s, strict=False)
        self._check_strength(s)
        kinds = tuple(self.thread_kind)
        if len(kinds) != s:
            raise InputError(f"'thread_kind' must have {s} entries (got {len(kinds)})")
        for kind in kinds:
            v.one_of("thread_kind", kind, THREAD_KINDS)
        object.__setattr__(self, "thread_kind", kinds)
        self._check_nodes(pos)

    def _check_strength(self, s: int) -> None:
        """``thread_strength``: (s,) values > 0 [Pa] or NaN (unknown)."""
        try:
            strength = np.asarray(self.thread_strength, dtype=float)
        except (TypeError, ValueError):
            raise InputError(
                f"'thread_strength' must be numbers [Pa] or NaN (got {self.thread_strength!r})"
            ) from None
        if strength.shape != (s,) or np.isinf(strength).any() or (strength <= 0).any():
            raise InputError(
                f"'thread_strength' must be ({s},) values > 0 [Pa] or NaN "
                f"(got shape {strength.shape}, {v.short_repr(strength)})"
            )
        object.__setattr__(self, "thread_strength", frozen(strength))

    def _check_nodes(self, pos: np.ndarray) -> None:
        """Cells, corners and the hub: node indices in range; the hub at the origin."""
        n = len(pos)
        cells = tuple(_node_tuple("cells", c, n) for c in self.cells)
        for c in cells:
            if len(c) < 3 or len(set(c)) != len(c):
                raise InputError(f"'cells' must be polygons of >= 3 distinct nodes (got {c})")
        object.__setattr__(self, "cells", cells)
        corners = _node_tuple("corners", self.corners, n)
        if len(set(corners)) != len(corners):
            raise InputError(f"'corners' must not repeat a node (got {corners})")
        object.__setattr__(self, "corners", corners)
        if self.hub is not None:
            (hub,) = _node_tuple("hub", (self.hub,), n)
            if np.linalg.norm(pos[hub]) > 1e-9 * max(self.size_of(pos), 1.0):
                raise InputError(
                    f"'positions' of the hub node {hub} must be the origin (the web's "
                    f"coordinates are centred on the hub) (got {pos[hub].tolist()} [m])"
                )
            object.__setattr__(self, "hub", hub)

    def _per_thread(self, name: str, unit: str, s: int, *, strict: bool) -> None:
        arr = v.real_array(name, getattr(self, name), unit)
        if arr.shape != (s,):
            raise InputError(f"'{name}' must have shape ({s},) (got {arr.shape})")
        bad = np.flatnonzero(arr <= 0 if strict else arr < 0)
        if bad.size:
            raise InputError(
                f"'{name}' must be {'>' if strict else '>='} 0 [{unit}] "
                f"(got {float(arr[bad[0]])!r} for thread {bad[0]})"
            )
        object.__setattr__(self, name, frozen(arr))

    @staticmethod
    def size_of(positions: np.ndarray) -> float:
        """The largest distance of a node from the origin [m]."""
        return float(np.linalg.norm(positions, axis=1).max())

    @property
    def n_nodes(self) -> int:
        """Number of nodes n."""
        return len(self.positions)

    @property
    def n_threads(self) -> int:
        """Number of threads s."""
        return len(self.threads)

    @property
    def rest_lengths(self) -> np.ndarray:
        """Unstretched thread lengths, the distances between their nodes [m], shape (s,)."""
        d = self.positions[self.threads[:, 1]] - self.positions[self.threads[:, 0]]
        return np.linalg.norm(d, axis=1)

    @property
    def axial_stiffness(self) -> np.ndarray:
        """E A of every thread [N], shape (s,)."""
        return self.thread_modulus * self.thread_area

    @property
    def thread_mass(self) -> np.ndarray:
        """Mass of every thread, density * area * rest length [kg], shape (s,)."""
        return self.thread_density * self.thread_area * self.rest_lengths

    def lumped_masses(self) -> np.ndarray:
        """Node masses from the threads, half of each thread's mass to each end [kg], (n,)."""
        half = np.repeat(self.thread_mass / 2.0, 2)
        return np.bincount(self.threads.ravel(), weights=half, minlength=self.n_nodes)

    @property
    def total_mass(self) -> float:
        """Mass of all threads [kg]."""
        return float(self.thread_mass.sum())

    @property
    def size(self) -> float:
        """The largest distance of a node from the hub (the origin) [m]."""
        return self.size_of(self.positions)

    def threads_of_kind(self, kind: str) -> np.ndarray:
        """Indices of the threads of one kind (see :data:`THREAD_KINDS`)."""
        v.one_of("kind", kind, THREAD_KINDS)
        return np.array([k for k, x in enumerate(self.thread_kind) if x == kind], dtype=int)

    def node_index(self, node: int | str, name: str = "node") -> int:
        """The index of a node given by index or by name (``name`` is the argument's name)."""
        if isinstance(node, str):
            if node not in self.node_names:
                raise InputError(f"'{name}' must be a node name (got {node!r})")
            return self.node_names.index(node)
        (index,) = _node_tuple(name, (node,), self.n_nodes)
        return index


def per_node(name: str, values: Any, mesh: WebMesh, unit: str) -> np.ndarray:
    """An (n,) array from an (n,) sequence or a mapping {node index or name: value}."""
    if isinstance(values, dict):
        out = np.zeros(mesh.n_nodes)
        for node, value in values.items():
            out[mesh.node_index(node, name)] += v.real(f"{name}[{node!r}]", value, unit)
        return out
    arr = v.real_array(name, values, unit)
    if arr.shape != (mesh.n_nodes,):
        raise InputError(
            f"'{name}' must have shape ({mesh.n_nodes},) or be a dict (got {arr.shape})"
        )
    return arr


def node_sequence(name: str, nodes: Sequence[int | str], mesh: WebMesh) -> tuple[int, ...]:
    """Node indices from indices or names."""
    return tuple(mesh.node_index(x, name) for x in nodes)


__all__ = ["THREAD_KINDS", "WebMesh"]
