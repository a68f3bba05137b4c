"""Motor torques in Exudyn: a body-fixed torque on the rotor and, with a counter-inertia,
the reaction on a one-degree-of-freedom stator.

The torque law is evaluated once per time step, at its start, and held over the step (a
zero-order hold, as a digital motor drive does): a pre-step hook (:class:`TorqueHold`)
sets the two loads' constant values, which is much cheaper than Python load functions in
every Runge-Kutta stage (``docs/design/engine.md``). Rotor and stator always get the same
torque, so angular momentum stays exact.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from webmbs.engine._exudyn import exu, items
from webmbs.engine.callbacks import call_real, motor_name
from webmbs.engine.frame_terms import sparse_matrix
from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import OrbitalFrame

_NO_POSITION = np.full(3, np.nan)
_OUT = exu.OutputVariableType


def add_torques(
    mbs: Any,
    network: PointMassNetwork,
    body_objects: list[int],
    body_nodes: list[int],
    built: Any,
) -> None:
    """Every motor of ``network``: its stator, loads and hold (appended to
    ``built.pre_step_hooks``), its stator node (``built.stator_nodes``, None without a
    counter-inertia) and its torque law of the state (``built.torque_value``)."""
    for k, tq in enumerate(network.torques):
        axis = np.asarray(tq.axis, dtype=float)
        axis = axis / np.linalg.norm(axis)
        rotor = body_nodes[tq.body]
        stator = None if tq.counter_inertia is None else _add_stator(mbs, tq.counter_inertia)
        value = _torque_law(mbs, built.frame, k, tq, rotor, stator, axis)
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
        hold = TorqueHold(mbs, value, axis, rotor_load, stator_load, tq.update_interval)
        built.pre_step_hooks.append(hold)
        built.stator_nodes.append(stator)
        built.torque_value.append(value)


def _add_stator(mbs: Any, counter_inertia: float) -> int:
    """A one-coordinate stator node of inertia ``counter_inertia`` [kg m^2]."""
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
            massMatrix=sparse_matrix([[0, 0, counter_inertia]], 1),
            visualization=items.VObjectGenericODE2(show=False),
        )
    )
    return stator


def _torque_law(
    mbs: Any, frame: Any, k: int, tq: Any, rotor: int, stator: int | None, axis: np.ndarray
) -> Callable[[float], float]:
    """Motor ``k``'s torque [N m] at time t [s] from the current state: its law of the
    rotor's rate relative to the stator about ``axis`` [rad/s] (and, if it asks for it,
    the rotor's inertial position [m])."""
    rotating = isinstance(frame, OrbitalFrame)

    def value(t: float) -> float:
        # rotation-vector Lie-group nodes carry the body-axes angular velocity as their
        # last three velocity coordinates (relative to a rotating frame: add its rate)
        omega = np.asarray(mbs.GetNodeOutput(rotor, _OUT.Coordinates_t))[3:6] @ axis
        if rotating:
            rot = np.reshape(mbs.GetNodeOutput(rotor, _OUT.RotationMatrix), (3, 3))
            omega += frame.mean_motion * rot[2] @ axis
        if stator is not None:
            omega -= float(np.ravel(mbs.GetNodeOutput(stator, _OUT.Coordinates_t))[0])
        position = _NO_POSITION
        if tq.needs_position:
            position = np.asarray(mbs.GetNodeOutput(rotor, _OUT.Position))
            if rotating:
                position = frame.to_inertial(
                    np.array([t]), position[None, None], np.zeros((1, 1, 3))
                )[0][0, 0]
        return call_real(motor_name(k), tq.law, t, t, omega, position)

    return value


class TorqueHold:
    """A motor's pre-step hook: at the start of a step, once ``interval`` [s] has passed
    since the last update, evaluate the torque law and set the rotor's load (``torque``
    along ``axis``) and the stator's (``-torque``) for the steps until the next update."""

    def __init__(
        self,
        mbs: Any,
        value: Callable[[float], float],
        axis: np.ndarray,
        rotor_load: int,
        stator_load: int | None,
        interval: float,
    ) -> None:
        self.mbs = mbs
        self.value = value
        self.axis = axis
        self.rotor_load = rotor_load
        self.stator_load = stator_load
        self.interval = interval
        self.last = -np.inf  # when the torque was last set [s]

    def __call__(self, t: float) -> None:
        if t < self.last + self.interval - 1e-12:
            return
        self.last = t
        torque = self.value(t)
        self.mbs.SetLoadParameter(self.rotor_load, "loadVector", (torque * self.axis).tolist())
        if self.stator_load is not None:
            self.mbs.SetLoadParameter(self.stator_load, "load", -torque)
