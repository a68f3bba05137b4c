"""ParaView time series: one ``.vtu`` per exported sample (written with meshio) and a
``.pvd`` collection that plays them in time, every file written atomically, the ``.pvd``
last (a reader that sees it sees every frame).

Each frame is an unstructured grid whose points are the anchors (the nodes, then the rigid
bodies' attachment points, see :mod:`webmbs.exports.topology`) followed by the body
centres (then, with contact, the meshes' vertices), with these cell blocks:

- ``line`` cells, one per segment (thread), in segment order, with cell data ``tension``
  [N], ``strain`` [-] (NaN if the run has no strain series), ``segment_id`` and
  ``body_id`` = -1;
- ``vertex`` cells, one per rigid body, with ``body_id`` = the body's index (``tension``,
  ``strain`` NaN, ``segment_id`` = -1);
- for a run with contact, ``triangle`` cells: every contact mesh
  (:func:`webmbs.exports.meshes.contact_meshes`: the bodies' meshes at their pose, then the
  fixed ones), its vertices appended to the points after the body centres, with
  ``body_id`` = the body's index (-1 for a fixed mesh), ``mesh_id`` = the mesh's index
  (-1 on every other cell; the array exists only when there are meshes), ``segment_id``
  = -1 and ``tension``, ``strain`` NaN. Their points have ``speed`` NaN, ``mass`` 0.

Point data: ``speed`` [m/s] (relative to the centre of mass), ``mass`` [kg] (node masses;
body centres carry the body mass, attachment points 0) and ``node_id`` (-1 off the nodes).
Positions in ``"relative"`` (centre of mass, LVLH axes) or ``"inertial"`` coordinates [m].
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import meshio
import numpy as np

from webmbs.exports.meshes import PlacedMesh, contact_meshes
from webmbs.exports.topology import FramePoints, Topology, frame_indices, frame_points
from webmbs.results.files import atomic_path, atomic_write, make_folder
from webmbs.results.series import Results


def frame_mesh(
    results: Results,
    topology: Topology,
    points: FramePoints,
    k: int,
    meshes: Sequence[PlacedMesh] = (),
) -> meshio.Mesh:
    """The meshio mesh of sample ``k`` (see the module docstring for its layout), with the
    triangles of ``meshes`` (placed in the coordinates of ``points``)."""
    n_anchor = topology.n_anchors
    nb = topology.n_bodies
    ns = topology.n_segments
    xyz = np.concatenate([points.anchors[k], points.bodies[k]], axis=0)
    mass = np.zeros(n_anchor + nb)
    mass[: topology.n_nodes] = points.node_masses[k]
    mass[n_anchor:] = topology.body_masses
    speed = np.zeros(n_anchor + nb)
    speed[:n_anchor] = points.speeds[k]
    if nb:
        com_v = np.asarray(results["com_velocity"].values[k])
        speed[n_anchor:] = np.linalg.norm(results["body_velocity"].values[k] - com_v, axis=-1)
    node_id = np.full(n_anchor + nb, -1, dtype=np.int64)
    node_id[: topology.n_nodes] = np.arange(topology.n_nodes)
    tension = np.asarray(results["tension"].values[k], dtype=float) if ns else np.zeros(0)
    strain = (
        np.asarray(results["strain"].values[k], dtype=float)
        if "strain" in results
        else np.full(ns, np.nan)
    )
    cells = [("line", topology.segments)]
    cell_data: dict[str, list[np.ndarray]] = {
        "tension": [tension],
        "strain": [strain],
        "segment_id": [np.arange(ns, dtype=np.int64)],
        "body_id": [np.full(ns, -1, dtype=np.int64)],
    }
    if nb:
        cells.append(("vertex", (n_anchor + np.arange(nb)).reshape(-1, 1)))
        cell_data["tension"].append(np.full(nb, np.nan))
        cell_data["strain"].append(np.full(nb, np.nan))
        cell_data["segment_id"].append(np.full(nb, -1, dtype=np.int64))
        cell_data["body_id"].append(np.arange(nb, dtype=np.int64))
    point_data = {"speed": speed, "mass": mass, "node_id": node_id}
    if meshes:
        xyz = _add_meshes(xyz, cells, cell_data, point_data, meshes, k)
    return meshio.Mesh(xyz, cells, point_data=point_data, cell_data=cell_data)


def _add_meshes(
    xyz: np.ndarray,
    cells: list[tuple[str, np.ndarray]],
    cell_data: dict[str, list[np.ndarray]],
    point_data: dict[str, np.ndarray],
    meshes: Sequence[PlacedMesh],
    k: int,
) -> np.ndarray:
    """Append the triangles of ``meshes`` at sample ``k`` to ``cells`` and their cell and
    point data (in place); return the points [m] with the meshes' vertices after them."""
    cell_data["mesh_id"] = [np.full(len(block), -1, dtype=np.int64) for _, block in cells]
    parts, start = [xyz], len(xyz)
    for m, mesh in enumerate(meshes):
        nf = len(mesh.faces)
        cells.append(("triangle", start + mesh.faces))
        cell_data["tension"].append(np.full(nf, np.nan))
        cell_data["strain"].append(np.full(nf, np.nan))
        cell_data["segment_id"].append(np.full(nf, -1, dtype=np.int64))
        cell_data["body_id"].append(np.full(nf, mesh.body, dtype=np.int64))
        cell_data["mesh_id"].append(np.full(nf, m, dtype=np.int64))
        parts.append(mesh.at(k))
        start += len(mesh.vertices)
    added = start - len(xyz)
    point_data["speed"] = np.concatenate([point_data["speed"], np.full(added, np.nan)])
    point_data["mass"] = np.concatenate([point_data["mass"], np.zeros(added)])
    point_data["node_id"] = np.concatenate(
        [point_data["node_id"], np.full(added, -1, dtype=np.int64)]
    )
    return np.concatenate(parts, axis=0)


