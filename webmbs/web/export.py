"""Export a web's geometry to trimesh: faces from its cells, lines from its threads.

``to_trimesh(mesh)`` is a :class:`trimesh.Trimesh` of the cells (each polygon cut into a
triangle fan from its first node), ``threads_path(mesh)`` a :class:`trimesh.path.Path3D`
with one line per thread, in thread order. Both keep the mesh's node order as their vertex
order (no merging or reordering), so per-node and per-thread data stay aligned; pass
``positions`` (n, 3) [m] to export a deformed configuration, e.g. an equilibrium's.
Save them with trimesh's own ``export`` (PLY, GLB, OBJ, STL, ...).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import trimesh
from trimesh.path import Path3D
from trimesh.path.entities import Line

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.web.mesh import WebMesh


def _vertices(mesh: WebMesh, positions: Any) -> np.ndarray:
    if positions is None:
        return np.array(mesh.positions)
    pos = v.real_array("positions", positions, "m")
    if pos.shape != (mesh.n_nodes, 3):
        raise InputError(f"'positions' must have shape ({mesh.n_nodes}, 3) (got {pos.shape})")
    return pos


def fan_triangles(mesh: WebMesh) -> np.ndarray:
    """The cells cut into triangles (first node, k, k + 1), shape (f, 3)."""
    faces = [(c[0], c[k], c[k + 1]) for c in mesh.cells for k in range(1, len(c) - 1)]
    return np.array(faces, dtype=int).reshape(-1, 3)


def to_trimesh(mesh: WebMesh, positions: Any = None) -> trimesh.Trimesh:
    """The web's cells as a triangle surface (vertices = the nodes, in order)."""
    if not mesh.cells:
        raise InputError(
            "'mesh' must have cells to make faces from (got none); use threads_path for a "
            "net of threads only"
        )
    return trimesh.Trimesh(_vertices(mesh, positions), fan_triangles(mesh), process=False)


def threads_path(mesh: WebMesh, positions: Any = None) -> Path3D:
    """The threads as a 3-D path: one :class:`~trimesh.path.entities.Line` per thread."""
    entities = [Line(points=np.array(pair)) for pair in mesh.threads]
    return Path3D(entities=entities, vertices=_vertices(mesh, positions), process=False)


__all__ = ["fan_triangles", "threads_path", "to_trimesh"]
