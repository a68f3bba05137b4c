"""A rigid, motor-driven hub for a web: the MMET facility at the centre of the net.

With ``WebSystem(hub=RigidBody(...), hub_radius=r_h > 0)`` the mesh's hub node becomes a
rigid body (:class:`~webmbs.model.network.BodyState`) and every thread that met the hub
node starts from a point on the body's rim instead: at ``r_h`` from its centre, along the
thread's direction in the mesh's rest shape (body axes = the web's axes at t = 0). Such a
thread's rest length is its mesh length minus ``r_h`` and its spring constant is
``E A / (L0 - r_h)``; the whole mesh length's mass is kept (the part inside the rim rides
on the body, as the half of every hub thread lumped on the hub node does). Tangential
forces at the rim are what turn a spinning hub's torque into the web's spin, so a motor
(:class:`~webmbs.model.mmet.MotorDrive`, reacting on its counter-inertia) can spin a
turning web up; from rest it needs booms (below).

The centrifugal equilibrium of a pretensioned start is solved with the hub held at the
centre and each hub thread replaced by one from the centre with the same force-extension
law (rest length ``L0``, spring constant ``E A / (L0 - r_h)``), which is exact for threads
that leave the hub radially, as in the generated meshes.

**Booms.** ``WebSystem(boom_length=r_b > r_h)`` adds rigid booms to the hub, one towards
each corner: the threads from the hub node to a corner (``corner_tethers=True``, "ties")
are anchored at the boom tips, ``r_b`` from the centre, instead of on the rim. The booms'
mass and inertia belong to the hub's :class:`~webmbs.RigidBody`. A boom is what lets the
motor spin a net up from rest: a thread from radius ``r`` gives a corner at ``R`` a moment
arm of at most ``r``, so from a rim (``r = r_h << R``) the tension that turns the corner
pulls it inward ~ R / r_h times harder and the net collapses onto the hub (design note
"Webs"), while from a boom tip (``r_b`` close to ``R``) a short tie drags the corner
round with it.

Node indices: the network's nodes are the mesh's without the hub node (mesh node k is
network node k for k < hub, k - 1 above it); :meth:`WebSystem.robot_nodes` translates
robot paths, which stay in mesh indices.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from webmbs.errors import InputError
from webmbs.model.network import BodyState, BodyTorque, PointMassNetwork, segment_damping
from webmbs.web.mesh import WebMesh

if TYPE_CHECKING:
    from webmbs.model.mmet import MotorDrive
    from webmbs.web.system import WebSystem


def hub_threads(mesh: WebMesh) -> np.ndarray:
    """Indices of the threads that meet the hub node."""
    return np.nonzero((mesh.threads == mesh.hub).any(axis=1))[0]


def corner_ties(mesh: WebMesh) -> np.ndarray:
    """Indices of the threads from the hub node straight to a corner node (the "ties")."""
    k = hub_threads(mesh)
    other = np.where(mesh.threads[k, 0] == mesh.hub, mesh.threads[k, 1], mesh.threads[k, 0])
    return k[np.isin(other, mesh.corners)]


def anchor_radii(mesh: WebMesh, hub_radius: float, boom_length: float = 0.0) -> np.ndarray:
    """Distance [m] from the hub's centre at which each hub thread (in
    :func:`hub_threads` order) is anchored: the boom tip ``boom_length`` for a corner tie
    when there are booms, the rim ``hub_radius`` otherwise."""
    radii = np.full(len(hub_threads(mesh)), float(hub_radius))
    if boom_length > 0.0:
        radii[np.isin(hub_threads(mesh), corner_ties(mesh))] = boom_length
    return radii


def check_hub_radius(mesh: WebMesh, hub_radius: float, boom_length: float = 0.0) -> None:
    """Every hub thread must be longer than the radius it is anchored at; booms need ties
    and must reach past the rim."""
    if boom_length > 0.0:
        if not len(corner_ties(mesh)):
            raise InputError(
                "'boom_length' > 0 needs threads from the hub node to the corners for the "
                "booms to hold (e.g. square_web(..., corner_tethers=True)); the mesh has none "
                f"(got boom_length={boom_length!r} m)"
            )
        if boom_length <= hub_radius:
            raise InputError(
                f"'boom_length' must be longer than 'hub_radius' {hub_radius!r} m: the booms "
                f"stand out of the rim (got {boom_length!r} m)"
            )
        ties = mesh.rest_lengths[corner_ties(mesh)]
        if ties.min() <= boom_length:
            raise InputError(
                f"'boom_length' must be shorter than every tie from the hub to a corner, the "
                f"shortest {float(ties.min())!r} m (got {boom_length!r} m)"
            )
    others = np.setdiff1d(hub_threads(mesh), corner_ties(mesh) if boom_length > 0.0 else [])
    rest = mesh.rest_lengths[others]
    if len(rest) and rest.min() <= hub_radius:
        raise InputError(
            f"'hub_radius' must be shorter than every thread from the hub node, the shortest "
            f"{float(rest.min())!r} m (got {hub_radius!r} m)"
        )


def equivalent_mesh(mesh: WebMesh, hub_radius: float, boom_length: float = 0.0) -> WebMesh:
    """The mesh whose hub threads, from the centre, pull as the anchored threads do (module
    notes): modulus scaled by L0 / (L0 - r), r the thread's anchor radius."""
    k = hub_threads(mesh)
    rest = mesh.rest_lengths[k]
    modulus = np.array(mesh.thread_modulus, dtype=float)
    modulus[k] *= rest / (rest - anchor_radii(mesh, hub_radius, boom_length))
    return replace(mesh, thread_modulus=modulus)


