"""A headless PNG snapshot of one frame: matplotlib's 3-D axes on the Agg backend.

trimesh renders PNGs through OpenGL (pyglet), which a headless machine (no display, no GL
context) does not have, so the snapshot draws the same geometry with matplotlib instead:
threads as lines coloured by tension (viridis, with a colour bar [N]), nodes as dots sized
by mass, rigid bodies as squares. Axes are the export coordinates [m] (``"relative"``:
x radial, y along-track, z orbit normal, from the centre of mass), with equal scales.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import Normalize
from mpl_toolkits.mplot3d.art3d import Line3DCollection

from webmbs.exports.topology import FramePoints, Topology, frame_indices, frame_points
from webmbs.results.series import Results
from webmbs.viz.plotting import plt, save_figure


def cube_limits(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre and half-width of a cube holding ``points`` (..., 3) [m]."""
    flat = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = flat.min(axis=0), flat.max(axis=0)
    return 0.5 * (lo + hi), max(0.5 * float((hi - lo).max()) * 1.05, 1e-3)


def draw_frame(
    ax: Any,
    results: Results,
    topology: Topology,
    points: FramePoints,
    k: int,
    norm: Normalize,
    limits: tuple[np.ndarray, float],
    coordinates: str,
) -> Any:
    """Draw sample ``k`` into the 3-D axes ``ax``; return the thread line collection."""
    ax.clear()
    anchors = points.anchors[k]
    seg = topology.segments
    lines = Line3DCollection(anchors[seg], cmap="viridis", norm=norm, linewidths=1.2)
    if topology.n_segments:
        lines.set_array(np.nan_to_num(np.asarray(results["tension"].values[k], dtype=float)))
    ax.add_collection3d(lines)
    masses = points.node_masses[k]
    size = 4.0 + 40.0 * np.cbrt(masses / max(masses.max(), 1e-300))
    nodes = anchors[: topology.n_nodes]
    ax.scatter(nodes[:, 0], nodes[:, 1], nodes[:, 2], s=size, c="0.25", depthshade=False)
    if topology.n_bodies:
        b = points.bodies[k]
        ax.scatter(b[:, 0], b[:, 1], b[:, 2], s=80, marker="s", c="tab:orange", depthshade=False)
    centre, half = limits
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1.0, 1.0, 1.0))
    names = ("radial x", "along-track y", "normal z") if coordinates == "relative" else "xyz"
    ax.set_xlabel(f"{names[0]} [m]", fontsize=8)
    ax.set_ylabel(f"{names[1]} [m]", fontsize=8)
    ax.set_zlabel(f"{names[2]} [m]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(f"t = {results.time[k]:.6g} s", fontsize=9)
    return lines


def tension_norm(results: Results, indices: list[int]) -> Normalize:
    """Colour scale of the tension from zero to its peak over ``indices`` [N]."""
    if "tension" not in results or results["tension"].values.shape[1] == 0:
        return Normalize(0.0, 1.0)
    peak = float(np.nanmax(np.asarray(results["tension"].values)[indices], initial=0.0))
    return Normalize(0.0, peak if peak > 0 else 1.0)


def write_snapshot(
    results: Results,
    path: str | Path,
    frame: int = -1,
    *,
    topology: Topology | None = None,
    coordinates: str = "relative",
    title: str = "",
) -> Path:
    """Write a PNG of sample ``frame`` (negative counts from the end); return the path."""
    topo = Topology.of(results, topology)
    (k,) = frame_indices(len(results.time), frames=[frame])
    pts = frame_points(results, topo, coordinates)
    fig = plt.figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot(projection="3d")
    norm = tension_norm(results, [k])
    lines = draw_frame(
        ax,
        results,
        topo,
        pts,
        k,
        norm,
        cube_limits(np.concatenate([pts.anchors[k], pts.bodies[k]])),
        coordinates,
    )
    fig.colorbar(lines, ax=ax, shrink=0.6, label="tension [N]")
    if title:
        fig.suptitle(title, fontsize=10)
    return save_figure(fig, path)
