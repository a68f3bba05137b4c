"""Exports of contact runs: the meshes travel in the result file, and ParaView frames and
GLB/PLY draw the target's mesh at its pose with the net (issue 20)."""

from __future__ import annotations

import meshio
import numpy as np
import pytest
import trimesh

import webmbs as wm
from webmbs.cli.main import main
from webmbs.contact import Contact, TriangleMesh
from webmbs.contact.scene import PlacedBody, Scene
from webmbs.exports import contact_meshes, frame_pose, read_pvd, write_geometry, write_pvd
from webmbs.exports.topology import Topology, frame_points
from webmbs.orbits.frames import lvlh_basis
from webmbs.results.series import Results

ORBIT = wm.Orbit.circular(altitude=500e3)
BOX = TriangleMesh.box((1.0, 1.0, 1.5), name="target")
BELOW = np.array([0.0, 0.0, -0.5])  # the floor's offset from the frame's origin [m]
FLOOR = TriangleMesh(TriangleMesh.plane(3.0).vertices + BELOW, [[0, 1, 2], [0, 2, 3]], "floor")
SOLVER = wm.SolverSettings(method="RK44", step=1e-3, output_interval=1e-2)


def _net(**kwargs) -> Scene:
    """Four 0.1 kg nodes on a 0.8 m square 1 m above the origin, falling at 2 m/s."""
    pos = np.array([[-0.4, -0.4, 1.0], [0.4, -0.4, 1.0], [0.4, 0.4, 1.0], [-0.4, 0.4, 1.0]])
    return Scene(
        ORBIT,
        masses=[0.1] * 4,
        positions=pos,
        velocities=np.tile([0.0, 0.0, -2.0], (4, 1)),
        segments=[[0, 1], [1, 2], [2, 3], [3, 0]],
        rest_lengths=np.full(4, 0.8),
        stiffness=np.full(4, 200.0),
        damping=np.full(4, 0.5),
        **kwargs,
    )


@pytest.fixture(scope="module")
def capture(tmp_path_factory) -> tuple[Results, str]:
    """The net onto a tumbling 1 x 1 x 1.5 m box for 0.2 s (orbital frame), saved and
    loaded back; and the file's path."""
    body = PlacedBody(BOX.body(20.0, "target"), angular_velocity=(0.3, 0.5, 1.0))
    contact = Contact(shapes={"target": BOX}, radius=0.05, stiffness=1e3, damping=1.0)
    sim = wm.Simulation(_net(bodies=(body,)), frame="orbital", contact=contact, solver=SOLVER)
    res = sim.run(duration=0.2)
    assert res["contact_count"].values.max() > 0  # the net reached the box
    path = res.save(tmp_path_factory.mktemp("capture") / "capture.npz")
    return Results.load(path), str(path)


@pytest.fixture(scope="module")
def floor() -> tuple[Results, Scene]:
    """The net onto a floor fixed 0.5 m below the Hill frame's origin, for 0.2 s."""
    scene = _net()
    contact = Contact(fixed=(FLOOR,), radius=0.05, stiffness=1e3)
    res = wm.Simulation(scene, frame="hill", contact=contact, solver=SOLVER).run(duration=0.2)
    return res, scene


def _relative(res: Results, inertial: np.ndarray) -> np.ndarray:
    """Inertial points (t, v, 3) [m] in the centre of mass's LVLH axes about it."""
    com_r, com_v = res["com_position"].values, res["com_velocity"].values
    basis = lvlh_basis(com_r, com_v)
    return np.einsum("tki,tvk->tvi", basis, inertial - com_r[:, None])


def _box_vertices(res: Results, coordinates: str) -> np.ndarray:
    """The target's mesh vertices at every sample, (t, v, 3) [m]: body_position +
    body_rotation @ vertices (inertial), in ``coordinates``."""
    rot = res["body_rotation"].values[:, 0]
    world = res["body_position"].values[:, 0, None] + np.einsum("tij,vj->tvi", rot, BOX.vertices)
    return world if coordinates == "inertial" else _relative(res, world)


def test_meshes_travel_in_the_result_file(capture):
    res, _ = capture
    summary = res.metadata["contact"]
    assert summary["shapes"] == {"target": 12} and summary["fixed"] == []
    mesh = summary["meshes"]["target"]
    assert np.array_equal(np.array(mesh["vertices"]), BOX.vertices)  # JSON keeps float64
    assert np.array_equal(np.array(mesh["faces"]), BOX.faces)
    assert summary["fixed_meshes"] == []


