"""Turn a :class:`~webmbs.model.network.PointMassNetwork` into an Exudyn system.

Everything runs in Exudyn's C++ core; nothing here is called per node in the time loop.
The system is built feature by feature, always in the same order (the order fixes Exudyn's
item numbers, and so the results to the last bit):

* nodes: a ``NodePoint`` with an ``ObjectMassPoint`` per node (here);
* rigid bodies and their frame terms (:mod:`webmbs.engine.bodies`);
* gravity: inverse-square point sources (:mod:`webmbs.engine.gravity`);
* frame terms: centrifugal, Coriolis and the Hill field as constant sparse matrices
  (:mod:`webmbs.engine.frame_terms`);
* motor torques (:mod:`webmbs.engine.motors`);
* threads: an ``ObjectConnectorSpringDamper`` per segment (here), whose tension-only law
  goes in after the first Assemble (:mod:`webmbs.engine.tension_law`);
* length drives (:mod:`webmbs.engine.drives`) and crawling robots
  (:mod:`webmbs.engine.robots`), whose pre-step hooks run once per step;
* the environment's held loads (:mod:`webmbs.engine.environment`), when there is one;
* a uniform acceleration field (:func:`webmbs.engine.gravity.add_uniform_field`) and
  contact (:mod:`webmbs.engine.contact`), when given.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu, items
from webmbs.engine.bodies import add_rigid_bodies
from webmbs.engine.contact import ContactRuntime, add_contact, assemble, index_contact
from webmbs.engine.environment import EnvironmentLoads
from webmbs.engine.frame_terms import add_frame_terms
from webmbs.engine.gravity import add_gravity, add_uniform_field, co_rotation_hook
from webmbs.engine.motors import add_torques
from webmbs.engine.tension_law import (
    THREAD_LAWS,
    active_set_of,
    install_symbolic_law,
    split_threads,
)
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
    active_set: Any = None  # engine.tension_law.ActiveSetThreads, with thread_law="active_set"
    contact: ContactRuntime | None = None  # GeneralContact and where to read its forces

    def release(self) -> None:
        """Free the Exudyn system once its run has been read back.

        Dropping the last reference is not enough: Exudyn holds the Python callbacks (the
        pre-step and post-Newton functions, which refer back to this record) and the symbolic
        spring law (whose expression dictionary refers to ``mbs``), so the system sits in a
        reference cycle through C++ that Python's collector cannot see (every run leaked its
        whole model; ``docs/design/engine.md``). Calling this twice is harmless.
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
        self.contact = None
        self.robots = []
        self.drives = []
        self.mbs = None
        self.container = None


def build(
    network: PointMassNetwork,
    frame: InertialFrame | OrbitalFrame | CoRotatingFrame,
    *,
    tension_only: bool = True,
    thread_law: str = "symbolic",
    environment: Any = None,
    contact: Any = None,
    acceleration: np.ndarray | None = None,
) -> BuiltSystem:
    """Build and assemble the Exudyn system of ``network`` in ``frame``.

    Args:
        network: the point masses, bodies, segments, motors, drives and robots.
        frame: the engine's coordinates (co-rotating ones take point masses and robots
            only).
        tension_only: False keeps Exudyn's linear spring law (segments also push); it
            exists only to measure the cost of the tension-only law (``webmbs bench``).
        thread_law: how a segment between two point masses stays tension-only:
            ``"symbolic"`` (the symbolic user function, for explicit solvers) or
            ``"active_set"`` (linear springs switched after each converged Newton solve,
            for generalised-alpha; :mod:`webmbs.engine.tension_law`).
        environment: an :class:`~webmbs.environment.forces.EnvironmentForces`, whose
            forces are held over every step (:mod:`webmbs.engine.environment`); None for
            none.
        contact: a :class:`~webmbs.contact.Contact` (nodes as spheres against meshes,
            :mod:`webmbs.engine.contact`); None for none.
        acceleration: a uniform acceleration field in the engine's axes [m/s^2] on every
            node and body (a drop tower's gravity); None for none.

    Returns:
        The assembled system, with its pre-step hooks and active set.

    Raises:
        ValueError: an unknown ``thread_law``.
        InputError: rigid bodies or length drives in co-rotating coordinates; contact or
            a uniform field in co-rotating coordinates, or a uniform field with robots.
    """
    if thread_law not in THREAD_LAWS:
        raise ValueError(f"thread_law must be 'symbolic' or 'active_set' (got {thread_law!r})")
    from webmbs.engine import drives as drive_engine
    from webmbs.engine import robots as robot_engine

    if isinstance(frame, CoRotatingFrame) and (network.bodies or network.drives):
        raise InputError(
            "co-rotating coordinates take point masses and robots only (got "
            f"{len(network.bodies)} rigid bodies and {len(network.drives)} length drives); "
            "run this model without co-rotation"
        )
    _check_extras(network, frame, contact, acceleration)
    built, grounds = _add_structure(network, frame)
    add_torques(built.mbs, network, built.body_objects, built.body_nodes, built)
    _add_threads(built)
    runtimes = [drive_engine.add_drive(built, network, drive) for drive in network.drives]
    built.robots = robot_engine.add_robots(built, network)
    loads = None if environment is None else EnvironmentLoads(built, environment)
    if acceleration is not None:
        add_uniform_field(built, np.asarray(acceleration, dtype=float))
    if contact is not None:
        built.contact = add_contact(built, contact)
    assemble(built.mbs)
    _install_laws(built, runtimes, tension_only, thread_law)
    index_contact(built)
    if runtimes:
        built.pre_step_hooks.append(drive_engine.drive_hook(built, network))
    if isinstance(frame, CoRotatingFrame):
        built.pre_step_hooks.append(co_rotation_hook(built, frame, grounds))
    if built.robots:
        built.pre_step_hooks.append(robot_engine.robot_hook(built))
    if loads is not None:
        built.pre_step_hooks.append(loads.hook)
    return built


