"""The Exudyn engine: frame loads against Kepler and Clohessy-Wiltshire solutions, the
tension-only law against Exudyn's own connector output, and runs that fail stop cleanly."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

import webmbs as wm
from webmbs import engine
from webmbs.engine._exudyn import exu
from webmbs.orbits.frames import OrbitalFrame
from webmbs.results.outputs import segment_state


@dataclass(frozen=True)
class Loose:
    """A model of free or loosely joined point masses, for engine tests."""

    orbit: wm.Orbit
    net: wm.PointMassNetwork

    def network(self) -> wm.PointMassNetwork:
        return self.net


def _network(positions, velocities, masses, segments=(), rest=(), k=(), mu=wm.MU_EARTH):
    s = len(segments)
    return wm.PointMassNetwork(
        masses=np.asarray(masses, float),
        positions=np.asarray(positions, float),
        velocities=np.asarray(velocities, float),
        segments=np.asarray(segments, np.int64).reshape(s, 2),
        rest_lengths=np.asarray(rest, float),
        stiffness=np.asarray(k, float),
        damping=np.zeros(s),
        areas=np.full(s, np.nan),
        strengths=np.full(s, np.nan),
        mu=mu,
    )


@pytest.mark.parametrize("frame", ["inertial", "orbital"])
def test_free_mass_follows_kepler(orbit, frame):
    """A free point mass 2 km above the reference orbit follows its own Kepler ellipse.

    Tolerance 1 mm after one orbit: RK44 at h = T/2000 has a global error ~ 1e-4 m here.
    """
    r0, v0 = orbit.state()
    r = r0 * (1 + 2e3 / np.linalg.norm(r0))
    v = v0 * 1.0001
    model = Loose(orbit, _network([r], [v], [10.0]))
    res = wm.Simulation(model, frame=frame).run(orbits=1.0)
    expected, _ = wm.Orbit.from_state(r, v).state_at(res.time)
    err = np.linalg.norm(res["position"].values[:, 0] - expected, axis=-1)
    assert err.max() < 1e-3


def test_hill_frame_matches_clohessy_wiltshire(orbit):
    """In the Hill frame a free mass follows the closed-form CW solution to round-off.

    The Hill field is exactly the CW equations, so only the RK44 error (1e-9 m) remains.
    """
    r0, v0 = orbit.state()
    frame = OrbitalFrame.for_state(r0, v0, orbit.mu, linear=True)
    n = frame.mean_motion
    x0, y0, z0, xd0, yd0, zd0 = 100.0, -50.0, 30.0, 0.01, -0.02, 0.005
    r, v = frame.to_inertial(
        np.array([0.0]), np.array([[[x0, y0, z0]]]), np.array([[[xd0, yd0, zd0]]])
    )
    solver = wm.SolverSettings(step=orbit.period / 2000, output_interval=orbit.period / 200)
    traj = engine.integrate(engine.build(_network(r[0], v[0], [1.0]), frame), solver, orbit.period)
    t = traj.time
    nt = n * t
    x = (4 - 3 * np.cos(nt)) * x0 + np.sin(nt) / n * xd0 + 2 / n * (1 - np.cos(nt)) * yd0
    y = (
        6 * (np.sin(nt) - nt) * x0
        + y0
        - 2 / n * (1 - np.cos(nt)) * xd0
        + (4 * np.sin(nt) - 3 * nt) / n * yd0
    )
    z = z0 * np.cos(nt) + zd0 / n * np.sin(nt)
    assert np.allclose(traj.positions[:, 0], np.stack([x, y, z], -1), rtol=0, atol=1e-6)


def test_slack_segment_carries_no_force(orbit):
    """Two masses joined by a segment longer than their distance move as free bodies."""
    r0, v0 = orbit.state()
    up = r0 / np.linalg.norm(r0)
    pos = [r0 - 45 * up, r0 + 45 * up]
    vel = [v0, v0]
    net = _network(pos, vel, [5.0, 5.0], segments=[(0, 1)], rest=[100.0], k=[1e3])
    model = Loose(orbit, net)
    res = wm.Simulation(model, frame="orbital").run(duration=200.0)
    assert np.all(res["segment_length"].values < 100.0)  # it stays slack for the whole run
    assert np.all(res["tension"].values == 0.0)
    for i in (0, 1):
        expected, _ = wm.Orbit.from_state(pos[i], vel[i]).state_at(res.time)
        assert np.abs(res["position"].values[:, i] - expected).max() < 1e-6


def test_reported_tension_is_exudyns_connector_force(dumbbell):
    """The tension in the results is the force Exudyn's tension-only connector applies."""
    sim = wm.Simulation(dumbbell, frame="orbital")
    built = engine.build(sim.network, sim.frame)
    traj = engine.integrate(built, sim.solver, 600.0)
    # lengths and their rates are frame invariant: use the frame coordinates directly
    _, _, tension = segment_state(sim.network, traj.positions[-1:], traj.velocities[-1:])
    exudyn_force = built.mbs.GetObjectOutput(built.springs[0], exu.OutputVariableType.Force)
    assert tension[0, 0] > 1.0
    assert np.linalg.norm(exudyn_force) == pytest.approx(tension[0, 0], rel=1e-12)


