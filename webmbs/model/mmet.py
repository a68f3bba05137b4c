"""The motorised momentum-exchange tether (MMET): a motor facility spinning two tethers.

A rigid facility (the rotor, its z axis the spin axis) carries two tethers, one from each
rim attachment, with a payload at each tip; a motor between the rotor and a counter-inertia
(the stator or an outrigger, one rotational degree of freedom about the same axis) spins it
up. The motor's torque follows a torque law (a :class:`webmbs.catalogue.motors.Motor`'s torque-speed
line, or a constant torque), is switched on between ``on_time`` and ``off_time`` and, with an
eclipse model, off while the facility is in Earth's shadow (a solar-powered motor).

The symmetric MMET has equal arms and payloads; give ``tether_b`` and unequal payloads for
the asymmetric variant. With a :class:`~webmbs.model.deployment.Reel` the facility pays its
tethers out (or reels them in) during the run: one length drive per arm, anchored at the
arm's rim attachment.

Rigid bodies are simulated in the inertial frame (see :mod:`webmbs.engine.builder`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.attitude import (
    Attitude,
    LineStart,
    check_above_surface,
    check_start_strain,
    check_start_velocities,
    line_offsets,
)
from webmbs.model.bodies import PointMass, RigidBody
from webmbs.model.deployment import Reel
from webmbs.model.events import Release, release_cut
from webmbs.model.kinds import check_kinds
from webmbs.model.network import (
    BodyState,
    BodyTorque,
    LengthDrive,
    PointMassNetwork,
    segment_damping,
)
from webmbs.model.tether import Tether
from webmbs.orbits.orbit import Orbit


class TorqueSource(Protocol):
    """Anything with ``torque(relative_speed) -> [N m]`` (a Motor, a ConstantTorque)."""

    def torque(self, relative_speed: Any) -> Any: ...


class ShadowModel(Protocol):
    """Anything with ``shadow(t, r) -> bool`` (a webmbs.orbits.eclipse.Eclipse)."""

    def shadow(self, t: Any, r: Any) -> Any: ...


@dataclass(frozen=True)
class ConstantTorque:
    """A constant motor torque [N m], whatever the speed."""

    value: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "value", v.real("value", self.value, "N m"))

    def torque(self, relative_speed: Any) -> Any:
        return self.value + 0.0 * np.asarray(relative_speed, dtype=float)


@dataclass(frozen=True)
class MotorDrive:
    """The facility's motor: torque law, counter-inertia, schedule and eclipse switch.

    Args:
        source: the torque-speed law (``torque(relative_speed)`` [N m]).
        counter_inertia: inertia of the stator/outrigger about the spin axis [kg m^2]; it
            takes the reaction torque and counter-rotates.
        on_time: the motor runs for on_time <= t < off_time [s].
        off_time: see ``on_time`` [s].
        eclipse: if given, the motor is off while the facility is in shadow.
        max_relative_speed: the motor switches off above this rotor-stator speed [rad/s].
        update_interval: the drive's control period: it reads the speeds and the eclipse
            state and sets its torque every ``update_interval`` [s] (0: every time step).
    """

    source: TorqueSource
    counter_inertia: float
    on_time: float = 0.0
    off_time: float = math.inf
    eclipse: ShadowModel | None = None
    max_relative_speed: float = math.inf
    update_interval: float = 0.1

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "update_interval", v.non_negative("update_interval", self.update_interval, "s")
        )
        if not callable(getattr(self.source, "torque", None)):
            raise InputError(
                f"'source' must have a torque(relative_speed) method, e.g. a webmbs Motor "
                f"(got {type(self.source).__name__})"
            )
        object.__setattr__(
            self, "counter_inertia", v.positive("counter_inertia", self.counter_inertia, "kg m^2")
        )
        object.__setattr__(self, "on_time", v.non_negative("on_time", self.on_time, "s"))
        off = v.real_or_inf("off_time", self.off_time, "s")
        if not off > self.on_time:
            raise InputError(
                f"'off_time' must be > 'on_time' [s] (got {off!r} <= {self.on_time!r})"
            )
        object.__setattr__(self, "off_time", off)
        top = v.real_or_inf("max_relative_speed", self.max_relative_speed, "rad/s")
        if not top > 0:
            raise InputError(f"'max_relative_speed' must be > 0 [rad/s] (got {top!r})")
        object.__setattr__(self, "max_relative_speed", top)
        if self.eclipse is not None and not callable(getattr(self.eclipse, "shadow", None)):
            raise InputError(
                f"'eclipse' must have a shadow(t, r) method (got {type(self.eclipse).__name__})"
            )

    def powered(self, t: Any, position: Any) -> np.ndarray:
        """True where the motor is on: scheduled, and out of shadow [-]."""
        t = np.asarray(t, dtype=float)
        on = (t >= self.on_time) & (t < self.off_time)
        if self.eclipse is not None:
            on = on & ~np.asarray(self.eclipse.shadow(t, position), dtype=bool)
        return on

    def torque(self, t: float, relative_speed: float, position: np.ndarray) -> float:
        """The torque [N m] on the rotor at time t [s] (the stator gets its reaction)."""
        if not self.powered(t, position) or relative_speed > self.max_relative_speed:
            return 0.0
        return float(self.source.torque(relative_speed))


@dataclass(frozen=True)
class _Line:
    """The MMET's line at t = 0, payload A to payload B: its points' masses [kg], the rest
    lengths [m] and spring constants [N/m] of the gaps between them (the two next to the
    facility span the hub radius too), and each arm's free segment length [m] and spring
    constant [N/m]; ``na``, ``nb``: points on arm A (0 with one arm) and arm B."""

    na: int
    nb: int
    len_a: float
    len_b: float
    k_seg_a: float
    k_seg_b: float
    facility_mass: float
    masses: np.ndarray
    rest: np.ndarray
    stiffness: np.ndarray


def _section(t: Tether, attr: str) -> float:
    """The tether's area [m^2] (``attr == "area"``) or its material's strength [Pa], NaN
    if unknown."""
    if attr == "area":
        return np.nan if t.area is None else t.area
    return np.nan if t.material is None else t.material.ultimate_strength


@dataclass(frozen=True)
class MMET:
    """A motorised momentum-exchange tether with its centre of mass on ``orbit``.

    Args:
        orbit: the osculating orbit of the whole system's centre of mass at t = 0.
        facility: the rotor (mass, principal inertia; its z axis is the spin axis).
        tether: the tether of arm A (and of arm B unless ``tether_b`` is given).
        payload_a: the tip mass of arm A; None puts the facility at end A of a single
            tether (the asymmetric MMET with the facility at one end).
        payload_b: the tip mass of arm B.
        hub_radius: distance of each attachment from the facility's centre [m].
        drive: the motor, or None for a free-spinning MMET.
        attitude: direction of the line from payload A to payload B (psi, alpha) and its
            rates relative to the LVLH frame; ``psi_rate`` is the initial spin rate.
        tether_b: arm B's tether, for an asymmetric MMET.
        releases: payload releases during the run (``Release("payload_b", angle=0.0)``).
        reel: the facility's reel, paying out (or reeling in) both tethers the same way
            (:class:`~webmbs.model.deployment.Reel`; with a drum, each arm has its own drum
            coordinate and the same drum law). Each arm's tether ``length`` is then its whole
            cable and ``reel.initial_length`` the free length of each arm at t = 0. The
            stored cable of both arms rides on the facility: its mass is part of the
            facility body's mass, at the body's centre of mass, and adds no inertia. With
            ``payload_a=None`` only arm B is reeled. The arms' length drives are named as
            their chains (``"arm_a"``, ``"arm_b"``; ``"tether"`` for the single arm), so
            the results hold ``free_length_arm_a``, ``free_length_arm_b`` (``free_length``).
    """

    orbit: Orbit
    facility: RigidBody
    tether: Tether
    payload_a: PointMass | None
    payload_b: PointMass
    hub_radius: float = 1.0
    drive: MotorDrive | None = None
    attitude: Attitude = field(default_factory=Attitude)
    tether_b: Tether | None = None
    releases: tuple[Release, ...] = ()
    reel: Reel | None = None

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "releases", v.records("releases", self.releases, "Release records")
        )
        self._check_releases()
        self._check_parts()
        shortest = min(t.length for t in self.arms)
        if not self.hub_radius < shortest:
            raise InputError(
                f"'hub_radius' must be < the shortest arm's tether length {shortest!r} [m] "
                f"(got {self.hub_radius!r})"
            )
        if self.reel is not None:
            if not isinstance(self.reel, Reel):
                raise InputError(f"'reel' must be a Reel or None (got {type(self.reel).__name__})")
            arm_a, arm_b = self.arms
            for arm in (arm_a, arm_b) if self.payload_a is not None else (arm_b,):
                self.reel.check_against(arm.length)

    def _check_releases(self) -> None:
        """Each release names an end that exists, of an MMET that spins by then."""
        for r in self.releases:
            if not isinstance(r, Release) or r.end not in ("payload_a", "payload_b"):
                raise InputError(
                    "'releases' must be Release('payload_a' or 'payload_b', ...) records "
                    f"(got {r!r})"
                )
            if r.end == "payload_a" and self.payload_a is None:
                raise InputError(
                    "release of payload_a, but this MMET has no arm A (payload_a=None)"
                )
            spinning = self.attitude.psi_rate != 0.0
            if not spinning and self.drive is None:
                raise InputError(
                    f"release of {r.end} from an MMET that never spins: give an initial "
                    "'attitude.psi_rate' [rad/s] or a 'drive' (got psi_rate=0.0, drive=None)"
                )
            if not spinning and r.time is not None and r.time <= self.drive.on_time:
                raise InputError(
                    f"release of {r.end} at t = {r.time!r} s is before the spin-up: the motor "
                    f"starts at on_time = {self.drive.on_time!r} s and the MMET starts at rest"
                )

    def _check_parts(self) -> None:
        """The kind of every part, and a positive hub radius [m]."""
        if self.payload_a is not None and not isinstance(self.payload_a, PointMass):
            raise InputError(
                f"'payload_a' must be a PointMass, or None for a facility at end A "
                f"(got {type(self.payload_a).__name__})"
            )
        check_kinds(
            self,
            [
                ("orbit", Orbit),
                ("facility", RigidBody),
                ("tether", Tether),
                ("payload_b", PointMass),
                ("attitude", Attitude),
            ],
        )
        object.__setattr__(self, "hub_radius", v.positive("hub_radius", self.hub_radius, "m"))
        if self.drive is not None and not isinstance(self.drive, MotorDrive):
            raise InputError(
                f"'drive' must be a MotorDrive or None (got {type(self.drive).__name__})"
            )
        if self.tether_b is not None and not isinstance(self.tether_b, Tether):
            raise InputError(
                f"'tether_b' must be a Tether or None (got {type(self.tether_b).__name__})"
            )

    @property
    def arms(self) -> tuple[Tether, Tether]:
        return self.tether, self.tether_b or self.tether

    def _free(self, arm: Tether) -> float:
        """Free length of ``arm`` at t = 0 [m]: the reel's, or the whole tether."""
        return arm.length if self.reel is None else self.reel.initial_length

    @property
    def total_mass(self) -> float:
        """Facility, tethers (free and stored) and payloads [kg]."""
        a, b = self.arms
        if self.payload_a is None:
            return self.facility.mass + b.mass + self.payload_b.mass
        return self.facility.mass + a.mass + b.mass + self.payload_a.mass + self.payload_b.mass

    def network(self) -> PointMassNetwork:
        """Payload A, arm A's nodes, the facility, arm B's nodes, payload B on one line."""
        arm_a, arm_b = self.arms
        line = self._line()
        na, nb = line.na, line.nb
        positions, velocities, body = self._start(line)
        rows = [i for i in range(len(line.masses)) if i != na]  # the nodes: not the facility
        segments, chains = self._topology(na, nb)
        seg = np.array(segments)
        k = np.array([line.k_seg_a] * na + [line.k_seg_b] * nb)
        node_masses = line.masses[rows]
        gap = self.hub_radius
        two_arms = self.payload_a is not None
        return PointMassNetwork(
            masses=node_masses,
            positions=positions[rows],
            velocities=velocities[rows],
            segments=seg,
            rest_lengths=np.array([line.len_a] * na + [line.len_b] * nb),
            stiffness=k,
            damping=self._damping(seg, k, node_masses, line.facility_mass, na, nb),
            areas=np.array([_section(arm_a, "area")] * na + [_section(arm_b, "area")] * nb),
            strengths=np.array([_section(arm_a, "s")] * na + [_section(arm_b, "s")] * nb),
            mu=self.orbit.mu,
            chains=chains,
            node_names=self._node_names(na, nb),
            bodies=(body,),
            attachments=np.array([[-gap, 0, 0], [gap, 0, 0]] if two_arms else [[gap, 0, 0]], float),
            attachment_body=np.zeros(2 if two_arms else 1, dtype=np.int64),
            torques=self._torques(),
            cuts=tuple(
                release_cut(r, 0 if r.end == "payload_a" else len(seg) - 1, 0, na + nb - 1)
                for r in self.releases
            ),
            drives=self._drives(chains, na, nb),
        )

    def _line(self) -> _Line:
        """The line's points and gaps at t = 0 (free lengths, with a reel)."""
        arm_a, arm_b = self.arms
        two_arms = self.payload_a is not None
        na, nb = (arm_a.n_segments if two_arms else 0), arm_b.n_segments
        # free segment lengths, spring constants and masses (with a reel, of the free part)
        len_a, len_b = self._free(arm_a) / arm_a.n_segments, self._free(arm_b) / nb
        k_seg_a, k_seg_b = arm_a.axial_stiffness / len_a, arm_b.axial_stiffness / len_b
        seg_a = arm_a.mass_per_length * len_a if two_arms else 0.0
        seg_b = arm_b.mass_per_length * len_b
        stored = arm_b.mass_per_length * (arm_b.length - self._free(arm_b))
        if two_arms:
            stored += arm_a.mass_per_length * (arm_a.length - self._free(arm_a))
        # the half segment next to each attachment, and the cable on the reel, ride on the
        # facility (the stored cable at its centre of mass: no inertia)
        facility_mass = self.facility.mass + 0.5 * (seg_a + seg_b) + stored
        # line points, from payload A to payload B: tip A, interior A (outer to inner),
        # facility centre, interior B (inner to outer), tip B (no A points with one arm)
        masses_a = np.full(na, seg_a)
        if two_arms:
            masses_a[0] = self.payload_a.mass + 0.5 * seg_a
        masses_b = np.full(nb, seg_b)
        masses_b[-1] = self.payload_b.mass + 0.5 * seg_b
        # the gaps next to the facility hold one segment plus the rigid hub radius; give
        # them the segment's compliance stretched over the longer gap (these place the
        # nodes at t = 0 only; the network's segment runs from the rim attachment)
        gap = self.hub_radius
        rest_a = [*[len_a] * (na - 1), len_a + gap][:na]
        k_a = [*[k_seg_a] * (na - 1), k_seg_a * (1 + gap / len_a)][:na]
        return _Line(
            na=na,
            nb=nb,
            len_a=len_a,
            len_b=len_b,
            k_seg_a=k_seg_a,
            k_seg_b=k_seg_b,
            facility_mass=facility_mass,
            masses=np.concatenate([masses_a, [facility_mass], masses_b]),
            rest=np.array([*rest_a, len_b + gap, *[len_b] * (nb - 1)]),
            stiffness=np.array([*k_a, k_seg_b * (1 + gap / len_b), *[k_seg_b] * (nb - 1)]),
        )

    def _start(self, line: _Line) -> tuple[np.ndarray, np.ndarray, BodyState]:
        """Positions [m] and velocities [m/s] of the line's points, facility included,
        and the facility's state at t = 0; the checks of a physical start."""
        arm_a, arm_b = self.arms
        start = LineStart.of(self.orbit, self.attitude)
        span = arm_a.length + arm_b.length
        check_start_strain(
            self.attitude, start, line.masses, line.rest, line.stiffness, span, self.orbit.mu
        )
        s, _ = line_offsets(line.masses, line.rest, line.stiffness, start.axial_rate_sq)
        check_above_surface(start, s, span, self.orbit.body)
        basis, u_l = start.basis, start.direction
        u, du = basis @ u_l, basis @ start.direction_rate
        r_c, v_c = start.com_position, start.com_velocity
        centre = line.na  # index of the facility on the line
        positions = r_c + np.outer(s, u)
        velocities = v_c + np.outer(s, du)
        check_start_velocities(self.attitude, velocities)
        if self.reel is not None:
            velocities += np.outer(self._payout_velocity(line.masses, centre), u)
        # facility orientation: x along the line, z normal to the plane of u and du/dpsi
        z_l = np.cross(u_l, self.attitude.partials()[0])
        z = basis @ (z_l / np.linalg.norm(z_l))
        rotation = np.column_stack([u, np.cross(z, u), z])
        body = BodyState(
            name=self.facility.name,
            mass=line.facility_mass,
            inertia=self.facility.inertia,
            position=positions[centre],
            velocity=velocities[centre],
            rotation=rotation,
            angular_velocity=np.cross(u, du),
        )
        return positions, velocities, body

    def _topology(self, na: int, nb: int) -> tuple[list[tuple[int, int]], dict[str, np.ndarray]]:
        """The segments (anchor pairs, payload A to payload B) and the chains, nodes
        ``0 .. na - 1`` on arm A (payload A first), ``na .. na + nb - 1`` on arm B (payload
        B last), then the attachments (arm A's only with two arms)."""
        two_arms = self.payload_a is not None
        n_nodes = na + nb
        att_a, att_b = (n_nodes, n_nodes + 1) if two_arms else (None, n_nodes)
        nodes_a = list(range(na))  # payload A ... innermost A node
        nodes_b = list(range(na, na + nb))  # innermost B ... payload B
        segments = [(nodes_a[k], nodes_a[k + 1]) for k in range(na - 1)]
        if two_arms:
            segments.append((nodes_a[-1], att_a))
        segments.append((att_b, nodes_b[0]))
        segments += [(nodes_b[k], nodes_b[k + 1]) for k in range(nb - 1)]
        chains = (
            {
                "tether": np.array([*nodes_a, att_a, att_b, *nodes_b]),
                "arm_a": np.array([att_a, *nodes_a[::-1]]),
                "arm_b": np.array([att_b, *nodes_b]),
            }
            if two_arms
            else {"tether": np.array([att_b, *nodes_b])}
        )
        return segments, chains

    def _damping(
        self,
        seg: np.ndarray,
        k: np.ndarray,
        node_masses: np.ndarray,
        facility_mass: float,
        na: int,
        nb: int,
    ) -> np.ndarray:
        """Every segment's viscous coefficient [N s/m], from its arm's damping ratio and
        the masses at its two anchors (an attachment's: the facility's)."""
        arm_a, arm_b = self.arms
        n_attachments = 2 if self.payload_a is not None else 1
        anchor_mass = np.concatenate([node_masses, [facility_mass] * n_attachments])
        zeta = np.array([arm_a.damping_ratio] * na + [arm_b.damping_ratio] * nb)
        return np.array(
            [
                segment_damping(
                    np.array([kk]), np.array([anchor_mass[i]]), np.array([anchor_mass[j]]), z_
                )[0]
                for (i, j), kk, z_ in zip(seg, k, zeta, strict=True)
            ]
        )

    def _node_names(self, na: int, nb: int) -> tuple[str, ...]:
        """Payload A's name, the arms' interior nodes, payload B's name."""
        return (
            *([self.payload_a.name] if self.payload_a is not None else []),
            *[f"arm_a{i}" for i in range(1, na)],
            *[f"arm_b{i}" for i in range(1, nb)],
            self.payload_b.name,
        )

    def _torques(self) -> tuple[BodyTorque, ...]:
        """The motor's torque on the facility about its spin axis (none without a drive)."""
        if self.drive is None:
            return ()
        return (
            BodyTorque(
                body=0,
                axis=(0.0, 0.0, 1.0),
                law=self.drive.torque,
                counter_inertia=self.drive.counter_inertia,
                needs_position=self.drive.eclipse is not None,
                update_interval=self.drive.update_interval,
            ),
        )

    def _drives(self, chains: dict[str, np.ndarray], na: int, nb: int) -> tuple[LengthDrive, ...]:
        """One length drive per reeled arm (none without a reel)."""
        if self.reel is None:
            return ()
        arm_a, arm_b = self.arms
        # each arm's chain from its attachment outward; its segments in the same order
        arms = [("arm_a", arm_a, range(na - 1, -1, -1)), ("arm_b", arm_b, range(na, na + nb))]
        if self.payload_a is None:
            arms = [("tether", arm_b, range(nb))]
        return tuple(self._drive(name, arm, chains[name], seg_k) for name, arm, seg_k in arms)

    def _payout_velocity(self, line_masses: np.ndarray, centre: int) -> np.ndarray:
        """Velocities [m/s] along the line (payload A to B) of the line points of arms
        paying out at the reel's rate l', from payload A to payload B.

        The node a fraction i/N out along an arm moves outward at (i/N) l' relative to its
        attachment; the cable streaming past it moves at (1 - i/N) l' faster still (see
        webmbs.engine.drives), so all of an arm's material moves outward at l' relative to
        the facility. Every point also gets the facility's recoil c, which makes the
        material's momentum zero relative to the centre of mass: M c = -l' (M_B - M_A),
        with M_A, M_B the node masses of each arm (c = 0 for a symmetric MMET).
        """
        rate = self.reel.start_rate
        n = len(line_masses)
        outward = np.zeros(n)  # +1 on arm B (along the line), -1 on arm A
        fraction = np.zeros(n)
        if centre > 0:  # arm A: points 0 (payload A, i = N) to centre - 1 (i = 1)
            outward[:centre] = -1.0
            fraction[:centre] = np.arange(centre, 0, -1) / centre
        n_b = n - centre - 1
        outward[centre + 1 :] = 1.0
        fraction[centre + 1 :] = np.arange(1, n_b + 1) / n_b
        recoil = -rate * np.dot(line_masses, outward) / line_masses.sum()
        return recoil + rate * outward * fraction

    def _drive(self, name: str, arm: Tether, chain: np.ndarray, segments: range) -> LengthDrive:
        """The length drive of one arm: its chain from the attachment (the reel) outward.

        The chain's first segment runs from the rim attachment, not the facility's centre,
        so no segment holds the hub radius (``gaps`` all 0); the rest length ``l/N + hub
        radius`` that :meth:`network` gives the line's first gap treats the facility as a
        point at its centre, only to place the nodes at t = 0."""
        reel = self.reel
        return LengthDrive(
            name=name,
            anchors=tuple(int(a) for a in chain),
            segments=tuple(segments),
            gaps=(0.0,) * arm.n_segments,
            mass_per_length=arm.mass_per_length,
            axial_stiffness=arm.axial_stiffness,
            damping_ratio=arm.damping_ratio,
            stored_length=arm.length,
            initial_length=reel.initial_length,
            initial_rate=reel.start_rate,
            min_length=reel.shortest_length,
            profile=reel.profile,
            reel=reel.drum,
        )

    def extra_outputs(self, network: PointMassNetwork, time: np.ndarray, entries: dict) -> dict:
        """Tip speeds relative to the centre of mass, and the motor's on/off state."""
        v = entries["velocity"][0]
        com_v = entries["com_velocity"][0]
        tips = [0, network.n_nodes - 1] if self.payload_a is not None else [network.n_nodes - 1]
        out = {
            "tip_delta_v": (
                np.linalg.norm(v[:, tips] - com_v[:, None], axis=-1),
                "m/s",
                "speed of payloads A and B relative to the centre of mass",
                ("time", "payload"),
            )
        }
        if self.drive is not None:
            position = entries["body_position"][0][:, 0]
            out["motor_powered"] = (
                self.drive.powered(time, position).astype(float),
                "-",
                "1 while the motor may run (schedule and eclipse)",
                ("time",),
            )
        return out
