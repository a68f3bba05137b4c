"""Everything that reads positions gives the same physical answer in every frame (issue 16,
section 1, last point).

The events read the simulation frame's coordinates as Earth-centred until they were given
one frame-independent state (tests/test_trust_events.py). The same trap was looked for in
every other reader of positions: the web stability metrics, the exports (both
``--coordinates``), the run monitor's surface check and the robots' outputs. Each is run
here on one physical motion in the inertial, orbital, Hill and co-rotating frames, every
frame at the same RK44 step, so what differs is the frame alone (and its round-off).
"""

from __future__ import annotations

import dataclasses
import warnings

import meshio
import numpy as np
import pytest
import trimesh

import webmbs as wm
from webmbs.cli.main import main
from webmbs.errors import AccuracyWarning
from webmbs.exports import Topology, frame_points, read_pvd
from webmbs.model.robots import Robot, with_robots
from webmbs.units import deg, km
from webmbs.web import WebSystem, graph_route
from webmbs.web.reference import reference_mesh
from webmbs.web.stability import web_stability
from webmbs.web.system import web_plane_basis

FRAMES = ("inertial", "orbital", "hill", "co-rotating")
NORMAL = (0.0, 0.6, 0.8)  # the web tilted 37 deg from the orbit normal: it wobbles out of plane


def _sim_frame(frame: str) -> str:
    return "orbital" if frame == "co-rotating" else frame


def _web() -> wm.WebSystem:
    """The 4 x 4 reference web (20 m, 0.5 rad/s) on an inclined circular orbit, tilted,
    with a 0.5 kg robot crawling from the hub to a corner: a motion with no symmetry left
    (in-plane and normal offsets, out-of-plane flatness, slack threads)."""
    mesh = reference_mesh(4)
    web = WebSystem(
        wm.Orbit.circular(altitude=500 * km, inclination=51.6 * deg, raan=0.3),
        mesh,
        spin_rate=0.5,
        corner_masses=2.0,
        hub_mass=10.0,
        damping_ratio=0.05,
        normal=NORMAL,
    )
    robot = Robot("r", 0.5, graph_route(mesh, mesh.hub, mesh.corners[0]), speed=0.2)
    return with_robots(web, [robot])


def _solver(web: wm.WebSystem, frame: str) -> wm.SolverSettings:
    """RK44 at the slack web's step in every frame; co-rotating: turning with the web at
    its inertial rate about its normal (as ``WebSystem.solver`` sets it for
    generalised-alpha)."""
    solver = web.solver(_sim_frame(frame), slack=True, explicit=True)
    if frame == "co-rotating":
        axis = web_plane_basis(NORMAL)[:, 2]
        solver = dataclasses.replace(
            solver,
            co_rotation_rate=web.inertial_spin_rate,
            co_rotation_axis=tuple(float(c) for c in axis),
        )
    return solver


@pytest.fixture(scope="module")
def webs() -> dict[str, tuple[wm.Simulation, wm.Results]]:
    """A quarter spin (3.1 s, 26 samples) of the web in every frame, about 2 s each."""
    web = _web()
    runs = {}
    with warnings.catch_warnings():
        # RK44 at h omega_max = 1.5 errs in tension by per cents: the same in every frame
        warnings.simplefilter("ignore", AccuracyWarning)
        for frame in FRAMES:
            sim = wm.Simulation(web, frame=_sim_frame(frame), solver=_solver(web, frame))
            runs[frame] = (sim, sim.run(duration=0.25 * web.spin_period))
    return runs


# Tolerances on positions [m] against the orbital frame, by frame; the web's size is 14 m.
# Inertial: its coordinates are 7e6 m, so each of the 9000 steps rounds the motion by ~1e-9
# m (measured 1.8e-7 m on the node positions, 1.9e-9 m on the robot's). Hill: the
# linearised field differs from the exact one by (20 m / 6.9e6 m) of the tide (measured
# 9e-10 m). Co-rotating: the robot's crawl-speed jump is spread over one step in both
# frames but acts on differently moving nodes, a first-order error in h
# (tests/test_corotation.py; measured 1.9e-6 m).
POSITION_TOL = {"inertial": 1e-6, "orbital": 0.0, "hill": 1e-7, "co-rotating": 1e-5}


