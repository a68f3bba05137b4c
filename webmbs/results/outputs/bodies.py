"""Rigid bodies: their energy and momentum, and the body series (position, velocity,
angular velocity, spin rate, spin momentum)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from webmbs.model.network import PointMassNetwork
from webmbs.results.outputs.run import Entry, Run


def body_spin_momentum(network: PointMassNetwork, bodies: Mapping[str, np.ndarray]) -> np.ndarray:
    """Each rigid body's angular momentum about its own centre of mass, R I R^T w.

    Args:
        network: the simulated network.
        bodies: inertial rigid-body samples (``rotation``, ``angular_velocity``).

    Returns:
        Angular momentum [kg m^2/s], inertial axes, shape (nt, b, 3).
    """
    inertia = np.array([b.inertia for b in network.bodies])  # (b, 3) principal
    omega_body = np.einsum("tbji,tbj->tbi", bodies["rotation"], bodies["angular_velocity"])
    return np.einsum("tbij,tbj->tbi", bodies["rotation"], inertia * omega_body)


def body_energy_and_momentum(
    network: PointMassNetwork,
    bodies: Mapping[str, np.ndarray],
    masses: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kinetic energy, gravitational energy and angular momentum of the rigid bodies.

    Args:
        network: the simulated network.
        bodies: inertial rigid-body samples.
        masses: body masses [kg], shape (nt, b), if they change (a reel on a body); the
            network's otherwise.

    Returns:
        Kinetic energy [J] (nt,), gravitational energy [J] (nt,) and angular momentum about
        the Earth's centre [kg m^2/s] (nt, 3); three zeros without bodies.
    """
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


def body_outputs(run: Run) -> dict[str, Entry]:
    """Position, velocity, angular velocity, rotation, spin rate and spin momentum of every
    body."""
    if not run.network.bodies:
        return {}
    bodies = run.bodies
    spin_axis = bodies["rotation"][..., :, 2]  # body z axis in inertial axes
    vector = ("time", "body", "xyz")
    return {
        "body_position": (bodies["position"], "m", "inertial rigid-body positions", vector),
        "body_velocity": (bodies["velocity"], "m/s", "inertial rigid-body velocities", vector),
        "body_angular_velocity": (
            bodies["angular_velocity"],
            "rad/s",
            "rigid-body angular velocities, inertial axes",
            vector,
        ),
        "body_rotation": (
            bodies["rotation"],
            "-",
            "rigid-body rotation matrices, body axes to inertial axes",
            ("time", "body", "row", "column"),
        ),
        "body_spin_rate": (
            np.einsum("tbk,tbk->tb", bodies["angular_velocity"], spin_axis),
            "rad/s",
            "rigid-body rate about its own z axis",
            ("time", "body"),
        ),
        "body_spin_momentum": (
            body_spin_momentum(run.network, bodies),
            "kg m^2/s",
            "rigid-body angular momentum about its own centre of mass, inertial axes",
            vector,
        ),
    }
