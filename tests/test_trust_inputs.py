"""Inputs that were accepted without a word, or raised raw exceptions (issue 16, section 3):
each is refused naming the argument, or warned about with the limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

import webmbs as wm
from webmbs.model.robots import Robot, with_robots
from webmbs.orbits.constants import CentralBody
from webmbs.units import km
from webmbs.web import centrifugal_equilibrium, square_web

WEAK = CentralBody("weak", mu=wm.MU_EARTH * 1e-8, radius=1000.0)
ORBIT = wm.Orbit(7e6, 0.0, 0.0, 0.0, 0.0, 0.0, body=WEAK)


def _chain() -> wm.TetherSystem:
    """A straight 20 m chain of two 10 m segments (nodes 0, 1, 2)."""
    return wm.TetherSystem(
        ORBIT,
        wm.Tether(20.0, 1e5, 0.5, n_segments=2, damping_ratio=0.1),
        wm.PointMass(10.0),
        wm.PointMass(10.0),
    )


def _robot_run(speed: float) -> wm.Results:
    solver = wm.SolverSettings(method="RK44", step=0.01, output_interval=0.5)
    system = with_robots(_chain(), [Robot("r", 1.0, (0, 1, 2), speed=speed)])
    return wm.Simulation(system, frame="inertial", solver=solver).run(duration=1.0)


def test_robot_faster_than_a_segment_a_step_is_refused():
    """1e3 m/s on 10 m segments at h = 0.01 s is a segment a step: refused naming
    'speed' and the limit (10 m / 0.01 s = 1000 m/s is the edge)."""
    with pytest.raises(wm.InputError, match=r"'speed' must let the step resolve .*<= 1000 m/s"):
        _robot_run(2e3)


def test_robot_crossing_a_segment_in_few_steps_warns():
    with pytest.warns(wm.AccuracyWarning, match="crosses its shortest segment"):
        res = _robot_run(400.0)
    assert any("robot 'r'" in w for w in res.metadata["warnings"])


@pytest.mark.parametrize("end", [3.0, None, math.nan, "end_c"])
def test_release_end_is_checked_at_construction(end):
    with pytest.raises(wm.InputError, match="'end' must be one of"):
        wm.Release(end, time=1.0)


def test_eclipse_epoch_far_from_j2000_is_refused():
    """1e300 d overflowed the precession's cubic (OverflowError)."""
    with pytest.raises(wm.InputError, match="'epoch' must be in"):
        wm.Eclipse.at(1e300)


def test_huge_spin_rate_is_refused_by_name():
    """omega = 1e300 rad/s overflowed omega^2 (OverflowError)."""
    web = square_web(100.0, 2, material="kevlar", thread_diameter=1e-3)
    with pytest.raises(wm.InputError, match=r"'omega' must be <= 1e\+100"):
        centrifugal_equilibrium(web, 1e300)


def test_simulation_flags_must_be_booleans():
    with pytest.raises(wm.InputError, match="'break_overloaded'"):
        wm.Simulation(_chain(), break_overloaded=math.nan)


def _reel_system(profile) -> wm.TetherSystem:
    tether = wm.Tether(length=5 * km, axial_stiffness=2e4, mass_per_length=0.0)
    return wm.TetherSystem(
        wm.Orbit.circular(altitude=400 * km),
        tether,
        wm.PointMass(200.0),
        wm.PointMass(20.0),
        reel=wm.Reel(1 * km, profile=profile, min_length=500.0),
    )


def test_user_functions_failing_while_a_model_is_built_are_named():
    """A rate function that raises at t = 0 escaped as a raw ZeroDivisionError."""
    bad_rate = wm.LengthFunction(lambda t: 1e3 + 0.5 * np.asarray(t), lambda t: 1 / 0)
    with pytest.raises(wm.InputError, match=r"the profile's rate\(0\) raised ZeroDivisionError"):
        _reel_system(bad_rate).network()


