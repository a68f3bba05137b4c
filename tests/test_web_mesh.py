"""Web meshes: the generators' geometry and masses, the topology checks, graph routes and
the trimesh export."""

from __future__ import annotations

import dataclasses
import io
import math

import numpy as np
import pytest
import trimesh

from webmbs.catalogue.materials import material
from webmbs.errors import InputError
from webmbs.web import (
    WebMesh,
    graph_route,
    path_threads,
    square_web,
    threads_path,
    to_trimesh,
    triangular_web,
    web_from_graph,
)

KEVLAR = material("kevlar")
D = 1e-3  # thread diameter [m]
AREA = math.pi * D**2 / 4


def square(n: int = 4, **kw) -> WebMesh:
    return square_web(100.0, n, material="kevlar", thread_diameter=D, **kw)


def chain(n: int) -> WebMesh:
    """n threads of 1 m along +x from the hub."""
    pos = np.column_stack([np.arange(n + 1.0), np.zeros(n + 1)])
    pairs = np.column_stack([np.arange(n), np.arange(1, n + 1)])
    return web_from_graph(pos, pairs, material=KEVLAR, thread_diameter=D, hub=0)


def test_even_square_grid_geometry() -> None:
    """An even square web is the (n+1)^2 grid with 2n(n+1) threads of side/n and n^2 cells,
    its hub the centre node at the origin and its corners at (+-side/2, +-side/2), ccw."""
    web = square(4)
    assert (web.n_nodes, web.n_threads, len(web.cells)) == (25, 40, 16)
    np.testing.assert_allclose(web.rest_lengths, 25.0, rtol=1e-15)
    assert web.hub is not None and web.node_names[web.hub] == "hub"
    np.testing.assert_array_equal(web.positions[web.hub], 0.0)
    np.testing.assert_allclose(
        web.positions[list(web.corners), :2], [[-50, -50], [50, -50], [50, 50], [-50, 50]]
    )
    assert web.size == pytest.approx(50.0 * math.sqrt(2.0), rel=1e-15)
    assert set(web.thread_kind) == {"mesh"}


def test_odd_square_hub_is_tied_to_the_central_cell() -> None:
    """With an odd number of divisions a hub node is added at the origin and tied to the four
    corners of the central cell, which becomes four triangles; no grid node is removed."""
    web = square(5)
    ties = web.threads_of_kind("tie")
    assert web.n_nodes == 36 + 1 and len(ties) == 4
    assert web.hub == web.n_nodes - 1
    np.testing.assert_allclose(web.rest_lengths[ties], 10.0 * math.sqrt(2.0), rtol=1e-14)
    assert len(web.cells) == 25 - 1 + 4


def test_hub_size_removes_the_grid_inside_the_hub_square() -> None:
    """A hub square of two spacings on a 6x6 grid removes the one node inside it and ties the
    eight nodes on its edge to the hub; a size that is not centred on the grid is refused."""
    web = square_web(60.0, 6, material="kevlar", thread_diameter=D, hub_size=20.0)
    assert web.n_nodes == 49 - 1 + 1
    ties = web.threads_of_kind("tie")
    assert len(ties) == 8
    np.testing.assert_allclose(np.sort(web.rest_lengths[ties]), [10] * 4 + [10 * 2**0.5] * 4)
    with pytest.raises(InputError, match=r"'hub_size' must be a whole .* centred \(got 10.0\)"):
        square_web(60.0, 6, material="kevlar", thread_diameter=D, hub_size=10.0)


def test_diagonals_radials_and_corner_tethers() -> None:
    """diagonals adds both diagonals of each of the n^2 cells (length h sqrt 2); radials one
    thread from the hub to each of the 4n edge nodes; corner tethers join a pair already
    joined by a radial only once."""
    web = square(4, diagonals=True, radials=True, corner_tethers=True)
    diag = web.threads_of_kind("diagonal")
    assert len(diag) == 2 * 16
    np.testing.assert_allclose(web.rest_lengths[diag], 25.0 * math.sqrt(2.0), rtol=1e-14)
    assert len(web.threads_of_kind("radial")) == 16
    assert len(web.threads_of_kind("tie")) == 0  # the corners already have their radials
    tethered = square(4, corner_tethers=True)
    tethers = tethered.threads_of_kind("tie")
    assert len(tethers) == 4
    np.testing.assert_allclose(tethered.rest_lengths[tethers], 50 * math.sqrt(2.0), rtol=1e-14)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 6])
