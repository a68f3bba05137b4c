"""The MMET: a rigid motor facility spinning two tethers, with a counter-rotating stator."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import webmbs as wm
from webmbs import ConstantTorque, MotorDrive
from webmbs.model import mmet_system
from webmbs.units import km

TAU = 2.0  # [N m]
STATOR = 1e3  # [kg m^2]
# a 1000 kg facility (a 2 m disc, the tethers tied at its rim) and two 100 kg payloads
FACILITY = {"facility_mass": 1000.0, "hub_radius": 2.0, "payload_mass": 100.0}
# each arm: 1 km, E A = 2e5 N, 2 g/m, two segments, damping ratio 0.1
TETHER = wm.Tether(1 * km, 2e5, 2e-3, n_segments=2, damping_ratio=0.1)


def _mmet(orbit, drive=None, psi_rate=0.01):
    return mmet_system(
        FACILITY,
        names=("A", "B"),
        orbit=orbit,
        tether=TETHER,
        drive=drive,
        attitude=wm.Attitude(psi_rate=psi_rate),
    )


def test_network_conserves_mass_and_centre_of_mass(orbit):
    """Nodes plus facility carry exactly the MMET's mass, centred on the orbit's state."""
    m = _mmet(orbit)
    net = m.network()
    assert net.total_mass == pytest.approx(m.total_mass, rel=1e-14)
    r, v = orbit.state()
    body = net.bodies[0]
    com = (net.masses @ net.positions + body.mass * body.position) / net.total_mass
    assert np.allclose(com, r, rtol=0, atol=1e-6)
    assert np.allclose(body.rotation[:, 2], np.cross(r, v) / np.linalg.norm(np.cross(r, v)))


def test_motor_torque_spins_up_the_tethers_and_the_stator_takes_the_reaction(orbit):
    """dH/dt = tau for rotor + tethers + payloads, I_s w_s = -tau t, total H conserved.

    The stator's rate is exact to round-off (it integrates a constant). The total angular
    momentum about the Earth (~7e13 kg m^2/s) is kept to its ECI round-off, about 1 kg m^2/s
    over the run, which we bound at 1e-3 of tau t.
    """
    drive = MotorDrive(ConstantTorque(TAU), counter_inertia=STATOR)
    res = wm.Simulation(_mmet(orbit, drive), frame="inertial").run(duration=200.0)
    t = res.time
    stator_h = STATOR * res["stator_rate"].values[:, 0]
    assert stator_h == pytest.approx(-TAU * t, rel=1e-9, abs=1e-9)
    h = res["angular_momentum"].values[:, 2]
    assert abs(h[-1] - h[0]) < 1e-3 * TAU * t[-1]
    assert np.all(res["motor_torque"].values == TAU)


def test_rigid_bodies_in_the_orbital_frame_match_the_inertial_frame(orbit):
    """A motor-driven MMET tilted 20 deg out of the orbit plane runs the same in the
    rotating orbital frame as in the inertial frame, with the same RK44 steps.

    Tilted, the facility's spin axis is off the frame's axis and the frame torque
    -w x I w + w_r x I w_r + I (w_r x W) is about I omega n = 0.02 N m: left out, it would
    turn the body's rate by ~1e-3 rad/s over the run, 1e4 times the bound below. What is
    left is the two frames' round-off and RK44's O(h^4) error on different coordinates.
    """
    drive = MotorDrive(ConstantTorque(TAU), counter_inertia=STATOR)
    model = replace(_mmet(orbit, drive), attitude=wm.Attitude(psi_rate=0.01, alpha=0.35))
    solver = wm.SolverSettings(method="RK44", step=4e-3, output_interval=5.0)
    runs = [
        wm.Simulation(model, frame=f, solver=solver).run(duration=60.0)
        for f in ("inertial", "orbital")
    ]
    a, b = runs
    assert np.allclose(a.time, b.time, rtol=0, atol=1e-9)
    w_a, w_b = a["body_angular_velocity"].values, b["body_angular_velocity"].values
    assert np.max(np.abs(w_a - w_a[0])) > 1e-3  # the motor turns it
    assert np.max(np.abs(w_b - w_a)) < 1e-7
    assert np.max(np.abs(b["tension"].values - a["tension"].values)) < 1e-6 * np.max(
        a["tension"].values
    )
    assert np.max(np.abs(b["relative_position"].values - a["relative_position"].values)) < 1e-5
    # The stator's rate is integrated by the same arithmetic in both frames: round-off of
    # N = 15 000 steps on its 0.12 rad/s scale, N eps max|rate| = 4.0e-13 rad/s.
    n_steps = round(60.0 / solver.step)
    stator_a, stator_b = a["stator_rate"].values, b["stator_rate"].values
    eps = np.finfo(float).eps
    assert np.max(np.abs(stator_b - stator_a)) <= n_steps * eps * np.max(np.abs(stator_a))
    # the same angular momentum about the Earth (the one-axis stator's momentum turns with
    # the tilted rotor without a torque, so it is not conserved; it is the same in both),
    # to round-off relative to |H| = 6.3e13 kg m^2/s, formed from 7e6 m positions: each
    # step rounds them by eps, a random walk of sqrt(N) eps |H| over the N steps; bound
    # 10 sqrt(N) eps |H| = 2.7e-13 |H| = 17 kg m^2/s (measured: docs/design/tethers.md);
    # leaving out the stator's 120 kg m^2/s in one frame would fail it.
    h_a, h_b = a["angular_momentum"].values, b["angular_momentum"].values
    bound = 10.0 * np.sqrt(n_steps) * eps * np.linalg.norm(h_a[0])
    assert np.max(np.abs(h_b - h_a)) < bound


def test_drive_rejects_bad_input():
    """Counter-inertia and schedule are checked and named."""
    with pytest.raises(wm.InputError, match="'counter_inertia' must be > 0"):
        MotorDrive(ConstantTorque(1.0), counter_inertia=0.0)
    with pytest.raises(wm.InputError, match="'off_time' must be > 'on_time'"):
        MotorDrive(ConstantTorque(1.0), counter_inertia=1.0, on_time=5.0, off_time=1.0)
    with pytest.raises(wm.InputError, match="'source' must have a torque"):
        MotorDrive(3.0, counter_inertia=1.0)


def test_release_at_the_upper_vertical(orbit):
    """Release at angle 0 fires as the line from payload A to B passes the local vertical:
    the cut happens within one step's rotation of psi = 0, and the payload flies free."""
    from webmbs.units import deg

    m = replace(
        _mmet(orbit, psi_rate=0.01),
        attitude=wm.Attitude(psi=-30 * deg, psi_rate=0.01),
        releases=(wm.Release("payload_b", angle=0.0),),
    )
    res = wm.Simulation(m, frame="inertial").run(duration=120.0)
    t_cut = res.metadata["cut_times_s"]["release payload_b"]
    psi_cut = np.interp(t_cut, res.time, res["psi"].values)
    step = res.metadata["solver"]["step"]
    # sampled psi is interpolated linearly over 28 s samples: allow 1e-3 rad for that
    assert abs(psi_cut) < 0.0111 * step + 1e-3
    assert np.all(res["tension"].values[res.time > t_cut, -1] == 0.0)


