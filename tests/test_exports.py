"""Every visual-inspection export is read back: meshio reads the ParaView frames, trimesh
the GLB/PLY, PIL the PNG and GIF, and what comes back matches the results it was made of."""

from __future__ import annotations

from pathlib import Path

import meshio
import numpy as np
import pytest
import trimesh
from PIL import Image

import webmbs as wm
from webmbs.cli.modelscript import ModelScript, resolve_parameters
from webmbs.exports import (
    Topology,
    read_pvd,
    write_animation,
    write_geometry,
    write_pvd,
    write_snapshot,
)
from webmbs.exports.geometry import BOX_VERTICES, ICOSPHERE_VERTICES
from webmbs.exports.snapshot import STYLES, Scene, draw_frame, move_frame, snapshot_figure
from webmbs.results.series import Results
from webmbs.units import deg, km

MODELS = Path(__file__).resolve().parents[1] / "models"


@pytest.fixture(scope="module")
def chain(tmp_path_factory) -> Results:
    """A 4-segment tether over a tenth of an orbit, saved and loaded back (the exports work
    from the file alone)."""
    system = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether.from_material(
            wm.material("dyneema"), 2 * km, diameter=1e-3, n_segments=4, damping_ratio=0.1
        ),
        end_a=wm.PointMass(300.0, "a"),
        end_b=wm.PointMass(100.0, "b"),
        attitude=wm.Attitude(psi=20 * deg, alpha=5 * deg),
    )
    res = wm.Simulation(system, samples_per_orbit=100).run(orbits=0.1)
    return Results.load(res.save(tmp_path_factory.mktemp("chain") / "chain.npz"))


@pytest.fixture(scope="module")
def mmet(tmp_path_factory) -> Results:
    """models/mmet_spinup.py for 20 s: a rigid facility carrying two 2-segment tethers."""
    script = ModelScript.load(MODELS / "mmet_spinup.py")
    sim, _ = script.build(resolve_parameters(script.parameters))
    res = sim.run(20.0)
    return Results.load(res.save(tmp_path_factory.mktemp("mmet") / "mmet.npz"))


@pytest.fixture(scope="module")
def robot_web(tmp_path_factory) -> Results:
    """The 4 x 4 reference web (point-mass hub) with a robot crawling 3 m in from a corner
    at 2 m/s over 1.5 s, saved and loaded back."""
    from webmbs.web import graph_route, reference_web

    web = reference_web(4)
    route = graph_route(web.mesh, web.mesh.corners[0], web.mesh.hub)
    model = wm.with_robots(web, [wm.Robot("crawler", 0.5, route, speed=2.0)])
    res = wm.Simulation(model, solver=web.solver(slack=True, samples_per_spin=40)).run(1.5)
    return Results.load(res.save(tmp_path_factory.mktemp("web") / "web.npz"))


@pytest.fixture(scope="module")
def rigid_hub_web(tmp_path_factory) -> Results:
    """The 4 x 4 reference web with a rigid 10 kg hub (its threads on a 0.3 m rim)."""
    from webmbs.web import reference_web

    hub = wm.RigidBody.disc(10.0, 0.3, name="hub")
    web = reference_web(4, hub_mass=0.0, hub=hub, hub_radius=0.3)
    res = wm.Simulation(web, solver=web.solver(samples_per_spin=40)).run(0.5)
    return Results.load(res.save(tmp_path_factory.mktemp("hub") / "hub.npz"))


def _legend(fig) -> list[str]:
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def _pixels_near(fig, ax, point, colour, half=6) -> int:
    """How many pixels within ``half`` of the projection of 3-D ``point`` have ``colour``
    (RGB 0-255, to within 40 a channel)."""
    from mpl_toolkits.mplot3d import proj3d

    fig.canvas.draw()
    x, y, _ = proj3d.proj_transform(*point, ax.get_proj())
    px, py = ax.transData.transform((x, y))
    image = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(int)
    row, col = round(float(image.shape[0] - py)), round(float(px))
    window = image[row - half : row + half + 1, col - half : col + half + 1]
    return int((np.abs(window - np.array(colour)).max(axis=-1) <= 40).sum())


