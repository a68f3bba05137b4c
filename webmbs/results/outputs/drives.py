"""Length drives (reels): the cable streaming along reeled chains, and the drive series (free
length and its rates, stored length, exit tension, reel force) with the mass book."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from webmbs.model.network import PointMassNetwork
from webmbs.results.outputs.run import Entry, Run
from webmbs.results.outputs.segments import anchor_states


def material_offsets(
    network: PointMassNetwork,
    r: np.ndarray,
    bodies: Mapping[str, np.ndarray],
    drives: Mapping[str, Mapping[str, np.ndarray]],
) -> np.ndarray:
    """Material minus node velocity of every node: the cable streaming along reeled chains
    moves faster than their nodes, so momentum and the centre of mass's velocity use it.

    Args:
        network: the simulated network.
        r: inertial node positions [m], shape (nt, n, 3).
        bodies: inertial rigid-body samples.
        drives: per length drive, its samples (``rate`` [m/s]).

    Returns:
        The offsets [m/s], shape (nt, n, 3), inertial axes; zero off the reeled chains.
    """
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


def drive_outputs(run: Run) -> dict[str, Entry]:
    """Free length, its rates, reel force and stored length of every drive, and the mass
    book (node masses, total mass); nothing without drives."""
    network = run.network
    if not network.drives:
        return {}
    out: dict[str, Entry] = {
        "node_mass": (run.masses, "kg", "node masses as the reels set them", ("time", "node")),
        "total_mass": (
            run.masses.sum(axis=1) + run.body_masses.sum(axis=1) + network.robot_mass,
            "kg",
            "total mass of nodes, bodies (reels included, read back from the engine) and robots",
            ("time",),
        ),
    }
    for drive in network.drives:
        suffix = "" if drive.name == "tether" else f"_{drive.name}"
        out.update(_one_drive(run.drives[drive.name], drive.stored_length, suffix))
    return out


def _one_drive(d: Mapping[str, np.ndarray], stored_length: float, suffix: str) -> dict[str, Entry]:
    """One drive's series from its samples ``d`` and its whole cable ``stored_length`` [m]
    (free plus on the reel)."""
    return {
        f"free_length{suffix}": (
            d["length"],
            "m",
            "free (deployed) tether length: the sum of the rest lengths",
            ("time",),
        ),
        f"free_length_rate{suffix}": (
            d["rate"],
            "m/s",
            "payout rate (> 0 deploying, < 0 retrieving)",
            ("time",),
        ),
        f"free_length_acceleration{suffix}": (
            d["acceleration"],
            "m/s^2",
            "payout acceleration",
            ("time",),
        ),
        f"stored_length{suffix}": (
            stored_length - d["length"],
            "m",
            "tether length still on the reel",
            ("time",),
        ),
        f"exit_tension{suffix}": (
            d["exit_tension"],
            "N",
            "tension of the segment leaving the reel",
            ("time",),
        ),
        f"reel_force{suffix}": (
            d["reel_force"],
            "N",
            "the reel's force on the tether: the brake or tension law's force, or for a "
            "prescribed profile the exit tension the reel must hold",
            ("time",),
        ),
    }