def test_triangular_web_geometry(n: int) -> None:
    """A triangular web has (n+1)(n+2)/2 lattice nodes and 3n(n+1)/2 threads of side/n, its
    corners side/sqrt(3) from the origin; the hub is the centroid node when 3 divides n,
    else an added node tied to the three nodes of the small triangle round the centroid."""
    web = triangular_web(30.0, n, material="kevlar", thread_diameter=D)
    added = n % 3 != 0
    assert web.n_nodes == (n + 1) * (n + 2) // 2 + added
    mesh_threads = web.threads_of_kind("mesh")
    assert len(mesh_threads) == 3 * n * (n + 1) // 2
    np.testing.assert_allclose(web.rest_lengths[mesh_threads], 30.0 / n, rtol=1e-13)
    corners = web.positions[list(web.corners)]
    np.testing.assert_allclose(np.linalg.norm(corners, axis=1), 30.0 / math.sqrt(3.0))
    np.testing.assert_array_equal(web.positions[web.hub], 0.0)
    ties = web.threads_of_kind("tie")
    assert len(ties) == 3 * added
    # the hub is at the centroid of an equilateral triangle of side `side / n`
    np.testing.assert_allclose(web.rest_lengths[ties], 30.0 / n / math.sqrt(3.0), rtol=1e-13)
    assert len(web.cells) == n * n + 2 * added


def test_lumped_masses_sum_to_the_thread_mass() -> None:
    """Thread mass is rho A L; lumping gives each end half, so the node masses sum to the
    total and a grid corner (two threads) gets one thread's mass."""
    web = square(4)
    total = KEVLAR.density * AREA * 40 * 25.0
    assert web.total_mass == pytest.approx(total, rel=1e-14)
    masses = web.lumped_masses()
    assert masses.sum() == pytest.approx(total, rel=1e-14)
    assert masses[web.corners[0]] == pytest.approx(KEVLAR.density * AREA * 25.0, rel=1e-14)
    assert masses[web.hub] == pytest.approx(2 * KEVLAR.density * AREA * 25.0, rel=1e-14)


def test_records_are_frozen_and_sections_come_from_the_material() -> None:
    """The arrays are read-only and the record immutable; E, rho and strength are the
    table's, by name or record."""
    web = square(2)
    with pytest.raises(ValueError, match="read-only"):
        web.positions[0, 0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        web.hub = 0  # type: ignore[misc]
    assert np.all(web.thread_modulus == KEVLAR.youngs_modulus)
    assert np.all(web.thread_strength == KEVLAR.ultimate_strength)
    np.testing.assert_allclose(web.thread_area, AREA, rtol=1e-15)
    by_record = square_web(100.0, 2, material=KEVLAR, thread_diameter=D)
    np.testing.assert_array_equal(by_record.thread_density, web.thread_density)


def test_web_from_graph_sections_and_planar_positions() -> None:
    """(n, 2) positions get z = 0; explicit per-thread sections are kept; an unknown strength
    is NaN."""
    web = web_from_graph(
        [[0, 0], [1, 0], [0, 2]],
        [[0, 1], [0, 2]],
        thread_area=[1e-6, 2e-6],
        thread_modulus=1e9,
        thread_density=1000.0,
        thread_kind=["mesh", "radial"],
        hub=0,
    )
    assert web.positions.shape == (3, 3) and np.all(web.positions[:, 2] == 0.0)
    np.testing.assert_allclose(web.axial_stiffness, [1e3, 2e3])
    np.testing.assert_allclose(web.thread_mass, [1e-3, 4e-3])
    assert np.isnan(web.thread_strength).all()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"divisions": 0}, r"'divisions' must be an integer >= 1 \(got 0\)"),
        ({"divisions": 2.0}, r"'divisions' must be an integer >= 1 \(got float 2.0\)"),
        ({"side": -1.0}, r"'side' must be > 0 \[m\] \(got -1.0\)"),
        ({"thread_diameter": 0.0}, r"'thread_diameter' must be > 0 \[m\] \(got 0.0\)"),
        ({"material": "kevlarr"}, r"did you mean \['Kevlar 49'\]"),
    ],
)
def test_generator_input_errors(kwargs: dict, message: str) -> None:
    """Bad generator arguments raise InputError naming the argument and the value."""
    args = {"side": 10.0, "divisions": 2, "material": "kevlar", "thread_diameter": D, **kwargs}
    with pytest.raises(InputError, match=message):
        square_web(**args)


