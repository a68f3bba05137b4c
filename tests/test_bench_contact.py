"""``webmbs bench``'s contact rows (issue 20): a tiny net arriving on the box target, with
and without contact, gives the row every key and the contact keys; the other rows carry
them as None (no timing assertions: the ratio depends on the machine and its load)."""

from __future__ import annotations

import numpy as np
import pytest

from webmbs.bench import runner as bench
from webmbs.bench.contact import CONTACT_KEYS, GAP, CaptureRun, arriving_net, capture_rows


def _tiny_case() -> bench.BenchCase:
    """A 5 x 5 net (25 nodes) for 3 ms: about 100 RK44 steps each way."""
    run = CaptureRun(4, 0.003)
    return bench.BenchCase(
        "tiny_net_capture", "", lambda: arriving_net(run.capture()), 0.0, frame="hill",
        repeat=1, contact=run,
    )  # fmt: skip


def test_arriving_net_starts_open_just_short_of_the_face():
    cap = CaptureRun(4, 0.003).capture()
    scene = arriving_net(cap)
    face = cap.distance + cap.target_mesh.vertices[:, 1].min()
    assert np.allclose(scene.positions[:, 1], face - cap.radius - GAP)
    assert np.ptp(scene.positions[:, 0]) == pytest.approx(cap.side)
    assert np.allclose(scene.velocities, [0.0, cap.launch_speed, 0.0])
    # the open net is at its rest lengths: every thread a cell long
    a, b = scene.segments.T
    assert np.allclose(np.linalg.norm(scene.positions[a] - scene.positions[b], axis=1), cap.cell)


def test_contact_row_keys_on_a_tiny_net():
    row = bench.run_case(_tiny_case(), repeat=1)
    reference = bench.run_case(
        bench.BenchCase("tiny_web_keys", "", lambda: bench._web(2, 0), 0.0, steps=2), repeat=1
    )
    assert set(row) == set(reference) and set(CONTACT_KEYS) <= set(row)
    assert all(reference[k] is None for k in CONTACT_KEYS)
    assert row["nodes"] == row["contact_nodes"] == 25
    assert row["touching_nodes_max"] > 0  # the net is on the target in the window
    start, end = row["contact_window_s"]
    assert 0.0 < start < end == pytest.approx(row["sim_time_s"])
    assert row["no_contact_wall_s"] > 0 and row["wall_per_simulated_s"] > 0
    assert row["ratio_vs_no_contact"] == pytest.approx(
        row["wall_per_simulated_s"] / row["no_contact_wall_per_simulated_s"]
    )
    assert np.isfinite(row["contact_us_per_node_step"])
    assert row["step_ratio_vs_floor"] is None  # rigid bodies: no compiled floor


def test_contact_rows_are_listed_at_two_sizes():
    names = [c.name for c in bench.CASES if c.contact is not None]
    assert names == [c.name for c in capture_rows(bench.BenchCase)]
    assert names == ["net_capture_625_nodes_0.02_s", "net_capture_169_nodes_0.08_s"]
