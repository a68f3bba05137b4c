"""The result series of a run with contact: forces on nodes and bodies, and counts."""

from __future__ import annotations

from typing import Any

import numpy as np


def contact_outputs(traj: Any, network: Any) -> dict[str, tuple]:
    """The contact series of ``traj`` (an :class:`~webmbs.engine.Trajectory` of a run with
    contact) of ``network``: every node's and body's contact force in the frame's axes
    [N], their sum on the network, the number of nodes touching, and the largest node
    force (the forces are those of the sampled state, ``webmbs.engine.contact``)."""
    nodes, bodies = traj.contact_forces, traj.contact_body_forces
    magnitude = np.linalg.norm(nodes, axis=-1)
    out: dict[str, tuple] = {
        "contact_force": (
            nodes,
            "N",
            "contact force on every point mass, frame axes",
            ("time", "node", "xyz"),
        ),
        "contact_force_total": (
            nodes.sum(axis=1),
            "N",
            "sum of the contact forces on the point masses, frame axes",
            ("time", "xyz"),
        ),
        "contact_count": (
            np.count_nonzero(magnitude > 0.0, axis=1),
            "-",
            "number of point masses touching a mesh",
            ("time",),
        ),
        "contact_force_max": (
            magnitude.max(axis=1) if network.n_nodes else np.zeros(len(nodes)),
            "N",
            "largest contact force on one point mass",
            ("time",),
        ),
    }
    if network.bodies:
        out["body_contact_force"] = (
            bodies,
            "N",
            "contact force on every rigid body's centre of mass, frame axes",
            ("time", "body", "xyz"),
        )
    return out
