"""Reading an Exudyn system's state at a sample, and keeping the samples of a run."""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs.engine import drives as drive_engine
from webmbs.engine._exudyn import exu
from webmbs.engine.builder import BuiltSystem
from webmbs.engine.callbacks import call_real, motor_name
from webmbs.orbits.frames import CoRotatingFrame

_OUT = exu.OutputVariableType
BODY_KEYS = ("position", "velocity", "rotation", "angular_velocity")
DRIVE_KEYS = ("length", "rate", "acceleration", "exit_tension", "reel_force")


@dataclass(frozen=True)
class Sample:
    """One state read from Exudyn: node positions [m] and velocities [m/s] in the
    simulation frame's coordinates (n, 3); rigid bodies' ``BODY_KEYS`` (b, 3) or (b, 3, 3);
    motors' ``torque`` [N m] and ``stator_rate`` [rad/s] (k,); drives' samples by name;
    node and body masses [kg] (with drives); the contact forces on every node (n, 3) and
    body (b, 3) in the engine's axes [N] (with contact)."""

    time: float
    positions: np.ndarray
    velocities: np.ndarray
    bodies: dict[str, np.ndarray]
    torques: dict[str, np.ndarray]
    drives: dict[str, Any]
    masses: tuple[np.ndarray, np.ndarray] | None
    contact: tuple[np.ndarray, np.ndarray] | None = None

    @property
    def finite(self) -> bool:
        """True if the positions and velocities are all finite."""
        return bool(np.all(np.isfinite(self.positions)) and np.all(np.isfinite(self.velocities)))

    @property
    def latest_bodies(self) -> dict[str, np.ndarray]:
        """The bodies as a one-sample series (nt = 1), as monitors take them."""
        return {k: v[None] for k, v in self.bodies.items()}


def _bodies(mbs: Any, nodes: list[int]) -> dict[str, np.ndarray]:
    if not nodes:
        return {}
    rot = [np.reshape(mbs.GetNodeOutput(b, _OUT.RotationMatrix), (3, 3)) for b in nodes]
    return {
        "position": np.array([mbs.GetNodeOutput(b, _OUT.Position) for b in nodes]),
        "velocity": np.array([mbs.GetNodeOutput(b, _OUT.Velocity) for b in nodes]),
        "rotation": np.array(rot),
        "angular_velocity": np.array([mbs.GetNodeOutput(b, _OUT.AngularVelocity) for b in nodes]),
    }


def _torques(built: BuiltSystem, t: float) -> dict[str, np.ndarray]:
    if not built.torque_value:
        return {}
    mbs = built.mbs
    torque = [call_real(motor_name(k), f, t, t) for k, f in enumerate(built.torque_value)]
    rates = [
        0.0 if n is None else float(np.ravel(mbs.GetNodeOutput(n, _OUT.Coordinates_t))[0])
        for n in built.stator_nodes
    ]
    return {"torque": np.array(torque), "stator_rate": np.array(rates)}


def read_sample(built: BuiltSystem, t: float) -> Sample:
    """The state of ``built`` at time ``t`` [s] (user laws may raise
    :class:`~webmbs.engine.callbacks.CallbackError`)."""
    mbs = built.mbs
    q = np.asarray(mbs.systemData.GetODE2Coordinates())
    qd = np.asarray(mbs.systemData.GetODE2Coordinates_t())
    drives, masses = {}, None
    if built.drives:
        anchors_r, anchors_v = drive_engine.anchor_kinematics(built, built.network)
        for rt in built.drives:
            chain = list(rt.drive.anchors)
            drives[rt.drive.name] = rt.sample(t, anchors_r[chain], anchors_v[chain])
        masses = drive_engine.engine_masses(built)
    p, v = built.reference + q[built.ode2_index], qd[built.ode2_index]
    if isinstance(built.frame, CoRotatingFrame):  # the simulation's frame, never the engine's
        p, v = built.frame.to_base(t, p, v)
    contact = None if built.contact is None else built.contact.forces(mbs, len(built.nodes))
    return Sample(
        float(t), p, v, _bodies(mbs, built.body_nodes), _torques(built, t), drives, masses, contact
    )


@dataclass
class Recorder:
    """The samples of one run, kept in order (the wall time and the active set's switches
    since the start with each)."""

    built: BuiltSystem
    samples: list[Sample] = field(default_factory=list)
    walls: list[float] = field(default_factory=list)
    switches: list[int] = field(default_factory=list)
    wall0: float = field(default_factory=_time.perf_counter)

    def store(self, sample: Sample) -> None:
        """Keep ``sample``, with the wall time and the switches so far (the wall clock
        starts at the first sample, the state at t = 0)."""
        now = _time.perf_counter()
        if not self.samples:
            self.wall0 = now
        self.samples.append(sample)
        self.walls.append(now - self.wall0)
        if self.built.active_set is not None:
            # threads switched since the run began (the t = 0 sample is read before it)
            self.switches.append(self.built.active_set.switches if self.switches else 0)

    @property
    def last_time(self) -> float:
        """The time of the last stored sample [s]."""
        return self.samples[-1].time

    def series(self) -> dict[str, Any]:
        """The samples as the arrays of a :class:`~webmbs.engine.integrate.Trajectory`."""
        s = self.samples
        names = s[0].drives.keys()
        return {
            "time": np.array([x.time for x in s]),
            "positions": np.array([x.positions for x in s]),
            "velocities": np.array([x.velocities for x in s]),
            "bodies": {k: np.array([x.bodies[k] for x in s]) for k in s[0].bodies},
            "torques": {k: np.array([x.torques[k] for x in s]) for k in s[0].torques},
            "drives": {
                n: {k: np.array([getattr(x.drives[n], k) for x in s]) for k in DRIVE_KEYS}
                for n in names
            },
            "masses": np.array([x.masses[0] for x in s]) if s[0].masses else None,
            "body_masses": np.array([x.masses[1] for x in s]) if s[0].masses else None,
            "sample_wall_times": np.array(self.walls),
            "sample_switches": np.array(self.switches) if self.built.active_set else None,
            "contact_forces": np.array([x.contact[0] for x in s]) if s[0].contact else None,
            "contact_body_forces": np.array([x.contact[1] for x in s]) if s[0].contact else None,
        }
