"""Rigid bodies in Exudyn: rotation-vector Lie-group nodes, for explicit and implicit solvers.

In a rotating frame a body's node holds its position relative to the reference point and
its attitude and angular velocity relative to the frame; the frame's terms on it are a
6-coordinate ``ObjectGenericODE2`` (translation: as a node's,
:func:`~webmbs.engine.frame_terms.body_frame_matrices`) and a body-fixed torque
(:func:`frame_torque`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu, items
from webmbs.engine.frame_terms import body_frame_matrices, sparse_matrix
from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import InertialFrame, OrbitalFrame


def add_rigid_bodies(
    mbs: Any, network: PointMassNetwork, frame: InertialFrame | OrbitalFrame
) -> tuple[list[int], list[int], list[int]]:
    """Every body of ``network`` (and, in the orbital frame, its frame terms).

    Returns:
        The bodies' nodes, their objects and their frame-term objects (empty in the
        inertial frame).
    """
    from exudyn.utilities import RigidBodyInertia

    body_nodes, body_objects, frame_objects = [], [], []
    for b in network.bodies:
        q, qd = frame.from_inertial(0.0, b.position, b.velocity)
        rotation, omega = frame.attitude_from_inertial(0.0, b.rotation, b.angular_velocity)
        inertia = RigidBodyInertia(mass=b.mass, inertiaTensor=np.diag(b.inertia))
        obj = mbs.CreateRigidBody(
            inertia=inertia,
            referencePosition=np.asarray(q).tolist(),
            referenceRotationMatrix=rotation,
            initialVelocity=np.asarray(qd).tolist(),
            initialAngularVelocity=omega,  # frame axes, relative to the frame
            nodeType=exu.NodeType.RotationRotationVector,
            show=False,
        )
        node = mbs.GetObject(obj)["nodeNumber"]
        body_objects.append(obj)
        body_nodes.append(node)
        if isinstance(frame, OrbitalFrame):
            frame_objects.append(_add_body_frame_terms(mbs, b, obj, node, np.asarray(q), frame))
    return body_nodes, body_objects, frame_objects


def _add_body_frame_terms(
    mbs: Any, body: Any, obj: int, node: int, q: np.ndarray, frame: OrbitalFrame
) -> int:
    """The orbital frame's terms on one body at reference position ``q`` [m]: the
    translation's ``ObjectGenericODE2`` (returned) and the body-fixed frame torque."""
    stiffness, damping, load = body_frame_matrices(body.mass, q, frame)
    frame_object = mbs.AddObject(
        items.ObjectGenericODE2(
            nodeNumbers=[node],
            massMatrix=sparse_matrix([], 6),  # the mass is in the rigid body
            stiffnessMatrix=stiffness,
            dampingMatrix=damping,
            forceVector=load,
            visualization=items.VObjectGenericODE2(show=False),
        )
    )
    marker = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=obj))
    mbs.AddLoad(
        items.LoadTorqueVector(
            markerNumber=marker,
            bodyFixed=True,
            loadVector=[0.0] * 3,
            loadVectorUserFunction=frame_torque(
                node, np.array(body.inertia, dtype=float), frame.mean_motion
            ),
        )
    )
    return frame_object


def frame_torque(node: int, inertia: np.ndarray, rate: float):
    """The body-fixed torque [N m] that turns Exudyn's Euler equation in frame-relative
    rates into the true one.

    Exudyn integrates I w_r' + w_r x I w_r = tau; with w = w_r + W and W the frame's rate
    ``rate`` [rad/s] along e_z in body axes (dW/dt = -w_r x W) the true equation is
    I w' + w x I w = tau, so the load is

        tau_frame = - w x I w + w_r x I w_r + I (w_r x W)

    (body axes, principal inertia ``inertia`` [kg m^2]). It is zero for a body spinning
    about the frame's axis; one Python call per stage, per body (not per node), in plain
    float arithmetic (numpy on 3-vectors costs more than the rest of a small web's step).

    Args:
        node: the body's rotation-vector node.
        inertia: principal moments of inertia [kg m^2].
        rate: the frame's rate [rad/s].

    Returns:
        Exudyn's ``loadVectorUserFunction`` (mbs, t, load) -> torque.
    """
    out = exu.OutputVariableType
    i1, i2, i3 = (float(x) for x in inertia)

    def torque(mbs: Any, t: float, load: Any) -> list[float]:
        r0, r1, r2 = mbs.GetNodeOutput(node, out.Coordinates_t)[3:6]
        rot = mbs.GetNodeOutput(node, out.RotationMatrix)  # row-major 3 x 3
        f0, f1, f2 = rate * rot[6], rate * rot[7], rate * rot[8]  # rot.T @ (0, 0, rate)
        w0, w1, w2 = r0 + f0, r1 + f1, r2 + f2
        # -w x I w + w_r x I w_r + I (w_r x W); (a x I a)_k = (I_l - I_j) a_j a_l cyclic
        return [
            -(i3 - i2) * w1 * w2 + (i3 - i2) * r1 * r2 + i1 * (r1 * f2 - r2 * f1),
            -(i1 - i3) * w2 * w0 + (i1 - i3) * r2 * r0 + i2 * (r2 * f0 - r0 * f2),
            -(i2 - i1) * w0 * w1 + (i2 - i1) * r0 * r1 + i3 * (r0 * f1 - r1 * f0),
        ]

    return torque
