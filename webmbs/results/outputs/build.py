"""All standard series of a run: one :class:`~webmbs.results.outputs.run.Run` of shared
quantities, then every family's provider in turn."""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import InertialFrame, OrbitalFrame
from webmbs.results.outputs.attitude import attitude_outputs
from webmbs.results.outputs.bodies import body_outputs
from webmbs.results.outputs.centre import centre_of_mass, centre_outputs
from webmbs.results.outputs.drives import drive_outputs, material_offsets
from webmbs.results.outputs.energy import energy_outputs
from webmbs.results.outputs.motors import motor_outputs
from webmbs.results.outputs.robots import robot_outputs, robot_states
from webmbs.results.outputs.run import Entry, Run
from webmbs.results.outputs.segments import (
    anchor_states,
    sample_segments,
    segment_outputs,
    strength_outputs,
)

#: the families' providers, in the order their series appear
PROVIDERS: tuple[Callable[[Run], dict[str, Entry]], ...] = (
    centre_outputs,
    segment_outputs,
    energy_outputs,
    strength_outputs,
    body_outputs,
    motor_outputs,
    drive_outputs,
    robot_outputs,
    attitude_outputs,
)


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
        r: inertial node positions [m], shape (nt, n, 3).
        v: inertial node velocities [m/s], shape (nt, n, 3).
        q: node positions [m] in the simulation frame's coordinates; differences between
            nodes (segment lengths, tension, attitude) are taken from these, which keeps the
            precision of the orbital frame instead of differencing 7e6 m numbers.
        qd: node velocities [m/s] in the simulation frame's coordinates.
        frame: the simulation frame.
        reference_rate: rate n [rad/s] of the Jacobi integral E - n H_z.
        plane_basis: 3x3 basis (columns x, y, z) of the initial orbit plane, x toward the
            centre of mass at t = 0.
        theta0: argument of latitude of the centre of mass at t = 0 [rad].
        bodies: rigid-body samples of the engine's trajectory, in the simulation frame's
            coordinates and axes.
        torques: motor samples of the engine's trajectory (``torque``, ``stator_rate``).
        cut_times: when each of the network's cuts happened [s]; a cut segment carries no
            tension from then on.
        drives: per length drive, its samples (``length``, ``rate``, ``acceleration``,
            ``exit_tension``, ``reel_force``) from the engine.
        masses: node masses [kg] at every sample, (nt, n), when drives move mass; the
            network's otherwise.
        body_masses: body masses [kg] at every sample, (nt, b), likewise.

    Returns:
        ``{name: (values, unit, description, axes)}`` of every series, family by family
        (:data:`PROVIDERS`).
    """
    run = _run(
        network,
        time,
        (r, v, q, qd),
        frame,
        (reference_rate, plane_basis, theta0),
        bodies or {},
        torques or {},
        cut_times or {},
        drives or {},
        (masses, body_masses),
    )
    entries: dict[str, Entry] = {}
    for provider in PROVIDERS:
        entries.update(provider(run))
    return entries


def _run(
    network: PointMassNetwork,
    time: np.ndarray,
    states: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    frame: InertialFrame | OrbitalFrame,
    reference: tuple[float, np.ndarray, float],
    bodies_q: Mapping[str, np.ndarray],
    torques: Mapping[str, np.ndarray],
    cut_times: Mapping[str, float],
    drives: Mapping[str, Mapping[str, np.ndarray]],
    sampled_masses: tuple[np.ndarray | None, np.ndarray | None],
) -> Run:
    """The shared quantities of a run (arguments as :func:`build_outputs`'s)."""
    r, v, q, qd = states
    # the engine's body samples are in the simulation frame; the anchors and the frame
    # coordinates of the centre of mass use those, energy and momentum the inertial ones
    bodies = frame.bodies_to_inertial(time, bodies_q)
    m, body_m = _masses(network, len(time), *sampled_masses)
    total = (m.sum(axis=1) + body_m.sum(axis=1) + network.robot_mass)[:, None]
    v = v + material_offsets(network, r, bodies, drives)
    robots = robot_states(network, time, r, v, q, qd)
    centre = centre_of_mass(network, (r, v, q, qd), (m, body_m, total), robots, bodies, bodies_q)
    anchors_q, anchors_qd = anchor_states(network, q, qd, bodies_q)
    segments = sample_segments(
        network, time, (anchors_q, anchors_qd), drives, (m, body_m), cut_times
    )
    relative, relative_v = frame.relative_to_inertial(
        time, anchors_q - centre.position_q[:, None], anchors_qd - centre.velocity_q[:, None]
    )
    reference_rate, plane_basis, theta0 = reference
    return Run(
        network=network,
        time=time,
        r=r,
        v=v,
        q=q,
        qd=qd,
        frame=frame,
        reference_rate=reference_rate,
        plane_basis=plane_basis,
        theta0=theta0,
        bodies=bodies,
        bodies_q=bodies_q,
        torques=torques,
        drives=drives,
        masses=m,
        body_masses=body_m,
        total_mass=total,
        robots=robots,
        centre=centre,
        anchors_q=anchors_q,
        anchors_qd=anchors_qd,
        segments=segments,
        relative=relative,
        relative_v=relative_v,
    )


def _masses(
    network: PointMassNetwork, nt: int, masses: np.ndarray | None, body_masses: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """Node (nt, n) and body (nt, b) masses [kg]: the sampled ones, else the network's."""
    m = np.broadcast_to(network.masses if masses is None else masses, (nt, network.n_nodes))
    body_m = np.broadcast_to(
        np.array([b.mass for b in network.bodies]) if body_masses is None else body_masses,
        (nt, len(network.bodies)),
    )
    return m, body_m
