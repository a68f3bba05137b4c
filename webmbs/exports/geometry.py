"""Geometry of one frame of a run as trimesh objects, saved as GLB or PLY.

:func:`scene_at` gives a :class:`trimesh.Scene` with these geometries:

- ``threads``: one open tube per segment (``sides`` vertices around each end, so
  ``2 sides`` vertices and ``2 sides`` triangles per segment, in segment order), coloured by
  tension (viridis, zero to the frame's peak);
- ``nodes``: one icosphere per node (42 vertices each, in node order), its radius growing
  with the cube root of the node's mass;
- ``bodies``: one box per rigid body without a contact mesh (8 vertices each), if there
  are any;
- ``body_NAME``: the contact mesh of body ``NAME`` at its pose (its own vertices and
  triangles, in order; :func:`webmbs.exports.meshes.contact_meshes`), for every body that
  has one, and ``fixed_I``: the I-th fixed contact mesh, where the simulation frame puts it;
- ``thread_lines``: a :class:`trimesh.path.Path3D` with one line per segment whose vertices
  are the anchors (GLB only: PLY holds one triangle mesh).

:func:`write_geometry` writes the scene as ``.glb`` or, concatenated into one mesh in the
order threads, nodes, bodies, contact meshes, as ``.ply``. Sizes default to fractions of
the frame's extent (the largest side of the anchors' bounding box [m]) so every model is
visible; positions in ``"relative"`` (centre of mass, LVLH axes) or ``"inertial"``
coordinates [m].

Precision. GLB vertices and trimesh's PLY vertices are float32, whose spacing is 0.5 m at the
7e6 m of Earth-centred coordinates: a 20 m web would be drawn 0.25 m off, its threads
thinner than the rounding. So in ``"inertial"`` coordinates every GLB geometry holds its
vertices relative to the frame's ``origin`` (the centre of the anchors' bounding box, kept in
float64 as each scene node's translation, which glTF stores as JSON numbers: a viewer, or
``trimesh.load(...).to_geometry()``, places them at origin + vertex), and the PLY is written
here with double-precision vertices. ``"relative"`` coordinates are small: origin 0.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
from matplotlib import colormaps
from trimesh.path import Path3D
from trimesh.path.entities import Line

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.exports.meshes import FIXED, PlacedMesh, contact_meshes
from webmbs.exports.topology import Topology, frame_indices, frame_points
from webmbs.results.files import atomic_write, make_folder
from webmbs.results.series import Results

ICOSPHERE_VERTICES = 42  # trimesh.creation.icosphere(subdivisions=1)
BOX_VERTICES = 8
BODY_COLOUR = (230, 140, 40, 255)
FIXED_COLOUR = (120, 150, 190, 255)


def tubes(starts: np.ndarray, ends: np.ndarray, radius: float, sides: int = 6) -> trimesh.Trimesh:
    """Open tubes of ``radius`` [m] from ``starts`` to ``ends`` (each (s, 3) [m])."""
    starts = np.asarray(starts, dtype=float).reshape(-1, 3)
    ends = np.asarray(ends, dtype=float).reshape(-1, 3)
    d = ends - starts
    length = np.linalg.norm(d, axis=1, keepdims=True)
    axis = np.where(length > 0, d / np.where(length > 0, length, 1.0), [[0.0, 0.0, 1.0]])
    helper = np.where(np.abs(axis[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    w = np.cross(axis, u)
    theta = 2.0 * np.pi * np.arange(sides) / sides
    ring = radius * (
        np.cos(theta)[None, :, None] * u[:, None] + np.sin(theta)[None, :, None] * w[:, None]
    )  # (s, sides, 3)
    verts = np.concatenate([starts[:, None] + ring, ends[:, None] + ring], axis=1)
    i = np.arange(sides)
    j = (i + 1) % sides
    quad = np.concatenate(
        [np.stack([i, j, sides + i], 1), np.stack([j, sides + j, sides + i], 1)], axis=0
    )
    offsets = (2 * sides * np.arange(len(starts)))[:, None, None]
    faces = (quad[None] + offsets).reshape(-1, 3)
    return trimesh.Trimesh(verts.reshape(-1, 3), faces, process=False)


def _placed(template: trimesh.Trimesh, centres: np.ndarray, scales: np.ndarray) -> trimesh.Trimesh:
    n = len(centres)
    verts = template.vertices[None] * np.asarray(scales)[:, None, None] + centres[:, None]
    faces = template.faces[None] + (len(template.vertices) * np.arange(n))[:, None, None]
    return trimesh.Trimesh(verts.reshape(-1, 3), faces.reshape(-1, 3), process=False)


def _colours(values: np.ndarray, per: int) -> np.ndarray:
    values = np.nan_to_num(np.asarray(values, dtype=float))
    top = values.max() if values.size and values.max() > 0 else 1.0
    rgba = (colormaps["viridis"](np.clip(values / top, 0.0, 1.0)) * 255).astype(np.uint8)
    return np.repeat(rgba, per, axis=0)


def scene_at(
    results: Results,
    frame: int = -1,
    *,
    topology: Topology | None = None,
    coordinates: str = "relative",
    thread_radius: float | None = None,
    node_radius: float | None = None,
    body_size: float | None = None,
    sides: int = 6,
) -> trimesh.Scene:
    """The scene of sample ``frame`` (see the module docstring).

    Args:
        thread_radius: tube radius [m]; default 0.4 % of the frame's extent.
        node_radius: radius of the heaviest node's sphere [m]; default 1.5 % of the extent.
        body_size: side of a body's box [m]; default 4 % of the extent.
        sides: vertices around each tube end, >= 3.
    """
    topo = Topology.of(results, topology)
    (k,) = frame_indices(len(results.time), frames=[frame])
    sides = v.integer_at_least("sides", sides, 3)
    pts = frame_points(results, topo, coordinates)
    anchors, bodies = pts.anchors[k], pts.bodies[k]
    allp = np.concatenate([anchors, bodies])
    extent = max(float(np.ptp(allp, axis=0).max()), 1e-3)
    # float32 vertices near the origin; the origin itself in float64 (module notes)
    origin = np.zeros(3)
    if coordinates == "inertial":
        origin = 0.5 * (allp.min(axis=0) + allp.max(axis=0))
        anchors, bodies = anchors - origin, bodies - origin
    place = trimesh.transformations.translation_matrix(origin)
    thread_radius = v.positive("thread_radius", thread_radius or 0.004 * extent, "m")
    node_radius = v.positive("node_radius", node_radius or 0.015 * extent, "m")
    body_size = v.positive("body_size", body_size or 0.04 * extent, "m")
    scene = trimesh.Scene()
    seg = topo.segments
    if topo.n_segments:
        threads = tubes(anchors[seg[:, 0]], anchors[seg[:, 1]], thread_radius, sides)
        threads.visual.vertex_colors = _colours(results["tension"].values[k], 2 * sides)
        scene.add_geometry(threads, geom_name="threads", transform=place)
        lines = Path3D(
            entities=[Line(points=np.array(pair)) for pair in seg],
            vertices=anchors.copy(),
            process=False,
        )
        scene.add_geometry(lines, geom_name="thread_lines", transform=place)
    masses = pts.node_masses[k]
    scale = node_radius * np.maximum(np.cbrt(masses / max(masses.max(), 1e-300)), 0.3)
    sphere = trimesh.creation.icosphere(subdivisions=1)
    nodes = _placed(sphere, anchors[: topo.n_nodes], scale)
    nodes.visual.vertex_colors = np.tile([[200, 200, 200, 255]], (len(nodes.vertices), 1))
    scene.add_geometry(nodes, geom_name="nodes", transform=place)
    meshes = contact_meshes(results, topo, coordinates)
    boxed = sorted(set(range(topo.n_bodies)) - {m.body for m in meshes})
    if boxed:
        box = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
        boxes = _placed(box, bodies[boxed], np.full(len(boxed), body_size))
        boxes.visual.vertex_colors = np.tile([BODY_COLOUR], (len(boxes.vertices), 1))
        scene.add_geometry(boxes, geom_name="bodies", transform=place)
    _add_meshes(scene, meshes, topo, k, origin)
    return scene


def _add_meshes(
    scene: trimesh.Scene, meshes: list[PlacedMesh], topo: Topology, k: int, origin: np.ndarray
) -> None:
    """Add every contact mesh at sample ``k`` to ``scene``, its vertices about ``origin``
    [m] (the scene's float64 translation, module notes)."""
    place = trimesh.transformations.translation_matrix(origin)
    fixed = 0
    for mesh in meshes:
        if mesh.body == FIXED:
            name, colour, fixed = f"fixed_{fixed}", FIXED_COLOUR, fixed + 1
        else:
            name, colour = f"body_{topo.body_names[mesh.body]}", BODY_COLOUR
        solid = trimesh.Trimesh(mesh.at(k) - origin, mesh.faces, process=False)
        solid.visual.vertex_colors = np.tile([colour], (len(solid.vertices), 1))
        scene.add_geometry(solid, geom_name=name, transform=place)


def ply_bytes(mesh: trimesh.Trimesh) -> bytes:
    """A binary little-endian PLY of ``mesh``: double-precision vertices [m] with their
    RGBA colours, triangle faces (trimesh's own writer rounds vertices to float32)."""
    verts = np.asarray(mesh.vertices, dtype="<f8")
    faces = np.asarray(mesh.faces, dtype="<i4")
    rgba = np.asarray(mesh.visual.vertex_colors, dtype=np.uint8).reshape(len(verts), 4)
    vertex = np.empty(len(verts), dtype=[("xyz", "<f8", (3,)), ("rgba", "u1", (4,))])
    vertex["xyz"], vertex["rgba"] = verts, rgba
    face = np.empty(len(faces), dtype=[("count", "u1"), ("index", "<i4", (3,))])
    face["count"], face["index"] = 3, faces
    header = "\n".join(
        [
            "ply",
            "format binary_little_endian 1.0",
            "comment webmbs export, coordinates [m]",
            f"element vertex {len(verts)}",
            *(f"property double {axis}" for axis in "xyz"),
            *(f"property uchar {c}" for c in ("red", "green", "blue", "alpha")),
            f"element face {len(faces)}",
            "property list uchar int vertex_indices",
            "end_header",
            "",
        ]
    )
    return header.encode("ascii") + vertex.tobytes() + face.tobytes()


def write_geometry(
    results: Results,
    path: str | Path,
    frame: int = -1,
    *,
    topology: Topology | None = None,
    coordinates: str = "relative",
    thread_radius: float | None = None,
    sides: int = 6,
) -> Path:
    """Write sample ``frame`` as ``.glb`` (the scene) or ``.ply`` (one mesh); return the path."""
    path = Path(path)
    kind = path.suffix.lower().lstrip(".")
    if kind not in ("glb", "ply"):
        raise InputError(f"'path' must end in .glb or .ply (got {str(path)!r})")
    scene = scene_at(
        results,
        frame,
        topology=topology,
        coordinates=coordinates,
        thread_radius=thread_radius,
        sides=sides,
    )
    if kind == "glb":
        data = scene.export(file_type="glb")
    else:
        meshes = []
        for name, geometry in scene.geometry.items():  # threads, nodes, bodies, meshes
            transform, _ = scene.graph[name]  # each node is named after its geometry
            if isinstance(geometry, trimesh.Trimesh):
                mesh = geometry.copy()
                mesh.vertices = geometry.vertices + transform[:3, 3]  # float64 (module notes)
                meshes.append(mesh)
        data = ply_bytes(trimesh.util.concatenate(meshes))
    make_folder(path.parent, "'path'")
    atomic_write(path, lambda fh: fh.write(data))
    return path