def test_snapshot_marks_the_hub_and_the_robots_apart_from_the_nodes(robot_web):
    """The snapshot's legend names the net's nodes, the hub and the robots; each has its own
    marker and colour, the hub is not among the net's dots, the robot sits where its series
    puts it, and magenta (the robots') and red (the hub's) pixels are drawn there."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import to_rgb

    from webmbs.web import reference_mesh

    fig, artists = snapshot_figure(robot_web)
    try:
        assert _legend(fig) == ["net nodes", "hub", "robots"]
        topo = Topology.of(robot_web)
        assert len(artists.nodes.get_offsets()) == topo.n_nodes - 1
        assert artists.bodies == {}
        fills = [tuple(a.get_facecolor()[0][:3]) for a in (artists.nodes, artists.hub)]
        fills.append(tuple(artists.robots.get_facecolor()[0][:3]))
        assert len(set(fills)) == 3
        scene = Scene.of(robot_web, topo, "relative", [-1])
        (robot,) = scene.robots[-1]
        assert np.allclose(np.array(artists.robots._offsets3d).T, [robot])
        # the robot has left the corner node: it lies on the thread, about 3 m in
        corner = scene.points.anchors[-1][reference_mesh(4).corners[0]]
        crawled = robot_web["robot_arc_length_crawler"].values[-1]
        assert crawled > 2.9
        assert np.linalg.norm(robot - corner) == pytest.approx(crawled, rel=1e-3)
        ax = fig.axes[0]
        magenta = [255 * c for c in to_rgb(STYLES["robots"][2])]
        red = [255 * c for c in to_rgb(STYLES["hub"][2])]
        hub = scene.points.anchors[-1][scene.marks.hub_node]
        assert _pixels_near(fig, ax, robot, magenta) >= 10
        assert _pixels_near(fig, ax, hub, red) >= 10
        assert _pixels_near(fig, ax, corner, magenta) == 0
    finally:
        plt.close(fig)


def test_rigid_hub_and_plain_tether_snapshots(rigid_hub_web, chain, tmp_path):
    """A rigid hub is drawn as the hub (a red square, its own legend entry) and no node is
    taken for it; a tether has nodes only. Both write readable PNGs."""
    import matplotlib.pyplot as plt

    fig, artists = snapshot_figure(rigid_hub_web)
    plt.close(fig)
    assert _legend(fig) == ["net nodes", "hub (rigid body)"]
    assert artists.hub is None and list(artists.bodies) == ["hub_body"]
    assert len(artists.nodes.get_offsets()) == Topology.of(rigid_hub_web).n_nodes
    fig, _ = snapshot_figure(chain)
    plt.close(fig)
    assert _legend(fig) == ["net nodes"]
    for res in (rigid_hub_web, chain):
        with Image.open(write_snapshot(res, tmp_path / "s.png")) as im:
            assert im.format == "PNG"


def test_animation_moves_the_robots_with_the_net(robot_web, tmp_path):
    """The GIF's frames move every marked artist to its sample (the robot along its
    series); a web GIF with robots is written and read back."""
    import matplotlib.pyplot as plt

    topo = Topology.of(robot_web)
    scene = Scene.of(robot_web, topo, "relative", [0, len(robot_web.time) - 1])
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    artists = draw_frame(ax, scene, 0)
    move_frame(ax, artists, scene, len(robot_web.time) - 1)
    plt.close(fig)
    assert np.allclose(np.array(artists.robots._offsets3d).T, scene.robots[-1])
    hub = scene.points.anchors[-1][[scene.marks.hub_node]]
    assert np.allclose(np.array(artists.hub._offsets3d).T, hub)
    gif = write_animation(robot_web, tmp_path / "w.gif", max_frames=3, dpi=40)
    with Image.open(gif) as im:
        assert im.n_frames == 3


def test_pvd_frames_read_back_with_the_results_arrays(chain, tmp_path):
    """meshio reads every .vtu of the series; points, lines, tension, strain, speed and mass
    are the results' (relative coordinates: the ``relative_position`` series)."""
    pvd = write_pvd(chain, tmp_path, name="chain", every=3)
    entries = read_pvd(pvd)
    picked = list(range(0, len(chain.time), 3))
    assert [t for t, _ in entries] == pytest.approx(chain.time[picked].tolist(), rel=1e-15)
    segments = np.array(chain.metadata["topology"]["segments"])
    for (_, file), k in zip(entries, picked, strict=True):
        mesh = meshio.read(file)
        assert np.allclose(mesh.points, chain["relative_position"].values[k], atol=1e-9)
        assert [c.type for c in mesh.cells] == ["line"]
        assert np.array_equal(mesh.cells[0].data, segments)
        assert np.allclose(mesh.cell_data["tension"][0], chain["tension"].values[k], rtol=1e-12)
        assert np.allclose(mesh.cell_data["strain"][0], chain["strain"].values[k], rtol=1e-12)
        v_rel = chain["velocity"].values[k] - chain["com_velocity"].values[k]
        assert np.allclose(mesh.point_data["speed"], np.linalg.norm(v_rel, axis=1), rtol=1e-12)
        assert np.allclose(
            mesh.point_data["mass"], chain.metadata["topology"]["node_masses_kg"], rtol=1e-12
        )
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "temporary files left"


def test_pvd_inertial_coordinates_are_the_position_series(chain, tmp_path):
    """With ``coordinates="inertial"`` the points are the inertial node positions."""
    (_, first), *_ = read_pvd(write_pvd(chain, tmp_path, frames=[-1], coordinates="inertial"))
    assert np.allclose(meshio.read(first).points, chain["position"].values[-1], rtol=1e-14)


