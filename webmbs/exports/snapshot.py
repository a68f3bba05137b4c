"""A headless PNG snapshot of one frame: matplotlib's 3-D axes on the Agg backend.

trimesh renders PNGs through OpenGL (pyglet), which a headless machine (no display, no GL
context) does not have, so the snapshot draws the same geometry with matplotlib instead:
threads as lines coloured by tension (viridis, with a colour bar [N]), the net's nodes as
grey dots sized by mass, and, each with its own marker, colour and legend entry, the hub
(a red star, or a red square for a rigid hub), other rigid bodies (orange squares) and the
robots (magenta triangles; :mod:`webmbs.exports.marks` finds them). Axes are the export
coordinates [m] (``"relative"``: x radial, y along-track, z orbit normal, from the centre of
mass), with equal scales.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import Normalize
from mpl_toolkits.mplot3d.art3d import Line3DCollection

from webmbs.exports.marks import Marks, robot_points, run_marks
from webmbs.exports.topology import FramePoints, Topology, frame_indices, frame_points
from webmbs.results.series import Results
from webmbs.viz.plotting import plt, save_figure

#: How each kind of point is drawn: legend label, marker, colour and size [pt^2].
STYLES = {
    "hub": ("hub", "*", "tab:red", 220.0),
    "hub_body": ("hub (rigid body)", "s", "tab:red", 90.0),
    "bodies": ("rigid bodies", "s", "tab:orange", 80.0),
    "robots": ("robots", "^", "magenta", 90.0),
}
NODE_LABEL, NODE_COLOUR = "net nodes", "0.25"


@dataclass(frozen=True)
class Scene:
    """What every frame of a drawing shares.

    Attributes:
        results: the run.
        topology: its network's topology.
        points: anchor and body positions of every sample (:func:`frame_points`).
        marks: its hub and robots.
        robots: robot positions of every sample [m], shape (t, robots, 3).
        norm: the tension colour scale [N].
        limits: centre [m] and half-width [m] of the drawn cube.
        coordinates: ``"relative"`` or ``"inertial"``.
    """

    results: Results
    topology: Topology
    points: FramePoints
    marks: Marks
    robots: np.ndarray
    norm: Normalize
    limits: tuple[np.ndarray, float]
    coordinates: str

    @classmethod
    def of(
        cls, results: Results, topology: Topology, coordinates: str, indices: list[int]
    ) -> Scene:
        """The scene of the samples ``indices``: the cube and tension scale hold them all."""
        pts = frame_points(results, topology, coordinates)
        marks = run_marks(results, topology)
        robots = robot_points(results, marks, coordinates)
        drawn = np.concatenate([pts.anchors[indices], pts.bodies[indices]], axis=1)
        return cls(
            results,
            topology,
            pts,
            marks,
            robots,
            tension_norm(results, indices),
            cube_limits(drawn),
            coordinates,
        )


@dataclass(frozen=True)
class FrameArtists:
    """The artists of a drawn frame, which an animation moves from sample to sample."""

    lines: Any
    nodes: Any
    hub: Any | None
    bodies: dict[str, tuple[Any, np.ndarray]]
    robots: Any | None


def cube_limits(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre and half-width of a cube holding ``points`` (..., 3) [m]."""
    flat = np.asarray(points, dtype=float).reshape(-1, 3)
    lo, hi = flat.min(axis=0), flat.max(axis=0)
    return 0.5 * (lo + hi), max(0.5 * float((hi - lo).max()) * 1.05, 1e-3)


def _scatter(ax: Any, points: np.ndarray, kind: str) -> Any:
    label, marker, colour, size = STYLES[kind]
    x, y, z = np.asarray(points, dtype=float).reshape(-1, 3).T
    style = {"marker": marker, "c": colour, "edgecolors": "k", "linewidths": 0.5}
    return ax.scatter(x, y, z, s=size, depthshade=False, label=label, zorder=3, **style)


def _net_nodes(scene: Scene) -> np.ndarray:
    """Indices of the nodes drawn as the net's (all but a point-mass hub)."""
    nodes = np.arange(scene.topology.n_nodes)
    return nodes[nodes != scene.marks.hub_node]


def _body_groups(scene: Scene) -> dict[str, np.ndarray]:
    """Body indices by style: the rigid hub, and the other rigid bodies."""
    bodies = np.arange(scene.topology.n_bodies)
    hub = bodies == scene.marks.hub_body
    groups = {"hub_body": bodies[hub], "bodies": bodies[~hub]}
    return {kind: idx for kind, idx in groups.items() if len(idx)}


