"""Contact meshes of a run, placed at every sample in the exports' coordinates.

A run with :class:`~webmbs.contact.Contact` stores its triangle meshes in
``Results.metadata["contact"]`` (``meshes``: by body name, in body axes about the centre of
mass; ``fixed_meshes``: in the simulation frame's coordinates). :func:`contact_meshes`
places them as the bodies are placed by :func:`~webmbs.exports.topology.frame_points`:

- a body's mesh at ``body_position + body_rotation @ vertex`` (inertial [m]); in
  ``"relative"`` coordinates ``B^T (that - com_position)`` with ``B`` the centre of mass's
  LVLH basis, the same conversion as the body centres;
- a fixed mesh at ``o(t) + A(t) @ vertex`` with ``o``, ``A`` the simulation frame's
  origin [m] and axes (inertial), then converted the same way.

The frame is read back from the results (:func:`frame_pose`): with the scene's
``frame_position``/``frame_velocity`` series (a :class:`~webmbs.contact.scene.Scene`), from
the first node's inertial and frame states, exactly (to round-off); without them, as the
orbital frame of the centre of mass's state at the first sample (the frame a
:class:`~webmbs.Simulation` takes for a model without ``frame_state``). Fixed meshes of a
co-rotating run (``solver.co_rotation_rate``) are left out with a warning: they turn
with the engine's coordinates, which the results do not record.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.exports.topology import COORDINATES, Topology
from webmbs.orbits.frames import OrbitalFrame, lvlh_basis
from webmbs.results.series import Results

#: the ``body`` of a fixed mesh
FIXED = -1


@dataclass(frozen=True)
class PlacedMesh:
    """A triangle mesh and its pose at every sample.

    Attributes:
        name: the mesh's label (the body's name for a body's mesh).
        body: the body's index in the topology, or :data:`FIXED` (-1) for a fixed mesh.
        vertices: vertices in the mesh's own axes [m], shape (v, 3).
        faces: vertex indices of every triangle, shape (f, 3).
        translation: where the mesh's origin is at every sample [m], shape (t, 3).
        rotation: the mesh's axes to the export's axes at every sample, shape (t, 3, 3).
    """

    name: str
    body: int
    vertices: np.ndarray
    faces: np.ndarray
    translation: np.ndarray
    rotation: np.ndarray

    def at(self, k: int) -> np.ndarray:
        """The vertices at sample ``k`` in the export's coordinates [m], shape (v, 3)."""
        return self.translation[k] + self.vertices @ self.rotation[k].T


def frame_pose(results: Results) -> tuple[np.ndarray, np.ndarray]:
    """The simulation frame's origin [m] (t, 3) and axes (t, 3, 3) (frame to inertial) at
    every sample, read back from the results (see the module docstring).

    Raises:
        InputError: results without ``metadata["network"]["mu_m3_s2"]``.
    """
    network = results.metadata.get("network")
    if not isinstance(network, dict) or network.get("mu_m3_s2") is None:
        raise InputError(
            "the results carry no gravitational parameter (metadata['network']['mu_m3_s2']): "
            "the simulation frame, and so the fixed meshes, cannot be placed"
        )
    mu = float(network["mu_m3_s2"])
    t = np.asarray(results.time, dtype=float)
    if "frame_position" not in results:
        com_r = np.asarray(results["com_position"].values, dtype=float)
        com_v = np.asarray(results["com_velocity"].values, dtype=float)
        frame = OrbitalFrame.for_state(com_r[0], com_v[0], mu)
        axes = np.array([frame.axes_to_inertial(float(s)) for s in t])
        origin, _ = frame.to_inertial(t, np.zeros((len(t), 1, 3)), np.zeros((len(t), 1, 3)))
        return origin[:, 0], axes
    r = np.asarray(results["position"].values, dtype=float)[:, 0]
    vel = np.asarray(results["velocity"].values, dtype=float)[:, 0]
    p = np.asarray(results["frame_position"].values, dtype=float)[:, 0]
    pd = np.asarray(results["frame_velocity"].values, dtype=float)[:, 0]
    # |r| = |p + R0 e_x| gives the frame radius R0; the frame's own view of r and v is
    # a = p + R0 e_x and b = pd + n e_z x a, so that r = A a and v = A b
    radius = np.sqrt(np.einsum("ti,ti->t", r, r) - p[:, 1] ** 2 - p[:, 2] ** 2) - p[:, 0]
    a = p.copy()
    a[:, 0] += radius
    n = np.sqrt(mu / radius**3)
    b = pd + n[:, None] * np.stack([-a[:, 1], a[:, 0], np.zeros(len(t))], axis=1)
    axes = lvlh_basis(r, vel) @ np.swapaxes(lvlh_basis(a, b), -1, -2)
    origin = r - np.einsum("tij,tj->ti", axes, p)
    return origin, axes


