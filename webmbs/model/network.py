"""The flat point-mass network every model discretises into, and the engine builds from.

A :class:`PointMassNetwork` is what Exudyn sees: point masses with inertial initial states
and tension-only spring-damper segments between them. Tethers, MMETs and webs are model
descriptions that produce one; the engine never needs to know which.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from webmbs.errors import InputError
from webmbs.model.events import SegmentCut
from webmbs.model.robots import Robot, check_robots
from webmbs.validators import callback_value


def _frozen(arr: np.ndarray, dtype: type = float) -> np.ndarray:
    out = np.array(arr, dtype=dtype, copy=True)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class BodyState:
    """A rigid body of a network and its initial state (inertial frame).

    Attributes:
        name: label.
        mass: mass [kg].
        inertia: principal moments about the centre of mass, body axes [kg m^2].
        position: centre-of-mass position [m].
        velocity: centre-of-mass velocity [m/s].
        rotation: body-to-inertial rotation matrix [-].
        angular_velocity: angular velocity in inertial axes [rad/s].
    """

    name: str
    mass: float
    inertia: tuple[float, float, float]
    position: np.ndarray
    velocity: np.ndarray
    rotation: np.ndarray
    angular_velocity: np.ndarray

    def __post_init__(self) -> None:
        for name in ("position", "velocity", "angular_velocity"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))
        rot = _frozen(self.rotation)
        if rot.shape != (3, 3) or not np.allclose(rot.T @ rot, np.eye(3), atol=1e-10):
            raise InputError(f"'rotation' of body {self.name!r} must be a rotation matrix")
        object.__setattr__(self, "rotation", rot)


TorqueLaw = Callable[[float, float, np.ndarray], float]


@dataclass(frozen=True)
class BodyTorque:
    """A torque on a rigid body about a body-fixed axis, e.g. a motor.

    Attributes:
        body: index of the body in the network.
        axis: unit axis in body axes.
        law: ``law(t, relative_speed, position) -> torque`` [N m], with ``relative_speed``
            the body's rate about ``axis`` minus the counter-inertia's rate [rad/s] and
            ``position`` the body's inertial position [m] (for an eclipse switch).
        counter_inertia: inertia [kg m^2] of the stator/outrigger that takes the reaction
            torque (one rotational degree of freedom about the same axis); None: the torque
            is external (reacts on nothing modelled).
        name: label used in results.
        needs_position: whether ``law`` uses the position (reading it costs time in the
            solver loop; without it the law gets NaNs).
        update_interval: the torque is re-evaluated at the first step start at least this
            long after the last evaluation and held in between [s] (0: every step).
    """

    body: int
    axis: tuple[float, float, float]
    law: TorqueLaw
    counter_inertia: float | None = None
    name: str = "motor"
    needs_position: bool = True
    update_interval: float = 0.0


BREAK_PREFIX = "break segment "  # name of the cut made when segment k breaks: prefix + k


class ReelLaw(Protocol):
    """A reel with inertia whose free length is a state: ``effective_mass`` [kg] (drum
    inertia over radius squared) and ``force(t, length, rate, tension) -> [N]``, the
    reel's force on the tether (resisting payout when > 0)."""

    effective_mass: float

    def force(self, t: float, length: float, rate: float, tension: float) -> float: ...


