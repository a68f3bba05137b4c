"""The measures of a net capture: mouth area, closure, the target's tumble, the peaks.

The closure criterion: the net holds the target when all four corner bullets are past
the target's centre along the flight axis and the mouth (the corners' quadrilateral) is
smaller than the target's silhouette seen along the axis, so that the target cannot back
out through it; ``closed`` is that, sample by sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull

AXIS_INDEX = 1  # the flight axis is the frame's y (along-track)


def mouth_area(corners: np.ndarray) -> np.ndarray:
    """The vector area of the quadrilateral of four points in order [m^2], shape (..., 4, 3)
    -> (...): half the cross product of its diagonals (the area of the plane polygon; of a
    skew one, its projection on the best plane)."""
    d1 = corners[..., 2, :] - corners[..., 0, :]
    d2 = corners[..., 3, :] - corners[..., 1, :]
    return 0.5 * np.linalg.norm(np.cross(d1, d2), axis=-1)


def silhouette(vertices: np.ndarray, rotation: np.ndarray) -> float:
    """The area of a mesh's outline seen along the frame's y axis [m^2]: its vertices
    (body axes) turned by ``rotation`` (body to frame), projected on x-z, convex hull."""
    turned = vertices @ rotation.T
    return float(ConvexHull(turned[:, [0, 2]]).volume)  # a 2-D hull's volume is its area


def _target_in_frame(
    capture: Any, time: np.ndarray, entries: dict
) -> tuple[np.ndarray, np.ndarray]:
    """The target's rotation (time, 3, 3) body to frame axes and its angular velocity
    relative to the frame, frame axes (time, 3) [rad/s]."""
    frame = capture.scene().frame()
    axes = np.array([frame.axes_to_inertial(t) for t in time])
    rot = np.einsum("tji,tjk->tik", axes, entries["body_rotation"][0][:, 0])
    omega = np.einsum("tji,tj->ti", axes, entries["body_angular_velocity"][0][:, 0])
    omega[:, 2] -= frame.mean_motion
    return rot, omega


def capture_outputs(capture: Any, time: np.ndarray, entries: dict) -> dict[str, tuple]:
    """The capture's series at ``time`` [s] from a run's ``entries`` (with the scene's
    frame positions)."""
    corners = entries["frame_position"][0][:, list(capture.corners)]
    target = entries["body_frame_position"][0][:, 0]
    area = mouth_area(corners)
    rot, omega = _target_in_frame(capture, time, entries)
    shadow = np.array([silhouette(capture.target_mesh.vertices, r) for r in rot])
    past = np.min(corners[..., AXIS_INDEX], axis=1) > target[:, AXIS_INDEX]
    return {
        "mouth_area": (area, "m^2", "area of the corner bullets' quadrilateral", ("time",)),
        "target_silhouette": (
            shadow,
            "m^2",
            "area of the target's outline seen along the flight axis",
            ("time",),
        ),
        "closed": (
            past & (area < shadow),
            "-",
            "corners past the target's centre and the mouth smaller than its silhouette",
            ("time",),
        ),
        "target_tumble_rate": (
            np.linalg.norm(omega, axis=1),
            "rad/s",
            "the target's angular speed relative to the frame",
            ("time",),
        ),
    }


@dataclass(frozen=True)
class CaptureSummary:
    """What a capture run did.

    Attributes:
        time_to_contact: first sample with a node touching the target [s] (NaN: never).
        closed_at: first sample at which the net holds the target [s] (NaN: never).
        closed_at_end: True if it holds it at the last sample.
        largest_mouth: the largest mouth area [m^2].
        tumble_start: the target's tumble rate at t = 0 [rad/s].
        tumble_end: and at the last sample [rad/s].
        peak_tension: the largest thread tension [N].
        peak_contact_force: the largest contact force on one node [N].
        peak_target_force: the largest net contact force on the target [N].
    """

    time_to_contact: float
    closed_at: float
    closed_at_end: bool
    largest_mouth: float
    tumble_start: float
    tumble_end: float
    peak_tension: float
    peak_contact_force: float
    peak_target_force: float


def _first(time: np.ndarray, mask: np.ndarray) -> float:
    hits = np.flatnonzero(mask)
    return float(time[hits[0]]) if len(hits) else math.nan


def capture_summary(results: Any) -> CaptureSummary:
    """The summary of a :class:`~webmbs.contact.capture.NetCapture` run's results."""
    time = results.time
    target_force = np.linalg.norm(results["body_contact_force"].values[:, 0], axis=-1)
    closed = results["closed"].values.astype(bool)
    tumble = results["target_tumble_rate"].values
    return CaptureSummary(
        time_to_contact=_first(time, target_force > 0.0),
        closed_at=_first(time, closed),
        closed_at_end=bool(closed[-1]),
        largest_mouth=float(results["mouth_area"].values.max()),
        tumble_start=float(tumble[0]),
        tumble_end=float(tumble[-1]),
        peak_tension=float(np.max(results["tension"].values)),
        peak_contact_force=float(results["contact_force_max"].values.max()),
        peak_target_force=float(target_force.max()),
    )