def test_inertial_and_orbital_frames_agree(dumbbell):
    """The same dumbbell gives the same libration in both exact formulations (1e-7 rad)."""
    a = wm.Simulation(dumbbell, frame="inertial").run(orbits=0.5)
    b = wm.Simulation(dumbbell, frame="orbital").run(orbits=0.5)
    assert np.abs(a["psi"].values - b["psi"].values).max() < 1e-7


def test_blow_up_stops_with_partial_results(dumbbell):
    """An unstable step diverges; the run stops with a clear error and keeps what it had.

    The equal-mass dumbbell's axial bound is its exact frequency, so omega h = 3.5 is past
    RK4's stability (|R(3.5 i)| = 3.8 a step) but inside the guard's warning band (it
    refuses only omega_b h / sqrt(2) > 2.83, certainly unstable for any network)."""
    omega = dumbbell.network().highest_axial_frequency()
    step = 3.5 / omega
    sim = wm.Simulation(
        dumbbell,
        frame="inertial",
        solver=wm.SolverSettings(method="RK44", step=step, output_interval=10 * step),
    )
    with (
        pytest.warns(wm.AccuracyWarning, match="may be beyond RK44's stability"),
        pytest.raises(wm.DivergenceError) as err,
    ):
        sim.run(orbits=1.0)
    partial = err.value.partial
    assert "stopped" in str(err.value) or "diverged" in str(err.value)
    assert not partial.complete and 1 <= len(partial.time) < 280
    assert np.all(np.isfinite(partial["psi"].values))
    again = sim.run(orbits=1.0, raise_on_failure=False)
    assert again.status == partial.status


def test_run_arguments_are_checked(dumbbell):
    """run() needs exactly one of duration or orbits, positive."""
    sim = wm.Simulation(dumbbell)
    with pytest.raises(wm.InputError, match="exactly one of 'duration'"):
        sim.run()
    with pytest.raises(wm.InputError, match="'duration' must be > 0"):
        sim.run(duration=-1.0)
    with pytest.raises(wm.InputError, match="'frame' must be one of"):
        wm.Simulation(dumbbell, frame="ecef")


def test_release_detaches_the_payload_inside_the_run(orbit):
    """A released end flies free: its tether carries no tension afterwards, and its
    osculating orbit stays that of its state at release (Kepler) to 1e-3 m in a.

    The semi-major axis of a free body changes only by the integrator's error (RK44 on
    T/2000-ish steps, < 1 mm over the run).
    """
    from webmbs.model.events import Release

    system = wm.TetherSystem(
        orbit,
        wm.Tether(10e3, 1e6, 0.0),
        wm.PointMass(1000.0),
        wm.PointMass(10.0),
        releases=(Release("end_b", time=600.0),),
    )
    res = wm.Simulation(system, frame="inertial").run(duration=2000.0)
    t_cut = res.metadata["cut_times_s"]["release end_b"]
    assert 600.0 <= t_cut < 600.0 + res.metadata["solver"]["step"] + 1e-9
    after = res.time > t_cut
    assert np.all(res["tension"].values[after, 0] == 0.0)
    assert np.all(res["tension"].values[res.time < 590.0, 0] > 0.0)
    r, v = res["position"].values[:, 1], res["velocity"].values[:, 1]
    k = np.argmax(after)
    a_release = wm.elements_from_state(r[k], v[k]).semi_major_axis
    a_end = wm.elements_from_state(r[-1], v[-1]).semi_major_axis
    assert abs(a_end - a_release) < 1e-3


