"""From sampled node states to named, labelled results.

Everything is computed from inertial node positions and velocities, so the inertial,
orbital and Hill formulations report identical quantities. The tension law here is the
engine's: ``T = max(k dL + d dL/dt, 0)`` while the segment is longer than its rest length,
else 0.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs.model.attitude import angles_from_direction
from webmbs.model.network import BREAK_PREFIX, PointMassNetwork, segment_damping
from webmbs.model.robots import RobotPath
from webmbs.orbits.frames import InertialFrame, OrbitalFrame, lvlh_basis

Entry = tuple[np.ndarray, str, str, tuple[str, ...]]


def cut_segments(
    network: PointMassNetwork, cut_times: Mapping[str, float]
) -> list[tuple[list[int], float]]:
    """(segments, time) of every cut that happened: releases and breaks."""
    out = [(list(c.segments), cut_times[c.name]) for c in network.cuts if c.name in cut_times]
    out += [
        ([int(name[len(BREAK_PREFIX) :])], t)
        for name, t in cut_times.items()
        if name.startswith(BREAK_PREFIX)
    ]
    return out


def anchor_states(
    network: PointMassNetwork, q: np.ndarray, qd: np.ndarray, bodies: Mapping[str, np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Positions [m] and velocities [m/s] of all anchors (nodes, then attachment points),
    shape (nt, n_anchors, 3), in the coordinates of ``q``."""
    if not len(network.attachment_body):
        return q, qd
    b = network.attachment_body
    rot = bodies["rotation"][:, b]  # (nt, a, 3, 3)
    arm = np.einsum("taij,aj->tai", rot, network.attachments)
    pos = bodies["position"][:, b] + arm
    vel = bodies["velocity"][:, b] + np.cross(bodies["angular_velocity"][:, b], arm)
    return np.concatenate([q, pos], axis=1), np.concatenate([qd, vel], axis=1)


def body_spin_momentum(network: PointMassNetwork, bodies: Mapping[str, np.ndarray]) -> np.ndarray:
    """Each rigid body's angular momentum about its own centre of mass, R I R^T w
    [kg m^2/s], inertial axes, shape (nt, b, 3) (inertial samples)."""
    inertia = np.array([b.inertia for b in network.bodies])  # (b, 3) principal
    omega_body = np.einsum("tbji,tbj->tbi", bodies["rotation"], bodies["angular_velocity"])
    return np.einsum("tbij,tbj->tbi", bodies["rotation"], inertia * omega_body)


