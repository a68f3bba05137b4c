"""Reeled tethers: records, bad input, and short runs of the length drives in Exudyn."""

from __future__ import annotations

import numpy as np
import pytest

import webmbs as wm
from webmbs import analytic
from webmbs.errors import InputError, SimulationError
from webmbs.model.network import LengthDrive
from webmbs.units import km

ORBIT = wm.Orbit.circular(altitude=400 * km)


def dumbbell(
    reel: wm.Reel,
    *,
    length: float = 5 * km,
    mass_per_length: float = 0.0,
    n_segments: int = 1,
    psi: float = 0.0,
) -> wm.TetherSystem:
    tether = wm.Tether(
        length=length,
        axial_stiffness=2e4,
        mass_per_length=mass_per_length,
        n_segments=n_segments,
        damping_ratio=0.1,
    )
    return wm.TetherSystem(
        ORBIT, tether, wm.PointMass(200.0), wm.PointMass(20.0), wm.Attitude(psi=psi), reel=reel
    )


# records ------------------------------------------------------------------------------
def test_reel_needs_exactly_one_of_profile_and_drum():
    """A reel is either prescribed or a state, never both or neither."""
    drum = wm.ReelDrum(0.1, 0.1, wm.ViscousBrake(1.0))
    with pytest.raises(InputError, match="exactly one of 'profile'"):
        wm.Reel(100.0)
    with pytest.raises(InputError, match="exactly one of 'profile'"):
        wm.Reel(100.0, profile=wm.ConstantRate(100.0, 1.0), drum=drum)


def test_profile_must_start_at_the_initial_length():
    """The profile's l(0) and the reel's initial length must agree."""
    with pytest.raises(InputError, match="length at t = 0 must equal 'initial_length'"):
        wm.Reel(100.0, profile=wm.ConstantRate(120.0, 1.0))


def test_negative_lengths_are_refused():
    """Negative or zero lengths get errors that name the argument."""
    with pytest.raises(InputError, match="'length_end' must be > 0"):
        wm.QuinticLength(100.0, -5.0, 0.0, 10.0)
    with pytest.raises(InputError, match="'initial_length' must be > 0"):
        wm.Reel(-1.0, profile=wm.ConstantRate(1.0, 0.0))
    with pytest.raises(InputError, match="'min_length' must be <= initial_length"):
        wm.Reel(100.0, profile=wm.ConstantRate(100.0, 1.0), min_length=200.0)


def test_free_length_cannot_exceed_the_cable():
    """A reel cannot start with more free tether than the whole cable."""
    with pytest.raises(InputError, match="'initial_length' must be <= the tether's length"):
        dumbbell(wm.Reel(6 * km, profile=wm.ConstantRate(6 * km, 0.0)))


def test_length_function_differentiates_by_central_differences():
    """Missing derivatives of a user profile come from central differences (O(dt^2))."""
    prof = wm.LengthFunction(lambda t: 100.0 + 2.0 * np.asarray(t) ** 2)
    assert prof.rate(3.0) == pytest.approx(12.0, rel=1e-9)
    assert prof.acceleration(3.0) == pytest.approx(4.0, rel=1e-6)


def test_drive_mass_slopes_sum_to_zero():
    """Paying out moves mass from the reel to the chain: the slopes sum to zero."""
    drive = LengthDrive(
        "t",
        (0, 1, 2, 3),
        (0, 1, 2),
        (0.0,) * 3,
        0.01,
        1e4,
        0.0,
        10.0,
        5.0,
        0.0,
        1.0,
        profile=wm.ConstantRate(5.0, 0.0),
    )
    slope = drive.mass_slope()
    assert slope.sum() == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(slope, [0.01 / 6 - 0.01, 0.01 / 3, 0.01 / 3, 0.01 / 6])


def test_network_puts_the_stored_cable_on_end_a():
    """Node masses at t = 0: the stored cable rides on end A, the free part is lumped."""
    system = dumbbell(
        wm.Reel(1 * km, profile=wm.ConstantRate(1 * km, 1.0)), mass_per_length=1e-3, n_segments=4
    )
    net = system.network()
    assert net.masses[0] == pytest.approx(200.0 + 1e-3 * 4000.0 + 1e-3 * 125.0)
    assert net.masses[2] == pytest.approx(1e-3 * 250.0)
    assert net.total_mass == pytest.approx(system.total_mass)
    np.testing.assert_allclose(net.rest_lengths, 250.0)


# runs ---------------------------------------------------------------------------------
def test_free_length_follows_the_profile_and_mass_is_kept():
    """The engine's rest lengths follow the profile exactly at the samples; the spans
    follow them to the strain (an exponential payout the gravity gradient keeps taut; a
    fast profile would leave the daughter behind and the chain slack, as it should); the
    total mass read back from Exudyn is constant."""
    profile = wm.ExponentialLength(length0=500.0, c=0.5, n=ORBIT.mean_motion)
    system = dumbbell(wm.Reel(500.0, profile=profile), mass_per_length=2e-3, n_segments=3)
    res = wm.Simulation(system, frame="orbital").run(duration=500.0)
    np.testing.assert_allclose(res["free_length"].values, profile.length(res.time), rtol=1e-12)
    # spans exceed the rest lengths only by the (small) strain of a taut tether
    np.testing.assert_allclose(res["length"].values, res["free_length"].values, rtol=1e-3)
    mass = res["total_mass"].values
    assert np.ptp(mass) <= 1e-13 * mass[0]
    assert res["stored_length"].values[-1] == pytest.approx(5 * km - profile.length(res.time[-1]))
    assert np.all(res["tension"].values >= 0.0)