def graph(pos: list, pairs: list, **kw) -> WebMesh:
    return web_from_graph(
        pos, pairs, thread_area=1e-6, thread_modulus=1e9, thread_density=1e3, **kw
    )


@pytest.mark.parametrize(
    ("pos", "pairs", "message"),
    [
        (
            [[0, 0], [1, 0], [5, 0], [6, 0]],
            [[0, 1], [2, 3]],
            r"got 2 separate parts: the largest has 2 nodes; the others contain node 2 \('n2'\)",
        ),
        (
            [[0, 0], [1, 0], [1, 0]],
            [[0, 1], [1, 2]],
            r"length > 0 \[m\] \(got thread 1 joining node 1 \('n1'\) and node 2",
        ),
        (
            [[0, 0], [1, 0], [0, 1]],
            [[0, 1], [1, 2], [1, 0]],
            r"got threads 0 and 2 both joining nodes 0 and 1",
        ),
        ([[0, 0], [1, 0]], [[0, 1], [1, 1]], r"got thread 1 joining node 1 \('n1'\) to itself"),
        ([[0, 0], [1, 0]], [[0, 1], [1, 2]], r"index the 2 nodes \(0 to 1\) \(got thread 1 "),
    ],
    ids=["disconnected", "zero-length", "duplicate", "self-loop", "out-of-range"],
)
def test_topology_errors_name_the_culprits(pos: list, pairs: list, message: str) -> None:
    """Each topology fault is refused with the threads or nodes at fault in the message."""
    with pytest.raises(InputError, match=message):
        graph(pos, pairs)


def test_hub_must_be_at_the_origin() -> None:
    """The web's coordinates are centred on the hub, so a hub elsewhere is refused."""
    with pytest.raises(InputError, match="hub node 1 must be the origin"):
        graph([[0, 0], [1, 0]], [[0, 1]], hub=1)


def test_graph_route_is_shortest_by_length_not_by_hops() -> None:
    """Dijkstra by rest length takes the three short threads (2.03 m), not the two long ones
    (10.2 m) a fewest-threads search would take."""
    pos = [[0, 0], [1, 5], [2, 0], [0.7, 0.1], [1.3, 0.1]]
    pairs = [[0, 1], [1, 2], [0, 3], [3, 4], [4, 2]]
    web = graph(pos, pairs, hub=0)
    assert graph_route(web, 0, 2) == (0, 3, 4, 2)
    assert path_threads(web, (0, 3, 4, 2)) == (2, 3, 4)
    assert graph_route(web, "n2", "n0") == (2, 4, 3, 0)
    assert graph_route(web, 1, 1) == (1,)


def test_square_route_from_corner_to_corner() -> None:
    """Across a plain grid the shortest route between opposite corners is 2 side long
    (2n threads); with diagonals it is the diagonal, n threads of h sqrt 2."""
    web = square(4)
    route = graph_route(web, web.corners[0], web.corners[2])
    assert len(route) == 9
    assert web.rest_lengths[list(path_threads(web, route))].sum() == pytest.approx(200.0)
    diag = square(4, diagonals=True)
    route = graph_route(diag, "corner 0", "corner 2")
    assert len(route) == 5 and diag.hub in route


def test_route_errors() -> None:
    """A node index out of range, an unknown name, or a path step without a thread is
    refused."""
    web = chain(3)
    with pytest.raises(InputError, match=r"'end' must index the 4 nodes \(0 to 3\) \(got 7\)"):
        graph_route(web, 0, 7)
    with pytest.raises(InputError, match="'start' must be a node name"):
        graph_route(web, "nowhere", 1)
    with pytest.raises(InputError, match="got nodes 1 and 3 at path positions 1 and 2"):
        path_threads(web, (0, 1, 3))