def write_pvd(
    results: Results,
    folder: str | Path,
    *,
    name: str = "run",
    topology: Topology | None = None,
    coordinates: str = "relative",
    every: int = 1,
    frames: Any = None,
) -> Path:
    """Write ``name_XXXXX.vtu`` for the chosen samples and ``name.pvd``; return the pvd.

    Args:
        results: a run's results (``position``, ``velocity``, ``com_position``,
            ``com_velocity``, ``tension``; bodies' ``body_position``/``body_velocity``;
            with contact, the meshes in ``metadata["contact"]`` are drawn as triangles).
        folder: output folder (created).
        name: file name stem.
        topology: the network's topology; default the one stored in ``results.metadata``.
        coordinates: ``"relative"`` (centre of mass, LVLH axes) or ``"inertial"`` [m].
        every: sample stride (when ``frames`` is None).
        frames: sample indices to write instead of every ``every``-th.
    """
    topo = Topology.of(results, topology)
    points = frame_points(results, topo, coordinates)
    meshes = contact_meshes(results, topo, coordinates)
    folder = make_folder(folder, "'folder'")
    entries = []
    for k in frame_indices(len(results.time), every, frames):
        fname = f"{name}_{k:05d}.vtu"
        mesh = frame_mesh(results, topo, points, k, meshes)
        with atomic_path(folder / fname) as tmp:
            meshio.write(tmp, mesh, file_format="vtu")
        entries.append(f'    <DataSet timestep="{results.time[k]:.17g}" file="{fname}"/>')
    pvd = "\n".join(
        [
            '<?xml version="1.0"?>',
            '<VTKFile type="Collection" version="0.1">',
            f"  <!-- webmbs {name}: {coordinates} coordinates [m], time [s] -->",
            "  <Collection>",
            *entries,
            "  </Collection>",
            "</VTKFile>",
            "",
        ]
    )
    path = folder / f"{name}.pvd"
    atomic_write(path, lambda fh: fh.write(pvd), mode="w")
    return path


def read_pvd(path: str | Path) -> list[tuple[float, Path]]:
    """The ``(time [s], frame file)`` entries of a ``.pvd`` collection, in order."""
    import xml.etree.ElementTree as ET

    path = Path(path)
    root = ET.parse(path).getroot()
    return [
        (float(d.attrib["timestep"]), path.parent / d.attrib["file"]) for d in root.iter("DataSet")
    ]
