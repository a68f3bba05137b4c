"""Frame transformations are exact inverses, and the orbital frame's reference point moves
on the reference circle."""

from __future__ import annotations

import numpy as np

from webmbs.orbits.frames import OrbitalFrame


def test_orbital_frame_round_trip(orbit):
    """from_inertial then to_inertial returns the same states at any time."""
    r0, v0 = orbit.state()
    frame = OrbitalFrame.for_state(r0, v0, orbit.mu)
    rng = np.random.default_rng(1)
    r = r0 + rng.normal(scale=1e3, size=(5, 3))
    v = v0 + rng.normal(scale=1.0, size=(5, 3))
    for t in (0.0, 1234.5):
        q, qd = frame.from_inertial(t, r, v)
        r2, v2 = frame.to_inertial(np.array([t]), q[None], qd[None])
        assert np.allclose(r2[0], r, rtol=0, atol=1e-6)
        assert np.allclose(v2[0], v, rtol=0, atol=1e-9)


def test_reference_point_follows_the_circular_orbit(orbit):
    """The frame origin (q = 0) at rest in the frame is the Keplerian circular motion."""
    r0, v0 = orbit.state()
    frame = OrbitalFrame.for_state(r0, v0, orbit.mu)
    t = np.array([0.0, 0.25 * orbit.period, 1000.0])
    r, v = frame.to_inertial(t, np.zeros((3, 1, 3)), np.zeros((3, 1, 3)))
    expected_r, expected_v = orbit.state_at(t)
    assert np.allclose(r[:, 0], expected_r, rtol=0, atol=1e-5)
    assert np.allclose(v[:, 0], expected_v, rtol=0, atol=1e-8)
