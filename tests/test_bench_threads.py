"""``webmbs bench``'s use of both cores (issue 7): the 1- against 2-thread comparison and
the study on 1 against 2 Dask workers produce their row keys on tiny cases (no timing
assertions: the speed-ups depend on the machine and its load)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from webmbs.bench import runner as bench

TINY_WEB = bench.BenchCase(
    "tiny_web_20_steps_rk44",
    "3 x 3 reference web, 20 RK44 steps",
    lambda: bench._web(3, 0),
    0.0,
    steps=20,
    explicit=True,
    repeat=1,
    compare_threads=True,
)


def test_thread_comparison_keys_on_a_tiny_web():
    """A compare_threads row gives both walls, the speed-up and the end-state difference
    (within round-off of the web's 10 m size); the row still holds the contract keys."""
    row = bench.run_case(TINY_WEB, repeat=1)
    assert row["threads"] == 1 and row["nodes"] == 17
    assert row["wall_1_thread_s"] == row["wall_s"] > 0 and row["wall_2_threads_s"] > 0
    assert row["speedup_2_threads"] == pytest.approx(
        row["wall_1_thread_s"] / row["wall_2_threads_s"]
    )
    assert 0.0 <= row["threads_max_position_diff_m"] < 1e-9
    assert 0.0 <= row["threads_max_velocity_diff_m_s"] < 1e-9
    assert isinstance(row["threads_identical"], bool)
    assert row["cpu_load_1min"] >= 0.0
    assert {"wall_s", "steps", "step_ratio_vs_floor", "ratio_vs_floor"} <= set(row)


def test_rows_without_the_comparison_carry_none():
    case = bench.BenchCase("tiny_web_no_threads", "", lambda: bench._web(3, 0), 0.0, steps=5)
    row = bench.run_case(case, repeat=1)
    assert row["threads"] == 1
    assert all(row[k] is None for k in bench.THREAD_KEYS)


def test_study_row_on_two_tiny_cases():
    """2 short cases (2 x 2 web, 0.02 spin) on 1 and 2 Dask workers: both walls, the
    speed-up, equal metrics, and every key the other rows have."""
    pytest.importorskip("distributed")
    case = bench.StudyBenchCase("tiny_study", "", cases=2, workers=2, divisions=2, spins=0.02)
    row = bench.run_study_case(case)
    assert row["cases"] == 2 and row["workers"] == 2 and row["nodes"] > 0
    assert row["wall_s"] == row["wall_2_workers_s"] > 0 and row["wall_1_worker_s"] > 0
    assert row["speedup_2_workers"] == pytest.approx(
        row["wall_1_worker_s"] / row["wall_2_workers_s"]
    )
    assert row["workers_identical"] is True
    assert row["case_wall_1_worker_s"] > 0 and row["case_wall_2_workers_s"] > 0
    assert row["steps"] > 0 and math.isfinite(row["real_time_factor"])
    reference = bench.run_case(
        bench.BenchCase("tiny_web_keys", "", lambda: bench._web(2, 0), 0.0, steps=2), repeat=1
    )
    assert set(reference) <= set(row)


def test_study_cases_are_listed_and_selected_by_name():
    assert [c.name for c in bench.STUDY_CASES] == ["study_4_cases_2_workers"]
    assert not set(c.name for c in bench.CASES) & set(c.name for c in bench.STUDY_CASES)
    compared = [c.name for c in bench.CASES if c.compare_threads]
    assert "web_400_nodes_1_spin" in compared
    assert "web_10001_nodes_10_steps_implicit" in compared
    assert "web_1025_nodes_200_steps_rk44" in compared


def test_web_cases_take_steps_per_spin_and_co_rotation():
    """A web row may set WebSystem.solver's steps per spin and co-rotation, and a web with
    robots (not a WebSystem) is still run as a web, by spin periods."""
    web = bench._web(2, 0)
    plain = bench.BenchCase(
        "tiny_web_orbital",
        "",
        lambda: web,
        0.0,
        spins=0.05,
        steps_per_spin=100,
        co_rotating=False,
    )
    row = bench.run_case(plain, repeat=1)
    assert row["step_s"] == pytest.approx(web.spin_period / 100)
    assert row["sim_time_s"] == pytest.approx(0.05 * web.spin_period, rel=0.05)
    robots = bench.BenchCase(
        "tiny_robot_web", "", lambda: bench._web(2, 1), 0.0, spins=0.02, slack=True
    )
    assert bench.run_case(robots, repeat=1)["sim_time_s"] > 0.0


def test_startup_steps_time_only_the_last_steps():
    """A case with start-up steps runs them first and reports the cost of the last
    ``steps`` only: it fits in the whole wall time, and scaled to an orbit and a spin by
    their steps; the other rows carry None."""
    case = bench.BenchCase(
        "tiny_web_after_startup", "", lambda: bench._web(3, 0), 0.0, steps=20, startup_steps=40
    )
    row = bench.run_case(case, repeat=1)
    assert row["steps"] == 60 and row["sim_time_s"] == pytest.approx(60 * row["step_s"])
    per_step = row["us_per_step_after_startup"] * 1e-6
    assert 0.0 < 20 * per_step < row["wall_s"]
    assert row["wall_per_spin_after_startup_s"] == pytest.approx(
        per_step * row["spin_period_s"] / row["step_s"], rel=1e-6
    )
    assert row["wall_per_orbit_after_startup_s"] > row["wall_per_spin_after_startup_s"]
    plain = bench.run_case(dataclasses.replace(case, startup_steps=0), repeat=1)
    assert all(plain[k] is None for k in bench.AFTER_STARTUP_KEYS)


def test_startup_steps_must_be_whole_windows():
    with pytest.raises(ValueError, match="'startup_steps' must be a multiple of 'steps'"):
        bench.BenchCase("bad", "", lambda: bench._web(3, 0), 0.0, steps=20, startup_steps=30)


def test_spin_window_times_the_later_spins_against_the_taut_web():
    """A windowed robot row times spins 1-2 of a 2-spin run: less than the whole wall, and
    its ratio against the taut web run in the same row is the quotient of the two; the
    other rows carry None."""
    case = bench.BenchCase(
        "tiny_robot_window",
        "",
        lambda: bench._web(3, 1),
        0.0,
        spins=2.0,
        slack=True,
        repeat=1,
        timed_after_spins=1.0,
        taut_build=lambda: bench._web(3, 0),
    )
    row = bench.run_case(case, repeat=1)
    assert row["timed_spins"] == pytest.approx([1.0, 2.0])
    assert 0.0 < row["wall_per_spin_s"] < row["wall_s"]
    assert row["taut_wall_per_spin_s"] > 0.0
    assert row["ratio_vs_taut"] == pytest.approx(
        row["wall_per_spin_s"] / row["taut_wall_per_spin_s"]
    )
    plain = bench.run_case(dataclasses.replace(case, timed_after_spins=0.0), repeat=1)
    assert all(plain[k] is None for k in bench.WINDOW_KEYS)
    assert plain["wall_per_spin_s"] == pytest.approx(plain["wall_s"] / 2.0, rel=1e-6)


@pytest.mark.parametrize("after", [2.0, 3.0, -1.0])
def test_spin_window_must_lie_inside_the_run(after):
    with pytest.raises(ValueError, match="'timed_after_spins' must lie inside"):
        bench.BenchCase(
            "bad", "", lambda: bench._web(3, 1), 0.0, spins=2.0, timed_after_spins=after
        )
