"""The samples of one run and the quantities the output families share.

:func:`~webmbs.results.outputs.build_outputs` fills one :class:`Run` from the engine's
trajectory; every family's provider (``provider(run) -> {name: entry}``) reads what it needs
from it, so a quantity used by several families (the centre of mass, the segments' tension)
is computed once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from webmbs.model.network import PointMassNetwork
    from webmbs.orbits.frames import InertialFrame, OrbitalFrame
    from webmbs.results.outputs.centre import Centre
    from webmbs.results.outputs.segments import SegmentSamples

#: one output: ``(values, unit, description, axes names)``
Entry = tuple[np.ndarray, str, str, tuple[str, ...]]


@dataclass(frozen=True)
class Run:
    """One run's samples and shared quantities, inertial unless named ``_q``.

    Attributes:
        network: the simulated network.
        time: sample times [s], shape (nt,).
        r: inertial node positions [m], shape (nt, n, 3).
        v: inertial velocities [m/s] of the material at the nodes (the node velocities plus
            the cable streaming along reeled chains), shape (nt, n, 3).
        q: node positions [m] in the simulation frame's coordinates.
        qd: node velocities [m/s] in the simulation frame's coordinates.
        frame: the simulation frame.
        reference_rate: rate n [rad/s] of the Jacobi integral E - n H_z.
        plane_basis: 3x3 basis (columns x, y, z) of the initial orbit plane.
        theta0: argument of latitude of the centre of mass at t = 0 [rad].
        bodies: rigid-body samples, inertial.
        bodies_q: rigid-body samples in the simulation frame's coordinates and axes.
        torques: motor samples (``torque``, ``stator_rate``), empty without motors.
        drives: per length drive, its samples from the engine, empty without drives.
        masses: node masses [kg], shape (nt, n).
        body_masses: body masses [kg], shape (nt, b).
        total_mass: total mass [kg] of nodes, bodies and robots, shape (nt, 1).
        robots: per robot, :func:`~webmbs.results.outputs.robots.robot_states`.
        centre: the centre of mass and its LVLH frame.
        anchors_q: anchor positions [m] (nodes, then attachment points), frame coordinates.
        anchors_qd: anchor velocities [m/s], frame coordinates.
        segments: length, rate and tension of every segment, cuts applied.
        relative: anchor positions [m] from the centre of mass, inertial axes.
        relative_v: anchor velocities [m/s] relative to the centre of mass, inertial axes.
    """

    network: PointMassNetwork
    time: np.ndarray
    r: np.ndarray
    v: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    frame: InertialFrame | OrbitalFrame
    reference_rate: float
    plane_basis: np.ndarray
    theta0: float
    bodies: Mapping[str, np.ndarray]
    bodies_q: Mapping[str, np.ndarray]
    torques: Mapping[str, np.ndarray]
    drives: Mapping[str, Mapping[str, np.ndarray]]
    masses: np.ndarray
    body_masses: np.ndarray
    total_mass: np.ndarray
    robots: Mapping[str, Mapping[str, np.ndarray]]
    centre: Centre
    anchors_q: np.ndarray
    anchors_qd: np.ndarray
    segments: SegmentSamples
    relative: np.ndarray
    relative_v: np.ndarray


def describe_network(network: PointMassNetwork) -> dict[str, Any]:
    """Metadata summary of a network for result files.

    Args:
        network: the simulated network.

    Returns:
        Node and segment counts, total mass [kg], mu [m^3/s^2], node and body names.
    """
    return {
        "n_nodes": network.n_nodes,
        "n_segments": network.n_segments,
        "total_mass_kg": network.total_mass,
        "mu_m3_s2": network.mu,
        "node_names": list(network.node_names),
        "body_names": [b.name for b in network.bodies],
    }