@dataclass(frozen=True)
class LengthDrive:
    """A chain of segments whose free length changes during the run (deployment/retrieval).

    The chain runs from the reel's anchor (``anchors[0]``, a node or an attachment point on
    a body) to the tip; its ``len(segments)`` segments share the free length ``l(t)``
    equally (rest-length scaling): segment k has rest length ``l/N + gaps[k]`` and
    stiffness ``(E A N / l)(1 + gaps[k] N / l)``. Tether mass moves between the reel and
    the chain as ``l`` changes: node masses are linear in ``l`` with slope ``mass_slope``
    per anchor [kg/m] (interior ``lambda/N``, tip ``lambda/2N``, reel ``lambda/2N - lambda``),
    so the total is constant.

    Attributes:
        name: label (prefix of the result series).
        anchors: anchor indices from the reel to the tip, ``len(segments) + 1``.
        segments: segment indices from the reel outward.
        gaps: fixed extra rest length of every segment (e.g. a hub radius) [m].
        mass_per_length: linear density [kg/m].
        axial_stiffness: E A [N].
        damping_ratio: axial damping ratio of every segment [-].
        stored_length: the whole cable, free plus on the reel [m].
        initial_length: free length at t = 0 [m].
        initial_rate: free-length rate at t = 0 [m/s].
        min_length: the run stops if the free length would fall below this [m]; the time
            step is chosen for the stiffest state, at this length.
        profile: the prescribed length (``length(t)``, ``rate(t)``, ``acceleration(t)``), or
        reel: a reel law with inertia (length as a state); exactly one of the two.
    """

    name: str
    anchors: tuple[int, ...]
    segments: tuple[int, ...]
    gaps: tuple[float, ...]
    mass_per_length: float
    axial_stiffness: float
    damping_ratio: float
    stored_length: float
    initial_length: float
    initial_rate: float
    min_length: float
    profile: Any = None
    reel: ReelLaw | None = None

    def __post_init__(self) -> None:
        if (self.profile is None) == (self.reel is None):
            raise InputError(
                f"drive {self.name!r}: give exactly one of 'profile' or 'reel' "
                f"(got profile={self.profile!r}, reel={self.reel!r})"
            )
        if len(self.anchors) != len(self.segments) + 1 or len(self.gaps) != len(self.segments):
            raise InputError(
                f"drive {self.name!r}: 'anchors' must have len(segments) + 1 entries and "
                f"'gaps' len(segments) (got {len(self.anchors)}, {len(self.gaps)} for "
                f"{len(self.segments)} segments)"
            )
        if not 0.0 < self.min_length <= self.initial_length <= self.stored_length:
            raise InputError(
                f"drive {self.name!r}: need 0 < min_length <= initial_length <= "
                f"stored_length [m] (got {self.min_length!r}, {self.initial_length!r}, "
                f"{self.stored_length!r})"
            )

    @property
    def n_segments(self) -> int:
        return len(self.segments)

    def mass_slope(self) -> np.ndarray:
        """d(mass)/d(free length) of every chain anchor, reel first [kg/m]."""
        lam, n = self.mass_per_length, self.n_segments
        slope = np.full(n + 1, lam / n)
        slope[0] = 0.5 * lam / n - lam
        slope[-1] = 0.5 * lam / n
        return slope

    def rest_lengths(self, length: float | np.ndarray) -> np.ndarray:
        """Rest length of every segment at free length ``length`` [m], shape (..., N)."""
        seg = np.asarray(length, dtype=float)[..., None] / self.n_segments
        return seg + np.asarray(self.gaps)

    def tangents(self, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment directions (..., N, 3) and node tangents (..., N + 1, 3) [-] of the chain
        at anchor positions ``r`` (..., N + 1, 3): a node's tangent bisects its segments."""
        e = np.diff(r, axis=-2)
        e = e / np.linalg.norm(e, axis=-1, keepdims=True)
        u = np.concatenate([e[..., :1, :], e[..., :-1, :] + e[..., 1:, :], e[..., -1:, :]], -2)
        return e, u / np.linalg.norm(u, axis=-1, keepdims=True)

    def material_offset(
        self, r: np.ndarray, rate: float | np.ndarray, tangents: np.ndarray | None = None
    ) -> np.ndarray:
        """Velocity of the cable streaming past every chain anchor minus the anchor's own,
        ``(1 - i/N) l' u_i`` [m/s], (..., N + 1, 3); zero at the reel, whose stored cable
        moves with it. ``r``: anchor positions (..., N + 1, 3) [m]; ``rate``: l' [m/s];
        ``tangents``: the node tangents of :meth:`tangents` if already computed."""
        n = self.n_segments
        u = self.tangents(r)[1] if tangents is None else tangents
        fraction = 1.0 - np.arange(n + 1) / n
        fraction[0] = 0.0
        return np.asarray(rate, dtype=float)[..., None, None] * fraction[:, None] * u

    def stiffness(self, length: float | np.ndarray) -> np.ndarray:
        """Spring constant of every segment at free length ``length`` [N/m], (..., N)."""
        seg = np.asarray(length, dtype=float)[..., None] / self.n_segments
        return self.axial_stiffness / seg * (1.0 + np.asarray(self.gaps) / seg)


@dataclass(frozen=True)
class PointMassNetwork:
    """Point masses joined by tension-only spring-damper segments, in inertial coordinates.

    Attributes:
        masses: node masses [kg], shape (n,).
        positions: initial node positions in the inertial (ECI) frame [m], shape (n, 3).
        velocities: initial node velocities [m/s], shape (n, 3).
        segments: node index pairs (i, j) of every segment, shape (s, 2).
        rest_lengths: unstretched segment lengths [m], shape (s,).
        stiffness: segment spring constants k = E A / l [N/m], shape (s,).
        damping: segment viscous coefficients [N s/m], shape (s,).
        areas: segment cross-section areas [m^2] (NaN if unknown), shape (s,).
        strengths: segment ultimate strengths [Pa] (NaN if unknown), shape (s,).
        mu: gravitational parameter of the central body [m^3/s^2].
        chains: anchor indices of each tether, from end A to end B (for attitude outputs).
        node_names: a label per node.
        bodies: rigid bodies, with their initial states.
        attachments: attachment points in body axes [m], shape (a, 3).
        attachment_body: the body of every attachment point, shape (a,).
        torques: torques on bodies (motors).
        cuts: segment cuts during the run (payload releases).
        drives: chains whose free length changes during the run (reels).
        robots: robots crawling along paths of nodes (:mod:`webmbs.model.robots`); their
            masses are not in ``masses``.

    Segments join *anchors*: index ``i < n_nodes`` is node i, ``n_nodes + k`` is
    attachment point k.
    """

    masses: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    segments: np.ndarray
    rest_lengths: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    areas: np.ndarray
    strengths: np.ndarray
    mu: float
    chains: Mapping[str, np.ndarray] = field(default_factory=dict)
    node_names: tuple[str, ...] = ()
    bodies: tuple[BodyState, ...] = ()
    attachments: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    attachment_body: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    torques: tuple[BodyTorque, ...] = ()
    cuts: tuple[SegmentCut, ...] = ()
    drives: tuple[LengthDrive, ...] = ()
    robots: tuple[Robot, ...] = ()

    def __post_init__(self) -> None:
        n = len(self.masses)
        for name, dtype in [
            ("masses", float),
            ("positions", float),
            ("velocities", float),
            ("rest_lengths", float),
            ("stiffness", float),
            ("damping", float),
            ("areas", float),
            ("strengths", float),
            ("segments", np.int64),
        ]:
            object.__setattr__(self, name, _frozen(getattr(self, name), dtype))
        s = len(self.segments)
        shapes = {
            "masses": (n,),
            "positions": (n, 3),
            "velocities": (n, 3),
            "segments": (s, 2),
            "rest_lengths": (s,),
            "stiffness": (s,),
            "damping": (s,),
            "areas": (s,),
            "strengths": (s,),
            "attachments": (len(self.attachment_body), 3),
        }
        for name, shape in shapes.items():
            if getattr(self, name).shape != shape:
                raise InputError(
                    f"'{name}' must have shape {shape} (got {getattr(self, name).shape})"
                )
        if n == 0:
            raise InputError("a network needs at least one node (got 0)")
        self._check_links()
        self._check_values()
        if not self.node_names:
            object.__setattr__(self, "node_names", tuple(f"node{i}" for i in range(n)))
        object.__setattr__(self, "robots", tuple(self.robots))
        check_robots(self)
        object.__setattr__(
            self, "chains", {k: _frozen(c, np.int64) for k, c in self.chains.items()}
        )

    def _check_links(self) -> None:
        """Attachments, cuts, drives and torques refer to parts of this network."""
        s = len(self.segments)
        if len(self.attachment_body) and (
            self.attachment_body.min() < 0 or self.attachment_body.max() >= len(self.bodies)
        ):
            raise InputError(f"'attachment_body' must index bodies 0..{len(self.bodies) - 1}")
        for cut in self.cuts:
            if min(cut.segments) < 0 or max(cut.segments) >= len(self.segments):
                raise InputError(f"cut {cut.name!r} must name segments 0..{len(self.segments) - 1}")
        for drive in self.drives:
            if not isinstance(drive, LengthDrive):
                raise InputError(f"'drives' must hold LengthDrive records (got {drive!r})")
            for a, b, k in zip(drive.anchors, drive.anchors[1:], drive.segments, strict=False):
                if not 0 <= k < s or {int(a), int(b)} != {int(x) for x in self.segments[k]}:
                    raise InputError(
                        f"drive {drive.name!r}: segment {k} must join anchors {a} and {b}"
                    )
        for tq in self.torques:
            if not 0 <= tq.body < len(self.bodies):
                raise InputError(f"torque {tq.name!r} must act on a body of the network")

    def _check_values(self) -> None:
        """Positive masses, finite states, segments between two anchors with positive
        rest lengths and spring constants and non-negative damping."""
        s = len(self.segments)
        if not np.all(self.masses > 0) or not np.all(np.isfinite(self.masses)):
            raise InputError(f"'masses' must all be > 0 [kg] (got min {self.masses.min()!r})")
        for name in ("positions", "velocities"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise InputError(f"'{name}' must be finite")
        if s and (self.segments.min() < 0 or self.segments.max() >= self.n_anchors):
            raise InputError(f"'segments' must index anchors 0..{self.n_anchors - 1}")
        if s and np.any(self.segments[:, 0] == self.segments[:, 1]):
            raise InputError("'segments' must join two different nodes")
        if not np.all(self.rest_lengths > 0):
            raise InputError("'rest_lengths' must all be > 0 [m]")
        if not np.all(self.stiffness > 0):
            raise InputError("'stiffness' must all be > 0 [N/m]")
        if not np.all(self.damping >= 0):
            raise InputError("'damping' must all be >= 0 [N s/m]")

    @property
    def n_nodes(self) -> int:
        return len(self.masses)

    @property
    def n_segments(self) -> int:
        return len(self.segments)

    @property
    def n_anchors(self) -> int:
        """Nodes plus attachment points."""
        return self.n_nodes + len(self.attachment_body)

    @property
    def total_mass(self) -> float:
        """Total mass of nodes, bodies and robots [kg]."""
        return float(self.masses.sum() + sum(b.mass for b in self.bodies) + self.robot_mass)

    @property
    def robot_mass(self) -> float:
        """Total mass of the robots [kg]."""
        return float(sum(r.mass for r in self.robots))

    def anchor_masses(self) -> np.ndarray:
        """Mass behind every anchor: the node's, or the attachment's body's [kg]."""
        body_mass = np.array([b.mass for b in self.bodies])
        return np.concatenate([self.masses, body_mass[self.attachment_body]])

    def reel_frequency(self) -> float:
        """Highest frequency of a reel drum and the first node against the exit segment
        [rad/s]: ``sqrt(k (1/m_drum + 1/m_1))`` at the shortest free length (0 without
        drums).

        The drum is coupled to the tether once per time step, outside the integrator, so
        the step has to resolve this mode (:func:`webmbs.solver.default_solver`), and four
        times the decay rate ``|dF/dl'| / m_drum`` of its own law (a stiff brake on a
        light drum)."""
        highest = 0.0
        masses = self.anchor_masses()
        for drive in self.drives:
            if drive.reel is None:
                continue
            k = float(drive.stiffness(drive.min_length)[0])
            m1 = masses[drive.anchors[1]] + drive.mass_slope()[1] * (
                drive.min_length - drive.initial_length
            )
            mass = drive.reel.effective_mass
            # the law's own decay rate, held over a step like explicit Euler: 4 c/m keeps
            # h c/m <= 0.5 at the default step, so the payout rate does not overshoot zero
            spring = math.sqrt(k * (1.0 / mass + 1.0 / m1))
            highest = max(highest, spring, 4.0 * _law_rate(drive) / mass)
        return highest

    def highest_axial_frequency(self) -> float:
        """An upper bound of the highest axial frequency [rad/s] (Gershgorin on M^-1 K).

        For a uniform chain this tends to the exact 2 sqrt(k/m); for a two-mass dumbbell it
        is at most sqrt(2) times the exact sqrt(k (1/m1 + 1/m2)). Chains of length drives
        count at their shortest free length (stiffest segments, lightest nodes).
        """
        if self.n_segments == 0:
            return 0.0
        stiffness = self.stiffness.copy()
        masses = self.anchor_masses()
        for drive in self.drives:  # the stiffest state: the shortest free length
            stiffness[list(drive.segments)] = drive.stiffness(drive.min_length)
            masses[list(drive.anchors)] += drive.mass_slope() * (
                drive.min_length - drive.initial_length
            )
        load = np.zeros(self.n_anchors)
        np.add.at(load, self.segments[:, 0], stiffness)
        np.add.at(load, self.segments[:, 1], stiffness)
        return float(np.sqrt(np.max(2.0 * load / masses)))


def _law_rate(drive: LengthDrive) -> float:
    """Largest |dF/dl'| [N s/m] of a drum's law, at rest and at the initial payout rate
    (a regularised friction is steepest at rest)."""
    slopes = []
    for rate in (0.0, drive.initial_rate):
        delta = max(1e-6, 1e-6 * abs(rate))
        name = f"drive {drive.name!r}: the reel law's force"
        up = callback_value(name, drive.reel.force, 0.0, drive.initial_length, rate + delta, 0.0)
        down = callback_value(name, drive.reel.force, 0.0, drive.initial_length, rate - delta, 0.0)
        slopes.append(abs(up - down) / (2.0 * delta))
    return max(slopes)


def lumped_chain_masses(
    n_segments: int, segment_mass: float, end_a_mass: float, end_b_mass: float
) -> np.ndarray:
    """Node masses of a uniform chain: half of each segment's mass to each of its nodes [kg]."""
    masses = np.full(n_segments + 1, segment_mass)
    masses[0] = masses[-1] = 0.5 * segment_mass
    masses[0] += end_a_mass
    masses[-1] += end_b_mass
    return masses


def segment_damping(
    stiffness: np.ndarray, mass_i: np.ndarray, mass_j: np.ndarray, damping_ratio: float
) -> np.ndarray:
    """Viscous coefficient d = 2 zeta sqrt(k m_i m_j / (m_i + m_j)) per segment [N s/m]."""
    reduced = mass_i * mass_j / (mass_i + mass_j)
    return 2.0 * damping_ratio * np.sqrt(stiffness * reduced)
