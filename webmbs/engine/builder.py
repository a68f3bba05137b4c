"""Turn a :class:`~webmbs.model.network.PointMassNetwork` into an Exudyn system.

Everything runs in Exudyn's C++ core; nothing here is called per node in the time loop:

* every node is a ``NodePoint`` with an ``ObjectMassPoint``;
* every segment is an ``ObjectConnectorSpringDamper`` whose force law is a *symbolic* user
  function ``F = max(k dL + d dL_t, 0)`` if ``dL > 0`` else ``0`` (tension only: a cable
  neither pushes nor is pushed by its damper). Symbolic functions are compiled expression
  trees evaluated in C++ inside every stage and Newton iteration, so slack switching is
  exact within the step (measured: 1.45x the cost of a linear spring, against 2.4x for a
  Python function; see the README). With ``thread_law="active_set"`` (generalised-alpha)
  a segment between two point masses is instead a linear spring switched on and off by
  :class:`webmbs.engine.slack.ActiveSetThreads`;
* inertial frame: an ``ObjectConnectorGravity`` from a ground point at the Earth's centre
  to every node (exact inverse-square gravity);
* orbital frame: the same gravity connectors to a ground point at (-R0, 0, 0), plus one
  ``ObjectGenericODE2`` over all nodes with constant sparse matrices for the centrifugal
  (stiffness -m n^2 in x, y) and Coriolis (gyroscopic damping +-2 m n) terms;
* Hill frame: only the ``ObjectGenericODE2``, with the linearised field 3 n^2 x, -n^2 z;
* crawling robots: ``ObjectGenericODE2`` objects over the nodes of their path's segments,
  set once per step by a pre-step hook (:mod:`webmbs.engine.robots`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs.engine._exudyn import CreateSymbolicUserFunction, esym, exu, items
from webmbs.engine.callbacks import call_real, motor_name
from webmbs.engine.frame_terms import (
    add_frame_terms,
    add_point_source,
    body_frame_matrices,
    co_rotating_far_source,
    co_rotation_hook,
    sparse_matrix,
)
from webmbs.engine.slack import ActiveSetThreads
from webmbs.errors import InputError
from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import CoRotatingFrame, InertialFrame, OrbitalFrame


@dataclass
class BuiltSystem:
    """An assembled Exudyn system and the indices needed to read it back."""

    container: Any
    mbs: Any
    nodes: list[int]
    springs: list[int]
    ode2_index: np.ndarray  # (n, 3) global ODE2 coordinate index of every node coordinate
    reference: np.ndarray  # (n, 3) reference coordinates of the nodes
    keep_alive: list[Any] = field(default_factory=list)  # symbolic functions must outlive mbs
    body_nodes: list[int] = field(default_factory=list)  # rigid-body node of every body
    stator_nodes: list[int | None] = field(default_factory=list)  # 1-DOF node per torque
    torque_value: list[Any] = field(default_factory=list)  # per torque: state -> torque [N m]
    # called with the start time of every step (motor torque holds, length drives); a hook
    # that returns a sentence stops the run there
    pre_step_hooks: list[Any] = field(default_factory=list)
    markers: list[int] = field(default_factory=list)  # position marker of every anchor
    mass_objects: list[int] = field(default_factory=list)  # ObjectMassPoint of every node
    body_objects: list[int] = field(default_factory=list)  # rigid-body object of every body
    # gravity connector of every node, then of every body (empty in the Hill frame)
    gravity_objects: list[int] = field(default_factory=list)
    frame_objects: list[int] = field(default_factory=list)  # frame-term object per node
    body_frame_objects: list[int] = field(default_factory=list)  # and per body
    frame: Any = None
    network: Any = None  # the PointMassNetwork it was built from
    drives: list[Any] = field(default_factory=list)  # engine.drives.DriveRuntime per drive
    stop_reason: list[str] = field(default_factory=list)  # why a hook stopped the run
    step_size: float = 0.0  # the integrator's step [s], set before the run
    robots: list[Any] = field(default_factory=list)  # engine.robots.RobotRuntime per robot
    active_set: Any = None  # engine.slack.ActiveSetThreads, with thread_law="active_set"

    def release(self) -> None:
        """Free the Exudyn system once its run has been read back.

        Dropping the last reference is not enough: Exudyn holds the Python callbacks (the
        pre-step and post-Newton functions, which refer back to this record) and the symbolic
        spring law (whose expression dictionary refers to ``mbs``), so the system sits in a
        reference cycle through C++ that Python's collector cannot see, and every run leaked
        its whole model. Measured (issue 7): the 10 001-node web grew the process by 48 MB a
        build, and 100 RK44 steps of the next build took 6.0-6.5 s instead of 3.1-3.5 s (its
        objects no longer lay together in memory). Calling this twice is harmless.
        """
        mbs = self.mbs
        if mbs is None:
            return
        mbs.SetPreStepUserFunction(0)
        mbs.SetPostNewtonUserFunction(0)
        mbs.Reset()
        self.keep_alive.clear()
        self.pre_step_hooks.clear()
        self.active_set = None
        self.robots = []
        self.drives = []
        self.mbs = None
        self.container = None


def _tension_only_force(mbs, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force):
    """Symbolic spring law: tension only, and the damper may not push either."""
    pull = esym.max(stiffness * deltaL + damping * deltaL_t, esym.Real(0.0))
    return esym.IfThenElse(deltaL > 0, pull, esym.Real(0.0))


def _add_rigid_bodies(
    mbs: Any, network: PointMassNetwork, frame: InertialFrame | OrbitalFrame
) -> tuple[list[int], list[int], list[int]]:
    """Rigid bodies (rotation-vector Lie-group nodes, for explicit and implicit solvers).

    In a rotating frame a body's node holds its position relative to the reference point and
    its attitude and angular velocity relative to the frame; the frame's terms on it are a
    6-coordinate ``ObjectGenericODE2`` (translation: as a node's) and a body-fixed torque
    (:func:`_frame_torque`). Returns the nodes, the bodies and the frame objects."""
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
            stiffness, damping, load = body_frame_matrices(b.mass, np.asarray(q), frame)
            frame_objects.append(
                mbs.AddObject(
                    items.ObjectGenericODE2(
                        nodeNumbers=[node],
                        massMatrix=sparse_matrix([], 6),  # the mass is in the rigid body
                        stiffnessMatrix=stiffness,
                        dampingMatrix=damping,
                        forceVector=load,
                        visualization=items.VObjectGenericODE2(show=False),
                    )
                )
            )
            marker = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=obj))
            mbs.AddLoad(
                items.LoadTorqueVector(
                    markerNumber=marker,
                    bodyFixed=True,
                    loadVector=[0.0] * 3,
                    loadVectorUserFunction=_frame_torque(
                        node, np.array(b.inertia, dtype=float), frame.mean_motion
                    ),
                )
            )
    return body_nodes, body_objects, frame_objects


def _frame_torque(node: int, inertia: np.ndarray, rate: float):
    """The body-fixed torque that turns Exudyn's Euler equation in frame-relative rates,
    I w_r' + w_r x I w_r = tau, into the true one, I w' + w x I w = tau with w = w_r + W
    and W the frame's rate n e_z in body axes (dW/dt = -w_r x W):

        tau_frame = - w x I w + w_r x I w_r + I (w_r x W)

    (body axes, principal inertia ``inertia`` [kg m^2]). It is zero for a body spinning
    about the frame's axis; one Python call per stage, per body (not per node)."""
    out = exu.OutputVariableType
    i1, i2, i3 = (float(x) for x in inertia)

    def torque(mbs: Any, t: float, load: Any) -> list[float]:
        # plain float arithmetic: the function runs ~20 times per implicit step (Newton
        # and its numerical Jacobian), and numpy's cross on 3-vectors cost ~50 us a call,
        # two thirds of a 24-node web's step (measured)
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


_NO_POSITION = np.full(3, np.nan)


def _add_torques(
    mbs: Any,
    network: PointMassNetwork,
    body_objects: list[int],
    body_nodes: list[int],
    built: BuiltSystem,
) -> None:
    """Motor torques: a body-fixed torque on the rotor and, with a counter-inertia, the
    reaction on a one-degree-of-freedom stator.

    The torque law is evaluated once per time step, at its start, and held over the step
    (a zero-order hold, as a digital motor drive does): a pre-step hook sets the two loads'
    constant values. Evaluating it inside every Runge-Kutta stage instead (Python load
    functions) measured 10x slower on an MMET with an eclipse switch; rotor and stator
    always get the same torque, so angular momentum stays exact either way."""
    out = exu.OutputVariableType
    frame = built.frame
    rotating = isinstance(frame, OrbitalFrame)
    for k, tq in enumerate(network.torques):
        axis = np.asarray(tq.axis, dtype=float)
        axis = axis / np.linalg.norm(axis)
        rotor = body_nodes[tq.body]
        stator = None
        if tq.counter_inertia is not None:
            stator = mbs.AddNode(
                items.NodeGenericODE2(
                    referenceCoordinates=[0.0],
                    initialCoordinates=[0.0],
                    initialCoordinates_t=[0.0],
                    numberOfODE2Coordinates=1,
                )
            )
            mbs.AddObject(
                items.ObjectGenericODE2(
                    nodeNumbers=[stator],
                    massMatrix=sparse_matrix([[0, 0, tq.counter_inertia]], 1),
                    visualization=items.VObjectGenericODE2(show=False),
                )
            )

        def value(t: float, _rotor=rotor, _stator=stator, _axis=axis, _tq=tq, _k=k) -> float:
            # rotation-vector Lie-group nodes carry the body-axes angular velocity as their
            # last three velocity coordinates (relative to a rotating frame: add its rate)
            omega = np.asarray(mbs.GetNodeOutput(_rotor, out.Coordinates_t))[3:6] @ _axis
            if rotating:
                rot = np.reshape(mbs.GetNodeOutput(_rotor, out.RotationMatrix), (3, 3))
                omega += frame.mean_motion * rot[2] @ _axis
            if _stator is not None:
                omega -= float(np.ravel(mbs.GetNodeOutput(_stator, out.Coordinates_t))[0])
            position = _NO_POSITION
            if _tq.needs_position:
                position = np.asarray(mbs.GetNodeOutput(_rotor, out.Position))
                if rotating:
                    position = frame.to_inertial(
                        np.array([t]), position[None, None], np.zeros((1, 1, 3))
                    )[0][0, 0]
            return call_real(
                motor_name(_k),
                _tq.law,
                t,
                t,
                omega,
                position,
            )

        marker = mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=body_objects[tq.body]))
        rotor_load = mbs.AddLoad(
            items.LoadTorqueVector(markerNumber=marker, bodyFixed=True, loadVector=[0.0] * 3)
        )
        stator_load = None
        if stator is not None:
            stator_marker = mbs.AddMarker(
                items.MarkerNodeCoordinate(nodeNumber=stator, coordinate=0)
            )
            stator_load = mbs.AddLoad(items.LoadCoordinate(markerNumber=stator_marker, load=0.0))

        last = {"t": -np.inf}

        def hold(
            t: float,
            _v=value,
            _a=axis,
            _rl=rotor_load,
            _sl=stator_load,
            _last=last,
            _dt=tq.update_interval,
        ) -> None:
            if t < _last["t"] + _dt - 1e-12:
                return
            _last["t"] = t
            torque = _v(t)
            mbs.SetLoadParameter(_rl, "loadVector", (torque * _a).tolist())
            if _sl is not None:
                mbs.SetLoadParameter(_sl, "load", -torque)

        built.pre_step_hooks.append(hold)
        built.stator_nodes.append(stator)
        built.torque_value.append(value)


