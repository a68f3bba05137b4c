"""Web stability metrics on synthetic motions whose answers are known exactly."""

from __future__ import annotations

import numpy as np
import pytest

from webmbs.errors import InputError
from webmbs.results.series import Results
from webmbs.web.stability import web_stability

OMEGA = 0.5  # [rad/s]


def spinning_ring(
    n: int = 12,
    radius: float = 10.0,
    shift=(0.0, 0.0, 0.0),
    tilt: float = 0.0,
    slack_window: tuple[float, float] | None = None,
) -> tuple[Results, np.ndarray]:
    """A hub at the origin and n nodes on a ring spinning rigidly about +z (optionally
    tilted about x, the ring shifted off the hub by ``shift``); threads hub-to-node."""
    t = np.linspace(0.0, 2 * np.pi / OMEGA, 101)
    angle = OMEGA * t[:, None] + 2 * np.pi * np.arange(n) / n
    ring = radius * np.stack([np.cos(angle), np.sin(angle), 0 * angle], -1)
    ring_v = radius * OMEGA * np.stack([-np.sin(angle), np.cos(angle), 0 * angle], -1)
    rot = np.array([[1, 0, 0], [0, np.cos(tilt), -np.sin(tilt)], [0, np.sin(tilt), np.cos(tilt)]])
    ring, ring_v = ring @ rot.T + np.asarray(shift), ring_v @ rot.T
    pos = np.concatenate([np.zeros((len(t), 1, 3)), ring], axis=1) + 7e6 * np.array([1, 0, 0])
    vel = np.concatenate([np.zeros((len(t), 1, 3)), ring_v], axis=1)
    tension = np.ones((len(t), n))
    if slack_window is not None:
        tension[(t >= slack_window[0]) & (t < slack_window[1]), 3] = 0.0
    res = Results.from_arrays(
        t,
        {
            "position": (pos, "m", "", ("time", "node", "xyz")),
            "velocity": (vel, "m/s", "", ("time", "node", "xyz")),
            "tension": (tension, "N", "", ("time", "segment")),
        },
    )
    masses = np.concatenate([[100.0], np.full(n, 2.0)])
    return res, masses


def test_rigid_flat_ring_is_stable_with_exact_metrics():
    """A ring centred on its hub spinning rigidly: no offset, flat, the spin rate exact."""
    res, masses = spinning_ring()
    st = web_stability(res, masses, hub=0, areas=np.full(12, 1e-6))
    assert st.stable and st.reason == "all criteria met"
    np.testing.assert_allclose(st.spin_rate, OMEGA, rtol=1e-9)
    assert np.max(st.com_offset_in_plane) < 1e-6 and np.max(st.flatness) < 1e-6
    assert np.all(st.slack_fraction == 0.0)
    np.testing.assert_allclose(st.peak_stress, 1e6)
    assert st.size == pytest.approx(10.0)


def test_tilted_ring_is_still_flat():
    """The plane is fitted, not assumed: a ring tilted 30 deg is flat with its rate."""
    res, masses = spinning_ring(tilt=np.radians(30.0))
    st = web_stability(res, masses, hub=0)
    assert np.max(st.flatness) < 1e-6
    np.testing.assert_allclose(st.spin_rate, OMEGA, rtol=1e-9)


def test_offsets_split_into_plane_and_normal_and_fail_the_verdict():
    """A ring shifted 2 m in plane and 1.5 m along the normal off its hub: the metrics
    give both, and 2 m > 0.1 x size (about 1.2 m) makes it unstable."""
    res, masses = spinning_ring(shift=(2.0, 0.0, 1.5))
    st = web_stability(res, masses, hub=0)
    np.testing.assert_allclose(st.com_offset_in_plane, 2.0, atol=1e-6)
    np.testing.assert_allclose(st.com_offset_normal, 1.5, atol=1e-6)
    assert not st.stable and "in-plane CoM offset" in st.reason
    assert "normal CoM offset" in st.reason


def test_long_slack_fails_the_verdict_short_slack_does_not():
    """A thread slack for 1 s passes (a quarter spin period is 3.1 s); slack for 5 s fails."""
    period = 2 * np.pi / OMEGA
    short, masses = spinning_ring(slack_window=(2.0, 3.0))
    longer, _ = spinning_ring(slack_window=(2.0, 7.0))
    assert web_stability(short, masses, hub=0).stable
    st = web_stability(longer, masses, hub=0)
    assert not st.stable and "slack" in st.reason
    assert st.longest_slack == pytest.approx(5.0, abs=period / 100 + 1e-9)
    assert st.as_results()["slack_fraction"].values.max() == pytest.approx(1 / 12)


def test_threads_slack_from_the_start_can_be_left_out_of_the_slack_rule():
    """A thread slack at t = 0 (a triangular mesh's equilibrium) and for the whole run fails
    the default rule, and passes with taut_at_start_only; the slack fraction still counts it."""
    always, masses = spinning_ring(slack_window=(0.0, 1e9))
    assert not web_stability(always, masses, hub=0).stable
    st = web_stability(always, masses, hub=0, taut_at_start_only=True)
    assert st.stable and "taut at t = 0" in st.rule
    assert st.slack_fraction.max() == pytest.approx(1 / 12)
    late, _ = spinning_ring(slack_window=(2.0, 7.0))  # taut at t = 0, then slack for 5 s
    assert not web_stability(late, masses, hub=0, taut_at_start_only=True).stable


def test_bad_arguments_are_named():
    """Wrong mass shapes and hub indices get errors naming the argument."""
    res, masses = spinning_ring()
    with pytest.raises(InputError, match="'masses'"):
        web_stability(res, masses[:-1], hub=0)
    with pytest.raises(InputError, match="'hub'"):
        web_stability(res, masses, hub=99)
