"""Segment cuts during a run (payload releases), decided at the start of every step on a
state that is the same in every frame (:class:`webmbs.model.events.EventState`)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from webmbs.engine._exudyn import exu
from webmbs.engine.builder import BuiltSystem
from webmbs.engine.callbacks import call_bool
from webmbs.model.events import EventState, SegmentCut

_OUT = exu.OutputVariableType


def event_state(built: BuiltSystem, t: float, line: tuple[int, int]) -> EventState:
    """The :class:`EventState` of ``built`` now (time ``t`` [s]): inertial positions and
    velocities from the Earth's centre, whatever the engine's coordinates."""
    mbs = built.mbs
    q = np.asarray(mbs.systemData.GetODE2Coordinates())
    qd = np.asarray(mbs.systemData.GetODE2Coordinates_t())
    tt = np.array([t])
    r, v = built.frame.to_inertial(
        tt, (built.reference + q[built.ode2_index])[None], qd[built.ode2_index][None]
    )
    net = built.network
    mass = float(net.masses.sum())
    com_r, com_v = net.masses @ r[0], net.masses @ v[0]
    if built.body_nodes:
        body_q = np.array([mbs.GetNodeOutput(b, _OUT.Position) for b in built.body_nodes])
        body_v = np.array([mbs.GetNodeOutput(b, _OUT.Velocity) for b in built.body_nodes])
        body_r, body_rv = built.frame.to_inertial(tt, body_q[None], body_v[None])
        body_m = np.array([b.mass for b in net.bodies])
        com_r, com_v = com_r + body_m @ body_r[0], com_v + body_m @ body_rv[0]
        mass += float(body_m.sum())
    return EventState.of(t, r[0], v[0], (com_r / mass, com_v / mass), line)


def cut_hook(
    built: BuiltSystem, cuts: tuple[SegmentCut, ...], step: float, cut_times: dict[str, float]
) -> Callable[[float], bool]:
    """A pre-step hook that deactivates the segments of each cut when it fires (its time,
    condition or angle crossing, at the step's start ``t``); it returns True once the last
    cut has fired. A condition that raises or returns NaN raises
    :class:`~webmbs.engine.callbacks.CallbackError`."""
    mbs = built.mbs
    pending = list(cuts)
    last_offset: dict[str, float] = {}  # per angle cut: psi - angle at the last step
    default_line = (0, built.network.n_nodes - 1)

    def fires(cut: SegmentCut, t: float, states: dict) -> bool:
        if cut.time is not None:
            return t >= cut.time - 1e-9 * step
        line = cut.line or default_line
        if line not in states:
            states[line] = event_state(built, t, line)
        if cut.condition is not None:
            return call_bool(f"{cut.name} condition", cut.condition, t, states[line])
        offset = math.remainder(states[line].psi - cut.angle, 2 * math.pi)
        previous = last_offset.get(cut.name)
        last_offset[cut.name] = offset
        return previous is not None and previous < 0.0 <= offset < 1.0

    def hook(t: float) -> bool:
        states: dict[tuple[int, int], EventState] = {}
        for cut in list(pending):
            if fires(cut, t, states):
                for k in cut.segments:
                    mbs.SetObjectParameter(built.springs[k], "activeConnector", False)
                cut_times[cut.name] = float(t)
                pending.remove(cut)
        return not pending

    return hook
