"""The environment's result series: its forces at the stored samples, in the frame's axes.

The forces are evaluated again at every sample with the run's own
:class:`~webmbs.environment.forces.EnvironmentForces` (the same laws the engine held over
each step, there at the step's midpoint), so they are the forces of the stored states.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs.environment.forces import PART_NAMES, EnvironmentForces
from webmbs.results.outputs import anchor_states

Entry = tuple[np.ndarray, str, str, tuple[str, ...]]

_WHAT = {
    "gravity": "zonal gravity (J2..J6)",
    "drag": "atmospheric drag",
    "electrodynamic": "the electrodynamic tether's Lorentz force",
    "solar_pressure": "solar radiation pressure",
}


def environment_outputs(
    forces: EnvironmentForces,
    frame: Any,
    time: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
    bodies: dict,
) -> dict[str, Entry]:
    """``{part}_force_total`` (nt, 3) for every part that is on, ``environment_force`` on
    the point masses (nt, n, 3) and ``environment_body_force`` (nt, bodies, 3), all in the
    frame's axes [N]; with an electrodynamic tether ``edt_current`` (nt, segments) [A] and
    ``edt_emf`` (nt,) [V]. ``r``, ``v`` and ``bodies`` are inertial."""
    network = forces.network
    ra, va = anchor_states(network, r, v, bodies)
    nb = len(network.bodies)
    rb = bodies["position"] if nb else np.zeros((len(time), 0, 3))
    vb = bodies["velocity"] if nb else np.zeros((len(time), 0, 3))
    samples = [forces(t, ra[k], va[k], rb[k], vb[k]) for k, t in enumerate(time)]
    axes = np.array([frame.axes_to_inertial(t) for t in time])  # (nt, 3, 3)

    def in_frame(x: np.ndarray) -> np.ndarray:  # (nt, k, 3) inertial -> frame axes
        return np.einsum("tki,tij->tkj", x, axes)

    out: dict[str, Entry] = {}
    for part in forces.env.parts:
        total = np.array([s.anchors[part].sum(0) + s.bodies[part].sum(0) for s in samples])
        out[f"{PART_NAMES[part]}_force_total"] = (
            in_frame(total[:, None])[:, 0],
            "N",
            f"total force of {_WHAT[part]}, frame axes",
            ("time", "xyz"),
        )
    on_anchor = np.array([s.total()[0] for s in samples])
    out["environment_force"] = (
        in_frame(on_anchor)[:, : network.n_nodes],
        "N",
        "the environment's force on every point mass, frame axes",
        ("time", "node", "xyz"),
    )
    if nb:
        on_body = np.array([s.total()[1] for s in samples])
        out["environment_body_force"] = (
            in_frame(on_body),
            "N",
            "the environment's force on every rigid body's centre of mass, frame axes",
            ("time", "body", "xyz"),
        )
    if forces.chain is not None:
        out["edt_current"] = (
            np.array([s.current for s in samples]),
            "A",
            "current in the conducting tether's segments, positive along the chain",
            ("time", "edt_segment"),
        )
        out["edt_emf"] = (
            np.array([s.emf for s in samples]),
            "V",
            "motional EMF along the conducting tether, (v - w x r) x B . dl",
            ("time",),
        )
    return out
