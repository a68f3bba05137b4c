"""What the exports need to know about a run's network, stored in its result file.

:func:`network_topology` turns a :class:`~webmbs.model.network.PointMassNetwork` into a
JSON-able dict (``Results.metadata["topology"]``, written by :class:`webmbs.Simulation`);
:class:`Topology` reads it back, so ``webmbs export RESULT.npz`` works from the file alone.
:func:`frame_points` places every *anchor* (the nodes, then the rigid bodies' attachment
points) and every body centre at each sample, in the coordinates the exports draw in.

Coordinates: ``"relative"`` is from the centre of mass in its LVLH axes (x radial, y
along-track, z orbit normal) [m], the axes of the ``relative_position`` series;
``"inertial"`` is Earth-centred inertial [m].

Attachment points sit at ``body centre + R a`` with ``R`` the body's rotation, which the
result series do not hold unless a ``body_rotation`` series (time, body, 3, 3) is present;
without it they are drawn at the body's centre (the hub radius is small next to the
tethers it carries).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.orbits.frames import lvlh_basis
from webmbs.results.series import Results

COORDINATES = ("relative", "inertial")


def network_topology(network: Any) -> dict[str, Any]:
    """JSON-able topology of a network: anchors joined by each segment, rest lengths [m],
    areas [m^2] (None if unknown), node masses [kg], names, bodies and attachments."""

    def finite_or_none(x: np.ndarray) -> list[float | None]:
        return [float(a) if np.isfinite(a) else None for a in np.asarray(x, dtype=float)]

    return {
        "n_nodes": int(network.n_nodes),
        "segments": np.asarray(network.segments, dtype=int).tolist(),
        "rest_lengths_m": [float(x) for x in network.rest_lengths],
        "areas_m2": finite_or_none(network.areas),
        "node_masses_kg": [float(m) for m in network.masses],
        "node_names": list(network.node_names),
        "body_names": [b.name for b in network.bodies],
        "body_masses_kg": [float(b.mass) for b in network.bodies],
        "attachments_m": np.asarray(network.attachments, dtype=float).tolist(),
        "attachment_body": np.asarray(network.attachment_body, dtype=int).tolist(),
    }


@dataclass(frozen=True)
class Topology:
    """A network's topology as the exports use it.

    Attributes:
        n_nodes: number of point-mass nodes.
        segments: anchor index pairs of every segment (thread), shape (s, 2); index
            ``i < n_nodes`` is node i, ``n_nodes + k`` attachment point k.
        rest_lengths: segment rest lengths at t = 0 [m], shape (s,) (NaN if unknown).
        node_masses: node masses at t = 0 [kg], shape (n,).
        body_names: rigid-body names.
        body_masses: rigid-body masses [kg].
        attachments: attachment points in body axes [m], shape (a, 3).
        attachment_body: the body of each attachment point, shape (a,).
    """

    n_nodes: int
    segments: np.ndarray
    rest_lengths: np.ndarray
    node_masses: np.ndarray
    body_names: tuple[str, ...] = ()
    body_masses: tuple[float, ...] = ()
    attachments: np.ndarray | None = None
    attachment_body: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = v.integer_at_least("n_nodes", self.n_nodes, 1)
        seg = np.asarray(self.segments, dtype=int).reshape(-1, 2)
        att = np.zeros((0, 3)) if self.attachments is None else np.asarray(self.attachments)
        att = np.asarray(att, dtype=float).reshape(-1, 3)
        att_body = np.zeros(0, dtype=int) if self.attachment_body is None else self.attachment_body
        att_body = np.asarray(att_body, dtype=int).reshape(-1)
        masses = np.asarray(self.node_masses, dtype=float).reshape(-1)
        rest = np.asarray(self.rest_lengths, dtype=float).reshape(-1)
        if masses.shape != (n,):
            raise InputError(f"'node_masses' must have shape ({n},) (got {masses.shape})")
        if rest.shape != (len(seg),):
            raise InputError(f"'rest_lengths' must have shape ({len(seg)},) (got {rest.shape})")
        if len(att_body) != len(att):
            raise InputError(
                f"'attachment_body' must have one entry per attachment, {len(att)} "
                f"(got {len(att_body)})"
            )
        if seg.size and (seg.min() < 0 or seg.max() >= n + len(att)):
            raise InputError(
                f"'segments' must index the {n} nodes and {len(att)} attachment points "
                f"(got indices {seg.min()}..{seg.max()})"
            )
        if len(att_body) and (att_body.min() < 0 or att_body.max() >= len(self.body_names)):
            raise InputError(
                f"'attachment_body' must index the {len(self.body_names)} bodies "
                f"(got {att_body.tolist()})"
            )
        object.__setattr__(self, "n_nodes", n)
        object.__setattr__(self, "segments", seg)
        object.__setattr__(self, "rest_lengths", rest)
        object.__setattr__(self, "node_masses", masses)
        object.__setattr__(self, "attachments", att)
        object.__setattr__(self, "attachment_body", att_body)
        object.__setattr__(self, "body_names", tuple(self.body_names))
        object.__setattr__(self, "body_masses", tuple(float(m) for m in self.body_masses))

    @property
    def n_segments(self) -> int:
        """Number of segments (threads)."""
        return len(self.segments)

    @property
    def n_anchors(self) -> int:
        """Nodes plus attachment points."""
        return self.n_nodes + len(self.attachments)

    @property
    def n_bodies(self) -> int:
        """Number of rigid bodies."""
        return len(self.body_names)

    @classmethod
    def from_metadata(cls, metadata: dict[str, Any]) -> Topology:
        """Read ``metadata["topology"]`` as :func:`network_topology` wrote it."""
        topo = metadata.get("topology")
        if not isinstance(topo, dict):
            raise InputError(
                "the results carry no network topology (metadata['topology']); they were "
                "written before webmbs stored it, or not by a Simulation: pass 'topology' "
                "(webmbs.exports.Topology) explicitly"
            )
        return cls(
            n_nodes=topo["n_nodes"],
            segments=np.array(topo["segments"], dtype=int).reshape(-1, 2),
            rest_lengths=np.array(
                [np.nan if x is None else x for x in topo["rest_lengths_m"]], dtype=float
            ),
            node_masses=np.array(topo["node_masses_kg"], dtype=float),
            body_names=tuple(topo.get("body_names", ())),
            body_masses=tuple(topo.get("body_masses_kg", ())),
            attachments=np.array(topo.get("attachments_m", []), dtype=float).reshape(-1, 3),
            attachment_body=np.array(topo.get("attachment_body", []), dtype=int),
        )

    @classmethod
    def of(cls, results: Results, topology: Topology | None = None) -> Topology:
        """``topology`` if given, else the one stored in ``results``."""
        if topology is not None:
            if not isinstance(topology, Topology):
                raise InputError(
                    f"'topology' must be a Topology or None (got {type(topology).__name__})"
                )
            return topology
        return cls.from_metadata(dict(results.metadata))


@dataclass(frozen=True)
class FramePoints:
    """Anchor and body positions and speeds at every sample (see :func:`frame_points`).

    Attributes:
        anchors: anchor positions [m], shape (t, n_anchors, 3).
        speeds: anchor speeds relative to the centre of mass [m/s] (inertial velocity
            minus the centre of mass's), shape (t, n_anchors).
        bodies: body centre positions [m], shape (t, b, 3).
        node_masses: node masses [kg] at every sample, shape (t, n).
    """

    anchors: np.ndarray
    speeds: np.ndarray
    bodies: np.ndarray
    node_masses: np.ndarray


def frame_points(
    results: Results, topology: Topology, coordinates: str = "relative"
) -> FramePoints:
    """Positions of the anchors and bodies of every sample in ``coordinates``."""
    v.one_of("coordinates", coordinates, COORDINATES)
    pos = np.asarray(results["position"].values, dtype=float)
    vel = np.asarray(results["velocity"].values, dtype=float)
    nt = len(results.time)
    if pos.shape[1] != topology.n_nodes:
        raise InputError(
            f"'topology' has {topology.n_nodes} nodes but the results have {pos.shape[1]}"
        )
    if topology.n_bodies:
        body_r = np.asarray(results["body_position"].values, dtype=float)
        body_v = np.asarray(results["body_velocity"].values, dtype=float)
    else:
        body_r = body_v = np.zeros((nt, 0, 3))
    att = topology.attachments
    if len(att):
        owner = topology.attachment_body
        if "body_rotation" in results:
            rot = np.asarray(results["body_rotation"].values, dtype=float)[:, owner]
            att_r = body_r[:, owner] + np.einsum("tkij,kj->tki", rot, att)
        else:
            att_r = body_r[:, owner]
        att_v = body_v[:, owner]
        pos = np.concatenate([pos, att_r], axis=1)
        vel = np.concatenate([vel, att_v], axis=1)
    com_r = np.asarray(results["com_position"].values, dtype=float)
    com_v = np.asarray(results["com_velocity"].values, dtype=float)
    speeds = np.linalg.norm(vel - com_v[:, None], axis=-1)
    if coordinates == "relative":
        basis = lvlh_basis(com_r, com_v)  # columns: LVLH axes in inertial coordinates
        pos = np.einsum("tki,tnk->tni", basis, pos - com_r[:, None])
        body_r = np.einsum("tki,tnk->tni", basis, body_r - com_r[:, None])
        if "relative_position" in results:  # the same, without the rounding of 7e6 m
            pos[:, : topology.n_nodes] = results["relative_position"].values
    if "node_mass" in results:
        masses = np.asarray(results["node_mass"].values, dtype=float)
    else:
        masses = np.broadcast_to(topology.node_masses, (nt, topology.n_nodes))
    return FramePoints(anchors=pos, speeds=speeds, bodies=body_r, node_masses=masses)


def frame_indices(n_samples: int, every: int = 1, frames: Any = None) -> list[int]:
    """Sample indices to export: every ``every``-th sample, or the given ``frames``
    (negative indices count from the end)."""
    if frames is None:
        every = v.integer_at_least("every", every, 1)
        return list(range(0, n_samples, every))
    picked = []
    for k in np.atleast_1d(frames).tolist():
        if not isinstance(k, int) or not -n_samples <= k < n_samples:
            raise InputError(
                f"'frames' must be sample indices in [{-n_samples}, {n_samples - 1}] (got {k!r})"
            )
        picked.append(k % n_samples)
    return picked
