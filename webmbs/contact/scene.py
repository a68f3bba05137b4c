"""A scene: point masses, threads and rigid bodies placed near a reference orbit.

:class:`Scene` is the general model of close-proximity work (a net shot at a target, a
node dropped on a rig's floor): every position [m] and velocity [m/s] is given in the
orbital (or Hill) frame of ``orbit``, whose origin is the orbit's point (x radial, y
along-track, z orbit normal; velocities relative to the rotating frame). A simulation of a
scene runs in that frame (:meth:`Scene.frame_state`), not in the one of the centre of
mass, so that meshes fixed in the frame stay where they were put.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.bodies import RigidBody
from webmbs.model.network import BodyState, LengthDrive, PointMassNetwork
from webmbs.orbits.frames import OrbitalFrame
from webmbs.orbits.orbit import Orbit


def _vector(name: str, value: Any, unit: str) -> tuple[float, float, float]:
    return tuple(float(x) for x in v.vector3(name, value, unit))


@dataclass(frozen=True)
class PlacedBody:
    """A rigid body in a scene, in the orbital frame's coordinates.

    Args:
        body: the body (its mass, principal inertia and name).
        position: its centre of mass [m].
        velocity: its velocity relative to the rotating frame [m/s].
        angular_velocity: its tumble relative to the frame, frame axes [rad/s].
        rotation: body axes to frame axes (3, 3), a rotation matrix.
    """

    body: RigidBody
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angular_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))

    def __post_init__(self) -> None:
        if not isinstance(self.body, RigidBody):
            raise InputError(f"'body' must be a RigidBody (got {type(self.body).__name__})")
        object.__setattr__(self, "position", _vector("position", self.position, "m"))
        object.__setattr__(self, "velocity", _vector("velocity", self.velocity, "m/s"))
        omega = _vector("angular_velocity", self.angular_velocity, "rad/s")
        object.__setattr__(self, "angular_velocity", omega)
        rot = v.numeric_array("rotation", self.rotation, "a 3 x 3 rotation matrix")
        if rot.shape != (3, 3) or not np.allclose(rot.T @ rot, np.eye(3), atol=1e-10):
            raise InputError(f"'rotation' must be a 3 x 3 rotation matrix (got {rot.tolist()})")
        if np.linalg.det(rot) < 0.0:
            raise InputError("'rotation' must be a proper rotation (got a reflection, det -1)")
        rot = rot.copy()
        rot.setflags(write=False)
        object.__setattr__(self, "rotation", rot)


def _array(name: str, value: Any, shape: tuple[int, ...], unit: str) -> np.ndarray:
    arr = np.asarray(v.numeric_array(name, value, f"an array of shape {shape}", unit), float)
    if arr.shape != shape or not np.all(np.isfinite(arr)):
        raise InputError(f"'{name}' must be finite with shape {shape} [{unit}] (got {arr.shape})")
    return arr


@dataclass(frozen=True, eq=False)
class Scene:
    """Point masses joined by tension-only threads, and rigid bodies, near ``orbit``.

    Args:
        orbit: the orbit of the frame's origin (a chaser, a rig), circular or nearly.
        masses: point masses [kg], (n,), each > 0.
        positions: their positions in the orbital frame [m], (n, 3).
        velocities: their velocities relative to the frame [m/s], (n, 3).
        segments: node pairs joined by a thread, (s, 2) (may be empty).
        rest_lengths: the threads' rest lengths [m], (s,).
        stiffness: their spring constants E A / l [N/m], (s,).
        damping: their dampers [N s/m], (s,).
        bodies: the rigid bodies (:class:`PlacedBody`).
        node_names: a label per node (default ``node0`` ...).
        areas: the threads' cross-sections [m^2], (s,) (NaN: unknown).
        strengths: their ultimate strengths [Pa], (s,) (NaN: unknown; a known one breaks
            an overloaded thread).
        drives: chains of threads whose free length changes (a drawstring, reeled corner
            tethers: :class:`~webmbs.model.network.LengthDrive`, its anchors node indices).
    """

    orbit: Orbit
    masses: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    segments: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))
    rest_lengths: np.ndarray = field(default_factory=lambda: np.zeros(0))
    stiffness: np.ndarray = field(default_factory=lambda: np.zeros(0))
    damping: np.ndarray = field(default_factory=lambda: np.zeros(0))
    bodies: tuple[PlacedBody, ...] = ()
    node_names: tuple[str, ...] = ()
    areas: np.ndarray | None = None
    strengths: np.ndarray | None = None
    drives: tuple[LengthDrive, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.orbit, Orbit):
            raise InputError(f"'orbit' must be an Orbit (got {type(self.orbit).__name__})")
        masses = np.atleast_1d(_array("masses", self.masses, np.shape(self.masses), "kg"))
        n = len(masses)
        if n == 0 or np.any(masses <= 0.0):
            raise InputError(f"'masses' must be one or more values > 0 [kg] (got {masses})")
        segments = np.asarray(self.segments, dtype=np.int64).reshape(-1, 2)
        s = len(segments)
        object.__setattr__(self, "masses", masses)
        object.__setattr__(self, "positions", _array("positions", self.positions, (n, 3), "m"))
        object.__setattr__(self, "velocities", _array("velocities", self.velocities, (n, 3), "m/s"))
        object.__setattr__(self, "segments", segments)
        for name, unit in (("rest_lengths", "m"), ("stiffness", "N/m"), ("damping", "N s/m")):
            object.__setattr__(self, name, _array(name, getattr(self, name), (s,), unit))
        for name in ("areas", "strengths"):
            value = getattr(self, name)
            value = np.full(s, np.nan) if value is None else np.asarray(value, dtype=float)
            if value.shape != (s,):
                raise InputError(f"'{name}' must have shape ({s},) (got {value.shape})")
            object.__setattr__(self, name, value)
        bodies = v.records("bodies", self.bodies, "PlacedBody")
        if not all(isinstance(b, PlacedBody) for b in bodies):
            raise InputError(f"'bodies' must be PlacedBody records (got {v.short_value(bodies)})")
        object.__setattr__(self, "bodies", bodies)

    @property
    def total_mass(self) -> float:
        """Nodes and bodies [kg]."""
        return float(self.masses.sum() + sum(b.body.mass for b in self.bodies))

    def frame_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The inertial state [m], [m/s] whose orbital frame a simulation runs in: the
        orbit's point at t = 0 (``Simulation`` asks a model for it, else takes the centre
        of mass)."""
        r, vel = self.orbit.state()
        return np.asarray(r, dtype=float), np.asarray(vel, dtype=float)

    def frame(self) -> OrbitalFrame:
        """The orbital frame of ``orbit`` at t = 0, the scene's coordinates."""
        return OrbitalFrame.for_state(*self.frame_state(), self.orbit.mu)

    def network(self) -> PointMassNetwork:
        """The network in inertial coordinates."""
        frame = self.frame()
        r_o, v_o = self.frame_state()
        c, cv = (-np.asarray(x) for x in frame.from_inertial(0.0, r_o, v_o))  # origin offset
        t0 = np.zeros(1)
        r, vel = frame.to_inertial(t0, (self.positions - c)[None], (self.velocities - cv)[None])
        axes = frame.axes_to_inertial(0.0)
        bodies = []
        for b in self.bodies:
            br, bv = frame.to_inertial(
                t0, (np.array(b.position) - c)[None, None], (np.array(b.velocity) - cv)[None, None]
            )
            spin = np.array(b.angular_velocity) + np.array([0.0, 0.0, frame.mean_motion])
            bodies.append(
                BodyState(
                    b.body.name, b.body.mass, b.body.inertia, br[0, 0], bv[0, 0],
                    axes @ b.rotation, axes @ spin,
                )
            )  # fmt: skip
        return PointMassNetwork(
            masses=self.masses,
            positions=r[0],
            velocities=vel[0],
            segments=self.segments,
            rest_lengths=self.rest_lengths,
            stiffness=self.stiffness,
            damping=self.damping,
            areas=self.areas,
            strengths=self.strengths,
            mu=self.orbit.mu,
            node_names=self.node_names,
            bodies=tuple(bodies),
            drives=tuple(self.drives),
        )

    def extra_outputs(self, network: PointMassNetwork, time: np.ndarray, entries: dict) -> dict:
        """The nodes' and bodies' positions [m] and velocities [m/s] in the scene's frame
        coordinates (relative to the rotating frame), as they were given."""
        frame = self.frame()
        out = {}
        for prefix, key in (("", "position"), ("body_", "body_position")):
            if key not in entries:
                continue
            r, vel = entries[key][0], entries[key.replace("position", "velocity")][0]
            pairs = [frame.from_inertial(t, r[k], vel[k]) for k, t in enumerate(time)]
            what = "point masses" if not prefix else "rigid bodies' centres of mass"
            dims = ("time", "node", "xyz") if not prefix else ("time", "body", "xyz")
            out[f"{prefix}frame_position"] = (
                np.array([p for p, _ in pairs]).reshape(r.shape),
                "m",
                f"{what} in the scene's frame coordinates",
                dims,
            )
            out[f"{prefix}frame_velocity"] = (
                np.array([q for _, q in pairs]).reshape(r.shape),
                "m/s",
                f"{what}' velocities relative to the scene's frame",
                dims,
            )
        return out