def hub_network(
    system: WebSystem,
    masses: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    axes: np.ndarray,
) -> PointMassNetwork:
    """The network of ``system`` with its hub node replaced by the rigid hub.

    Args:
        system: the web, with a rigid hub (``hub_radius > 0``).
        masses: the mesh nodes' masses [kg], the hub's mass on the hub node, shape (n,).
        positions: the mesh nodes' inertial positions [m], shape (n, 3).
        velocities: the mesh nodes' inertial velocities [m/s], shape (n, 3).
        axes: the web's axes in inertial components (columns) [-], the body's rotation.
    """
    mesh, hub_node = system.mesh, system.mesh.hub
    at_hub = hub_threads(mesh)
    radii = anchor_radii(mesh, system.hub_radius, system.boom_length)
    n = mesh.n_nodes
    keep = np.array([i for i in range(n) if i != hub_node])
    anchors, attachments = _anchored_threads(mesh, dict(zip(at_hub.tolist(), radii, strict=True)))
    rest = np.array(mesh.rest_lengths, dtype=float)
    rest[at_hub] -= radii
    stiffness = mesh.axial_stiffness / rest
    body_mass = float(masses[hub_node])
    anchor_mass = np.concatenate([masses[keep], np.full(len(attachments), body_mass)])
    body = BodyState(
        name=system.hub.name,
        mass=body_mass,
        inertia=system.hub.inertia,
        position=positions[hub_node],
        velocity=velocities[hub_node],
        rotation=axes,
        angular_velocity=system.inertial_spin_rate * axes[:, 2],
    )
    return PointMassNetwork(
        masses=masses[keep],
        positions=positions[keep],
        velocities=velocities[keep],
        segments=anchors,
        rest_lengths=rest,
        stiffness=stiffness,
        damping=segment_damping(
            stiffness,
            anchor_mass[anchors[:, 0]],
            anchor_mass[anchors[:, 1]],
            system.damping_ratio,
        ),
        areas=mesh.thread_area,
        strengths=mesh.thread_strength,
        mu=system.orbit.mu,
        chains={},
        node_names=tuple(mesh.node_names[i] for i in keep),
        bodies=(body,),
        attachments=np.array(attachments, dtype=float).reshape(-1, 3),
        attachment_body=np.zeros(len(attachments), dtype=np.int64),
        torques=_motor_torques(system.motor),
    )


def _anchored_threads(
    mesh: WebMesh, radius: dict[int, float]
) -> tuple[np.ndarray, list[np.ndarray]]:
    """Every thread's anchor pair, shape (s, 2), and the attachment points [m] in body axes
    of the hub threads' ends (at ``radius[thread]`` along the thread's rest direction).

    Anchor index ``i < n - 1`` is network node i (the mesh's without the hub node),
    ``n - 1 + k`` attachment point k, in thread order."""
    hub_node, n = mesh.hub, mesh.n_nodes
    keep = np.array([i for i in range(n) if i != hub_node])
    new_index = np.full(n, -1)
    new_index[keep] = np.arange(n - 1)
    attachments: list[np.ndarray] = []
    anchors = np.empty_like(mesh.threads)
    for s, (i, j) in enumerate(mesh.threads):
        ends = []
        for a, b in ((i, j), (j, i)):
            if a == hub_node:
                direction = mesh.positions[b] - mesh.positions[a]
                attachments.append(radius[s] * direction / np.linalg.norm(direction))
                ends.append(n - 1 + len(attachments) - 1)
            else:
                ends.append(new_index[a])
        anchors[s] = ends
    return anchors, attachments


def _motor_torques(drive: MotorDrive | None) -> tuple[BodyTorque, ...]:
    """The hub motor's torque about the body's z axis (the web's normal), or none."""
    if drive is None:
        return ()
    return (
        BodyTorque(
            body=0,
            axis=(0.0, 0.0, 1.0),
            law=drive.torque,
            counter_inertia=drive.counter_inertia,
            needs_position=drive.eclipse is not None,
            update_interval=drive.update_interval,
        ),
    )


def network_path(mesh: WebMesh, path: tuple[int, ...]) -> tuple[int, ...]:
    """Mesh node indices of a robot path as network node indices (the hub node removed)."""
    if mesh.hub in path:
        raise InputError(
            f"a robot path may not pass the rigid hub's node {mesh.hub} "
            f"({mesh.node_names[mesh.hub]!r}): start it on a node next to the hub (got "
            f"path {list(path)})"
        )
    return tuple(int(k) - (k > mesh.hub) for k in path)


__all__ = [
    "anchor_radii",
    "check_hub_radius",
    "corner_ties",
    "equivalent_mesh",
    "hub_network",
    "hub_threads",
    "network_path",
]