def body_energy_and_momentum(
    network: PointMassNetwork,
    bodies: Mapping[str, np.ndarray],
    masses: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kinetic energy [J], gravitational energy [J] and angular momentum about the Earth's
    centre [kg m^2/s] of the rigid bodies (inertial samples), per sample; ``masses`` [kg]
    (nt, b) if they change (a reel on a body)."""
    if not network.bodies:
        return 0.0, 0.0, 0.0
    m = np.array([b.mass for b in network.bodies]) if masses is None else masses
    r, v = bodies["position"], bodies["velocity"]
    omega = bodies["angular_velocity"]
    spin = body_spin_momentum(network, bodies)
    m = np.broadcast_to(m, r.shape[:-1])
    kinetic = 0.5 * np.einsum("tb,tbk,tbk->t", m, v, v) + 0.5 * np.einsum("tbk,tbk->t", omega, spin)
    potential = -network.mu * np.sum(m / np.linalg.norm(r, axis=-1), axis=-1)
    momentum = np.einsum("tb,tbk->tk", m, np.cross(r, v)) + spin.sum(axis=1)
    return kinetic, potential, momentum


@dataclass(frozen=True)
class SegmentLaw:
    """Rest lengths [m], stiffness [N/m], damping [N s/m] and rest-length rates [m/s] of
    every segment, each broadcastable to (nt, s): constant, or varying with the length
    drives (reels)."""

    rest_lengths: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    rest_rates: np.ndarray | float = 0.0

    @classmethod
    def of(
        cls,
        network: PointMassNetwork,
        drive_lengths: Mapping[str, np.ndarray] | None = None,
        drive_rates: Mapping[str, np.ndarray] | None = None,
        masses: np.ndarray | None = None,
        body_masses: np.ndarray | None = None,
    ) -> SegmentLaw:
        """The network's law; with drives, its chains' segments at the sampled free
        lengths and rates [m], [m/s] (by drive name), damping from the sampled masses."""
        if not network.drives or drive_lengths is None:
            return cls(network.rest_lengths, network.stiffness, network.damping)
        nt = len(next(iter(drive_lengths.values())))
        shape = (nt, network.n_segments)
        rest = np.broadcast_to(network.rest_lengths, shape).copy()
        stiffness = np.broadcast_to(network.stiffness, shape).copy()
        damping = np.broadcast_to(network.damping, shape).copy()
        rest_rate = np.zeros(shape)
        anchor_m = np.concatenate([masses, body_masses[:, network.attachment_body]], axis=1)
        for drive in network.drives:
            seg = list(drive.segments)
            length = drive_lengths[drive.name]
            rest[:, seg] = drive.rest_lengths(length)
            stiffness[:, seg] = drive.stiffness(length)
            rest_rate[:, seg] = (drive_rates[drive.name] / drive.n_segments)[:, None]
            chain_m = anchor_m[:, list(drive.anchors)]
            damping[:, seg] = segment_damping(
                stiffness[:, seg], chain_m[:, :-1], chain_m[:, 1:], drive.damping_ratio
            )
        return cls(rest, stiffness, damping, rest_rate)


def segment_state(
    network: PointMassNetwork, r: np.ndarray, v: np.ndarray, law: SegmentLaw | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Length [m], length rate [m/s] and tension [N] of every segment, shape (nt, s), from
    anchor positions ``r`` and velocities ``v`` (see :func:`anchor_states`)."""
    law = law or SegmentLaw.of(network)
    i, j = network.segments[:, 0], network.segments[:, 1]
    d = r[..., j, :] - r[..., i, :]
    dd = v[..., j, :] - v[..., i, :]
    length = np.linalg.norm(d, axis=-1)
    rate = np.einsum("...k,...k->...", d, dd) / length
    stretch = length - law.rest_lengths
    pull = np.maximum(law.stiffness * stretch + law.damping * (rate - law.rest_rates), 0.0)
    tension = np.where(stretch > 0.0, pull, 0.0)
    return length, rate, tension


def energy_terms(
    network: PointMassNetwork,
    r: np.ndarray,
    v: np.ndarray,
    length: np.ndarray,
    masses: np.ndarray | None = None,
    law: SegmentLaw | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kinetic, gravitational and elastic energy [J] at every sample (node ``masses``
    [kg] (nt, n) if they change)."""
    law = law or SegmentLaw.of(network)
    m = np.broadcast_to(network.masses if masses is None else masses, r.shape[:-1])
    kinetic = 0.5 * np.einsum("...n,...nk,...nk->...", m, v, v)
    potential = -network.mu * np.sum(m / np.linalg.norm(r, axis=-1), axis=-1)
    stretch = np.maximum(length - law.rest_lengths, 0.0)
    elastic = 0.5 * np.sum(law.stiffness * stretch**2, axis=-1)
    return kinetic, potential, elastic


def tether_outputs(
    name: str,
    chain: np.ndarray,
    rel: np.ndarray,
    rel_v: np.ndarray,
    basis: np.ndarray,
    frame_rate: np.ndarray,
    seg_length: np.ndarray,
    chain_segments: np.ndarray,
) -> dict[str, Entry]:
    """Attitude (psi, alpha, psi rate) and length of one tether chain, from node positions
    ``rel`` [m] and velocities ``rel_v`` [m/s] relative to the centre of mass (inertial axes)."""
    d = rel[:, chain[-1]] - rel[:, chain[0]]
    dd = rel_v[:, chain[-1]] - rel_v[:, chain[0]]
    d_l = np.einsum("tki,tk->ti", basis, d)  # LVLH components
    dd_l = np.einsum("tki,tk->ti", basis, dd)
    dd_l -= np.cross(np.stack([0 * frame_rate, 0 * frame_rate, frame_rate], -1), d_l)
    psi, alpha = angles_from_direction(d_l / np.linalg.norm(d_l, axis=-1, keepdims=True))
    psi_rate = (d_l[:, 0] * dd_l[:, 1] - d_l[:, 1] * dd_l[:, 0]) / (d_l[:, 0] ** 2 + d_l[:, 1] ** 2)
    norm = np.linalg.norm(d_l, axis=-1)
    u_dot_z = (dd_l[:, 2] - d_l[:, 2] * np.einsum("tk,tk->t", d_l, dd_l) / norm**2) / norm
    alpha_rate = u_dot_z / np.cos(alpha)
    suffix = "" if name == "tether" else f"_{name}"
    return {
        f"psi{suffix}": (
            np.unwrap(psi),
            "rad",
            "in-plane angle of the tether (end A to end B) from the local vertical, unwrapped",
            ("time",),
        ),
        f"alpha{suffix}": (
            alpha,
            "rad",
            "out-of-plane angle (elevation toward the orbit normal)",
            ("time",),
        ),
        f"psi_rate{suffix}": (psi_rate, "rad/s", "d psi/dt relative to the LVLH frame", ("time",)),
        f"alpha_rate{suffix}": (
            alpha_rate,
            "rad/s",
            "d alpha/dt relative to the LVLH frame",
            ("time",),
        ),
        f"length{suffix}": (
            seg_length[:, chain_segments].sum(axis=-1),
            "m",
            "tether length (sum of segment lengths)",
            ("time",),
        ),
        f"span{suffix}": (
            np.linalg.norm(d, axis=-1),
            "m",
            "distance from end A to end B",
            ("time",),
        ),
    }


def build_outputs(
    network: PointMassNetwork,
    time: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
    frame: InertialFrame | OrbitalFrame,
    *,
    reference_rate: float,
    plane_basis: np.ndarray,
    theta0: float,
    bodies: Mapping[str, np.ndarray] | None = None,
    torques: Mapping[str, np.ndarray] | None = None,
    cut_times: Mapping[str, float] | None = None,
    drives: Mapping[str, Mapping[str, np.ndarray]] | None = None,
    masses: np.ndarray | None = None,
    body_masses: np.ndarray | None = None,
) -> Mapping[str, Entry]:
    """All standard series of a run.

    Args:
        network: the simulated network.
        time: sample times [s], shape (nt,).
        r, v: inertial node positions [m] and velocities [m/s], shape (nt, n, 3).
        q, qd: the same in the simulation frame's coordinates; differences between nodes
            (segment lengths, tension, attitude) are taken from these, which keeps the
            precision of the orbital frame instead of differencing 7e6 m numbers.
        frame: the simulation frame.
        bodies, torques: rigid-body and motor samples of the engine's trajectory (bodies
            in the simulation frame's coordinates and axes).
        cut_times: when each of the network's cuts happened [s]; a cut segment carries no
            tension from then on.
        reference_rate: rate n [rad/s] of the Jacobi integral E - n H_z.
        plane_basis: 3x3 basis (columns x, y, z) of the initial orbit plane, x toward the
            centre of mass at t = 0.
        theta0: argument of latitude of the centre of mass at t = 0 [rad].
        drives: per length drive, its samples (``length``, ``rate``, ``acceleration``,
            ``exit_tension``, ``reel_force``) from the engine.
        masses, body_masses: node and body masses [kg] at every sample, (nt, n) and
            (nt, b), when drives move mass; the network's otherwise.
    """
    # the engine's body samples are in the simulation frame; the anchors and the frame
    # coordinates of the centre of mass use those, energy and momentum the inertial ones
    bodies_q = bodies or {}
    bodies = frame.bodies_to_inertial(time, bodies_q)
    torques = torques or {}
    drives = drives or {}
    nt = len(time)
    m = np.broadcast_to(network.masses if masses is None else masses, (nt, network.n_nodes))
    body_m = np.broadcast_to(
        np.array([b.mass for b in network.bodies]) if body_masses is None else body_masses,
        (nt, len(network.bodies)),
    )
    total = (m.sum(axis=1) + body_m.sum(axis=1) + network.robot_mass)[:, None]
    # the cable streaming past the nodes of a reeled chain moves faster than they do: the
    # momentum (and the centre of mass's velocity) is the material's
    v = v + _material_offsets(network, r, bodies, drives)
    com = np.einsum("tn,tnk->tk", m, r) / total
    com_v = np.einsum("tn,tnk->tk", m, v) / total
    com_q = np.einsum("tn,tnk->tk", m, q) / total
    com_qd = np.einsum("tn,tnk->tk", m, qd) / total
    robots = robot_states(network, time, r, v, q, qd)
    for robot in network.robots:  # robots count in the centre of mass and the momentum
        rs = robots[robot.name]
        com = com + robot.mass * rs["position"] / total
        com_v = com_v + robot.mass * rs["velocity"] / total
        com_q = com_q + robot.mass * rs["position_q"] / total
        com_qd = com_qd + robot.mass * rs["velocity_q"] / total
    if network.bodies:
        com = com + np.einsum("tb,tbk->tk", body_m, bodies["position"]) / total
        com_v = com_v + np.einsum("tb,tbk->tk", body_m, bodies["velocity"]) / total
        com_q = com_q + np.einsum("tb,tbk->tk", body_m, bodies_q["position"]) / total
        com_qd = com_qd + np.einsum("tb,tbk->tk", body_m, bodies_q["velocity"]) / total
    basis = lvlh_basis(com, com_v)
    radius = np.linalg.norm(com, axis=-1)
    frame_rate = np.linalg.norm(np.cross(com, com_v), axis=-1) / radius**2
    in_plane = com @ plane_basis
    theta = theta0 + np.unwrap(np.arctan2(in_plane[:, 1], in_plane[:, 0]))
    anchor_q, anchor_qd = anchor_states(network, q, qd, bodies_q)
    law = SegmentLaw.of(
        network,
        {k: d["length"] for k, d in drives.items()},
        {k: d["rate"] for k, d in drives.items()},
        m,
        body_m,
    )
    length, rate, tension = segment_state(network, anchor_q, anchor_qd, law)
    active = np.ones_like(tension, dtype=bool)
    for segments, t_cut in cut_segments(network, cut_times or {}):
        active[np.ix_(time >= t_cut - 1e-9, segments)] = False
    tension = np.where(active, tension, 0.0)
    kinetic, potential, elastic = energy_terms(network, r, v, np.where(active, length, 0.0), m, law)
    body_kinetic, body_potential, body_h = body_energy_and_momentum(network, bodies, body_m)
    kinetic = kinetic + body_kinetic
    potential = potential + body_potential
    h = np.einsum("tn,tnk->tk", m, np.cross(r, v)) + body_h
    for robot in network.robots:
        rs = robots[robot.name]
        kinetic = kinetic + 0.5 * robot.mass * np.einsum("tk,tk->t", rs["velocity"], rs["velocity"])
        potential = potential - network.mu * robot.mass / np.linalg.norm(rs["position"], axis=-1)
        h = h + robot.mass * np.cross(rs["position"], rs["velocity"])
    if "stator_rate" in torques:
        for k, tq in enumerate(network.torques):
            if tq.counter_inertia is None:
                continue
            rate_k = torques["stator_rate"][:, k]
            axis = np.einsum("tij,j->ti", bodies["rotation"][:, tq.body], np.asarray(tq.axis))
            kinetic = kinetic + 0.5 * tq.counter_inertia * rate_k**2
            h = h + tq.counter_inertia * rate_k[:, None] * axis
    energy = kinetic + potential + elastic
    h_normal = h @ plane_basis[:, 2]
    rel_i, rel_vi = frame.relative_to_inertial(
        time, anchor_q - com_q[:, None], anchor_qd - com_qd[:, None]
    )
    rel = np.einsum("tki,tnk->tni", basis, rel_i[:, : network.n_nodes])
    entries: dict[str, Entry] = {
        "position": (r, "m", "inertial node positions", ("time", "node", "xyz")),
        "velocity": (v, "m/s", "inertial node velocities", ("time", "node", "xyz")),
        "relative_position": (
            rel,
            "m",
            "node positions from the centre of mass in its LVLH "
            "frame (x radial, y along-track, z normal)",
            ("time", "node", "xyz"),
        ),
        "com_position": (com, "m", "inertial centre-of-mass position", ("time", "xyz")),
        "com_velocity": (com_v, "m/s", "inertial centre-of-mass velocity", ("time", "xyz")),
        "R": (radius, "m", "orbit radius of the centre of mass", ("time",)),
        "inclination": (
            np.arccos(
                np.clip(
                    np.cross(com, com_v)[:, 2] / np.linalg.norm(np.cross(com, com_v), axis=-1),
                    -1,
                    1,
                )
            ),
            "rad",
            "osculating inclination of the centre of mass's orbit",
            ("time",),
        ),
        "theta": (
            theta,
            "rad",
            "orbit angle of the centre of mass (argument of latitude), unwrapped",
            ("time",),
        ),
        "segment_length": (length, "m", "length of every segment", ("time", "segment")),
        "segment_rate": (
            rate,
            "m/s",
            "rate of change of every segment's length",
            ("time", "segment"),
        ),
        "tension": (tension, "N", "tension of every segment", ("time", "segment")),
        "strain": (
            length / law.rest_lengths - 1.0,
            "-",
            "strain of every segment",
            ("time", "segment"),
        ),
        "energy": (energy, "J", "total energy: kinetic + gravitational + elastic", ("time",)),
        "kinetic_energy": (kinetic, "J", "kinetic energy", ("time",)),
        "potential_energy": (potential, "J", "gravitational energy", ("time",)),
        "elastic_energy": (elastic, "J", "elastic energy of the taut segments", ("time",)),
        "angular_momentum": (
            h,
            "kg m^2/s",
            "angular momentum about the Earth's centre",
            ("time", "xyz"),
        ),
        "angular_momentum_normal": (
            h_normal,
            "kg m^2/s",
            "angular momentum along the initial orbit normal",
            ("time",),
        ),
        "jacobi": (
            energy - reference_rate * h_normal,
            "J",
            "Jacobi integral E - n H_z of the reference rotation rate n",
            ("time",),
        ),
    }
    if np.all(np.isfinite(network.areas)):
        entries["stress"] = (
            tension / network.areas,
            "Pa",
            "axial stress of every segment",
            ("time", "segment"),
        )
        if np.all(np.isfinite(network.strengths)):
            breaking = network.strengths * network.areas
            with np.errstate(divide="ignore"):
                factor = np.where(tension > 0.0, breaking / np.maximum(tension, 1e-300), np.inf)
            entries["safety_factor"] = (
                factor,
                "-",
                "breaking force / tension of every segment (inf while slack)",
                ("time", "segment"),
            )
    if network.bodies:
        spin_axis = bodies["rotation"][..., :, 2]  # body z axis in inertial axes
        entries["body_position"] = (
            bodies["position"],
            "m",
            "inertial rigid-body positions",
            ("time", "body", "xyz"),
        )
        entries["body_velocity"] = (
            bodies["velocity"],
            "m/s",
            "inertial rigid-body velocities",
            ("time", "body", "xyz"),
        )
        entries["body_angular_velocity"] = (
            bodies["angular_velocity"],
            "rad/s",
            "rigid-body angular velocities, inertial axes",
            ("time", "body", "xyz"),
        )
        entries["body_spin_rate"] = (
            np.einsum("tbk,tbk->tb", bodies["angular_velocity"], spin_axis),
            "rad/s",
            "rigid-body rate about its own z axis",
            ("time", "body"),
        )
        entries["body_spin_momentum"] = (
            body_spin_momentum(network, bodies),
            "kg m^2/s",
            "rigid-body angular momentum about its own centre of mass, inertial axes",
            ("time", "body", "xyz"),
        )
    if torques:
        entries["motor_torque"] = (
            torques["torque"],
            "N m",
            "motor torque on the rotor",
            ("time", "motor"),
        )
        entries["stator_rate"] = (
            torques["stator_rate"],
            "rad/s",
            "rate of the counter-inertia (stator/outrigger) about the motor axis",
            ("time", "motor"),
        )
    if network.drives:
        entries.update(_drive_outputs(network, drives, m, body_m))
    entries.update(_robot_outputs(network, robots))
    for name, chain in network.chains.items():
        seg_of_chain = _chain_segments(network, chain)
        entries.update(
            tether_outputs(name, chain, rel_i, rel_vi, basis, frame_rate, length, seg_of_chain)
        )
    return entries


def _material_offsets(
    network: PointMassNetwork,
    r: np.ndarray,
    bodies: Mapping[str, np.ndarray],
    drives: Mapping[str, Mapping[str, np.ndarray]],
) -> np.ndarray:
    """Material minus node velocity of every node [m/s] (nt, n, 3), inertial axes: the
    cable streaming along reeled chains (zero elsewhere)."""
    offsets = np.zeros_like(r)
    if not network.drives:
        return offsets
    anchors, _ = anchor_states(network, r, np.zeros_like(r), bodies)
    for drive in network.drives:
        chain = np.asarray(drive.anchors)
        offset = drive.material_offset(anchors[:, chain], drives[drive.name]["rate"])
        is_node = chain < network.n_nodes
        offsets[:, chain[is_node]] += offset[:, is_node]
    return offsets


def _drive_outputs(
    network: PointMassNetwork,
    drives: Mapping[str, Mapping[str, np.ndarray]],
    masses: np.ndarray,
    body_masses: np.ndarray,
) -> dict[str, Entry]:
    """Free length, its rates, reel force and stored length of every drive, and the mass
    book (node masses, total mass)."""
    out: dict[str, Entry] = {
        "node_mass": (masses, "kg", "node masses as the reels set them", ("time", "node")),
        "total_mass": (
            masses.sum(axis=1) + body_masses.sum(axis=1) + network.robot_mass,
            "kg",
            "total mass of nodes, bodies (reels included, read back from the engine) and robots",
            ("time",),
        ),
    }
    for drive in network.drives:
        d = drives[drive.name]
        suffix = "" if drive.name == "tether" else f"_{drive.name}"
        out[f"free_length{suffix}"] = (
            d["length"],
            "m",
            "free (deployed) tether length: the sum of the rest lengths",
            ("time",),
        )
        out[f"free_length_rate{suffix}"] = (
            d["rate"],
            "m/s",
            "payout rate (> 0 deploying, < 0 retrieving)",
            ("time",),
        )
        out[f"free_length_acceleration{suffix}"] = (
            d["acceleration"],
            "m/s^2",
            "payout acceleration",
            ("time",),
        )
        out[f"stored_length{suffix}"] = (
            drive.stored_length - d["length"],
            "m",
            "tether length still on the reel",
            ("time",),
        )
        out[f"exit_tension{suffix}"] = (
            d["exit_tension"],
            "N",
            "tension of the segment leaving the reel",
            ("time",),
        )
        out[f"reel_force{suffix}"] = (
            d["reel_force"],
            "N",
            "the reel's force on the tether: the brake or tension law's force, or for a "
            "prescribed profile the exit tension the reel must hold",
            ("time",),
        )
    return out


def robot_states(
    network: PointMassNetwork,
    time: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
) -> dict[str, dict[str, np.ndarray]]:
    """Per robot: its inertial ``position`` [m] and ``velocity`` [m/s], the same in the
    frame's coordinates (``position_q``, ``velocity_q``), each (nt, 3), and its path
    sample (:meth:`webmbs.model.robots.RobotPath.sample`): the robot sits at
    ``(1 - xi) r_a + xi r_b`` and moves at ``(1 - xi) v_a + xi v_b + s' (r_b - r_a) / L``."""
    out = {}
    for robot in network.robots:
        smp = RobotPath.of(robot, network).sample(time)
        rows = np.arange(len(time))
        xi = smp["xi"][:, None]
        rate = (smp["s_rate"] / smp["rest_length"])[:, None]
        states = {}
        for name, pos, vel in (("", r, v), ("_q", q, qd)):
            a, b = pos[rows, smp["node_a"]], pos[rows, smp["node_b"]]
            va, vb = vel[rows, smp["node_a"]], vel[rows, smp["node_b"]]
            states[f"position{name}"] = (1.0 - xi) * a + xi * b
            states[f"velocity{name}"] = (1.0 - xi) * va + xi * vb + rate * (b - a)
        out[robot.name] = {**states, **smp}
    return out


def _robot_outputs(
    network: PointMassNetwork, robots: Mapping[str, Mapping[str, np.ndarray]]
) -> dict[str, Entry]:
    """Position, velocity, arc length and segment of every robot."""
    out: dict[str, Entry] = {}
    for robot in network.robots:
        rs, name = robots[robot.name], robot.name
        out[f"robot_position_{name}"] = (
            rs["position"],
            "m",
            f"inertial position of robot {name!r}",
            ("time", "xyz"),
        )
        out[f"robot_velocity_{name}"] = (
            rs["velocity"],
            "m/s",
            f"inertial velocity of robot {name!r} (just before a jump of its crawl velocity)",
            ("time", "xyz"),
        )
        out[f"robot_arc_length_{name}"] = (
            rs["s"],
            "m",
            f"commanded arc length of robot {name!r} along its path, on the rest lengths",
            ("time",),
        )
        out[f"robot_segment_{name}"] = (
            rs["segment"].astype(float),
            "-",
            f"index of the network segment robot {name!r} is on",
            ("time",),
        )
    return out


def _chain_segments(network: PointMassNetwork, chain: np.ndarray) -> np.ndarray:
    """Indices of the segments joining consecutive nodes of a chain."""
    lookup: dict[tuple[int, int], int] = {}
    for k, (i, j) in enumerate(network.segments):
        lookup[(int(i), int(j))] = k
        lookup[(int(j), int(i))] = k
    # consecutive anchors on the same rigid body have no segment between them
    pairs = [(int(a), int(b)) for a, b in itertools.pairwise(chain)]
    return np.array([lookup[p] for p in pairs if p in lookup], dtype=np.int64)


def describe_network(network: PointMassNetwork) -> dict[str, Any]:
    """Metadata summary of a network for result files."""
    return {
        "n_nodes": network.n_nodes,
        "n_segments": network.n_segments,
        "total_mass_kg": network.total_mass,
        "mu_m3_s2": network.mu,
        "node_names": list(network.node_names),
        "body_names": [b.name for b in network.bodies],
    }