def test_trimesh_faces_cover_the_web() -> None:
    """The fan-triangulated cells keep the node order and cover the web's area: side^2 for a
    square (with or without a hub fan), sqrt(3)/4 side^2 for a triangle."""
    for web, area in (
        (square(4), 100.0**2),
        (square(5), 100.0**2),
        (triangular_web(30.0, 4, material="kevlar", thread_diameter=D), 3**0.5 / 4 * 900.0),
    ):
        surface = to_trimesh(web)
        np.testing.assert_array_equal(surface.vertices, web.positions)
        assert surface.area == pytest.approx(area, rel=1e-12)
        assert len(surface.faces) == sum(len(c) - 2 for c in web.cells)


def test_ply_and_glb_round_trip_a_deformed_web() -> None:
    """A deformed configuration written as PLY and GLB reads back with the same vertices,
    exactly as rounded to float32 (the precision both files store)."""
    web = square(4)
    rng = np.random.default_rng(1)
    moved = web.positions + rng.normal(scale=0.5, size=web.positions.shape)
    surface = to_trimesh(web, moved)
    ply = trimesh.load(io.BytesIO(surface.export(file_type="ply")), file_type="ply", process=False)
    np.testing.assert_array_equal(ply.vertices, moved.astype(np.float32))
    np.testing.assert_array_equal(ply.faces, surface.faces)
    scene = trimesh.load(
        io.BytesIO(surface.export(file_type="glb")), file_type="glb", process=False
    )
    (glb,) = scene.geometry.values()
    np.testing.assert_array_equal(glb.vertices, moved.astype(np.float32))


def test_threads_path_has_one_line_per_thread() -> None:
    """Every thread is one Line entity between its two nodes; through GLB the path comes back
    as the threads' end points in thread order (rounded to float32, as above)."""
    web = square(3, diagonals=True)
    path = threads_path(web)
    assert len(path.entities) == web.n_threads
    np.testing.assert_array_equal([e.points for e in path.entities], web.threads)
    np.testing.assert_array_equal(path.vertices, web.positions)
    blob = trimesh.Scene(path).export(file_type="glb")
    (lines,) = trimesh.load(io.BytesIO(blob), file_type="glb").geometry.values()
    ends = web.positions[web.threads].reshape(-1, 3)
    np.testing.assert_array_equal(lines.vertices, ends.astype(np.float32))


def test_export_errors() -> None:
    """A web without cells has no faces, and positions must match the nodes."""
    with pytest.raises(InputError, match="'mesh' must have cells"):
        to_trimesh(chain(2))
    with pytest.raises(InputError, match=r"'positions' must have shape \(3, 3\) \(got \(2, 3\)\)"):
        threads_path(chain(2), np.zeros((2, 3)))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"thread_area": [1e-6, -1e-6]}, r"'thread_area' must be > 0 \[m\^2\] \(got -1e-06 for"),
        ({"thread_density": [1.0, -2.0]}, r"'thread_density' must be >= 0 \[kg/m\^3\]"),
        ({"thread_strength": [1e9, 0.0]}, r"'thread_strength' must be \(2,\) values > 0 \[Pa\]"),
        ({"thread_kind": ("mesh", "rope")}, r"'thread_kind' must be one of .* \(got 'rope'\)"),
        ({"corners": (1, 1)}, r"'corners' must not repeat a node \(got \(1, 1\)\)"),
        ({"cells": ((0, 1),)}, r"'cells' must be polygons of >= 3 distinct nodes"),
        ({"node_names": ("a", "a", "b")}, r"'node_names' must be 3 unique strings"),
    ],
)
def test_record_value_errors(change: dict, message: str) -> None:
    """WebMesh checks every per-thread value and the node lists, naming the argument."""
    fields = {
        "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        "threads": [[0, 1], [0, 2]],
        "thread_area": [1e-6, 1e-6],
        "thread_modulus": [1e9, 1e9],
        "thread_density": [1e3, 1e3],
        "thread_strength": [np.nan, np.nan],
        "thread_kind": ("mesh", "mesh"),
        **change,
    }
    with pytest.raises(InputError, match=message):
        WebMesh(**fields)