def test_orbital_and_inertial_frames_agree_while_deploying():
    """The same deployment in the two exact frames gives the same angle (same physics)."""
    n = ORBIT.mean_motion
    profile = wm.ExponentialLength(length0=200.0, c=0.5, n=n)
    system = dumbbell(wm.Reel(200.0, profile=profile))
    solver = wm.SolverSettings(method="RK44", step=0.1, output_interval=10.0)
    psi = [
        wm.Simulation(system, frame=f, solver=solver).run(duration=600.0)["psi"].values
        for f in ("orbital", "inertial")
    ]
    # The same RK44 steps in both frames: they differ by round-off (halving the step leaves
    # the difference at 1.2 times, not 1/16). Relative to its scale: the inertial
    # coordinates (R = 6.8e6 m) are rounded by eps R each step, an angle of eps R / L0 on
    # the 200 m tether; over N = 6000 steps at most N eps R / L0 = 4.5e-8 rad (measured:
    # docs/design/tethers.md).
    n_steps = round(600.0 / solver.step)
    scale = ORBIT.semi_major_axis / 200.0  # R / L0, rad per relative rounding of R
    np.testing.assert_allclose(psi[0], psi[1], rtol=0, atol=n_steps * np.finfo(float).eps * scale)


def test_deployment_against_the_lagrangian_reference():
    """A short exponential deployment follows the variable-length Lagrangian (Hill frame)."""
    n = ORBIT.mean_motion
    profile = wm.ExponentialLength(length0=200.0, c=0.25, n=n)
    res = wm.Simulation(dumbbell(wm.Reel(200.0, profile=profile)), frame="hill").run(orbits=0.2)
    ref = analytic.integrate_deployment(n, 0.0, 0.0, res.time, length=profile)
    steady = abs(analytic.exponential_deployment_angle(0.25))
    # generalised-alpha at T/10000 and a stiff massless tether: 1e-3 of the steady angle is
    # 20 times what it gives (docs/design/tethers.md)
    assert np.max(np.abs(res["psi"].values - ref["psi"].values)) < 1e-3 * steady


def test_retrieval_below_min_length_stops_with_partial_results():
    """Reeling in past the reel's min_length stops the run with a clear message and keeps
    the samples computed so far."""
    profile = wm.ConstantRate(500.0, -2.0)  # would reach zero length at t = 250 s
    system = dumbbell(wm.Reel(500.0, profile=profile, min_length=100.0))
    with pytest.raises(SimulationError, match="below min_length") as info:
        wm.Simulation(system, frame="orbital").run(duration=400.0)
    partial = info.value.partial
    assert 150.0 < partial.time[-1] <= 200.0
    assert partial["free_length"].values[-1] >= 100.0


def test_profile_that_goes_below_zero_stops_before_it():
    """A user profile that reaches zero length is stopped at min_length, not run into."""
    profile = wm.LengthFunction(lambda t: 300.0 - 3.0 * np.asarray(t), lambda t: -3.0 + 0 * t)
    system = dumbbell(wm.Reel(300.0, profile=profile))
    res = wm.Simulation(system, frame="orbital").run(duration=200.0, raise_on_failure=False)
    assert not res.complete and "min_length" in res.status
    assert res["free_length"].values.min() > 0.0


def test_deployment_past_the_stored_length_stops():
    """Paying out more cable than the reel holds stops the run and keeps what it had."""
    profile = wm.ConstantRate(4.9 * km, 5.0)
    system = dumbbell(wm.Reel(4.9 * km, profile=profile))
    res = wm.Simulation(system, frame="orbital").run(duration=60.0, raise_on_failure=False)
    assert "past the stored tether length" in res.status
    assert 10.0 < res.time[-1] <= 20.0


def test_braked_drum_slows_the_payout():
    """A drum with a viscous brake slows the ejected daughter; the reel force is the
    brake's; the length is a state (it grows, decelerating)."""
    drum = wm.ReelDrum(0.05, 0.1, wm.ViscousBrake(coefficient=0.5))
    system = dumbbell(wm.Reel(100.0, drum=drum, initial_rate=2.0, min_length=100.0))
    res = wm.Simulation(system, frame="orbital").run(duration=30.0)
    rate = res["free_length_rate"].values
    assert rate[-1] < 0.8 * rate[0]
    assert np.all(np.diff(res["free_length"].values) > 0.0)
    np.testing.assert_allclose(res["reel_force"].values, 0.5 * rate, rtol=1e-12)


def test_tension_command_reels_in():
    """A reel motor holding more tension than the tether carries winds it in."""
    drum = wm.ReelDrum(0.05, 0.1, wm.TensionCommand(tension=0.5, damping=2.0))
    system = dumbbell(wm.Reel(1 * km, drum=drum, min_length=500.0))
    res = wm.Simulation(system, frame="orbital").run(duration=60.0)
    assert res["free_length"].values[-1] < 1 * km - 1.0
    assert res["free_length_rate"].values[-1] < 0.0
