"""Robots: where each robot is on its path, its energy and momentum, and the robot series
(position, velocity, arc length, segment)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from webmbs.model.network import PointMassNetwork
from webmbs.model.robots import RobotPath
from webmbs.results.outputs.run import Entry, Run


def robot_states(
    network: PointMassNetwork,
    time: np.ndarray,
    r: np.ndarray,
    v: np.ndarray,
    q: np.ndarray,
    qd: np.ndarray,
) -> dict[str, dict[str, np.ndarray]]:
    """Every robot's state: it sits at ``(1 - xi) r_a + xi r_b`` and moves at
    ``(1 - xi) v_a + xi v_b + s' (r_b - r_a) / L``.

    Args:
        network: the simulated network.
        time: sample times [s], shape (nt,).
        r: inertial node positions [m], shape (nt, n, 3).
        v: inertial node velocities [m/s], shape (nt, n, 3).
        q: node positions [m] in the frame's coordinates.
        qd: node velocities [m/s] in the frame's coordinates.

    Returns:
        Per robot: its inertial ``position`` [m] and ``velocity`` [m/s], the same in the
        frame's coordinates (``position_q``, ``velocity_q``), each (nt, 3), and its path
        sample (:meth:`webmbs.model.robots.RobotPath.sample`).
    """
    out = {}
    for robot in network.robots:
        smp = RobotPath.of(robot, network).sample(time)
        rows = np.arange(len(time))
        xi = smp["xi"][:, None]
        rate = (smp["s_rate"] / smp["rest_length"])[:, None]
        states = {}
        for name, pos, vel in (("", r, v), ("_q", q, qd)):
            a, b = pos[rows, smp["node_a"]], pos[rows, smp["node_b"]]
            va, vb = vel[rows, smp["node_a"]], vel[rows, smp["node_b"]]
            states[f"position{name}"] = (1.0 - xi) * a + xi * b
            states[f"velocity{name}"] = (1.0 - xi) * va + xi * vb + rate * (b - a)
        out[robot.name] = {**states, **smp}
    return out


def robot_energy(
    run: Run, kinetic: np.ndarray, potential: np.ndarray, h: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Add the robots' kinetic and gravitational energy and angular momentum, robot by robot.

    Args:
        run: the run.
        kinetic: kinetic energy [J] of the rest, (nt,).
        potential: gravitational energy [J] of the rest, (nt,).
        h: angular momentum [kg m^2/s] about the Earth's centre of the rest, (nt, 3).

    Returns:
        ``kinetic``, ``potential`` and ``h`` with every robot added.
    """
    mu = run.network.mu
    for robot in run.network.robots:
        rs = run.robots[robot.name]
        kinetic = kinetic + 0.5 * robot.mass * np.einsum("tk,tk->t", rs["velocity"], rs["velocity"])
        potential = potential - mu * robot.mass / np.linalg.norm(rs["position"], axis=-1)
        h = h + robot.mass * np.cross(rs["position"], rs["velocity"])
    return kinetic, potential, h


def robot_outputs(run: Run) -> dict[str, Entry]:
    """Position, velocity, arc length and segment of every robot."""
    out: dict[str, Entry] = {}
    for robot in run.network.robots:
        out.update(_one_robot(run.robots[robot.name], robot.name))
    return out


def _one_robot(rs: Mapping[str, np.ndarray], name: str) -> dict[str, Entry]:
    return {
        f"robot_position_{name}": (
            rs["position"],
            "m",
            f"inertial position of robot {name!r}",
            ("time", "xyz"),
        ),
        f"robot_velocity_{name}": (
            rs["velocity"],
            "m/s",
            f"inertial velocity of robot {name!r} (just before a jump of its crawl velocity)",
            ("time", "xyz"),
        ),
        f"robot_arc_length_{name}": (
            rs["s"],
            "m",
            f"commanded arc length of robot {name!r} along its path, on the rest lengths",
            ("time",),
        ),
        f"robot_segment_{name}": (
            rs["segment"].astype(float),
            "-",
            f"index of the network segment robot {name!r} is on",
            ("time",),
        ),
    }