@pytest.mark.parametrize("frame", FRAMES)
def test_web_stability_metrics_agree_across_frames(webs, frame):
    """The metrics (offsets, flatness, spin rate, peak tension, slack) and the verdict of
    one motion are the frame's to within its round-off: they read the inertial series."""
    sim, res = webs[frame]
    reference = webs["orbital"]
    mesh = sim.model.mesh
    st = web_stability(res, sim.network.masses, mesh.hub, areas=mesh.thread_area)
    ref = web_stability(reference[1], reference[0].network.masses, mesh.hub)
    assert ref.com_offset_in_plane.max() > 1e-3  # the robot pushes the web off its hub
    tol = POSITION_TOL[frame]
    for name in ("com_offset_in_plane", "com_offset_normal", "flatness"):
        assert np.abs(getattr(st, name) - getattr(ref, name)).max() <= tol, name
    # the spin rate: a velocity error over a 10 m arm (measured 2e-11 rad/s inertial,
    # 1e-10 co-rotating)
    np.testing.assert_allclose(st.spin_rate, ref.spin_rate, rtol=0, atol=tol / 10.0 + 1e-10)
    # tension: a thread's EA / L = 4.6e3 N/m times the position error (measured 3.5e-6 N
    # inertial, 6.5e-7 N co-rotating, of 5 N)
    np.testing.assert_allclose(st.peak_tension, ref.peak_tension, rtol=0, atol=5e3 * tol + 1e-9)
    assert st.stable == ref.stable and st.size == pytest.approx(ref.size, abs=1e-6)


@pytest.mark.parametrize("frame", FRAMES)
def test_robot_outputs_agree_across_frames(webs, frame):
    """``robot_position_r`` and ``robot_velocity_r`` are inertial in every frame: the same
    to the frame's round-off. The robot crawls 0.63 m in the run."""
    res = webs[frame][1]
    ref = webs["orbital"][1]
    pos, ref_pos = res["robot_position_r"].values, ref["robot_position_r"].values
    assert np.linalg.norm(ref_pos[-1] - ref_pos[0]) > 1e3  # it goes round the Earth too
    assert np.abs(pos - ref_pos).max() <= POSITION_TOL[frame]
    vel, ref_vel = res["robot_velocity_r"].values, ref["robot_velocity_r"].values
    # velocities: the position error over a tenth of a second (measured 1.1e-7 m/s
    # inertial, 7.4e-7 m/s co-rotating)
    assert np.abs(vel - ref_vel).max() <= 10.0 * POSITION_TOL[frame]
    # and it rides on the web: at its path's nodes (inertial position, from the Earth's centre)
    assert abs(np.linalg.norm(pos[0]) - np.linalg.norm(res["com_position"].values[0])) < 20.0


