"""``complete`` means right, or it says why not (issue 16, section 2): the accuracy guard,
conservation drift, divergence between samples, interrupts and stalled runs."""

from __future__ import annotations

import importlib
import warnings
from types import SimpleNamespace

import numpy as np
import pytest

import webmbs as wm
from webmbs.cli.info import describe_file
from webmbs.units import deg, km

ORBIT = wm.Orbit.circular(altitude=400 * km)


def _dumbbell(length=2 * km, psi=10 * deg, releases=(), **attitude) -> wm.TetherSystem:
    return wm.TetherSystem(
        orbit=ORBIT,
        tether=wm.Tether(length=length, axial_stiffness=1e6, mass_per_length=0.0),
        end_a=wm.PointMass(500.0, "a"),
        end_b=wm.PointMass(500.0, "b"),
        attitude=wm.Attitude(psi=psi, **attitude),
        releases=releases,
    )


def test_coarse_implicit_step_is_refused_with_a_step_that_works():
    """Generalised-alpha at 500 s put psi 236 deg off with status complete: 5.5 steps per
    libration period (T / 2) is refused, and the step it suggests runs without warning."""
    solver = wm.SolverSettings(method="GeneralizedAlpha", step=500.0, output_interval=500.0)
    sim = wm.Simulation(_dumbbell(), solver=solver)
    with pytest.raises(wm.InputError, match=r"'step' must resolve the libration") as err:
        sim.run(orbits=1.0)
    suggested = float(str(err.value).rsplit("step <= ", 1)[1].split(" s")[0])
    good = wm.SolverSettings(method="GeneralizedAlpha", step=suggested, output_interval=500.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", wm.AccuracyWarning)
        res = wm.Simulation(_dumbbell(), solver=good).run(orbits=0.5)
    assert res.complete and res.metadata["warnings"] == []


def test_marginal_step_warns_and_the_warning_is_kept(tmp_path):
    """10 steps per libration period: a Python AccuracyWarning, metadata['warnings'], and
    ``webmbs info`` shows it with the drift."""
    period = ORBIT.period / 2.0
    solver = wm.SolverSettings(
        method="GeneralizedAlpha", step=period / 10, output_interval=period / 10
    )
    with pytest.warns(wm.AccuracyWarning, match="only 10 steps per period"):
        res = wm.Simulation(_dumbbell(), solver=solver).run(orbits=0.5)
    assert any("steps per period" in w for w in res.metadata["warnings"])
    path = res.save(tmp_path / "marginal.npz")
    described = describe_file(path)
    assert "warning: step = " in described and "conservation: jacobi drifts" in described


def test_unforced_run_reports_its_jacobi_drift():
    """The default run of an undamped dumbbell conserves E - n H_z to far below the bound."""
    res = wm.Simulation(_dumbbell()).run(orbits=1.0)
    drift = res.metadata["conservation"]
    assert drift["quantity"] == "jacobi"
    assert abs(drift["per_orbit"]) < 1e-3 * drift["bound"]
    assert res.metadata["warnings"] == []


def test_release_after_the_end_warns():
    system = _dumbbell(psi=0.0, releases=(wm.Release("end_b", time=1e9),))
    with pytest.warns(wm.AccuracyWarning, match="after the run's end"):
        res = wm.Simulation(system).run(duration=100.0)
    assert res.metadata["cut_times_s"] == {}


def test_divergence_between_far_samples_keeps_the_last_good_state():
    """RK44 past its stability with one sample per orbit: it said "stopped at t = 0 s:
    ... length = 0" with diverged=False and only t = 0 kept. Now the chunk checks see the
    blow-up, mark it diverged and keep a finite state after t = 0."""
    system = _dumbbell(length=10 * km)
    omega = system.network().highest_axial_frequency()
    # equal masses: the bound is exact; RK4 grows 6.7x a step at omega h = 3.9 (at 3.5
    # the tension-only line saturates it: complete, strain 0.18, with the warning)
    step = 3.9 / omega
    solver = wm.SolverSettings(method="RK44", step=step, output_interval=ORBIT.period)
    with pytest.warns(wm.AccuracyWarning):
        res = wm.Simulation(system, frame="inertial", solver=solver).run(
            orbits=1.0, raise_on_failure=False
        )
    assert res.metadata["diverged"] and "diverged" in res.status
    assert len(res.time) == 2 and 0.0 < res.time[-1] < ORBIT.period
    assert np.all(np.isfinite(res["position"].values))


def _interrupting_release():
    def when(state: wm.EventState) -> bool:
        if state.time > 30.0:
            raise KeyboardInterrupt
        return False

    return wm.Release("end_b", when=when)


def test_keyboard_interrupt_ends_the_run_with_what_it_computed():
    system = _dumbbell(releases=(_interrupting_release(),))
    sim = wm.Simulation(system, samples_per_orbit=1000)
    res = sim.run(orbits=1.0, raise_on_failure=False)
    assert res.status.startswith("interrupted at t = ")
    assert res.metadata["interrupted"] and not res.complete
    assert 25.0 <= res.time[-1] <= 31.0 and len(res.time) >= 5
    with pytest.raises(wm.SimulationError, match="interrupted") as err:
        sim.run(orbits=1.0)
    assert err.value.partial.metadata["interrupted"]


class _FakeRun:
    """What the step-cut guard reads of a run: the step size, max_cut_steps, end()."""

    def __init__(self, max_cut_steps: int) -> None:
        self.built = SimpleNamespace(step_size=1.0)
        self.solver = SimpleNamespace(max_cut_steps=max_cut_steps)
        self.status = None

    def end(self, status: str, diverged: bool = False) -> None:
        self.status = status


def test_stalled_implicit_run_stops_within_bounded_wall_time(monkeypatch):
    """A 10^4-segment tether on the default solver cut its step towards zero for more than
    15 minutes. The guard's wall-time window (a minute) stops a
    run whose steps over the last STALL_WALL_S of wall time averaged below h / 64, long
    before max_cut_steps of them: here 2 s a step, 2000 allowed by count."""
    module = importlib.import_module("webmbs.engine.checks")
    clock = [0.0]
    monkeypatch.setattr(module._time, "perf_counter", lambda: clock[0])
    run = _FakeRun(max_cut_steps=2000)
    guard = module.StallGuard(run, h=1.0)
    run.built.step_size = 1.0 / 1024  # Newton keeps failing, the step keeps being cut
    calls = 0
    while guard(float(calls)):
        calls += 1
        clock[0] += 2.0  # seconds of wall time per (cut) step
        assert calls < 100, "the guard never stopped the stalled run"
    assert calls * 2.0 <= module.STALL_WALL_S  # a minute of wall time, not 2000 steps
    assert "'step'" in run.status and "max_cut_steps" in run.status
    healthy = _FakeRun(max_cut_steps=2000)
    guard = module.StallGuard(healthy, h=1.0)
    healthy.built.step_size = 0.5  # cut once, converging: no stop however long it takes
    assert all(guard(float(k)) for k in range(200))


def test_spin_from_rest_length_is_not_complete():
    """psi_rate = 1 rad/s from rest length on a 20 km line of E A = 1e6 N: its segments
    stretch past 1.5 times their rest length (they reported complete at 1.48), and the
    default step (the orbit's, 11 steps a spin) is warned about."""
    system = wm.TetherSystem(
        orbit=ORBIT,
        tether=wm.Tether(length=20 * km, axial_stiffness=1e6, mass_per_length=1e-2, n_segments=10),
        end_a=wm.PointMass(1000.0),
        end_b=wm.PointMass(500.0),
        attitude=wm.Attitude(psi_rate=1.0, prestretch=False),
    )
    with (
        pytest.warns(wm.AccuracyWarning, match="resolves the spin"),
        pytest.raises(wm.DivergenceError, match="times its rest length"),
    ):
        wm.Simulation(system).run(duration=60.0)


def test_unbreakable_thread_past_its_breaking_strain_warns():
    """With break_overloaded=False a segment of known strength past its breaking strain is
    no longer the material: the run says so."""
    system = wm.TetherSystem(
        orbit=ORBIT,
        tether=wm.Tether.from_material(wm.material("dyneema"), 10 * km, diameter=1e-4),
        end_a=wm.PointMass(1000.0),
        end_b=wm.PointMass(500.0),
        attitude=wm.Attitude(psi_rate=0.01, prestretch=False),
    )
    sim = wm.Simulation(system, break_overloaded=False)
    with pytest.warns(wm.AccuracyWarning, match="passed its breaking strain"):
        res = sim.run(duration=120.0, raise_on_failure=False)
    assert any("breaking strain" in w for w in res.metadata["warnings"])


def test_a_run_that_ends_short_of_its_duration_is_not_complete(monkeypatch):
    """A chunk loop that stopped a chunk early once reported a 3-orbit run complete a
    sample short; whatever ends the time loop early, the run says so."""
    module = importlib.import_module("webmbs.engine.integrate")
    original = module._explicit_loop

    def first_chunk_only(engine, run, settings, n_steps, per_chunk, h):
        return original(engine, run, settings, per_chunk, per_chunk, h)

    monkeypatch.setattr(module, "_explicit_loop", first_chunk_only)
    res = wm.Simulation(_dumbbell(), frame="inertial").run(orbits=0.1, raise_on_failure=False)
    assert not res.complete and "before the run's end" in res.status
