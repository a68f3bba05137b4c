"""Exports for visual inspection, each reading a run's :class:`~webmbs.results.series.Results`
(and the network topology stored in its metadata), each written atomically:

- :func:`write_pvd` (:mod:`.vtk`): a ParaView time series, ``.pvd`` + one ``.vtu`` per
  frame (meshio), nodes, threads as lines and bodies as vertex cells, with tension, strain,
  speed and mass arrays, and a contact run's meshes as triangle cells;
- :func:`write_geometry` (:mod:`.geometry`): GLB or PLY of one frame (trimesh): threads as
  tubes (and, in GLB, as a line path), nodes as spheres, rigid bodies as boxes, or as their
  contact meshes (:mod:`.meshes`), with the fixed contact meshes;
- :func:`write_snapshot` (:mod:`.snapshot`): a headless PNG of one frame (matplotlib 3-D;
  trimesh's own renderer needs OpenGL);
- :func:`write_animation` (:mod:`.animation`): a GIF of a run (matplotlib's PillowWriter).

Submodules are imported on first use, so ``import webmbs`` does not load meshio or trimesh.
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "Topology": "topology",
    "FramePoints": "topology",
    "frame_points": "topology",
    "network_topology": "topology",
    "write_pvd": "vtk",
    "read_pvd": "vtk",
    "frame_mesh": "vtk",
    "contact_meshes": "meshes",
    "PlacedMesh": "meshes",
    "frame_pose": "meshes",
    "scene_at": "geometry",
    "write_geometry": "geometry",
    "write_snapshot": "snapshot",
    "snapshot_figure": "snapshot",
    "Marks": "marks",
    "run_marks": "marks",
    "robot_points": "marks",
    "write_animation": "animation",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
