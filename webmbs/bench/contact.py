"""The contact rows (issue 20): a net wrapping a box target, against the same net in free
flight, at two sizes of net.

The net is :class:`~webmbs.contact.capture.NetCapture`'s (5 m, Dyneema 1 mm, four 0.25 kg
corner bullets, the 1 x 1 x 1.5 m box target 8 m ahead, tumbling at 0.1 rad/s, and the
chaser), at the moment it reaches the target: open and flat at its rest lengths across the
flight axis, its node spheres 1 mm short of the target's near face, every node flying at
the launch speed (4 m/s) along the axis (:func:`arriving_net`). Its centre stops on the face
within the first millisecond while the rest flies on round the box: the whole run is the
capture, the net touching the target. A run from the shot is out of reach: the threads'
step is 4.8 us (9.5 us at 12 cells), the flight to the target about 1.7 s (360 000 steps
at 24 cells), and while the net is folded at the shot its contact search makes a step cost
7 to 13 times one of its free flight (measured at 169 and 625 nodes).

Each row runs that net with its contact (the node spheres against the target's and the
chaser's meshes) and again without (the net passes through the target) over the same
simulated time, and times both over the same window, from the second sample to the end
(:func:`webmbs.bench.window.window_wall_per_spin` with a "spin" of 1 s):

* ``contact_nodes``: the nodes with a contact sphere (every node of the net);
* ``touching_nodes_max``: the most nodes touching a mesh at a sample of the window;
* ``contact_window_s``: the window, ``[start, end]`` of simulated time [s];
* ``wall_per_simulated_s``: the window's wall time per second of simulated capture [s];
* ``no_contact_wall_s``, ``no_contact_wall_per_simulated_s``: the free flight's whole run
  and its window's wall time per simulated second [s];
* ``ratio_vs_no_contact``: the window's wall with contact over without (issue 20's goal
  for the 625-node net: at most 3);
* ``contact_us_per_node_step``: what contact adds to a step, per contact node [us] (the
  difference of the two windows' walls over their steps and nodes): the same at 169 and at
  625 nodes if the contact search scales like the number of nodes, 3.7 times as much if
  like its square.

Every other row carries these keys as None.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.bench.window import window_wall_per_spin
from webmbs.contact.capture import AXIS, NetCapture
from webmbs.contact.scene import Scene

CONTACT_KEYS = (
    "contact_nodes",
    "touching_nodes_max",
    "contact_window_s",
    "wall_per_simulated_s",
    "no_contact_wall_s",
    "no_contact_wall_per_simulated_s",
    "ratio_vs_no_contact",
    "contact_us_per_node_step",
)

#: the nodes' spheres start this far short of the target's near face [m]
GAP = 1.0e-3
#: samples over a run; the window starts at the first after the start
SAMPLES = 10


def arriving_net(capture: NetCapture) -> Scene:
    """``capture``'s scene with its net arriving at the target: open and flat at its rest
    lengths (laid out as :class:`NetCapture` lays it, across the flight axis), its spheres
    :data:`GAP` short of the target's near face, every node at the launch speed along the
    axis; the target and the chaser as at the shot."""
    n = capture.n_side
    u = np.linspace(-0.5, 0.5, n) * capture.side
    xx, zz = np.meshgrid(u, u, indexing="ij")
    face = capture.distance + float(capture.target_mesh.vertices[:, 1].min())
    y = face - capture.radius - GAP
    positions = np.column_stack([xx.ravel(), np.full(n * n, y), zz.ravel()])
    velocities = np.tile(capture.launch_speed * AXIS, (n * n, 1))
    return dataclasses.replace(capture.scene(), positions=positions, velocities=velocities)


@dataclass(frozen=True)
class CaptureRun:
    """A contact row's run: the arriving net of a ``divisions``-cell :class:`NetCapture`
    (its defaults otherwise) for ``duration`` [s] of simulated capture."""

    divisions: int
    duration: float
    orbit_altitude: float = 500e3  # the chaser's circular orbit [m]

    def capture(self) -> NetCapture:
        orbit = wm.Orbit.circular(altitude=self.orbit_altitude)
        return NetCapture(orbit, divisions=self.divisions)

    def simulation(self, contact: bool = True) -> wm.Simulation:
        """The run in the Hill frame with :meth:`NetCapture.solver` (RK44 at the threads'
        step), with the capture's contact or without."""
        cap = self.capture()
        return wm.Simulation(
            arriving_net(cap),
            frame="hill",
            contact=cap.contact() if contact else None,
            solver=cap.solver(self.duration, SAMPLES),
        )