def test_overloaded_segment_breaks_and_carries_no_load(orbit):
    """A spinning tether whose tension passes its breaking force breaks at that sample;
    the ends then fly apart and the segment reports no tension."""
    weak = wm.Material("weak", 970.0, 1e9, 1e5, "test material, 0.1 MPa strength")
    tether = wm.Tether.from_material(weak, 1000.0, diameter=5e-3)  # breaks at 2 N
    system = wm.TetherSystem(
        orbit, tether, wm.PointMass(50.0), wm.PointMass(50.0), attitude=wm.Attitude(psi_rate=0.01)
    )  # 2.5 N of tension
    res = wm.Simulation(system, frame="inertial").run(duration=300.0)
    t_break = res.metadata["cut_times_s"]["break segment 0"]
    assert t_break == pytest.approx(res.time[1])  # found at the first sample after t = 0
    assert np.all(res["tension"].values[res.time >= t_break, 0] == 0.0)
    assert res["segment_length"].values[-1, 0] > 1000.0 * 1.1  # the ends parted
    intact = wm.Simulation(system, frame="inertial", break_overloaded=False).run(duration=300.0)
    assert "cut_times_s" in intact.metadata and not intact.metadata["cut_times_s"]
    assert intact["tension"].values[-1, 0] > 2.0


def _small_web(n_robots: int = 0):
    from webmbs.bench.runner import _web

    return _web(4, n_robots)


@pytest.mark.parametrize(("explicit", "n_robots"), [(True, 0), (False, 2)])
def test_release_frees_the_exudyn_system(explicit, n_robots):
    """After ``release`` the system holds no items and nothing but the caller refers to
    ``mbs``: the symbolic law (explicit) and the post-Newton active set and robots' pre-step
    (implicit) no longer tie it in a cycle through C++, which leaked every run's model."""
    import sys

    web = _small_web(n_robots)
    solver = web.solver("orbital", slack=True, explicit=explicit)
    sim = wm.Simulation(web, frame="orbital", solver=solver)
    built = engine.build(sim.network, sim.frame, thread_law=solver.engine_thread_law)
    engine.integrate(built, solver, 5 * solver.step)
    mbs = built.mbs
    assert mbs.systemData.NumberOfObjects() > 0
    built.release()
    built.release()  # twice is harmless
    assert mbs.systemData.NumberOfObjects() == 0
    assert built.mbs is None and built.active_set is None
    del built
    import gc

    gc.collect()
    # getrefcount counts its own argument: 2 means only the local name is left
    assert sys.getrefcount(mbs) == 2


def test_simulation_run_releases_its_system(monkeypatch):
    """``Simulation.run`` frees its Exudyn system once the results are read."""
    seen = []
    build = engine.build

    def spy(*args, **kwargs):
        seen.append(build(*args, **kwargs))
        return seen[-1]

    monkeypatch.setattr(engine, "build", spy)
    web = _small_web()
    res = wm.Simulation(web, frame="orbital", solver=web.solver("orbital")).run(
        3 * web.solver("orbital").step
    )
    assert res.complete
    assert len(seen) == 1 and seen[0].mbs is None


def test_a_run_whose_implicit_step_keeps_being_cut_stops_with_its_results(monkeypatch):
    """Generalised-alpha halves its step when Newton fails; when its last ``max_cut_steps``
    steps average below h / CUT_STEP_RATIO the run ends with a sentence and the samples so
    far. Here the 6 x 6 web with four robots at 20 steps per spin has its step halved once
    (measured), so with the ratio lowered to 1.5 and max_cut_steps=1 that single cut stops
    it."""
    import dataclasses

    from webmbs.bench.runner import _web

    integrate_module = __import__("webmbs.engine.checks", fromlist=["CUT_STEP_RATIO"])
    web = _web(6, 4)
    solver = dataclasses.replace(web.solver("orbital", 20, slack=True), max_cut_steps=1)
    sim = wm.Simulation(web, frame="orbital", solver=solver)
    full = sim.run(duration=3 * web.spin_period)
    assert full.complete  # the cut alone does not stop it at the default ratio
    monkeypatch.setattr(integrate_module, "CUT_STEP_RATIO", 1.5)
    res = sim.run(duration=3 * web.spin_period, raise_on_failure=False)
    assert not res.complete
    assert "below h / 1.5" in res.status and "max_cut_steps" in res.status
    assert 0.0 < res.time[-1] < 3 * web.spin_period
    assert np.array_equal(res.time, full.time[: len(res.time)])


def test_max_cut_steps_is_checked():
    with pytest.raises(wm.InputError, match="max_cut_steps"):
        wm.SolverSettings(max_cut_steps=0)
