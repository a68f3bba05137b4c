"""The centre of mass (its state, orbit and LVLH frame) and the nodes' motion about it.

Everything is computed from inertial node positions and velocities, so the inertial, orbital
and Hill formulations report identical quantities; differences between nodes are taken in the
simulation frame's coordinates, which keeps the precision of the orbital frame.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import lvlh_basis
from webmbs.results.outputs.run import Entry, Run


@dataclass(frozen=True)
class Centre:
    """The centre of mass of nodes, robots and bodies, each (nt, 3): ``position`` [m] and
    ``velocity`` [m/s] inertial, ``position_q``, ``velocity_q`` in frame coordinates; its
    LVLH ``basis`` (nt, 3, 3), orbit ``radius`` [m] and the LVLH ``frame_rate`` [rad/s]."""

    position: np.ndarray
    velocity: np.ndarray
    position_q: np.ndarray
    velocity_q: np.ndarray
    basis: np.ndarray
    radius: np.ndarray
    frame_rate: np.ndarray


def centre_of_mass(
    network: PointMassNetwork,
    states: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    masses: tuple[np.ndarray, np.ndarray, np.ndarray],
    robots: Mapping[str, Mapping[str, np.ndarray]],
    bodies: Mapping[str, np.ndarray],
    bodies_q: Mapping[str, np.ndarray],
) -> Centre:
    """The centre of mass of a run: nodes, then robots, then bodies.

    Args:
        network: the simulated network.
        states: node ``r``, ``v`` (inertial, material velocity) and ``q``, ``qd`` (frame
            coordinates), [m] and [m/s], each (nt, n, 3).
        masses: node masses (nt, n), body masses (nt, b) and total mass (nt, 1) [kg].
        robots: per robot, its states (:func:`~webmbs.results.outputs.robots.robot_states`).
        bodies: rigid-body samples, inertial.
        bodies_q: rigid-body samples, frame coordinates.

    Returns:
        The centre of mass and its frame.
    """
    r, v, q, qd = states
    m, body_m, total = masses
    com = np.einsum("tn,tnk->tk", m, r) / total
    com_v = np.einsum("tn,tnk->tk", m, v) / total
    com_q = np.einsum("tn,tnk->tk", m, q) / total
    com_qd = np.einsum("tn,tnk->tk", m, qd) / total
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
    return Centre(com, com_v, com_q, com_qd, basis, radius, frame_rate)


def centre_outputs(run: Run) -> dict[str, Entry]:
    """Node positions and velocities (inertial and about the centre of mass), and the
    centre of mass's state and orbit (radius, inclination, argument of latitude)."""
    c = run.centre
    rel = np.einsum("tki,tnk->tni", c.basis, run.relative[:, : run.network.n_nodes])
    in_plane = c.position @ run.plane_basis
    theta = run.theta0 + np.unwrap(np.arctan2(in_plane[:, 1], in_plane[:, 0]))
    h_direction = np.cross(c.position, c.velocity)
    inclination = np.arccos(
        np.clip(h_direction[:, 2] / np.linalg.norm(h_direction, axis=-1), -1, 1)
    )
    return {
        "position": (run.r, "m", "inertial node positions", ("time", "node", "xyz")),
        "velocity": (run.v, "m/s", "inertial node velocities", ("time", "node", "xyz")),
        "relative_position": (
            rel,
            "m",
            "node positions from the centre of mass in its LVLH "
            "frame (x radial, y along-track, z normal)",
            ("time", "node", "xyz"),
        ),
        "com_position": (c.position, "m", "inertial centre-of-mass position", ("time", "xyz")),
        "com_velocity": (c.velocity, "m/s", "inertial centre-of-mass velocity", ("time", "xyz")),
        "R": (c.radius, "m", "orbit radius of the centre of mass", ("time",)),
        "inclination": (
            inclination,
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
    }
