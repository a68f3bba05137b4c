"""Tension-only threads under generalised-alpha: the active set (webmbs.engine.tension_law) on a
snapping thread, against the symbolic law under RK44. The validation cases
(``validation/slack_threads.py``, run in quick mode by ``test_validation_cases``) check the
rebound against the elastic solution and the slack web's implicit solver against RK44."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import webmbs as wm
from webmbs import engine
from webmbs.errors import InputError
from webmbs.validate import load_case_module

_case = load_case_module("slack_threads")
REST, SPEED, snap, snapping_pair = _case.REST, _case.SPEED, _case.snap, _case.snapping_pair

GA = wm.SolverSettings(
    method="GeneralizedAlpha", step=1e-3, output_interval=0.01, spectral_radius=0.0
)


def test_active_set_thread_is_force_free_while_slack_and_only_dissipates():
    """Before the catch (t = 1 s) no force acts but the Hill frame's Coriolis term, which
    turns the separating pair a little (2e-7 m/s off the rate by t = 0.95 s, measured):
    1e-6 m/s. After the snap the pair separates no faster than before (the scheme only
    dissipates), the thread is slack again, and it switched exactly three times."""
    assert GA.engine_thread_law == "active_set"
    t, length, rate, built = snap(GA)
    before, after = t < 0.95, t > 1.1
    assert np.allclose(rate[before], SPEED, rtol=0, atol=1e-6)
    assert np.all(np.abs(rate[after]) <= SPEED * (1 + 1e-9))
    assert np.all(length[after] < REST)
    assert built.active_set.switches == 3  # off at the start, on at the catch, off again


def test_active_set_agrees_with_symbolic_law_under_rk44():
    """The same snap with the symbolic law under RK44 at h = 0.1 ms (h omega = 0.014): the
    end states agree to 0.2 % of the speed and 0.2 mm (measured 1.3e-3 and 0.15 mm: the
    active set's O(h) damping and switching at h omega = 0.14)."""
    rk = wm.SolverSettings(method="RK44", step=1e-4, output_interval=0.01)
    assert rk.engine_thread_law == "symbolic"
    _, length_ga, rate_ga, _ = snap(GA)
    _, length_rk, rate_rk, _ = snap(rk)
    assert rate_ga[-1] == pytest.approx(rate_rk[-1], rel=2e-3)
    assert length_ga[-1] == pytest.approx(length_rk[-1], abs=2e-4)


def test_active_set_needs_an_implicit_solver():
    with pytest.raises(InputError, match="'thread_law' 'active_set' needs method"):
        wm.SolverSettings(method="RK44", thread_law="active_set")
    with pytest.raises(InputError, match="thread_law"):
        wm.SolverSettings(thread_law="clipped")


def test_active_set_keeps_the_jacobian_pattern():
    """A slack thread is switched off by zeroing its stiffness and damping, never by
    ``activeConnector``: the connector stays in Exudyn's Jacobian, so the sparsity pattern
    (which the sparse LU analyses once, ``reuseAnalyzedPattern``) does not change."""
    _, length, _, built = snap(GA)
    (obj,) = built.active_set.objects
    mbs = built.mbs
    assert length[-1] < REST and not built.active_set.active[0]
    assert mbs.GetObjectParameter(obj, "activeConnector")
    assert mbs.GetObjectParameter(obj, "stiffness") == 0.0
    assert mbs.GetObjectParameter(obj, "damping") == 0.0


def test_samples_carry_wall_time_and_switch_counts():
    """Each sample holds the wall time since the run began and the active set's switches
    so far: none at t = 0, the first (off at the start) by the first sample, the catch and
    the release around t = 1 s; an explicit run has no active set, hence no counts."""
    net, frame = snapping_pair()
    built = engine.build(net, frame, thread_law=GA.engine_thread_law)
    traj = engine.integrate(built, GA, 2.0)
    walls, switches = traj.sample_wall_times, traj.sample_switches
    assert walls.shape == switches.shape == traj.time.shape
    assert walls[0] == 0.0 and np.all(np.diff(walls) >= 0) and walls[-1] <= traj.wall_time
    assert switches[0] == 0 and np.all(switches[(traj.time > 0) & (traj.time < 0.95)] == 1)
    assert np.all(switches[traj.time > 1.1] == 3) and switches[-1] == built.active_set.switches
    rk = wm.SolverSettings(method="RK44", step=1e-3, output_interval=0.01)
    built = engine.build(net, frame, thread_law=rk.engine_thread_law)
    explicit = engine.integrate(built, rk, 0.05)
    assert explicit.sample_switches is None
    assert explicit.sample_wall_times.shape == explicit.time.shape


def test_a_run_whose_samples_would_not_fit_in_memory_is_refused(monkeypatch):
    """2001 samples of 2 nodes take 192 kB: refused with 300 kB available (twice the samples
    must fit), before any step, naming output_interval and an interval that fits; with
    a MB available the same run goes ahead."""
    sample_memory = importlib.import_module("webmbs.engine.sample_memory")
    net, frame = snapping_pair()
    built = engine.build(net, frame, thread_law=GA.engine_thread_law)
    solver = wm.SolverSettings(
        method="GeneralizedAlpha", step=1e-3, output_interval=1e-3, spectral_radius=0.0
    )
    monkeypatch.setattr(sample_memory, "_available_memory", lambda: 3e5)
    with pytest.raises(InputError, match=r"'output_interval' 0.001 s: .* 2001 samples") as err:
        engine.integrate(built, solver, 2.0)
    longest = float(str(err.value).split("output_interval >= ")[1].split(" s")[0])
    assert 2 * (2.0 / longest + 1) * 2 * 48 <= 3e5  # the suggestion fits
    monkeypatch.setattr(sample_memory, "_available_memory", lambda: 1e6)
    assert engine.integrate(built, solver, 2.0).status == "complete"
