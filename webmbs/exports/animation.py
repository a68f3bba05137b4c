"""A GIF of a run: the snapshot's 3-D view (:mod:`webmbs.exports.snapshot`: the hub, rigid
bodies and robots each marked, with a legend) drawn at a chosen set of samples and written
with matplotlib's PillowWriter (atomically: to a temporary file beside the target, then
renamed). The axis limits and the tension colour scale are fixed over the whole animation,
so motion and tension changes are comparable between frames; each frame's title gives its
time [s].
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.animation import PillowWriter

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.exports.snapshot import Scene, draw_frame, move_frame
from webmbs.exports.topology import Topology, frame_indices
from webmbs.results.files import atomic_path, make_folder
from webmbs.results.series import Results
from webmbs.viz.plotting import plt


def animation_frames(n_samples: int, max_frames: int = 60) -> list[int]:
    """At most ``max_frames`` sample indices spread evenly from the first to the last."""
    max_frames = v.integer_at_least("max_frames", max_frames, 1)
    if n_samples <= max_frames:
        return list(range(n_samples))
    return sorted(set(np.linspace(0, n_samples - 1, max_frames).round().astype(int).tolist()))


def write_animation(
    results: Results,
    path: str | Path,
    *,
    topology: Topology | None = None,
    coordinates: str = "relative",
    frames: Any = None,
    max_frames: int = 60,
    fps: float = 10.0,
    dpi: int = 80,
    title: str = "",
) -> Path:
    """Write a GIF of the run; return its path.

    Args:
        results: a run with its topology in the metadata (or ``topology`` given).
        path: the ``.gif`` to write (atomically).
        topology: the network's topology; None: the one stored in ``results``.
        coordinates: ``"relative"`` (centre of mass, LVLH axes) or ``"inertial"`` [m].
        frames: sample indices to show; default :func:`animation_frames` (``max_frames``).
        fps: frames per second of the GIF, > 0.
        dpi: resolution (the figure is 6 x 5.2 inches).
        title: the figure's title.
    """
    path = Path(path)
    if path.suffix.lower() != ".gif":
        raise InputError(f"'path' must end in .gif (got {str(path)!r})")
    topo = Topology.of(results, topology)
    indices = (
        animation_frames(len(results.time), max_frames)
        if frames is None
        else frame_indices(len(results.time), frames=frames)
    )
    fps = v.positive("fps", fps, "1/s")
    dpi = v.integer_at_least("dpi", dpi, 10)
    scene = Scene.of(results, topo, coordinates, indices)
    fig = plt.figure(figsize=(6.0, 5.2))
    ax = fig.add_subplot(projection="3d")
    if title:
        fig.suptitle(title, fontsize=10)
    make_folder(path.parent, "'path'")
    writer = PillowWriter(fps=fps)
    try:
        with atomic_path(path) as tmp, writer.saving(fig, str(tmp), dpi):
            artists = draw_frame(ax, scene, indices[0])
            writer.grab_frame()
            for k in indices[1:]:  # move the artists: redrawing the axes costs 3x more
                move_frame(ax, artists, scene, k)
                writer.grab_frame()
    finally:
        plt.close(fig)
    return path