@pytest.mark.parametrize("coordinates", ("relative", "inertial"))
def test_export_coordinates_agree_across_frames(webs, coordinates, tmp_path):
    """``webmbs export --coordinates relative|inertial`` (pvd, ply, glb) place the nodes
    where the results say in every frame: ParaView's points and the PLY's double vertices
    exactly, the GLB's float32 vertices to 1e-6 m about their float64 origin (before the
    fix an inertial GLB or PLY rounded the web to 0.5 m at 7e6 m: 0.13 m off)."""
    nodes = {}
    for frame in FRAMES:
        res = webs[frame][1]
        topo = Topology.of(res)
        expected = frame_points(res, topo, coordinates).anchors[-1][: topo.n_nodes]
        path = tmp_path / f"{frame}.npz"
        res.save(path)
        out = {"pvd": tmp_path / f"{frame}_vtk"}
        for fmt in ("pvd", "ply", "glb"):
            out.setdefault(fmt, tmp_path / f"{frame}.{fmt}")
            args = ["export", str(path), "--format", fmt, "--coordinates", coordinates]
            assert main([*args, "--out", str(out[fmt])]) == 0
        _, last = read_pvd(out["pvd"] / f"{frame}.pvd")[-1]
        vtu = meshio.read(last).points[: topo.n_nodes]
        ply = trimesh.load(out["ply"], process=False).vertices
        spheres = 2 * 6 * topo.n_segments  # the tubes come first, then 42 per node
        ply_nodes = ply[spheres : spheres + 42 * topo.n_nodes].reshape(-1, 42, 3).mean(axis=1)
        scene = trimesh.load(out["glb"], force="scene", process=False)
        offset = scene.graph["nodes"][0][:3, 3]
        glb_nodes = (scene.geometry["nodes"].vertices + offset).reshape(-1, 42, 3).mean(axis=1)
        np.testing.assert_array_equal(vtu, expected)
        # the icosphere's vertices average to its centre within 1e-15 of its radius
        np.testing.assert_allclose(ply_nodes, expected, rtol=0, atol=1e-8)
        np.testing.assert_allclose(glb_nodes, expected, rtol=0, atol=1e-6)
        nodes[frame] = expected
    if coordinates == "inertial":  # they are the inertial series themselves
        np.testing.assert_array_equal(nodes["hill"], webs["hill"][1]["position"].values[-1])
    for frame in FRAMES:
        assert np.abs(nodes[frame] - nodes["orbital"]).max() <= POSITION_TOL[frame]


def _falling_payload() -> wm.TetherSystem:
    """A 100 km tether hanging below a 1000 kg mother at 300 km, its 10 kg end released
    at t = 0.5 s: slower than circular there, the payload falls to the surface."""
    return wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=300 * km),
        tether=wm.Tether.from_material(
            wm.material("dyneema"), 100 * km, diameter=3e-3, n_segments=2, damping_ratio=0.05
        ),
        end_a=wm.PointMass(1000.0, "mother"),
        end_b=wm.PointMass(10.0, "payload"),
        attitude=wm.Attitude(psi=180 * deg),
        releases=(wm.Release("end_b", time=0.5),),
    )


def test_surface_check_stops_at_the_same_instant_in_every_frame():
    """The monitor's surface check reads inertial radii: the falling payload stops the run
    at the same sample (t = 1284 s, 2 s apart) in the inertial, orbital and co-rotating
    frames (co-rotating at rate 0: axes fixed in inertial space, unlike the orbital
    frame's), its last kept radius within 1 m (measured 0.02 m). The Hill frame linearises
    gravity about the reference orbit, here 300 km above the payload (4 % of the radius):
    it stops 32 s later (measured), within 5 % of the fall time."""
    stops, lowest = {}, {}
    for frame in FRAMES:
        extra = {"co_rotation_rate": 0.0} if frame == "co-rotating" else {}
        solver = wm.SolverSettings(method="RK44", step=0.5, output_interval=2.0, **extra)
        sim = wm.Simulation(_falling_payload(), frame=_sim_frame(frame), solver=solver)
        res = sim.run(duration=3000.0, raise_on_failure=False)
        assert "reached the central body's surface" in res.status, (frame, res.status)
        stops[frame] = res.time[-1]
        lowest[frame] = np.linalg.norm(res["position"].values[-1, -1])
    for frame in ("inertial", "co-rotating"):
        assert stops[frame] == stops["orbital"]
        assert lowest[frame] == pytest.approx(lowest["orbital"], abs=1.0)
    assert lowest["orbital"] - wm.R_EARTH < 1000.0  # the last sample before the surface
    assert stops["hill"] == pytest.approx(stops["orbital"], rel=0.05)
