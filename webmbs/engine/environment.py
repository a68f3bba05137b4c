"""The environment's forces in the Exudyn system: evaluated at intervals, held between.

In the rotating frames the point masses' forces go into the ``forceVector`` of their
frame-term objects (:mod:`webmbs.engine.frame_terms`), on top of those objects' own load;
a ``LoadForceVector`` carries them in the inertial frame and with length drives (which
rewrite the frame terms), and always on attachment points and on every rigid body's
centre of mass. The loads cost the implicit solver 30 us a step on the 100-segment
tether (13 %); the frame terms' vectors nothing. (One
``ObjectGenericODE2`` over all nodes with the forces as its ``forceVector`` would cost one
call instead of one a node, but its dense 3n x 3n block slows every implicit step: +100 us
a step on the 100-segment tether, against +30-60 us for its 101 loads.)

The pre-step hook runs at every step's start; when an evaluation is due
(:attr:`~webmbs.environment.Environment.update_interval`: every step, or at the first
step start at least that long after the last), it reads the state, predicts it at the
middle of the interval under point-mass gravity (r + h v / 2 + h^2 g / 8, v + h g / 2),
evaluates :class:`~webmbs.environment.forces.EnvironmentForces` there in inertial axes,
all anchors at once, and sets the forces in the engine's axes until the next evaluation:
the hold is second order in the interval, like the robots' held gravity
(:mod:`webmbs.engine.robots`). Nothing here runs per stage.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu, items
from webmbs.engine.drives import anchor_kinematics, current_masses
from webmbs.engine.frame_terms import frame_triplets

_OUT = exu.OutputVariableType


class EnvironmentLoads:
    """The environment's load objects in ``built`` and the hook that sets them.

    Add before the system's first ``Assemble`` (:func:`webmbs.engine.build`)."""

    def __init__(self, built: Any, forces: Any) -> None:
        self.built, self.forces = built, forces
        mbs, network = built.mbs, built.network
        self.n_nodes = network.n_nodes
        # the nodes' frame-term objects carry the forces on top of their own load (no new
        # items in the solver's loop); without them, or when drives rewrite them, loads do
        self.frame_loads = None
        if built.frame_objects and not network.drives:
            load = frame_triplets(network.masses, built.reference, built.frame)[2]
            self.frame_loads = np.reshape(load, (-1, 3))
        on_loads = built.markers[self.n_nodes :] if self.frame_loads is not None else built.markers
        self.anchor_loads = [_load(mbs, mk) for mk in on_loads]
        body_markers = [
            mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=o, localPosition=[0.0] * 3))
            for o in built.body_objects
        ]
        self.body_loads = [_load(mbs, mk) for mk in body_markers]
        self.last_update, self.next_update = 0.0, None  # [s], when the forces were set

    def state(self, t: float) -> tuple[np.ndarray, ...]:
        """Inertial anchor and body positions [m] and velocities [m/s] at ``t`` [s]."""
        built = self.built
        frame = built.frame
        q, qd = anchor_kinematics(built, built.network)
        times = np.array([float(t)])
        r, v = frame.to_inertial(times, q[None], qd[None])
        return (r[0], v[0], *self._bodies(t))

    def _bodies(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Inertial body positions [m] and velocities [m/s] at ``t`` [s]."""
        built = self.built
        if not built.body_nodes:
            return np.zeros((0, 3)), np.zeros((0, 3))
        mbs = built.mbs
        pos = np.array([mbs.GetNodeOutput(n, _OUT.Position) for n in built.body_nodes])
        vel = np.array([mbs.GetNodeOutput(n, _OUT.Velocity) for n in built.body_nodes])
        rb, vb = built.frame.to_inertial(np.array([float(t)]), pos[None], vel[None])
        return rb[0], vb[0]

    def hook(self, t: float) -> None:
        """Evaluate the forces at the middle of the step, or of the update interval when
        one is due, and set them until the next evaluation."""
        built = self.built
        if self.next_update is not None and self.last_update <= t < self.next_update:
            return
        h = max(built.step_size, self.forces.interval)
        self.last_update, self.next_update = t, t + self.forces.interval
        r, v, rb, vb = self.state(t)
        r, v = _predict(r, v, h, self.forces.body.mu)
        rb, vb = _predict(rb, vb, h, self.forces.body.mu)
        masses = current_masses(built, built.network) if built.drives else None
        anchors, bodies = self.forces(t + 0.5 * h, r, v, rb, vb, masses).total()
        to_engine = built.frame.axes_to_inertial(t + 0.5 * h)  # engine = R^T inertial
        anchors = np.asarray(anchors) @ to_engine
        mbs = built.mbs
        if self.frame_loads is not None:
            on_nodes = (self.frame_loads + anchors[: self.n_nodes]).tolist()
            for obj, force in zip(built.frame_objects, on_nodes, strict=True):
                mbs.SetObjectParameter(obj, "forceVector", force)
            anchors = anchors[self.n_nodes :]
        for load, force in zip(self.anchor_loads, anchors.tolist(), strict=True):
            mbs.SetLoadParameter(load, "loadVector", force)
        if self.body_loads:
            for load, force in zip(self.body_loads, np.asarray(bodies) @ to_engine, strict=True):
                mbs.SetLoadParameter(load, "loadVector", force.tolist())


def _load(mbs: Any, marker: int) -> int:
    return mbs.AddLoad(
        items.LoadForceVector(
            markerNumber=marker,
            loadVector=[0.0] * 3,
            visualization=items.VLoadForceVector(show=False),
        )
    )


def _predict(r: np.ndarray, v: np.ndarray, h: float, mu: float) -> tuple[np.ndarray, np.ndarray]:
    """Positions [m] and velocities [m/s] half a step ``h`` [s] on under point-mass
    gravity of parameter ``mu`` [m^3/s^2] (inertial)."""
    if not len(r):
        return r, v
    g = -mu * r / np.linalg.norm(r, axis=1)[:, None] ** 3
    return r + 0.5 * h * v + 0.125 * h * h * g, v + 0.5 * h * g