def _meshes(results: Results) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    contact = results.metadata.get("contact")
    if not isinstance(contact, dict):
        return {}, []
    return dict(contact.get("meshes") or {}), list(contact.get("fixed_meshes") or [])


def _convert(
    results: Results, coordinates: str, where: np.ndarray, axes: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Inertial origins (t, 3) [m] and axes (t, 3, 3) in ``coordinates``."""
    if coordinates == "inertial":
        return where, axes
    com_r = np.asarray(results["com_position"].values, dtype=float)
    com_v = np.asarray(results["com_velocity"].values, dtype=float)
    basis = lvlh_basis(com_r, com_v)  # columns: LVLH axes in inertial coordinates
    moved = np.einsum("tki,tk->ti", basis, where - com_r)
    return moved, np.einsum("tki,tkj->tij", basis, axes)


def contact_meshes(
    results: Results, topology: Topology, coordinates: str = "relative"
) -> list[PlacedMesh]:
    """The contact meshes of ``results`` placed at every sample in ``coordinates``: one per
    body with a mesh (in body order, drawn only if a ``body_rotation`` series exists), then
    the fixed meshes; empty for a run without contact or written before webmbs stored
    the meshes."""
    v.one_of("coordinates", coordinates, COORDINATES)
    shapes, fixed = _meshes(results)
    out: list[PlacedMesh] = []
    named = [(b, name) for b, name in enumerate(topology.body_names) if name in shapes]
    if named and "body_rotation" in results:
        body_r = np.asarray(results["body_position"].values, dtype=float)
        body_rot = np.asarray(results["body_rotation"].values, dtype=float)
        for b, name in named:
            where, axes = _convert(results, coordinates, body_r[:, b], body_rot[:, b])
            out.append(_placed(name, b, shapes[name], where, axes))
    elif named:
        warnings.warn(
            "the results hold no 'body_rotation' series: the bodies' contact meshes are "
            "not drawn (their boxes are)",
            stacklevel=2,
        )
    if fixed and (results.metadata.get("solver") or {}).get("co_rotation_rate") is not None:
        warnings.warn(
            "fixed contact meshes of a co-rotating run are not drawn: they are fixed in the "
            "engine's co-rotating coordinates, which the results do not record",
            stacklevel=2,
        )
        fixed = []
    if fixed:
        origin, frame_axes = frame_pose(results)
        where, axes = _convert(results, coordinates, origin, frame_axes)
        for i, mesh in enumerate(fixed):
            out.append(_placed(mesh.get("name") or f"fixed{i}", FIXED, mesh, where, axes))
    return out


def _placed(
    name: str, body: int, mesh: dict[str, Any], where: np.ndarray, axes: np.ndarray
) -> PlacedMesh:
    vertices = np.asarray(mesh["vertices"], dtype=float).reshape(-1, 3)
    faces = np.asarray(mesh["faces"], dtype=np.int64).reshape(-1, 3)
    return PlacedMesh(name, body, vertices, faces, where, axes)