def _check_extras(network: PointMassNetwork, frame: Any, contact: Any, acceleration: Any) -> None:
    """Refuse contact and a uniform field where the engine cannot build them."""
    if isinstance(frame, CoRotatingFrame) and (contact is not None or acceleration is not None):
        raise InputError(
            "contact and a uniform acceleration field need fixed axes: run this model "
            "without co-rotation (got solver.co_rotation_rate set)"
        )
    if acceleration is not None and network.robots:
        raise InputError(
            f"a uniform acceleration field does not act on robots (got {len(network.robots)} "
            "robots); run the robots without it"
        )


def _add_structure(
    network: PointMassNetwork, frame: InertialFrame | OrbitalFrame | CoRotatingFrame
) -> tuple[BuiltSystem, list[int]]:
    """A new system with the nodes, rigid bodies, their markers, gravity and the frame
    terms; returns it and the gravity sources' ground objects."""
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    q0, qd0 = frame.from_inertial(0.0, network.positions, network.velocities)
    nodes, markers, mass_objects = _add_nodes(mbs, network, q0, qd0)
    body_nodes, body_objects, body_frame_objects = add_rigid_bodies(mbs, network, frame)
    markers += _attachment_markers(mbs, network, body_objects)
    body_markers = [
        mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=o, localPosition=[0.0] * 3))
        for o in body_objects
    ]
    gravity_objects, grounds = add_gravity(
        mbs, network, frame, markers[: network.n_nodes], body_markers
    )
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
    return built, grounds


def _add_nodes(
    mbs: Any, network: PointMassNetwork, q0: np.ndarray, qd0: np.ndarray
) -> tuple[list[int], list[int], list[int]]:
    """A ``NodePoint`` with an ``ObjectMassPoint`` and a position marker per node, at the
    engine coordinates ``q0`` [m] moving at ``qd0`` [m/s]; returns the nodes, the markers
    and the mass objects."""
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
    return nodes, markers, mass_objects


def _attachment_markers(mbs: Any, network: PointMassNetwork, body_objects: list[int]) -> list[int]:
    """A position marker per attachment point on a rigid body (the anchors after the
    nodes)."""
    return [
        mbs.AddMarker(
            items.MarkerBodyPosition(bodyNumber=body_objects[b], localPosition=local.tolist())
        )
        for b, local in zip(network.attachment_body, network.attachments, strict=True)
    ]


def _add_threads(built: BuiltSystem) -> None:
    """An ``ObjectConnectorSpringDamper`` per segment between its anchors' markers, with
    Exudyn's linear law (the tension-only laws go in after the first Assemble)."""
    network, mbs, markers = built.network, built.mbs, built.markers
    for (i, j), l0, k, d in zip(
        network.segments, network.rest_lengths, network.stiffness, network.damping, strict=True
    ):
        built.springs.append(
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


def _install_laws(
    built: BuiltSystem, runtimes: list[Any], tension_only: bool, thread_law: str
) -> None:
    """The threads' tension-only laws and the drives' symbolic laws (after the first
    Assemble, then assembled again), the nodes' coordinate indices and the active set."""
    mbs, network = built.mbs, built.network
    symbolic, switched = split_threads(network, tension_only, thread_law)
    keep = install_symbolic_law(mbs, built.springs, symbolic)
    for runtime in runtimes:
        keep += runtime.install_laws()
    if keep:
        assemble(mbs)
    built.ode2_index = np.array(
        [mbs.systemData.GetNodeLTGODE2(nd) for nd in built.nodes], dtype=np.int64
    ).reshape(-1, 3)
    built.keep_alive = keep
    built.drives = runtimes
    built.active_set = active_set_of(built, switched)
