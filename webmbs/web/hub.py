"""A rigid, motor-driven hub for a web: the MMET facility at the centre of the net.

With ``WebSystem(hub=RigidBody(...), hub_radius=r_h > 0)`` the mesh's hub node becomes a
rigid body (:class:`~webmbs.model.network.BodyState`) and every thread that met the hub
node starts from a point on the body's rim instead: at ``r_h`` from its centre, along the
thread's direction in the mesh's rest shape (body axes = the web's axes at t = 0). Such a
thread's rest length is its mesh length minus ``r_h`` and its spring constant is
``E A / (L0 - r_h)``; the whole mesh length's mass is kept (the part inside the rim rides
on the body, as the half of every hub thread lumped on the hub node does). Tangential
forces at the rim are what turn a spinning hub's torque into the web's spin, so a motor
(:class:`~webmbs.model.mmet.MotorDrive`, reacting on its counter-inertia) can spin the web
up from rest.

The centrifugal equilibrium of a pretensioned start is solved with the hub held at the
centre and each hub thread replaced by one from the centre with the same force-extension
law (rest length ``L0``, spring constant ``E A / (L0 - r_h)``), which is exact for threads
that leave the hub radially, as in the generated meshes.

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
    from webmbs.web.system import WebSystem


def hub_threads(mesh: WebMesh) -> np.ndarray:
    """Indices of the threads that meet the hub node."""
    return np.nonzero((mesh.threads == mesh.hub).any(axis=1))[0]


def check_hub_radius(mesh: WebMesh, hub_radius: float) -> None:
    """Every hub thread must be longer than the hub's radius."""
    rest = mesh.rest_lengths[hub_threads(mesh)]
    if len(rest) and rest.min() <= hub_radius:
        raise InputError(
            f"'hub_radius' must be shorter than every thread from the hub node, the shortest "
            f"{float(rest.min())!r} m (got {hub_radius!r} m)"
        )


def equivalent_mesh(mesh: WebMesh, hub_radius: float) -> WebMesh:
    """The mesh whose hub threads, from the centre, pull as the rim threads do (module
    notes): modulus scaled by L0 / (L0 - r_h), everything else the same."""
    k = hub_threads(mesh)
    rest = mesh.rest_lengths[k]
    modulus = np.array(mesh.thread_modulus, dtype=float)
    modulus[k] *= rest / (rest - hub_radius)
    return replace(mesh, thread_modulus=modulus)


def hub_network(
    system: WebSystem,
    masses: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    axes: np.ndarray,
) -> PointMassNetwork:
    """The network of ``system`` with its hub node replaced by the rigid hub.

    ``masses``, ``positions``, ``velocities`` are the mesh nodes' (inertial, the hub's mass
    on the hub node), ``axes`` the web's axes in inertial components (columns).
    """
    mesh, hub_node, r_h = system.mesh, system.mesh.hub, system.hub_radius
    n = mesh.n_nodes
    keep = np.array([i for i in range(n) if i != hub_node])
    new_index = np.full(n, -1)
    new_index[keep] = np.arange(n - 1)
    threads = mesh.threads
    rest = np.array(mesh.rest_lengths, dtype=float)
    attachments = []
    anchors = np.empty_like(threads)
    for s, (i, j) in enumerate(threads):
        ends = []
        for a, b in ((i, j), (j, i)):
            if a == hub_node:
                direction = mesh.positions[b] - mesh.positions[a]
                attachments.append(r_h * direction / np.linalg.norm(direction))
                ends.append(n - 1 + len(attachments) - 1)
            else:
                ends.append(new_index[a])
        anchors[s] = ends
    at_hub = hub_threads(mesh)
    rest[at_hub] -= r_h
    stiffness = mesh.axial_stiffness / rest
    hub = system.hub
    body_mass = float(masses[hub_node])
    anchor_mass = np.concatenate([masses[keep], np.full(len(attachments), body_mass)])
    body = BodyState(
        name=hub.name,
        mass=body_mass,
        inertia=hub.inertia,
        position=positions[hub_node],
        velocity=velocities[hub_node],
        rotation=axes,
        angular_velocity=system.inertial_spin_rate * axes[:, 2],
    )
    torques = ()
    if system.motor is not None:
        drive = system.motor
        torques = (
            BodyTorque(
                body=0,
                axis=(0.0, 0.0, 1.0),
                law=drive.torque,
                counter_inertia=drive.counter_inertia,
                needs_position=drive.eclipse is not None,
                update_interval=drive.update_interval,
            ),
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
        torques=torques,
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


__all__ = ["check_hub_radius", "equivalent_mesh", "hub_network", "hub_threads", "network_path"]