def build(
    network: PointMassNetwork,
    frame: InertialFrame | OrbitalFrame,
    *,
    tension_only: bool = True,
    thread_law: str = "symbolic",
) -> BuiltSystem:
    """Build and assemble the Exudyn system of ``network`` in ``frame``.

    ``thread_law`` is how a segment between two point masses stays tension-only:
    ``"symbolic"`` (the symbolic user function, for explicit solvers) or ``"active_set"``
    (a linear spring switched by :class:`webmbs.engine.slack.ActiveSetThreads` after each
    converged Newton solve, for generalised-alpha). ``tension_only=False`` keeps Exudyn's
    linear spring law (segments also push); it exists only to measure the cost of the
    symbolic tension-only law (``webmbs bench``).
    """
    if thread_law not in ("symbolic", "active_set"):
        raise ValueError(f"thread_law must be 'symbolic' or 'active_set' (got {thread_law!r})")
    from webmbs.engine import drives as drive_engine
    from webmbs.engine import robots as robot_engine

    if isinstance(frame, CoRotatingFrame) and (network.bodies or network.drives):
        raise InputError(
            "co-rotating coordinates take point masses and robots only (got "
            f"{len(network.bodies)} rigid bodies and {len(network.drives)} length drives); "
            "run this model without co-rotation"
        )
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    q0, qd0 = frame.from_inertial(0.0, network.positions, network.velocities)
    nodes, markers, mass_objects = [], [], []
    for i in range(network.n_nodes):
        nd = mbs.AddNode(
            items.NodePoint(
                referenceCoordinates=q0[i].tolist(),
                initialVelocities=qd0[i].tolist(),
                visualization=items.VNodePoint(show=False),
            )
        )
        mass_objects.append(
            mbs.AddObject(
                items.ObjectMassPoint(
                    nodeNumber=nd,
                    mass=float(network.masses[i]),
                    visualization=items.VObjectMassPoint(show=False),
                )
            )
        )
        nodes.append(nd)
        markers.append(mbs.AddMarker(items.MarkerNodePosition(nodeNumber=nd)))
    body_nodes, body_objects, body_frame_objects = _add_rigid_bodies(mbs, network, frame)
    for b, local in zip(network.attachment_body, network.attachments, strict=True):
        markers.append(
            mbs.AddMarker(
                items.MarkerBodyPosition(bodyNumber=body_objects[b], localPosition=local.tolist())
            )
        )
    body_markers = [
        mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=o, localPosition=[0.0] * 3))
        for o in body_objects
    ]

    linear = isinstance(frame, OrbitalFrame) and frame.linear
    co_rotating = isinstance(frame, CoRotatingFrame)
    gravity_objects = []
    grounds = []
    if not linear:
        if co_rotating:
            centre = frame.earth_position(0.0)
        elif isinstance(frame, OrbitalFrame):
            centre = [-frame.radius, 0.0, 0.0]
        else:
            centre = [0.0] * 3
        attracted = list(zip(markers[: network.n_nodes], network.masses, strict=True))
        attracted += list(zip(body_markers, [b.mass for b in network.bodies], strict=True))
        sources = [(list(map(float, centre)), network.mu)]
        if co_rotating:
            sources.append(co_rotating_far_source(frame, centre))
        for position, mu in sources:
            ground, connectors = add_point_source(mbs, attracted, position, mu)
            grounds.append(ground)
            gravity_objects += connectors
    frame_objects = []
    if isinstance(frame, OrbitalFrame | CoRotatingFrame):
        frame_objects = add_frame_terms(mbs, nodes, network.masses, q0, frame)

    built = BuiltSystem(
        sc,
        mbs,
        nodes,
        [],
        np.zeros((0, 3), dtype=np.int64),
        q0,
        body_nodes=body_nodes,
        markers=markers,
        mass_objects=mass_objects,
        body_objects=body_objects,
        gravity_objects=gravity_objects,
        frame_objects=frame_objects,
        body_frame_objects=body_frame_objects,
        frame=frame,
        network=network,
    )
    _add_torques(mbs, network, body_objects, body_nodes, built)
    springs = built.springs
    for (i, j), l0, k, d in zip(
        network.segments, network.rest_lengths, network.stiffness, network.damping, strict=True
    ):
        springs.append(
            mbs.AddObject(
                items.ObjectConnectorSpringDamper(
                    markerNumbers=[markers[i], markers[j]],
                    referenceLength=float(l0),
                    stiffness=float(k),
                    damping=float(d),
                    visualization=items.VObjectConnectorSpringDamper(show=False),
                )
            )
        )
    drive_segments = {k for drive in network.drives for k in drive.segments}
    runtimes = [drive_engine.add_drive(built, network, drive) for drive in network.drives]
    built.robots = robot_engine.add_robots(built, network)
    mbs.Assemble()
    keep = []
    switched = []
    # one symbolic function for every spring: the law reads only the spring's own
    # arguments (dL, dL_t, k, d), and one expression tree instead of one per spring stays
    # in cache. Measured, RK44, identical results: 401 nodes 1070 -> 826 us per step,
    # 10 001 nodes 70 -> 42 ms per step
    law = None
    for k, c in enumerate(springs if tension_only else []):
        if k in drive_segments:
            continue
        if thread_law == "active_set" and max(network.segments[k]) < network.n_nodes:
            switched.append(k)
            continue
        if law is None:
            law = CreateSymbolicUserFunction(mbs, _tension_only_force, "springForceUserFunction", c)
            keep.append(law)
        mbs.SetObjectParameter(c, "springForceUserFunction", law)
    for runtime in runtimes:
        keep += runtime.install_laws()
    if keep:
        mbs.Assemble()
    built.ode2_index = np.array(
        [mbs.systemData.GetNodeLTGODE2(nd) for nd in nodes], dtype=np.int64
    ).reshape(-1, 3)
    built.keep_alive = keep
    built.drives = runtimes
    if switched:
        ids = np.asarray(switched, dtype=np.int64)
        built.active_set = ActiveSetThreads(
            built, ids, np.asarray(network.segments)[ids], np.asarray(network.rest_lengths)[ids]
        )
        built.active_set.apply()  # threads slack at the start begin switched off
    if runtimes:
        built.pre_step_hooks.append(drive_engine.drive_hook(built, network))
    if co_rotating:
        built.pre_step_hooks.append(co_rotation_hook(built, frame, grounds))
    if built.robots:
        built.pre_step_hooks.append(robot_engine.robot_hook(built))
    return built
