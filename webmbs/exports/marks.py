"""The hub and the robots of a run, which the drawings mark apart from the net's nodes.

A web's hub is found in the model's parameter dump (``Results.metadata["parameters"]``, the
record holding a ``mesh``): a point-mass hub is the mesh's hub node (also the network's:
without a rigid hub the two number their nodes alike), a rigid hub (``hub_radius > 0``) the
rigid body of that name. Robots are found by their ``robot_position_<name>`` series, so a
result file alone is enough.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.exports.topology import COORDINATES, Topology
from webmbs.orbits.frames import lvlh_basis
from webmbs.results.series import Results

ROBOT_PREFIX = "robot_position_"


@dataclass(frozen=True)
class Marks:
    """What a drawing of the run marks apart from the net's nodes.

    Attributes:
        hub_node: network index of a point-mass hub node, or None.
        hub_body: index of the rigid body that is the web's hub, or None.
        robots: the robots' names, in the order of their series.
    """

    hub_node: int | None = None
    hub_body: int | None = None
    robots: tuple[str, ...] = ()


def web_record(parameters: Any) -> dict[str, Any] | None:
    """The web model's record (the dict with a ``mesh``) in a parameter dump, or None."""
    if isinstance(parameters, dict):
        if isinstance(parameters.get("mesh"), dict):
            return parameters
        for value in parameters.values():
            found = web_record(value)
            if found is not None:
                return found
    return None


def run_marks(results: Results, topology: Topology) -> Marks:
    """The hub and robots of ``results`` (none for a run that is not a web's)."""
    robots = tuple(name[len(ROBOT_PREFIX) :] for name in results if name.startswith(ROBOT_PREFIX))
    record = web_record(dict(results.metadata).get("parameters"))
    if record is None:
        return Marks(robots=robots)
    hub = record.get("hub")
    if isinstance(hub, dict) and float(record.get("hub_radius") or 0.0) > 0.0:
        name = hub.get("name")
        body = topology.body_names.index(name) if name in topology.body_names else None
        return Marks(hub_body=body, robots=robots)
    node = record["mesh"].get("hub")
    if isinstance(node, int) and 0 <= node < topology.n_nodes:
        return Marks(hub_node=node, robots=robots)
    return Marks(robots=robots)


def robot_points(results: Results, marks: Marks, coordinates: str = "relative") -> np.ndarray:
    """The robots' positions at every sample [m], shape (t, robots, 3), in ``coordinates``
    (those of :func:`~webmbs.exports.topology.frame_points`)."""
    v.one_of("coordinates", coordinates, COORDINATES)
    nt = len(results.time)
    if not marks.robots:
        return np.zeros((nt, 0, 3))
    pos = np.stack(
        [np.asarray(results[ROBOT_PREFIX + name].values, dtype=float) for name in marks.robots],
        axis=1,
    )
    if coordinates == "inertial":
        return pos
    com_r = np.asarray(results["com_position"].values, dtype=float)
    com_v = np.asarray(results["com_velocity"].values, dtype=float)
    basis = lvlh_basis(com_r, com_v)  # columns: LVLH axes in inertial coordinates
    return np.einsum("tki,tnk->tni", basis, pos - com_r[:, None])


__all__ = ["ROBOT_PREFIX", "Marks", "robot_points", "run_marks", "web_record"]
