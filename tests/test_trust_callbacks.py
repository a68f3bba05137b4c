"""User callbacks that raise or return NaN stop the run with a SimulationError naming the
callback and the time, chained to the original exception, keeping what was computed
(issue 16, section 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import webmbs as wm
from webmbs.model.bodies import RigidBody
from webmbs.model.mmet import MMET, MotorDrive
from webmbs.units import deg, km

ORBIT = wm.Orbit.circular(altitude=400 * km)
T_FAIL = 20.0  # [s] when the failing callbacks start failing


def _tether_system(**kw) -> wm.TetherSystem:
    tether = wm.Tether(
        length=5 * km, axial_stiffness=2e4, mass_per_length=1e-3, n_segments=2, damping_ratio=0.1
    )
    return wm.TetherSystem(
        ORBIT, tether, wm.PointMass(200.0), wm.PointMass(20.0), wm.Attitude(psi=5 * deg), **kw
    )


def _fails_after(value):
    def f(*args):
        t = args[0] if args and not isinstance(args[0], wm.EventState) else args[0].time
        if float(np.max(t)) > T_FAIL:
            return value() if callable(value) else value
        return 0.0

    return f


def _raise():
    return 1.0 / 0.0


def _run(system, frame="orbital", duration=60.0):
    # samples every 2.8 s, so some come before the failure
    return wm.Simulation(system, frame=frame, samples_per_orbit=2000).run(duration=duration)


def _check(err, name: str, cause_type: type) -> None:
    message = str(err.value)
    assert name in message, message
    assert "t = " in message
    assert isinstance(err.value.__cause__, cause_type), repr(err.value.__cause__)
    partial = err.value.partial
    assert partial is not None and not partial.complete
    assert len(partial.time) >= 2 and partial.time[-1] <= T_FAIL + 10.0
    assert np.all(np.isfinite(partial["psi"].values))


def test_nan_release_condition_stops_instead_of_firing():
    """bool(nan) is True: it fired a release at t = 0; now the run stops and names it."""
    system = _tether_system(releases=(wm.Release("end_b", when=lambda s: math.nan),))
    with pytest.raises(wm.SimulationError, match="release end_b condition") as err:
        _run(system)
    assert "nan" in str(err.value)
    assert err.value.partial is not None
    assert "release end_b" not in err.value.partial.metadata["cut_times_s"]


def test_raising_release_condition_is_chained():
    when = _fails_after(_raise)
    system = _tether_system(releases=(wm.Release("end_b", when=lambda s: when(s) > 1.0),))
    with pytest.raises(wm.SimulationError) as err:
        _run(system)
    _check(err, "release end_b condition", ZeroDivisionError)


def test_release_condition_must_return_a_truth_value():
    system = _tether_system(releases=(wm.Release("end_b", when=lambda s: "yes"),))
    with pytest.raises(wm.SimulationError, match="expected True or False"):
        _run(system)


@pytest.mark.parametrize("bad", [_raise, math.nan])
def test_failing_length_profile_stops_the_run(bad):
    """A raising profile said only "division by zero"; a NaN one reached Exudyn."""
    fail = _fails_after(bad)
    profile = wm.LengthFunction(
        lambda t: 5 * km - 0.5 * np.asarray(t) + fail(t), lambda t: -0.5 + 0 * np.asarray(t)
    )
    system = _tether_system(reel=wm.Reel(5 * km, profile=profile, min_length=1 * km))
    with pytest.raises(wm.SimulationError) as err:
        _run(system)
    cause = ZeroDivisionError if bad is _raise else wm.InputError
    _check(err, "length profile", cause)


class _NanBrake:
    def force(self, t, length, rate, tension):
        return math.nan if t > T_FAIL else 0.1 * rate


def test_nan_reel_law_stops_the_run():
    """A NaN drum law surfaced as Exudyn's "length = 0"; now it names the law."""
    drum = wm.ReelDrum(0.05, 0.1, _NanBrake())
    system = _tether_system(reel=wm.Reel(1 * km, drum=drum, initial_rate=1.0, min_length=500.0))
    with pytest.raises(wm.SimulationError) as err:
        _run(system)
    _check(err, "reel law", ValueError)


class _RaisingMotor:
    def torque(self, relative_speed):
        raise RuntimeError("motor controller fault")


def test_raising_motor_torque_is_wrapped():
    """A raising torque function escaped unwrapped; now it is a SimulationError."""
    system = MMET(
        orbit=ORBIT,
        facility=RigidBody.disc(1000.0, 2.0),
        tether=wm.Tether(length=1 * km, axial_stiffness=2e5, mass_per_length=2e-3, n_segments=2),
        payload_a=wm.PointMass(100.0, "A"),
        payload_b=wm.PointMass(100.0, "B"),
        hub_radius=2.0,
        drive=MotorDrive(_RaisingMotor(), counter_inertia=1e3),
    )
    with pytest.raises(wm.SimulationError, match="motor 0 torque") as err:
        _run(system, duration=10.0)
    assert isinstance(err.value.__cause__, RuntimeError)


def test_failure_is_an_error_even_without_raise_on_failure():
    """A broken callback is a bug in the model, not an outcome: it always raises."""
    system = _tether_system(releases=(wm.Release("end_b", when=lambda s: math.nan),))
    with pytest.raises(wm.SimulationError):
        wm.Simulation(system).run(duration=10.0, raise_on_failure=False)