def _window(traj: Any) -> tuple[float, float]:
    """The window's start [s] (the run's second sample) and its wall per simulated second."""
    start = float(traj.time[1])
    return start, window_wall_per_spin(traj, 1.0, start)


def contact_comparison(
    case: Any, sim: wm.Simulation, traj: Any, run_of: Callable[[wm.Simulation], Any]
) -> dict[str, Any]:
    """The contact keys of ``case``'s row: its trajectory ``traj`` (with contact) against
    the same run without contact, run by ``run_of`` (the runner's best of its repeats)."""
    if case.contact is None:
        return dict.fromkeys(CONTACT_KEYS)
    free = run_of(case.contact.simulation(contact=False))
    start, wall = _window(traj)
    free_start, free_wall = _window(free)
    if abs(free_start - start) > 1e-9:
        raise wm.SimulationError(f"benchmark {case.name}: the two runs' samples differ")
    nodes = len(sim.contact.contact_nodes(sim.network))
    window = slice(1, None)
    touching = np.linalg.norm(traj.contact_forces[window], axis=-1) > 0.0
    step = sim.solver.step
    return {
        "contact_nodes": nodes,
        "touching_nodes_max": int(touching.sum(axis=1).max()),
        "contact_window_s": [start, float(traj.time[-1])],
        "wall_per_simulated_s": wall,
        "no_contact_wall_s": free.wall_time,
        "no_contact_wall_per_simulated_s": free_wall,
        "ratio_vs_no_contact": wall / free_wall,
        "contact_us_per_node_step": 1e6 * (wall - free_wall) * step / nodes,
    }


#: (divisions, simulated seconds, repeats): the issue's 25 x 25 net (625 nodes), the best of
#: 2 runs with and without contact (about 40 s), and a 13 x 13 one over 0.08 s, the best of
#: the bench's ``--repeat`` (3 by default, about 50 s: over 0.02 s its 1.9 s windows were
#: disturbed enough to time the free flight slower than the contact)
CAPTURE_SIZES = ((24, 0.02, 2), (12, 0.08, None))


def capture_rows(case_type: Callable[..., Any]) -> tuple[Any, ...]:
    """The contact rows as ``case_type`` (the runner's :class:`BenchCase`)."""
    rows = []
    for divisions, duration, repeat in CAPTURE_SIZES:
        run = CaptureRun(divisions, duration)
        nodes = (divisions + 1) ** 2
        rows.append(
            case_type(
                f"net_capture_{nodes}_nodes_{duration:g}_s",
                f"{divisions + 1} x {divisions + 1} NetCapture net ({nodes} nodes, 5 m, "
                f"Dyneema 1 mm) arriving open at 4 m/s on the 1 x 1 x 1.5 m box target, "
                f"{duration:g} s of the capture (RK44 at the threads' step), against the same "
                "net in free flight (ratio_vs_no_contact, issue 20's goal at 625 nodes: at "
                "most 3); contact_us_per_node_step: the contact's cost per node and step",
                lambda run=run: arriving_net(run.capture()),
                0.0,
                frame="hill",
                repeat=repeat,
                contact=run,
            )
        )
    return tuple(rows)


__all__ = ["CONTACT_KEYS", "CaptureRun", "arriving_net", "capture_rows", "contact_comparison"]
