"""Runs that stop once a criterion is met (``Simulation.run(stop_when=...)``), the web's
centre-of-mass watch (:class:`webmbs.web.OffsetWatch`) and stability studies that stop at
their verdict (issue 18: a failed web is not simulated on)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import webmbs as wm
from webmbs.errors import InputError, SimulationError
from webmbs.model.robots import Robot, with_robots
from webmbs.studies.cases import web_stability_case
from webmbs.web import OffsetWatch, graph_route
from webmbs.web.reference import reference_web
from webmbs.web.study import stability_sweep

WEB = reference_web(3)  # 17 nodes
ROUTE = graph_route(WEB.mesh, WEB.mesh.hub, WEB.mesh.corners[0])


def ring(shift: float) -> np.ndarray:
    """A hub at the origin and 8 equal nodes on a 10 m ring, shifted ``shift`` [m] in x."""
    angle = 2 * np.pi * np.arange(8) / 8
    nodes = np.stack([10 * np.cos(angle) + shift, 10 * np.sin(angle), 0 * angle], -1)
    return np.vstack([[0.0, 0.0, 0.0], nodes]) + np.array([7e6, 0.0, 0.0])


def test_offset_watch_measures_the_verdicts_offset_from_the_first_size():
    """Size from the first call (10 m): a 0.5 m offset is within 0.1 x 10 m, 1.5 m is not,
    and the reason is kept."""
    watch = OffsetWatch(np.r_[100.0, np.full(8, 2.0)], hub=0, offset_fraction=0.1)
    assert watch(0.0, ring(0.0)) is None and watch.size == pytest.approx(10.0)
    assert watch(1.0, ring(0.5)) is None and watch.reason is None
    reason = watch(2.0, ring(1.5))
    assert reason == watch.reason and "1.5 m" in reason and "(1 m)" in reason


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"hub": 9}, "'hub' must index the 9 nodes (got 9)"),
        ({"hub": -1}, "'hub' must be"),
        ({"offset_fraction": 0.0}, "'offset_fraction' must be > 0"),
    ],
)
def test_offset_watch_bad_input(kwargs, message):
    args = {"masses": np.ones(9), "hub": 0, **kwargs}
    with pytest.raises(InputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        OffsetWatch(**args)


def test_stop_when_ends_the_run_there_and_keeps_the_state():
    """The run stops at the first check where the callback answers, stores that state,
    says why, and is not raised as a failure."""
    sim = wm.Simulation(WEB, solver=WEB.solver("orbital"))
    seen = []

    def enough(t, positions):
        seen.append(t)
        assert positions.shape == (WEB.mesh.n_nodes, 3)
        return "enough seen" if t >= 0.25 * WEB.spin_period else None

    res = sim.run(duration=WEB.spin_period, stop_when=enough)
    assert not res.complete and res.status.startswith("stopped at t = ")
    assert res.status.endswith("enough seen")
    assert res.time[-1] == pytest.approx(seen[-1]) and res.time[-1] < WEB.spin_period


def test_stop_when_bad_or_failing_callback():
    sim = wm.Simulation(WEB, solver=WEB.solver("orbital"))
    with pytest.raises(InputError, match="'stop_when' must be a function or None"):
        sim.run(duration=1.0, stop_when="soon")

    def broken(t, positions):
        raise ZeroDivisionError("no")

    with pytest.raises(SimulationError, match="stop_when") as info:
        sim.run(duration=1.0, stop_when=broken)
    assert isinstance(info.value.__cause__, ZeroDivisionError)


def test_a_study_stopped_at_its_verdict_gives_the_same_verdict_sooner():
    """A 2 kg robot crawling to a corner breaks a tight offset limit: stopped there the
    run gives the same "unstable" as the full run, with fewer steps and the offset that
    broke the limit in its metrics."""

    def load(mass):
        return with_robots(WEB, [Robot("r0", mass, ROUTE, speed=0.5, acceleration=0.5)])

    def sweep(stop):
        return stability_sweep(
            "robot mass",
            "kg",
            [2.0],
            load,
            duration=0.5 * WEB.spin_period,
            solver=lambda model: model.solver("orbital", slack=True),
            offset_fraction=0.005,
            stop_at_verdict=stop,
        ).cases[0]

    full, stopped = sweep(False), sweep(True)
    assert full.verdict == stopped.verdict == "unstable"
    assert "run stopped at the verdict" in stopped.reason
    assert stopped.steps < full.steps
    limit = 0.005 * stopped.stability.size
    assert stopped.stability.com_offset_in_plane[-1] > limit
    assert stopped.stability.com_offset_in_plane[:-1].max() <= limit
    with pytest.raises(InputError, match="'stop_at_verdict' must be True or False"):
        stability_sweep("x", "", [1.0], load, duration=1.0, stop_at_verdict=1)


def test_full_size_case_options_on_a_small_web():
    """The maps' case with the implicit solver, the return trip, the verdict stop and the
    offset-only verdict runs and reports when it ended."""
    metrics = web_stability_case(
        0.15,
        0.5,
        0.5,
        2.0,
        divisions=3,
        spins=0.3,
        solver="implicit",
        stop_at_verdict=True,
        return_trip=True,
        slack_verdict=False,
    )
    assert metrics["completed"] and math.isfinite(metrics["max_com_offset"])
    assert 0.0 < metrics["end_time"] <= 0.3 * 2 * np.pi / 0.5 + 1e-9


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"solver": "RK44"}, "'solver' must be one of ['explicit', 'implicit']"),
        ({"return_trip": 1}, "'return_trip' must be True or False"),
        ({"slack_verdict": "no"}, "'slack_verdict' must be True or False"),
        ({"stop_at_verdict": None}, "'stop_at_verdict' must be True or False"),
    ],
)
def test_full_size_case_bad_options(kwargs, message):
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("]", r"\]")):
        web_stability_case(0.15, 0.5, 0.5, 2.0, divisions=2, spins=0.1, **kwargs)