class _StringBrake:
    def force(self, t, length, rate, tension):
        return "brake"


def test_reel_law_of_the_wrong_kind_is_named_when_built():
    tether = wm.Tether(length=5 * km, axial_stiffness=2e4, mass_per_length=0.0)
    drum = wm.ReelDrum(0.05, 0.1, _StringBrake())
    system = wm.TetherSystem(
        wm.Orbit.circular(altitude=400 * km),
        tether,
        wm.PointMass(200.0),
        wm.PointMass(20.0),
        reel=wm.Reel(1 * km, drum=drum, initial_rate=1.0, min_length=500.0),
    )
    with pytest.raises(wm.InputError, match="reel law's force"):
        wm.Simulation(system)


def test_raising_progress_callback_is_named():
    system = _reel_system(wm.ConstantRate(1 * km, 0.5))
    with pytest.raises(wm.SimulationError, match="the progress callback failed") as err:
        wm.Simulation(system).run(duration=60.0, progress=lambda t, d: 1 / 0)
    assert isinstance(err.value.__cause__, ZeroDivisionError)


def test_a_run_too_long_to_store_is_refused_before_it_starts():
    """run(1e12) built a chunk list of 3.6e10 entries (MemoryError after seconds); the
    samples are now counted, not listed, and the refusal names both knobs."""
    system = wm.TetherSystem(
        wm.Orbit.circular(altitude=400 * km),
        wm.Tether(length=2 * km, axial_stiffness=1e6, mass_per_length=0.0),
        wm.PointMass(500.0),
        wm.PointMass(500.0),
    )
    with pytest.raises(wm.InputError, match=r"'output_interval'.*3.58e\+10 samples.*'duration'"):
        wm.Simulation(system).run(duration=1e12)


def test_web_sizes_and_spin_rates_beyond_any_orbit_are_refused():
    """1e300 m positions made infinite rest lengths; 1e300 rad/s an overflowing spin; an
    overflowing tie area was blamed on 'thread_diameter'."""
    from webmbs.web import WebSystem, triangular_web, web_from_graph

    with pytest.raises(wm.InputError, match="'positions' must lie within"):
        web_from_graph(
            [(0, 0), (1e300, 0), (0, 1e300)],
            [(0, 1), (0, 2)],
            material="kevlar",
            thread_diameter=1e-3,
        )
    with pytest.raises(wm.InputError, match="'side' must be <="):
        square_web(1e300, 2, material="kevlar", thread_diameter=1e-3)
    with pytest.raises(wm.InputError, match="'tie_diameter'"):
        triangular_web(10.0, 2, material="kevlar", thread_diameter=1e-3, tie_diameter=1e300)
    web = square_web(10.0, 2, material="kevlar", thread_diameter=1e-3)
    with pytest.raises(wm.InputError, match="'spin_rate' must be within"):
        WebSystem(wm.Orbit.circular(altitude=400 * km), web, 1e300)


def test_default_solver_refuses_an_unbound_eccentricity():
    with pytest.raises(wm.InputError, match="'eccentricity'"):
        wm.default_solver(1.0, 5500.0, "orbital", eccentricity=1e300)


def test_co_rotation_far_from_the_structure_is_refused():
    """Co-rotating at 1e6 rad/s diverged with a stretched segment; the guard names the knob."""
    system = wm.TetherSystem(
        wm.Orbit.circular(altitude=400 * km),
        wm.Tether(length=2 * km, axial_stiffness=1e6, mass_per_length=0.0),
        wm.PointMass(500.0),
        wm.PointMass(500.0),
    )
    solver = wm.SolverSettings(
        method="GeneralizedAlpha", step=0.5, output_interval=5.0, co_rotation_rate=1e6
    )
    with pytest.raises(wm.InputError, match="'co_rotation_rate' 1e\\+06 rad/s turns"):
        wm.Simulation(system, solver=solver).run(duration=10.0)
