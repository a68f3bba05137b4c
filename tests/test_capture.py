"""The net capture model (webmbs.contact.NetCapture): its scene, its checks and its
measures."""

from __future__ import annotations

import numpy as np
import pytest

import webmbs as wm
from webmbs.contact import NetCapture, TriangleMesh, capture_summary, mouth_area
from webmbs.contact.metrics import silhouette
from webmbs.errors import InputError

ORBIT = wm.Orbit.circular(altitude=700e3)


def test_the_shot_keeps_the_momentum_and_starts_slack():
    cap = NetCapture(ORBIT, divisions=4)
    scene = cap.scene()
    masses = scene.masses
    chaser = scene.bodies[1]
    momentum = masses @ scene.velocities + chaser.body.mass * np.array(chaser.velocity)
    # the chaser's recoil cancels the bullets' momentum to round-off of m v
    assert np.abs(momentum).max() < 1e-12 * cap.bullet_mass * cap.launch_speed * 4
    corners = list(cap.corners)
    speed = np.linalg.norm(scene.velocities[corners], axis=1)
    assert speed == pytest.approx(np.full(4, cap.launch_speed), rel=1e-12)
    off_axis = np.arccos(scene.velocities[corners, 1] / speed)
    assert off_axis == pytest.approx(np.full(4, cap.launch_angle), rel=1e-12)
    i, j = scene.segments.T
    lengths = np.linalg.norm(scene.positions[j] - scene.positions[i], axis=1)
    assert lengths.max() < scene.rest_lengths.min()  # folded: every thread slack
    assert masses[corners].min() > cap.bullet_mass  # a bullet plus its threads' share
    assert scene.total_mass == pytest.approx(masses.sum() + cap.target_mass + cap.chaser_mass)


def test_capture_bad_input_names_the_argument():
    with pytest.raises(InputError, match="'distance'"):
        NetCapture(ORBIT, distance=1.0)
    with pytest.raises(InputError, match="'divisions'"):
        NetCapture(ORBIT, divisions=1)
    with pytest.raises(InputError, match="'launch_angle'"):
        NetCapture(ORBIT, launch_angle=2.0)
    with pytest.raises(InputError, match="'target_mesh'"):
        NetCapture(ORBIT, target_mesh="box")
    with pytest.raises(InputError, match="closed"):
        NetCapture(ORBIT, target_mesh=TriangleMesh.plane(1.0)).scene()


def test_mouth_area_and_silhouette():
    square = np.array([[0, 0, 0], [2, 0, 0], [2, 0, 2], [0, 0, 2]], dtype=float)
    assert mouth_area(square) == pytest.approx(4.0)
    box = TriangleMesh.box((1.0, 3.0, 2.0)).vertices
    assert silhouette(box, np.eye(3)) == pytest.approx(2.0)  # x-z outline of 1 x 2
    quarter = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # y to x
    assert silhouette(box, quarter) == pytest.approx(6.0)


def test_a_short_capture_run_has_its_series():
    cap = NetCapture(ORBIT, divisions=2, distance=4.6, launch_speed=6.0, tumble=(0.1, 0, 0.2))
    res = wm.Simulation(cap, frame="hill", contact=cap.contact(), solver=cap.solver(0.4, 40)).run(
        duration=0.4
    )
    assert res.complete
    for name in ("mouth_area", "target_silhouette", "closed", "target_tumble_rate"):
        assert res[name].values.shape == (len(res.time),)
    summary = capture_summary(res)
    assert summary.tumble_start == pytest.approx(np.hypot(0.1, 0.2), rel=1e-9)
    assert summary.largest_mouth > mouth_area(cap.scene().positions[list(cap.corners)])
    assert np.isfinite(summary.time_to_contact)  # a 9-node net's big spheres reach it
    assert summary.peak_target_force > 0.0


def test_the_drawstring_is_a_length_drive_round_the_edge():
    cap = NetCapture(ORBIT, divisions=3, drawstring_time=0.0, drawstring_duration=0.2)
    chain = cap.perimeter
    assert len(chain) == 4 * 3 and len(set(chain)) == len(chain)  # every edge node once
    positions = cap.scene().positions
    steps = np.linalg.norm(np.diff(positions[list(chain)], axis=0), axis=1)
    # neighbours along the folded edge: one folded cell apart
    assert steps == pytest.approx(np.full(len(steps), cap.canister / 3), rel=1e-12)
    net = cap.network()
    (drive,) = net.drives
    assert drive.anchors == chain and drive.initial_length == pytest.approx(11 * cap.cell)
    plain = NetCapture(ORBIT, divisions=3)
    extra = cap.node_masses().sum() - plain.node_masses().sum()
    # the drawstring's mass: its density times its 11 cells
    assert extra == pytest.approx(drive.mass_per_length * 11 * cap.cell, rel=1e-12)
    res = wm.Simulation(cap, frame="hill", solver=cap.solver(0.1, 10)).run(duration=0.1)
    length = res["free_length_drawstring"].values
    assert length[0] == pytest.approx(drive.initial_length)
    # the profile's length at the samples (the drive's secant per step errs by l'' h^2 / 8,
    # 1e-8 of it here); half-way through, the quintic is the mean of its ends
    assert length == pytest.approx(drive.profile.length(res.time), rel=1e-7)
    assert drive.profile.length(0.1) == pytest.approx(
        0.5 * (1 + cap.drawstring_fraction) * length[0]
    )
    with pytest.raises(InputError, match="'drawstring_fraction'"):
        NetCapture(ORBIT, drawstring_time=1.0, drawstring_fraction=1.5)
