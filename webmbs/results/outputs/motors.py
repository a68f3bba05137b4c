"""Motors: the torque and the counter-inertia's (stator's) rate, and the counter-inertia's
share of the energy and angular momentum."""

from __future__ import annotations

import numpy as np

from webmbs.results.outputs.run import Entry, Run


def motor_energy(run: Run, kinetic: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Add the counter-inertias' kinetic energy and angular momentum, motor by motor.

    Args:
        run: the run.
        kinetic: kinetic energy [J] of everything else, (nt,).
        h: angular momentum [kg m^2/s] of everything else, (nt, 3).

    Returns:
        ``kinetic`` and ``h`` with every motor's counter-inertia added.
    """
    torques = run.torques
    if "stator_rate" not in torques:
        return kinetic, h
    for k, tq in enumerate(run.network.torques):
        if tq.counter_inertia is None:
            continue
        rate_k = torques["stator_rate"][:, k]
        axis = np.einsum("tij,j->ti", run.bodies["rotation"][:, tq.body], np.asarray(tq.axis))
        kinetic = kinetic + 0.5 * tq.counter_inertia * rate_k**2
        h = h + tq.counter_inertia * rate_k[:, None] * axis
    return kinetic, h


def motor_outputs(run: Run) -> dict[str, Entry]:
    """Torque and stator rate of every motor."""
    if not run.torques:
        return {}
    return {
        "motor_torque": (
            run.torques["torque"],
            "N m",
            "motor torque on the rotor",
            ("time", "motor"),
        ),
        "stator_rate": (
            run.torques["stator_rate"],
            "rad/s",
            "rate of the counter-inertia (stator/outrigger) about the motor axis",
            ("time", "motor"),
        ),
    }
