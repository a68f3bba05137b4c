"""The inputs issue 16 lists as raw tracebacks or silently accepted, each refused (or clamped
with a webmbs warning) by name."""

from __future__ import annotations

import re
import time

import pytest

import webmbs as wm
from webmbs.errors import WebmbsWarning
from webmbs.model.robots import Robot
from webmbs.solver import usable_cores
from webmbs.web import square_web


def _system(length: float = 10e3, **attitude: float) -> wm.TetherSystem:
    return wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400e3),
        tether=wm.Tether.from_material(wm.material("dyneema"), length, diameter=1e-3),
        end_a=wm.PointMass(500.0, "a"),
        end_b=wm.PointMass(500.0, "b"),
        attitude=wm.Attitude(**attitude),
    )


def test_a_spin_the_tether_cannot_start_at_names_psi_rate_and_a_rate_that_works():
    with pytest.raises(
        wm.InputError, match=r"'psi_rate' 100.0 rad/s .* to ([0-9.e-]+) rad/s"
    ) as info:
        wm.Simulation(_system(psi_rate=100.0))
    assert "radius" not in str(info.value)
    top = float(re.search(r"from about \S+ to ([0-9.e-]+) rad/s", str(info.value)).group(1))
    assert 0.0 < top < 100.0
    wm.Simulation(_system(psi_rate=0.9 * top))  # a rate inside the range builds


def test_a_tether_of_a_million_km_names_length():
    with pytest.raises(wm.InputError, match=r"'length' 1000000000.0 m"):
        wm.Simulation(_system(length=1e9))


def test_a_tether_through_the_earth_names_length():
    stiff = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400e3),
        tether=wm.Tether(2e7, 1e12, 1e-3),
        end_a=wm.PointMass(500.0, "a"),
        end_b=wm.PointMass(500.0, "b"),
        attitude=wm.Attitude(prestretch=False),
    )
    with pytest.raises(wm.InputError, match=r"'length' 20000000.0 m puts the tether below"):
        stiff.network()


@pytest.mark.parametrize("n", [10**7, 10**12])
def test_millions_of_segments_are_refused_before_allocating(n):
    start = time.perf_counter()
    with pytest.raises(wm.InputError, match=r"'n_segments' must be <= \d+ on this machine"):
        wm.Tether(10e3, 1e5, 1e-3, n_segments=n)
    assert time.perf_counter() - start < 1.0


def test_square_web_of_ten_thousand_divisions_is_refused_at_once():
    start = time.perf_counter()
    with pytest.raises(wm.InputError, match=r"'divisions' must be <= \d+ on this machine"):
        square_web(10.0, 10**4, material="dyneema", thread_diameter=1e-3)
    assert time.perf_counter() - start < 1.0


def test_threads_beyond_the_cores_are_clamped_with_a_webmbs_warning():
    with pytest.warns(WebmbsWarning, match=r"'threads' = 1000 is more than the \d+ cores"):
        solver = wm.SolverSettings(threads=1000)
    assert solver.threads == usable_cores()
    assert wm.SolverSettings(threads=1).threads == 1


def test_a_robot_path_given_as_a_string_is_refused():
    with pytest.raises(wm.InputError, match=r"'path' must be a sequence of node indices"):
        Robot("r0", 1.0, "01", 0.1)