def test_pvd_bodies_are_vertex_cells_with_their_id_and_mass(mmet, tmp_path):
    """A rigid body is a vertex cell (body_id 0, its mass) after the thread lines; its
    distance to every node is the inertial one (the LVLH transform is a rotation)."""
    (_, file), *_ = read_pvd(write_pvd(mmet, tmp_path, frames=[-1]))
    mesh = meshio.read(file)
    topo = Topology.of(mmet)
    assert [c.type for c in mesh.cells] == ["line", "vertex"]
    assert len(mesh.cells[0].data) == topo.n_segments == 4
    (body_point,) = mesh.cells[1].data[:, 0]
    assert mesh.cell_data["body_id"][1].tolist() == [0]
    assert mesh.cell_data["body_id"][0].tolist() == [-1] * 4
    assert mesh.point_data["mass"][body_point] == pytest.approx(topo.body_masses[0])
    inertial = np.linalg.norm(
        mmet["position"].values[-1] - mmet["body_position"].values[-1, 0], axis=1
    )
    relative = np.linalg.norm(mesh.points[: topo.n_nodes] - mesh.points[body_point], axis=1)
    assert relative == pytest.approx(inertial, rel=1e-9)


def test_glb_scene_reads_back_with_tubes_spheres_boxes_and_lines(mmet, tmp_path):
    """trimesh loads the GLB: 2 x sides vertices per thread tube, an icosphere per node, a
    box per body, and a line path whose vertex pairs are the threads' end points."""
    sides = 5
    path = write_geometry(mmet, tmp_path / "m.glb", sides=sides)
    scene = trimesh.load(path, process=False)
    topo = Topology.of(mmet)
    geometry = scene.geometry
    assert len(geometry["threads"].vertices) == 2 * sides * topo.n_segments
    assert len(geometry["nodes"].vertices) == ICOSPHERE_VERTICES * topo.n_nodes
    assert len(geometry["bodies"].vertices) == BOX_VERTICES * topo.n_bodies
    ends = geometry["thread_lines"].vertices.reshape(-1, 2, 3)
    assert len(ends) == topo.n_segments
    rel = mmet["relative_position"].values[-1]
    node_ends = topo.segments < topo.n_nodes
    assert np.allclose(ends[node_ends], rel[topo.segments[node_ends]], atol=1e-6)


def test_ply_is_one_mesh_of_every_part(chain, tmp_path):
    """The PLY holds threads, then node spheres (no bodies here) in one triangle mesh."""
    path = write_geometry(chain, tmp_path / "c.ply", frame=0, sides=6)
    mesh = trimesh.load(path, process=False)
    topo = Topology.of(chain)
    assert len(mesh.vertices) == 2 * 6 * topo.n_segments + ICOSPHERE_VERTICES * topo.n_nodes
    assert len(mesh.faces) == 2 * 6 * topo.n_segments + 80 * topo.n_nodes


def test_png_snapshot_and_gif_frame_count(chain, tmp_path):
    """PIL opens the headless snapshot; the GIF has one frame per chosen sample."""
    png = write_snapshot(chain, tmp_path / "c.png", title="chain")
    with Image.open(png) as im:
        assert im.format == "PNG" and min(im.size) > 200
    gif = write_animation(chain, tmp_path / "c.gif", max_frames=4, dpi=40)
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames == 4
    gif = write_animation(chain, tmp_path / "d.gif", frames=[0, 2], dpi=40)
    with Image.open(gif) as im:
        assert im.n_frames == 2


def test_compat_write_vtk_series_matches_the_new_writer(chain, tmp_path):
    """``webmbs.exports.legacy.write_vtk_series`` (the old signature) writes the same frames."""
    from webmbs.exports.legacy import write_vtk_series

    topo = chain.metadata["topology"]
    old = write_vtk_series(chain, topo["segments"], topo["node_masses_kg"], tmp_path / "a", every=4)
    new = write_pvd(chain, tmp_path / "b", name="tether", every=4)
    for (t_old, f_old), (t_new, f_new) in zip(read_pvd(old), read_pvd(new), strict=True):
        a, b = meshio.read(f_old), meshio.read(f_new)
        assert t_old == t_new
        assert np.array_equal(a.points, b.points)
        assert np.array_equal(a.cell_data["tension"][0], b.cell_data["tension"][0])


def test_exports_need_a_topology_and_valid_frames(chain, tmp_path):
    """Results without a stored topology, or a frame out of range, get clear errors."""
    bare = Results(chain.time, chain.series, {"model": "test"})
    with pytest.raises(wm.InputError, match="no network topology"):
        write_pvd(bare, tmp_path)
    with pytest.raises(wm.InputError, match=r"'frames' must be sample indices"):
        write_snapshot(chain, tmp_path / "x.png", frame=len(chain.time))
    with pytest.raises(wm.InputError, match=r"'path' must end in .glb or .ply"):
        write_geometry(chain, tmp_path / "x.obj")
    with pytest.raises(wm.InputError, match=r"'every' must be an integer >= 1 \(got 0\)"):
        write_pvd(chain, tmp_path, every=0)