def test_release_before_spin_up_is_refused(orbit):
    """A release from an MMET at rest, before (or without) its motor, is an input error."""
    at_rest = _mmet(orbit, psi_rate=0.0)
    with pytest.raises(wm.InputError, match="never spins"):
        replace(at_rest, releases=(wm.Release("payload_b", time=10.0),))
    drive = MotorDrive(ConstantTorque(1.0), counter_inertia=1.0, on_time=100.0)
    with pytest.raises(wm.InputError, match="before the spin-up"):
        replace(at_rest, drive=drive, releases=(wm.Release("payload_b", time=50.0),))


def test_facility_at_one_end(orbit, tmp_path):
    """payload_a=None: one tether from the facility to a payload; mass, centre of mass and
    the motor's angular momentum balance hold as for two arms, and the figure set works."""
    from webmbs.viz import write_figure_set

    drive = MotorDrive(ConstantTorque(TAU), counter_inertia=STATOR, update_interval=0.0)
    m = replace(_mmet(orbit, drive), payload_a=None)
    net = m.network()
    assert net.n_nodes == 2 and len(net.attachment_body) == 1
    assert net.total_mass == pytest.approx(m.total_mass, rel=1e-14)
    r, _ = orbit.state()
    body = net.bodies[0]
    com = (net.masses @ net.positions + body.mass * body.position) / net.total_mass
    assert np.allclose(com, r, rtol=0, atol=1e-6)
    res = wm.Simulation(m, frame="inertial").run(duration=100.0)
    assert np.all(res["tension"].values > 0.0)
    h = res["angular_momentum"].values[:, 2]
    assert abs(h[-1] - h[0]) < 1e-3 * TAU * res.time[-1]
    assert res["tip_delta_v"].values.shape == (len(res.time), 1)
    assert len(write_figure_set(res, tmp_path)) == 6
