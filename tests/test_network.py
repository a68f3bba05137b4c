"""Discretisation: the network puts the centre of mass exactly on the orbit, conserves mass,
and starts a hanging tether at the stretch of its quasi-static tension."""

from __future__ import annotations

import numpy as np
import pytest

import webmbs as wm
from webmbs import analytic
from webmbs.units import deg, km


def _massive(orbit, n_segments=6, attitude=None):
    return wm.TetherSystem(
        orbit=orbit,
        tether=wm.Tether(
            length=2 * km, axial_stiffness=2e4, mass_per_length=5e-3, n_segments=n_segments
        ),
        end_a=wm.PointMass(40.0, "a"),
        end_b=wm.PointMass(10.0, "b"),
        attitude=attitude or wm.Attitude(psi=20 * deg, alpha=5 * deg, psi_rate=1e-4),
    )


def test_centre_of_mass_is_on_the_orbit(orbit):
    """The mass-weighted node state equals the orbit's state to round-off."""
    net = _massive(orbit).network()
    r, v = orbit.state()
    m = net.masses
    assert np.allclose(m @ net.positions / m.sum(), r, rtol=0, atol=1e-7)
    assert np.allclose(m @ net.velocities / m.sum(), v, rtol=0, atol=1e-10)
    assert net.total_mass == pytest.approx(50.0 + 10.0, rel=1e-14)


def test_initial_direction_matches_attitude(orbit):
    """End B sits at (psi, alpha) from end A in the LVLH frame of the orbit."""
    net = _massive(orbit).network()
    u = net.positions[-1] - net.positions[0]
    u_lvlh = orbit.lvlh_basis().T @ (u / np.linalg.norm(u))
    assert np.arctan2(u_lvlh[1], u_lvlh[0]) == pytest.approx(20 * deg, abs=1e-12)
    assert np.arcsin(u_lvlh[2]) == pytest.approx(5 * deg, abs=1e-12)


def test_hanging_prestretch_tension_equals_the_dumbbell_formula(orbit):
    """A hanging massless dumbbell starts stretched by T / k with T = 3 n^2 L m1 m2/(m1+m2)."""
    system = wm.TetherSystem(
        orbit=orbit,
        tether=wm.Tether(length=1 * km, axial_stiffness=1e4, mass_per_length=0.0),
        end_a=wm.PointMass(300.0),
        end_b=wm.PointMass(100.0),
    )
    net = system.network()
    length = np.linalg.norm(net.positions[1] - net.positions[0])
    tension = (length - 1 * km) * net.stiffness[0]
    n = orbit.mean_motion
    # Same linear field on both sides; the only difference is reading the 2.9 cm stretch
    # back from 6.8e6 m coordinates (round-off 1e-9 m, i.e. 3e-8 of the stretch).
    assert tension == pytest.approx(analytic.hanging_tension(n, length, 300.0, 100.0), rel=1e-6)


def test_no_prestretch_starts_at_rest_length(orbit):
    """prestretch=False gives segments exactly at their rest length."""
    net = _massive(orbit, attitude=wm.Attitude(prestretch=False)).network()
    lengths = np.linalg.norm(np.diff(net.positions, axis=0), axis=1)
    assert np.allclose(lengths, net.rest_lengths, rtol=1e-12)


def test_highest_frequency_bounds_the_dumbbell_mode(orbit):
    """The Gershgorin estimate is >= the exact axial frequency sqrt(k/m_red)."""
    system = wm.TetherSystem(
        orbit, wm.Tether(100.0, 1e4, 0.0), wm.PointMass(3.0), wm.PointMass(1.0)
    )
    net = system.network()
    exact = np.sqrt(net.stiffness[0] * (1 / 3.0 + 1 / 1.0))
    assert exact <= net.highest_axial_frequency() <= np.sqrt(2) * exact


def test_tether_below_the_surface_is_refused():
    """A hanging tether whose lower end would start inside the Earth is an input error."""
    orbit = wm.Orbit.circular(altitude=200 * km)
    system = wm.TetherSystem(
        orbit, wm.Tether(600 * km, 1e6, 0.0), wm.PointMass(1.0), wm.PointMass(1.0)
    )
    with pytest.raises(wm.InputError, match="below the surface of Earth"):
        system.network()
