"""The compiled floor (webmbs.bench.numba_floor) integrates the same model as Exudyn: at the
same RK4 step its trajectory matches webmbs/Exudyn's RK44 run to round-off, slack threads included,
and it refuses what it does not model."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("numba")

import webmbs as wm
from webmbs import engine
from webmbs.bench.numba_floor import FloorModel, floor_cost_per_step, floor_integrate, floor_run
from webmbs.bench.runner import mmet_spinup, stiff_tether
from webmbs.engine._exudyn import exu
from webmbs.errors import InputError
from webmbs.model.robots import Robot, with_robots
from webmbs.web import graph_route
from webmbs.web.reference import reference_web

EPS = np.finfo(float).eps  # 2.2e-16, the relative rounding of one float64 operation


def _round_off(n_steps: int, scale: float) -> float:
    """Worst-case round-off of ``n_steps`` steps on a quantity of size ``scale``: one
    rounding (eps scale) per step, all of one sign (no cancellation assumed). Two codes
    that order the same arithmetic differently differ by at most about this much when the
    dynamics do not amplify errors (independent roundings give sqrt(n_steps) eps scale)."""
    return n_steps * EPS * scale


def _exudyn_rk44(network, frame, step: float, n_steps: int, every: int):
    """webmbs's own RK44 run (symbolic tension-only law) of ``n_steps`` steps of ``step``
    [s], sampled every ``every`` steps; returns the trajectory and the built system."""
    solver = wm.SolverSettings(
        method="RK44", step=step, output_interval=every * step, thread_law="symbolic"
    )
    built = engine.build(network, frame, thread_law="symbolic")
    traj = engine.integrate(built, solver, n_steps * step)
    assert traj.status == "complete"
    return traj, built


def _ten_segment_tether() -> wm.TetherSystem:
    system = stiff_tether()  # 1 km, E A = 1e5 N, 3 g/m, 10 kg ends, psi = 5 deg
    return dataclasses.replace(system, tether=dataclasses.replace(system.tether, n_segments=10))


@pytest.mark.parametrize("frame", ["orbital", "hill", "inertial"])
def test_tether_matches_exudyn_rk44_at_the_same_step(frame):
    """A 10-segment, 1 km tether over 0.01 orbit (12 826 steps at the axial step
    h = 0.5 / omega_max = 4.3 ms; the nodes move 0.26 m in the orbital frame, 4e5 m
    inertially). The two codes round differently, so the tolerance is round-off relative to
    the coordinates' size X (max |position|: 498 m in the rotating frames, 6.8e6 m
    inertially), not an absolute length a given CPU happens to meet: positions within
    N eps X (one rounding of X per step, all adding up), velocities within omega_max times
    that (an axial oscillation of that amplitude; the stiff mode turns a coordinate
    rounding eps X into a velocity error omega_max eps X).
    Measured (Exudyn 1.13, numba 0.68, AMD EPYC): positions 9.9e-14 m against a bound of
    1.4e-9 m (orbital), 9.2e-14 m (Hill, same bound), 8.3e-8 m against 1.9e-5 m
    (inertial, 55 eps X: the sqrt(N) random walk of independent roundings); velocities
    2.3e-12 and 2.6e-12 m/s against 1.7e-7 m/s, 5.8e-8 m/s against 2.2e-3 m/s. The bound
    still fails on any wrong load: the tidal acceleration alone (3 n^2 x, 7e-3 m/s^2 at
    the tether's ends) moves a node by 10 m and changes its speed by 0.4 m/s in 55 s."""
    sim = wm.Simulation(_ten_segment_tether(), frame=frame)
    omega_max = sim.network.highest_axial_frequency()
    step = 0.5 / omega_max
    n_steps = int(np.ceil(0.01 * sim.orbit_period / step))
    traj, _ = _exudyn_rk44(sim.network, sim.frame, step, n_steps, n_steps)
    floor = floor_integrate(FloorModel.from_simulation(sim), step, n_steps)
    assert floor.steps == n_steps and floor.time[-1] == pytest.approx(traj.time[-1], rel=1e-12)
    tolerance = _round_off(n_steps, np.abs(traj.positions).max())  # [m]
    assert np.abs(floor.positions - traj.positions).max() <= tolerance
    assert np.abs(floor.velocities - traj.velocities).max() <= omega_max * tolerance
    assert floor.wall_time > 0.0


def _web_step(web) -> float:
    return web.solver("orbital", slack=True, explicit=True).step


def test_taut_reference_web_matches_exudyn_rk44():
    """The 6 x 6 reference web (49 nodes, 84 threads) spinning taut at its centrifugal
    equilibrium, 0.05 spin (2745 steps at the RK44 slack step, 0.23 ms), sampled every 549
    steps: the nodes move 3.6 m, the two runs differ by 4.5e-14 m (measured, AMD EPYC;
    16 eps X for coordinates X = 12.6 m) against the worst-case round-off N eps X =
    7.7e-12 m (see _round_off; the taut web does not amplify errors)."""
    web = reference_web(6)
    sim = wm.Simulation(web, frame="orbital")
    step = _web_step(web)
    n_steps = 2745
    assert n_steps == int(np.ceil(0.05 * web.spin_period / step - 1e-9))
    traj, _ = _exudyn_rk44(sim.network, sim.frame, step, n_steps, 549)
    floor = floor_integrate(FloorModel.from_simulation(sim), step, n_steps, 549)
    assert floor.positions.shape == traj.positions.shape == (6, 49, 3)
    tolerance = _round_off(n_steps, np.abs(traj.positions).max())  # 7.7e-12 m
    assert np.abs(floor.positions - traj.positions).max() <= tolerance


def test_slack_threads_carry_no_force_in_either():
    """The same web with its hub kicked in-plane at 0.02 m/s: threads go slack and snap
    taut again (one to four slack at every sample, six at the end). Both runs end with the
    same slack threads, which carry exactly zero force in the floor's law and in Exudyn's
    own connector output, and the taut ones the same tension to round-off.

    Snapping threads amplify round-off, so the tolerances are the worst-case round-off
    N eps X (see _round_off; X = 12.6 m, the coordinates' size) times the growth measured
    here: nudging the floor's start by 1e-13 m (36 eps X) at node 10 changes its end
    positions by 1.5e-6 m (growth 1.5e7) and its thread forces by 2.9e-9 N, 5.8e-10 of
    the run's peak thread force F = 5.03 N (growth 7.3e4 in relative terms; nodes 0 and
    24: 1.6e-7 m, 8.9e-10 N and 6.3e-9 m, 3.7e-11 N). Bounds: positions 2e7 N eps X =
    1.5e-4 m, forces 1e5 N eps F = 3.1e-7 N. Measured (AMD EPYC): 1.2e-8 m and 2.4e-11 N
    here; 1.23e-9 N on the EPYC machine that failed the former absolute 1e-9 N. Still
    strict: a damper left on while slack (F = c dL_t) differs by millimetres here, and a
    1e-6 relative error in the thread stiffness alone moves the forces by 5e-6 N."""
    web = reference_web(6)
    sim = wm.Simulation(web, frame="orbital")
    velocities = np.array(sim.network.velocities)
    velocities[web.mesh.hub] += 0.02 * sim.frame.basis[:, 0]
    network = dataclasses.replace(sim.network, velocities=velocities)
    step, n_steps, every = _web_step(web), 2745, 61
    traj, built = _exudyn_rk44(network, sim.frame, step, n_steps, every)
    model = FloorModel.from_network(network, sim.frame)
    floor = floor_integrate(model, step, n_steps, every)
    size = np.abs(traj.positions).max()  # X [m]
    assert np.abs(floor.positions - traj.positions).max() <= 2e7 * _round_off(n_steps, size)

    slack_per_sample = [
        int(np.sum(model.segment_forces(p, v) == 0.0))
        for p, v in zip(floor.positions, floor.velocities, strict=True)
    ]
    assert max(slack_per_sample[1:]) >= 2  # threads do go slack during the run
    floor_force = model.segment_forces(floor.positions[-1], floor.velocities[-1])
    force = exu.OutputVariableType.Force
    exudyn_force = np.array(
        [np.linalg.norm(built.mbs.GetObjectOutput(s, force)) for s in built.springs]
    )
    slack = floor_force == 0.0
    assert slack.any()
    np.testing.assert_array_equal(exudyn_force == 0.0, slack)
    i, j = network.segments.T
    lengths = np.linalg.norm(floor.positions[-1][j] - floor.positions[-1][i], axis=1)
    assert np.all(lengths[slack] < network.rest_lengths[slack])  # slack: shorter than rest
    peak = max(
        model.segment_forces(p, v).max()
        for p, v in zip(floor.positions, floor.velocities, strict=True)
    )  # F [N]
    assert np.abs(floor_force - exudyn_force).max() <= 1e5 * _round_off(n_steps, peak)


def test_floor_run_takes_the_rk44_step_and_ends_like_engine_integrate():
    """floor_run on a simulation whose solver is generalised-alpha (h = 0.56 s, where RK4
    blows up) takes the RK44 axial step 0.5 / omega_max instead, samples about every
    output interval and ends at the whole step at or after the duration, as
    engine.integrate does; the state stays finite."""
    sim = wm.Simulation(_ten_segment_tether(), frame="hill")
    assert sim.solver.method == "GeneralizedAlpha"
    step = 0.5 / sim.network.highest_axial_frequency()
    duration = 2 * sim.solver.output_interval + 0.3 * step
    run = floor_run(sim, duration)
    n_steps = int(np.ceil(duration / step - 1e-9))
    assert run.step == pytest.approx(step, rel=1e-12)
    assert run.steps == n_steps and run.time[-1] == pytest.approx(n_steps * step)
    assert len(run.time) >= 3 and run.positions.shape[1:] == (sim.network.n_nodes, 3)
    assert np.all(np.isfinite(run.positions)) and np.all(np.isfinite(run.velocities))
    assert floor_cost_per_step(FloorModel.from_simulation(sim), step, 200) > 0.0


def _robot_web():
    web = reference_web(6)
    route = graph_route(web.mesh, web.mesh.hub, web.mesh.corners[0])
    return with_robots(web, [Robot("r0", 0.5, route, speed=0.1, acceleration=0.02)])


def _reeled_tether():
    system = _ten_segment_tether()
    profile = wm.ExponentialLength(length0=500.0, c=0.25, n=system.orbit.mean_motion)
    return dataclasses.replace(system, reel=wm.Reel(500.0, profile=profile))


@pytest.mark.parametrize(
    ("build", "reason"),
    [
        (mmet_spinup, "rigid bodies"),
        (_robot_web, "1 robots"),
        (_reeled_tether, "reels/length drives"),
    ],
)
def test_floor_refuses_what_it_does_not_model(build, reason):
    """Rigid bodies (and their motors), robots and reels are not in the floor: it says
    which it found instead of integrating a different model."""
    sim = wm.Simulation(build(), frame="orbital")
    with pytest.raises(InputError, match="must have no rigid bodies") as err:
        FloorModel.from_simulation(sim)
    assert reason in str(err.value)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"step": 0.0, "n_steps": 10}, "'step' must be > 0"),
        ({"step": 1e-3, "n_steps": 0}, "'n_steps' must be an integer >= 1"),
        ({"step": 1e-3, "n_steps": 10, "sample_every": 0}, "'sample_every' must be"),
    ],
)
def test_floor_integrate_rejects_bad_arguments(kwargs, message):
    sim = wm.Simulation(_ten_segment_tether(), frame="hill")
    with pytest.raises(InputError, match=message):
        floor_integrate(FloorModel.from_simulation(sim), **kwargs)


def test_equal_accuracy_ratio_picks_an_as_accurate_floor_step():
    """The bench's ratio_vs_floor on the 20-node chain over 0.01 orbit: the floor step it
    keeps is one of the factors tried, is stable and is at least as accurate as webmbs's
    generalised-alpha against the quarter-step reference; the ratio is wall over wall."""
    from webmbs.bench import floor as bench_floor
    from webmbs.bench import runner as bench

    sim = wm.Simulation(bench.chain20(), frame="orbital")
    out = bench_floor.equal_accuracy(sim, 0.01 * sim.orbit_period, wall_per_orbit=1.0)
    omega = sim.network.highest_axial_frequency()
    assert out["floor_error_m"] <= out["webmbs_error_m"]
    assert min(bench_floor.FLOOR_STEP_FACTORS) / omega * 0.999 <= out["floor_step_s"]
    assert out["floor_step_s"] <= max(bench_floor.FLOOR_STEP_FACTORS) / omega * 1.001
    assert out["ratio_vs_floor"] == pytest.approx(1.0 / out["floor_wall_per_orbit_s"])
