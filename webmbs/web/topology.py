"""Graph checks and routes on a web's threads (scipy.sparse.csgraph).

:func:`check_topology` is what :class:`webmbs.web.mesh.WebMesh` runs when it is built: thread
indices in range, no thread joining a node to itself, no two threads joining the same pair of
nodes, no zero-length thread, and one connected net. Every failure raises
:class:`~webmbs.errors.InputError` naming the threads or nodes at fault.

:func:`graph_route` is the shortest path along the threads (by rest length) between two
nodes, e.g. the way a robot crawls from a corner to the hub; :func:`path_threads` turns such
a node path into the threads it runs along.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra

from webmbs.errors import InputError

if TYPE_CHECKING:
    from webmbs.web.mesh import WebMesh


def _name(names: Sequence[str], node: int) -> str:
    return f"node {node} ({names[node]!r})" if names else f"node {node}"


def check_topology(
    positions: np.ndarray, threads: np.ndarray, node_names: Sequence[str] = ()
) -> None:
    """Raise :class:`InputError` unless ``threads`` (s, 2) form one connected net of the
    ``positions`` (n, 3) [m] without self-loops, duplicates or zero-length threads."""
    n = len(positions)
    for k, (i, j) in enumerate(threads):
        if not (0 <= i < n and 0 <= j < n):
            raise InputError(
                f"'threads' must index the {n} nodes (0 to {n - 1}) "
                f"(got thread {k} joining nodes ({i}, {j}))"
            )
        if i == j:
            raise InputError(
                f"'threads' must join two different nodes (got thread {k} joining "
                f"{_name(node_names, int(i))} to itself)"
            )
    pairs = np.sort(threads, axis=1)
    seen: dict[tuple[int, int], int] = {}
    for k, (i, j) in enumerate(pairs):
        key = (int(i), int(j))
        if key in seen:
            raise InputError(
                f"'threads' must join each pair of nodes at most once (got threads {seen[key]} "
                f"and {k} both joining nodes {key[0]} and {key[1]})"
            )
        seen[key] = k
    lengths = np.linalg.norm(positions[threads[:, 1]] - positions[threads[:, 0]], axis=1)
    scale = max(float(np.ptp(positions, axis=0).max()), 1.0)
    for k in np.flatnonzero(lengths <= 1e-12 * scale):
        i, j = (int(x) for x in threads[k])
        raise InputError(
            f"'threads' must have a length > 0 [m] (got thread {k} joining {_name(node_names, i)} "
            f"and {_name(node_names, j)}, both at {positions[i].tolist()})"
        )
    count, labels = _components(n, threads)
    if count > 1:
        sizes = np.bincount(labels, minlength=count)
        main = int(np.argmax(sizes))
        parts = [
            f"{_name(node_names, int(np.flatnonzero(labels == c)[0]))} ({sizes[c]} nodes)"
            for c in range(count)
            if c != main
        ]
        raise InputError(
            f"'threads' must join all {n} nodes into one net (got {count} separate parts: the "
            f"largest has {sizes[main]} nodes; the others contain {', '.join(parts)})"
        )


def _components(n: int, threads: np.ndarray) -> tuple[int, np.ndarray]:
    ones = np.ones(len(threads))
    graph = coo_matrix((ones, (threads[:, 0], threads[:, 1])), shape=(n, n))
    count, labels = connected_components(graph, directed=False)
    return int(count), labels


def _graph(mesh: WebMesh) -> coo_matrix:
    t = mesh.threads
    return coo_matrix((mesh.rest_lengths, (t[:, 0], t[:, 1])), shape=(mesh.n_nodes,) * 2)


def graph_route(mesh: WebMesh, start: int | str, end: int | str) -> tuple[int, ...]:
    """The nodes of the shortest path from ``start`` to ``end`` along the threads, measured
    by rest length [m] (Dijkstra), both ends included. Nodes are indices or names."""
    a = mesh.node_index(start, "start")
    b = mesh.node_index(end, "end")
    _, previous = dijkstra(
        _graph(mesh).tocsr(), directed=False, indices=a, return_predecessors=True
    )
    if a != b and previous[b] < 0:  # cannot happen for a validated (connected) mesh
        raise InputError(f"'end' node {b} cannot be reached from 'start' node {a}")
    path = [b]
    while path[-1] != a:
        path.append(int(previous[path[-1]]))
    return tuple(reversed(path))


def path_threads(mesh: WebMesh, path: Sequence[int]) -> tuple[int, ...]:
    """The thread indices joining consecutive nodes of ``path`` (node indices)."""
    index = {(int(i), int(j)): k for k, (i, j) in enumerate(np.sort(mesh.threads, axis=1))}
    nodes = [mesh.node_index(p, "path") for p in path]
    out = []
    for pos, (i, j) in enumerate(itertools.pairwise(nodes)):
        k = index.get((min(i, j), max(i, j)))
        if k is None:
            raise InputError(
                f"'path' must step along threads (got nodes {i} and {j} at path positions "
                f"{pos} and {pos + 1}, which no thread joins)"
            )
        out.append(k)
    return tuple(out)


__all__ = ["check_topology", "graph_route", "path_threads"]
