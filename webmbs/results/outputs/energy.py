"""Energy and angular momentum: kinetic, gravitational and elastic energy, their total, the
angular momentum about the Earth's centre and the Jacobi integral, with every family's share
(nodes, bodies, robots, motors' counter-inertias)."""

from __future__ import annotations

import numpy as np

from webmbs.model.network import PointMassNetwork
from webmbs.results.outputs.bodies import body_energy_and_momentum
from webmbs.results.outputs.motors import motor_energy
from webmbs.results.outputs.robots import robot_energy
from webmbs.results.outputs.run import Entry, Run
from webmbs.results.outputs.segments import SegmentLaw


def energy_terms(
    network: PointMassNetwork,
    r: np.ndarray,
    v: np.ndarray,
    length: np.ndarray,
    masses: np.ndarray | None = None,
    law: SegmentLaw | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kinetic, gravitational and elastic energy of the nodes and segments.

    Args:
        network: the simulated network.
        r: inertial node positions [m], shape (..., n, 3).
        v: inertial node velocities [m/s], same shape.
        length: segment lengths [m], shape (..., s) (zero for a cut segment).
        masses: node masses [kg], (nt, n), if they change; the network's otherwise.
        law: the tension law (default: the network's constant law).

    Returns:
        Kinetic, gravitational and elastic energy [J] at every sample.
    """
    law = law or SegmentLaw.of(network)
    m = np.broadcast_to(network.masses if masses is None else masses, r.shape[:-1])
    kinetic = 0.5 * np.einsum("...n,...nk,...nk->...", m, v, v)
    potential = -network.mu * np.sum(m / np.linalg.norm(r, axis=-1), axis=-1)
    stretch = np.maximum(length - law.rest_lengths, 0.0)
    elastic = 0.5 * np.sum(law.stiffness * stretch**2, axis=-1)
    return kinetic, potential, elastic


def energy_outputs(run: Run) -> dict[str, Entry]:
    """Energies, angular momentum and the Jacobi integral of the whole system."""
    network, segs = run.network, run.segments
    length = np.where(segs.active, segs.length, 0.0)
    kinetic, potential, elastic = energy_terms(network, run.r, run.v, length, run.masses, segs.law)
    body_kinetic, body_potential, body_h = body_energy_and_momentum(
        network, run.bodies, run.body_masses
    )
    kinetic = kinetic + body_kinetic
    potential = potential + body_potential
    h = np.einsum("tn,tnk->tk", run.masses, np.cross(run.r, run.v)) + body_h
    kinetic, potential, h = robot_energy(run, kinetic, potential, h)
    kinetic, h = motor_energy(run, kinetic, h)
    energy = kinetic + potential + elastic
    h_normal = h @ run.plane_basis[:, 2]
    return {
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
            energy - run.reference_rate * h_normal,
            "J",
            "Jacobi integral E - n H_z of the reference rotation rate n",
            ("time",),
        ),
    }