@pytest.mark.parametrize("coordinates", ["relative", "inertial"])
def test_pvd_holds_the_target_mesh_at_its_pose(capture, tmp_path, coordinates):
    """Each frame's triangle cells are the box's 12 faces, their points the box's vertices
    at the body's pose, with body_id 0; the net's points and lines are as before."""
    res, _ = capture
    pvd = write_pvd(res, tmp_path, name="cap", coordinates=coordinates, every=5)
    expected = _box_vertices(res, coordinates)
    topo = Topology.of(res)
    anchors = frame_points(res, topo, coordinates).anchors
    entries = read_pvd(pvd)
    assert len(entries) == len(range(0, len(res.time), 5))
    tol = 1e-8  # [m]: the rounding of 7e6 m inertial coordinates (spacing 9e-10 m)
    for k, (_, file) in zip(range(0, len(res.time), 5), entries, strict=True):
        m = meshio.read(file)
        blocks = [c.type for c in m.cells]
        assert blocks == ["line", "vertex", "triangle"]
        tri = m.cells[2].data
        assert tri.shape == (12, 3)
        drawn = m.points[tri]  # (12, 3, 3)
        assert drawn == pytest.approx(expected[k][BOX.faces], abs=tol)
        assert m.points[: topo.n_nodes] == pytest.approx(anchors[k], abs=tol)
        assert m.cell_data["body_id"][2].tolist() == [0] * 12
        assert m.cell_data["mesh_id"][2].tolist() == [0] * 12
        assert m.cell_data["mesh_id"][0].tolist() == [-1] * 4
        assert m.cell_data["segment_id"][2].tolist() == [-1] * 12
        assert np.isnan(m.cell_data["tension"][2]).all()
    # the box turns: the last frame's mesh is not the first one's, translated
    first, last = expected[0] - expected[0].mean(0), expected[-1] - expected[-1].mean(0)
    assert np.abs(first - last).max() > 0.01


@pytest.mark.parametrize("coordinates", ["relative", "inertial"])
def test_fixed_meshes_stay_in_the_scene_frame(floor, tmp_path, coordinates):
    """A fixed floor is drawn where the scene's frame puts it at every sample: the frame
    read back from the results is the scene's own to round-off."""
    res, scene = floor
    frame = scene.frame()
    origin, axes = frame_pose(res)
    t = res.time
    assert axes == pytest.approx(np.array([frame.axes_to_inertial(s) for s in t]), abs=1e-14)
    world, _ = frame.to_inertial(
        t, np.broadcast_to(FLOOR.vertices, (len(t), 4, 3)), np.zeros((len(t), 4, 3))
    )
    zero = np.zeros((len(t), 1, 3))
    assert origin == pytest.approx(frame.to_inertial(t, zero, zero)[0][:, 0], abs=1e-8)
    expected = world if coordinates == "inertial" else _relative(res, world)
    (mesh,) = contact_meshes(res, Topology.of(res), coordinates)
    assert mesh.body == -1
    tol = 1e-8  # [m]: the rounding of 7e6 m inertial coordinates (spacing 9e-10 m)
    for k in range(len(t)):
        assert mesh.at(k) == pytest.approx(expected[k], abs=tol)
    pvd = write_pvd(res, tmp_path, name="floor", coordinates=coordinates, frames=[-1])
    m = meshio.read(read_pvd(pvd)[0][1])
    assert [c.type for c in m.cells] == ["line", "triangle"]  # no bodies: no vertex cells
    assert m.points[m.cells[1].data] == pytest.approx(expected[-1][FLOOR.faces], abs=tol)
    assert m.cell_data["body_id"][1].tolist() == [-1, -1]


def test_glb_and_ply_draw_the_body_as_its_mesh(capture, tmp_path):
    res, _ = capture
    path = write_geometry(res, tmp_path / "cap.glb", frame=-1, coordinates="inertial")
    scene = trimesh.load(path)
    assert "body_target" in scene.geometry and "bodies" not in scene.geometry
    geometry = scene.geometry["body_target"]
    assert len(geometry.faces) == 12 and len(geometry.vertices) == 8
    transform, _ = scene.graph["body_target"]
    drawn = geometry.vertices + transform[:3, 3]  # float32 about a float64 origin
    expected = _box_vertices(res, "inertial")[-1]
    assert drawn == pytest.approx(expected, abs=1e-5)
    ply = write_geometry(res, tmp_path / "cap.ply", frame=-1)
    mesh = trimesh.load(ply, process=False)
    rel = _box_vertices(res, "relative")[-1]
    assert mesh.vertices[-8:] == pytest.approx(rel, abs=1e-9)  # the meshes come last


def test_cli_exports_a_saved_capture_run(capture, tmp_path):
    _, path = capture
    out = tmp_path / "v"
    assert main(["export", path, "--format", "pvd", "--out", str(out), "--every", "10"]) == 0
    m = meshio.read(read_pvd(out / "capture.pvd")[-1][1])
    assert "triangle" in [c.type for c in m.cells]
    assert main(["export", path, "--format", "glb", "--out", str(tmp_path / "c.glb")]) == 0
    assert "body_target" in trimesh.load(tmp_path / "c.glb").geometry
    assert main(["export", path, "--format", "png", "--out", str(tmp_path / "c.png")]) == 0


def test_a_run_without_contact_exports_as_before(tmp_path):
    """No contact: no meshes, no triangle cells and no mesh_id array; bodies are boxes."""
    body = PlacedBody(BOX.body(20.0, "target"), position=(0.0, 0.0, -3.0))
    res = wm.Simulation(_net(bodies=(body,)), frame="hill", solver=SOLVER).run(duration=0.05)
    assert res.metadata["contact"] is None
    assert contact_meshes(res, Topology.of(res)) == []
    m = meshio.read(read_pvd(write_pvd(res, tmp_path, frames=[-1]))[0][1])
    assert [c.type for c in m.cells] == ["line", "vertex"]
    assert "mesh_id" not in m.cell_data
    scene = trimesh.load(write_geometry(res, tmp_path / "plain.glb"))
    assert "bodies" in scene.geometry and "body_target" not in scene.geometry