def draw_frame(ax: Any, scene: Scene, k: int) -> FrameArtists:
    """Draw sample ``k`` of ``scene`` into the 3-D axes ``ax``; return its artists."""
    ax.clear()
    topology, anchors = scene.topology, scene.points.anchors[k]
    lines = Line3DCollection(
        anchors[topology.segments], cmap="viridis", norm=scene.norm, linewidths=1.2
    )
    if topology.n_segments:
        tension = np.asarray(scene.results["tension"].values[k], dtype=float)
        lines.set_array(np.nan_to_num(tension))
    ax.add_collection3d(lines)
    masses = scene.points.node_masses[k]
    size = 4.0 + 40.0 * np.cbrt(masses / max(masses.max(), 1e-300))
    net = _net_nodes(scene)
    nodes = anchors[net]
    x, y, z = nodes.T
    net_nodes = ax.scatter(x, y, z, s=size[net], c=NODE_COLOUR, depthshade=False, label=NODE_LABEL)
    hub_node = scene.marks.hub_node
    hub = None if hub_node is None else _scatter(ax, anchors[[hub_node]], "hub")
    bodies = {
        kind: (_scatter(ax, scene.points.bodies[k][idx], kind), idx)
        for kind, idx in _body_groups(scene).items()
    }
    robots = _scatter(ax, scene.robots[k], "robots") if scene.marks.robots else None
    _axes(ax, scene, k)
    ax.legend(loc="upper left", fontsize=7, markerscale=0.7, framealpha=0.8)
    return FrameArtists(lines, net_nodes, hub, bodies, robots)


def _axes(ax: Any, scene: Scene, k: int) -> None:
    """Equal-scaled limits, labels [m] and the sample's time as the title."""
    centre, half = scene.limits
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1.0, 1.0, 1.0))
    relative = scene.coordinates == "relative"
    names = ("radial x", "along-track y", "normal z") if relative else "xyz"
    ax.set_xlabel(f"{names[0]} [m]", fontsize=8)
    ax.set_ylabel(f"{names[1]} [m]", fontsize=8)
    ax.set_zlabel(f"{names[2]} [m]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(f"t = {scene.results.time[k]:.6g} s", fontsize=9)


def move_frame(ax: Any, artists: FrameArtists, scene: Scene, k: int) -> None:
    """Move ``artists`` (drawn by :func:`draw_frame`) to sample ``k``: three times cheaper
    than drawing the axes again."""
    anchors = scene.points.anchors[k]
    artists.lines.set_segments(anchors[scene.topology.segments])
    if scene.topology.n_segments:
        artists.lines.set_array(np.nan_to_num(scene.results["tension"].values[k]))
    artists.nodes._offsets3d = tuple(anchors[_net_nodes(scene)].T)
    if artists.hub is not None:
        artists.hub._offsets3d = tuple(anchors[[scene.marks.hub_node]].T)
    for artist, idx in artists.bodies.values():
        artist._offsets3d = tuple(scene.points.bodies[k][idx].T)
    if artists.robots is not None:
        artists.robots._offsets3d = tuple(scene.robots[k].T)
    ax.set_title(f"t = {scene.results.time[k]:.6g} s", fontsize=9)


def tension_norm(results: Results, indices: list[int]) -> Normalize:
    """Colour scale of the tension from zero to its peak over ``indices`` [N]."""
    if "tension" not in results or results["tension"].values.shape[1] == 0:
        return Normalize(0.0, 1.0)
    peak = float(np.nanmax(np.asarray(results["tension"].values)[indices], initial=0.0))
    return Normalize(0.0, peak if peak > 0 else 1.0)


def snapshot_figure(
    results: Results,
    frame: int = -1,
    *,
    topology: Topology | None = None,
    coordinates: str = "relative",
    title: str = "",
) -> tuple[Any, FrameArtists]:
    """The snapshot's figure of sample ``frame`` and its artists (the caller closes it)."""
    topo = Topology.of(results, topology)
    (k,) = frame_indices(len(results.time), frames=[frame])
    scene = Scene.of(results, topo, coordinates, [k])
    fig = plt.figure(figsize=(6.4, 5.6))
    ax = fig.add_subplot(projection="3d")
    artists = draw_frame(ax, scene, k)
    fig.colorbar(artists.lines, ax=ax, shrink=0.6, label="tension [N]")
    if title:
        fig.suptitle(title, fontsize=10)
    return fig, artists


def write_snapshot(
    results: Results,
    path: str | Path,
    frame: int = -1,
    *,
    topology: Topology | None = None,
    coordinates: str = "relative",
    title: str = "",
) -> Path:
    """Write a PNG of sample ``frame`` (negative counts from the end); return the path.

    Args:
        results: a run with its topology in the metadata (or ``topology`` given).
        path: the PNG to write (atomically).
        frame: the sample index.
        topology: the network's topology; None: the one stored in ``results``.
        coordinates: ``"relative"`` (centre of mass, LVLH axes) or ``"inertial"`` [m].
        title: the figure's title.
    """
    fig, _ = snapshot_figure(
        results, frame, topology=topology, coordinates=coordinates, title=title
    )
    return save_figure(fig, path)


__all__ = [
    "STYLES",
    "FrameArtists",
    "Scene",
    "cube_limits",
    "draw_frame",
    "move_frame",
    "snapshot_figure",
    "tension_norm",
    "write_snapshot",
]
