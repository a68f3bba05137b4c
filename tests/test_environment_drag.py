"""Drag forces: the relative wind, compact bodies, cross-flow on segments, spreading to nodes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from webmbs.environment.drag import compact_drag, relative_wind, segment_drag, spread_to_nodes
from webmbs.errors import InputError
from webmbs.orbits.constants import OMEGA_EARTH, R_EARTH


def test_relative_wind_at_rest_with_the_earth_is_zero():
    angle = np.radians([0.0, 90.0, 200.0])
    r = R_EARTH * np.stack([np.cos(angle), np.sin(angle), np.zeros(3)], axis=1)
    v = OMEGA_EARTH * np.stack([-r[:, 1], r[:, 0], np.zeros(3)], axis=1)  # omega e_z x r
    assert np.allclose(relative_wind(r, v, OMEGA_EARTH), 0.0, rtol=0, atol=1e-12)


def test_relative_wind_of_a_prograde_orbit():
    r = np.array([[7e6, 0.0, 0.0], [0.0, 0.0, 7e6]])
    v = np.array([[0.0, 7.5e3, 0.0], [0.0, 7.5e3, 0.0]])
    wind = relative_wind(r, v, OMEGA_EARTH)
    assert wind[0].tolist() == pytest.approx([0.0, 7.5e3 - OMEGA_EARTH * 7e6, 0.0])
    assert wind[1].tolist() == [0.0, 7.5e3, 0.0]  # over the pole the air does not move
    assert np.array_equal(v, [[0.0, 7.5e3, 0.0], [0.0, 7.5e3, 0.0]])  # input untouched


def test_compact_drag_magnitude_and_direction():
    rho = np.array([1e-11, 2e-11])
    v_rel = np.array([[7.5e3, 0.0, 0.0], [0.0, -3e3, 4e3]])
    cd_area = np.array([2.2 * 1.0, 2.2 * 0.5])
    force = compact_drag(rho, v_rel, cd_area)
    speed = np.linalg.norm(v_rel, axis=1)
    assert np.allclose(np.linalg.norm(force, axis=1), 0.5 * rho * cd_area * speed**2, rtol=1e-14)
    unit_force = force / np.linalg.norm(force, axis=1)[:, None]
    assert np.allclose(unit_force, -v_rel / speed[:, None], rtol=1e-14)
    assert np.allclose(compact_drag(1e-11, v_rel, 2.2), compact_drag([1e-11] * 2, v_rel, [2.2] * 2))


def test_segment_along_the_wind_has_no_force():
    force = segment_drag([1e-11], [[7.5e3, 0.0, 0.0]], [[-10.0, 0.0, 0.0]], [1e-3], 2.2)
    assert np.all(force == 0.0)


def test_segment_across_the_wind_has_the_full_force():
    rho, v, d, length, cd = 1e-11, 7.5e3, 1e-3, 10.0, 2.2
    force = segment_drag([rho], [[v, 0.0, 0.0]], [[0.0, 0.0, length]], [d], cd)
    assert force[0].tolist() == pytest.approx([-0.5 * rho * cd * d * length * v**2, 0.0, 0.0])


@pytest.mark.parametrize("angle_deg", [10.0, 30.0, 45.0, 60.0, 80.0])
def test_oblique_segment_scales_with_sin_squared(angle_deg):
    """At an angle alpha to the wind the normal wind is v sin(alpha): |F| = F_perp sin^2."""
    rho, v, d, length, cd = 1e-11, 7.5e3, 1e-3, 10.0, 2.2
    alpha = math.radians(angle_deg)
    chord = length * np.array([[math.cos(alpha), math.sin(alpha), 0.0]])
    force = segment_drag([rho], [[v, 0.0, 0.0]], chord, [d], [cd])[0]
    full = 0.5 * rho * cd * d * length * v**2
    assert np.linalg.norm(force) == pytest.approx(full * math.sin(alpha) ** 2, rel=1e-13)
    assert np.dot(force, chord[0]) == pytest.approx(0.0, abs=1e-12 * full * length)
    assert force[0] < 0  # against the wind's normal part


def test_zero_length_segment_has_no_force_and_no_nan():
    force = segment_drag(
        [1e-11, 1e-11], [[7.5e3, 0, 0], [7.5e3, 0, 0]], [[0, 0, 0], [0, 1, 0]], [1e-3] * 2, 2.2
    )
    assert np.all(np.isfinite(force))
    assert np.all(force[0] == 0.0) and force[1, 0] < 0


def test_spreading_conserves_the_total_force_and_halves():
    rng = np.random.default_rng(5)
    segments = np.array([[0, 1], [1, 2], [2, 3], [1, 4], [4, 0]])
    forces = rng.normal(size=(5, 3))
    nodal = spread_to_nodes(forces, segments, 6)
    assert nodal.shape == (6, 3)
    assert np.allclose(nodal.sum(axis=0), forces.sum(axis=0), rtol=1e-14, atol=1e-15)
    assert np.allclose(nodal[3], 0.5 * forces[2]) and np.all(nodal[5] == 0.0)
    assert np.allclose(nodal[1], 0.5 * (forces[0] + forces[1] + forces[3]))


def test_spreading_nothing():
    assert spread_to_nodes(np.zeros((0, 3)), np.zeros((0, 2), dtype=int), 3).shape == (3, 3)
    assert np.all(spread_to_nodes(np.zeros((0, 3)), [], 2) == 0.0)


def test_bad_shapes():
    with pytest.raises(InputError, match=r"'v' must be a \(1, 3\) array"):
        relative_wind(np.zeros((1, 3)), np.zeros((2, 3)), OMEGA_EARTH)
    with pytest.raises(InputError, match=r"'rho' must be a number or a \(2,\) array"):
        compact_drag(np.ones(3), np.ones((2, 3)), 1.0)
    with pytest.raises(InputError, match=r"'chord' must be a \(1, 3\) array"):
        segment_drag([1.0], [[1.0, 0, 0]], [1.0, 0, 0], [1.0], 1.0)
    with pytest.raises(InputError, match="'segments' must hold node indices in"):
        spread_to_nodes(np.zeros((1, 3)), np.array([[0, 3]]), 3)
    with pytest.raises(InputError, match="'segments' must be a"):
        spread_to_nodes(np.zeros((1, 3)), np.array([[0.0, 1.0]]), 3)
