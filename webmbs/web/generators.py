"""Web generators: square and triangular nets of one material, and a net of any shape.

Thread sections come from the materials table (:func:`webmbs.catalogue.materials.material`, or a
:class:`~webmbs.catalogue.materials.Material`): a solid round thread of ``thread_diameter`` [m].

Choices made here (the hub must sit at the origin and be a node):

- **Square** (:func:`square_web`): a (divisions + 1)^2 grid of side ``side`` centred on the
  hub; corners are the grid corners, counter-clockwise from (-, -). With an even number of
  divisions and no ``hub_size`` the centre grid node is the hub. Otherwise the hub is a
  square of ``hub_size`` (a whole number of grid spacings with the parity of ``divisions``;
  one spacing when ``divisions`` is odd and ``hub_size`` is None): the grid nodes inside it
  are removed, a hub node is added at the centre and joined by "tie" threads to the grid
  nodes on the hub square's edge (the hub's rigid structure). ``diagonals=True`` adds *both*
  diagonals of every cell (crossing, not joined where they cross), which keeps the net's
  four-fold symmetry.
- **Triangular** (:func:`triangular_web`): an equilateral triangle cut into divisions^2
  small triangles, its centroid at the origin and corner 0 on +y. When ``divisions`` is a
  multiple of 3 the centroid is a lattice node and is the hub; otherwise it is the centroid
  of one small triangle, and a hub node there is joined to that triangle's three nodes by
  "tie" threads.
- Hub areas are covered in the ``cells`` by triangles fanning from the hub node.
- ``radials=True`` joins the hub to every node of the outer edge ("radial");
  ``corner_tethers=True`` joins the hub to every corner ("tie"). Threads cross freely. A
  pair of nodes already joined is not joined again (the first thread made stays).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.catalogue.materials import Material
from webmbs.catalogue.materials import material as material_named
from webmbs.errors import InputError
from webmbs.web.mesh import MAX_SIZE, WebMesh


def _material(value: Material | str) -> Material:
    if isinstance(value, Material):
        return value
    if isinstance(value, str):
        return material_named(value)
    raise InputError(
        f"'material' must be a Material or a material name (got {type(value).__name__} {value!r})"
    )


#: Shortest cell edge a generator makes [m] (the topology check takes threads shorter
#: than 1e-12 of a web of 1 m or less as zero-length).
MIN_CELL = 1e-6


def _cell(name: str, side: float, n: int) -> float:
    """The cell edge ``side / n`` [m], refused below :data:`MIN_CELL`."""
    h = side / n
    if not h >= MIN_CELL:
        raise InputError(
            f"'{name}' / 'divisions' must give cells of at least {MIN_CELL!r} m "
            f"(got side {side!r} m, {n} divisions: {h!r} m)"
        )
    return h


class _Net:
    """Nodes, threads (pair -> kind, first one kept) and cells while a generator builds."""

    def __init__(self) -> None:
        self.positions: list[tuple[float, float, float]] = []
        self.names: list[str] = []
        self.threads: dict[tuple[int, int], str] = {}
        self.cells: list[tuple[int, ...]] = []

    def node(self, x: float, y: float, name: str) -> int:
        self.positions.append((x, y, 0.0))
        self.names.append(name)
        return len(self.positions) - 1

    def join(self, i: int, j: int, kind: str) -> None:
        self.threads.setdefault((min(i, j), max(i, j)), kind)

    def spokes(self, hub: int, nodes: Sequence[int], kind: str) -> None:
        for node in nodes:
            self.join(hub, node, kind)

    def mesh(
        self,
        material: Material | str,
        diameter: float,
        tie_diameter: float | None,
        corners: Sequence[int],
        hub: int,
    ) -> WebMesh:
        kinds = tuple(self.threads.values())
        d = v.positive("thread_diameter", diameter, "m")
        d_tie = d if tie_diameter is None else v.positive("tie_diameter", tie_diameter, "m")
        for name, value in (("thread_diameter", d), ("tie_diameter", d_tie)):
            if not math.pi / 4.0 * value * value < math.inf:
                raise InputError(f"'{name}' must give a finite area pi d^2 / 4 [m] (got {value!r})")
        diameters = np.array([d_tie if k == "tie" else d for k in kinds])
        return web_from_graph(
            np.array(self.positions),
            np.array(list(self.threads), dtype=int),
            material=material,
            thread_diameter=diameters,
            thread_kind=kinds,
            cells=tuple(self.cells),
            corners=tuple(corners),
            hub=hub,
            node_names=tuple(self.names),
        )


def square_web(
    side: float,
    divisions: int,
    *,
    material: Material | str,
    thread_diameter: float,
    diagonals: bool = False,
    radials: bool = False,
    hub_size: float | None = None,
    corner_tethers: bool = False,
    tie_diameter: float | None = None,
) -> WebMesh:
    """A square net of side ``side`` [m] with ``divisions`` cells along each edge.

    ``thread_diameter`` [m] is that of every thread, ``tie_diameter`` [m] that of the "tie"
    threads (default: the same); ``hub_size`` [m] the side of the hub square (see the
    module notes for the hub, the diagonals and the radials). ``divisions`` is refused
    before anything is built when the model would not fit in memory
    (:func:`webmbs.validators.fits_in_memory`).
    """
    side = v.positive("side", side, "m")
    if side > MAX_SIZE:
        raise InputError(f"'side' must be <= {MAX_SIZE:g} [m] (got {side!r})")
    n = v.integer_at_least("divisions", divisions, 1)
    diagonals, radials = v.flag("diagonals", diagonals), v.flag("radials", radials)
    corner_tethers = v.flag("corner_tethers", corner_tethers)
    # (n + 1)^2 nodes and at most 4 threads per node (mesh, both diagonals, spokes)
    v.fits_in_memory(
        "divisions", n, lambda k: v.model_bytes(5 * (k + 1) ** 2), "a square web that fine"
    )
    h = _cell("side", side, n)
    k = _hub_spacings(n, h, side, hub_size)
    lo, hi = (n - k) // 2, (n + k) // 2  # grid lines bounding the hub square
    net = _Net()
    index = _grid(net, n, side, h, lo, hi)
    corners = [index[0, 0], index[0, n], index[n, n], index[n, 0]]
    for number, node in enumerate(corners):
        net.names[node] = f"corner {number}"
    _grid_threads(net, index, n, lo, hi, diagonals)
    hub = _square_hub(net, index, n, k, lo, hi)
    if radials:
        edge = [node for (r, c), node in index.items() if r in (0, n) or c in (0, n)]
        net.spokes(hub, edge, "radial")
    if corner_tethers:
        net.spokes(hub, corners, "tie")
    return net.mesh(material, thread_diameter, tie_diameter, corners, hub)


def _hub_spacings(n: int, h: float, side: float, hub_size: float | None) -> int:
    """The hub square's side in grid spacings ``h`` [m]: 0 (the centre node is the hub) or 1
    by the parity of ``n`` without ``hub_size`` [m], else ``hub_size / h``, checked."""
    if hub_size is None:
        return n % 2
    size = v.positive("hub_size", hub_size, "m")
    k = round(size / h)
    if abs(k * h - size) > 1e-9 * side or k < 1 or k > n or (n - k) % 2:
        raise InputError(
            f"'hub_size' must be a whole number (1 to {n}) of grid spacings {h!r} [m] with "
            f"the parity of 'divisions' {n}, so the hub square is centred (got {size!r})"
        )
    return k


def _grid(net: _Net, n: int, side: float, h: float, lo: int, hi: int) -> dict[tuple[int, int], int]:
    """Add the grid nodes outside the hub square (grid lines ``lo`` to ``hi``), row by row;
    return their indices by (row, column)."""
    index: dict[tuple[int, int], int] = {}
    for r in range(n + 1):
        for c in range(n + 1):
            if not (lo < r < hi and lo < c < hi):
                index[r, c] = net.node(-side / 2 + c * h, -side / 2 + r * h, f"r{r}c{c}")
    return index


def _grid_threads(
    net: _Net, index: dict[tuple[int, int], int], n: int, lo: int, hi: int, diagonals: bool
) -> None:
    """Join grid neighbours ("mesh"), and add the cells outside the hub square with, if
    ``diagonals``, both their diagonals."""
    for (r, c), node in index.items():
        for other in ((r, c + 1), (r + 1, c)):
            if other in index:
                net.join(node, index[other], "mesh")
    in_hub = [(r, c) for r in range(lo, hi) for c in range(lo, hi)]
    for r in range(n):
        for c in range(n):
            if (r, c) in in_hub:
                continue
            quad = (index[r, c], index[r, c + 1], index[r + 1, c + 1], index[r + 1, c])
            net.cells.append(quad)
            if diagonals:
                net.join(quad[0], quad[2], "diagonal")
                net.join(quad[1], quad[3], "diagonal")


def _square_hub(
    net: _Net, index: dict[tuple[int, int], int], n: int, k: int, lo: int, hi: int
) -> int:
    """The hub node: the centre grid node (``k == 0``), or a new node at the origin tied to
    the ring of grid nodes round the hub square, its area fanned into triangles."""
    if k == 0:
        hub = index[n // 2, n // 2]
        net.names[hub] = "hub"
        return hub
    hub = net.node(0.0, 0.0, "hub")
    ring = [(lo, c) for c in range(lo, hi)] + [(r, hi) for r in range(lo, hi)]
    ring += [(hi, c) for c in range(hi, lo, -1)] + [(r, lo) for r in range(hi, lo, -1)]
    ring_nodes = [index[rc] for rc in ring]
    net.spokes(hub, ring_nodes, "tie")
    following = ring_nodes[1:] + ring_nodes[:1]
    net.cells += [(hub, a, b) for a, b in zip(ring_nodes, following, strict=True)]
    return hub


def triangular_web(
    side: float,
    divisions: int,
    *,
    material: Material | str,
    thread_diameter: float,
    radials: bool = False,
    corner_tethers: bool = False,
    tie_diameter: float | None = None,
) -> WebMesh:
    """An equilateral triangular net of side ``side`` [m], ``divisions`` threads per edge.

    Thread diameters [m] as for :func:`square_web`; see the module notes for the hub.
    """
    side = v.positive("side", side, "m")
    if side > MAX_SIZE:
        raise InputError(f"'side' must be <= {MAX_SIZE:g} [m] (got {side!r})")
    n = v.integer_at_least("divisions", divisions, 1)
    radials, corner_tethers = v.flag("radials", radials), v.flag("corner_tethers", corner_tethers)
    # (n + 1)(n + 2) / 2 nodes, 3 n (n + 1) / 2 mesh threads and the spokes
    v.fits_in_memory(
        "divisions", n, lambda k: v.model_bytes(2 * (k + 1) * (k + 2)), "a triangular web that fine"
    )
    _cell("side", side, n)
    net = _Net()
    index = _triangle_lattice(net, side, n)
    corners = [index[0, 0], index[n, 0], index[0, n]]
    for number, node in enumerate(corners):
        net.names[node] = f"corner {number}"
    hub = _triangle_hub(net, index, n)
    if radials:
        edge = [node for (i, j), node in index.items() if i == 0 or j == 0 or i + j == n]
        net.spokes(hub, edge, "radial")
    if corner_tethers:
        net.spokes(hub, corners, "tie")
    return net.mesh(material, thread_diameter, tie_diameter, corners, hub)


def _triangle_lattice(net: _Net, side: float, n: int) -> dict[tuple[int, int], int]:
    """Add the lattice nodes of the triangle of ``side`` [m] (corner 0 on +y, centroid at
    the origin) and the threads of its ``n``^2 small triangles; return the nodes by (i, j)."""
    radius = side / math.sqrt(3.0)
    a, b, c = (radius * np.array([math.cos(t), math.sin(t)]) for t in np.radians([90, 210, 330]))
    index: dict[tuple[int, int], int] = {}
    for i in range(n + 1):
        for j in range(n + 1 - i):
            x, y = a + i * (b - a) / n + j * (c - a) / n
            index[i, j] = net.node(float(x), float(y), f"t{i}_{j}")
    for (i, j), node in index.items():
        for other in ((i + 1, j), (i, j + 1)):
            if other in index:
                net.join(node, index[other], "mesh")
        if (i + 1, j) in index and (i, j + 1) in index:
            net.join(index[i + 1, j], index[i, j + 1], "mesh")
    return index


def _triangle_hub(net: _Net, index: dict[tuple[int, int], int], n: int) -> int:
    """The hub node at the centroid (a lattice node when 3 divides ``n``, else a new node
    tied to the small triangle round it), and the cells: the small triangles, the hub's
    fanned."""
    up = [(index[i, j], index[i + 1, j], index[i, j + 1]) for (i, j) in index if i + j < n]
    down = [
        (index[i + 1, j], index[i + 1, j + 1], index[i, j + 1]) for (i, j) in index if i + j < n - 1
    ]
    q = n // 3
    if n % 3 == 0:
        hub = index[q, q]
        net.positions[hub] = (0.0, 0.0, 0.0)  # the centroid, without round-off
        net.names[hub] = "hub"
        net.cells = up + down
        return hub
    # the small triangle whose centroid is the web's: up from (q, q), or down
    if n % 3 == 1:
        centre = (index[q, q], index[q + 1, q], index[q, q + 1])
    else:
        centre = (index[q + 1, q], index[q + 1, q + 1], index[q, q + 1])
    hub = net.node(0.0, 0.0, "hub")
    net.spokes(hub, centre, "tie")
    fan = [(hub, centre[m], centre[(m + 1) % 3]) for m in range(3)]
    net.cells = [cell for cell in up + down if cell != centre] + fan
    return hub


def _per_thread(name: str, value: Any, s: int, unit: str) -> np.ndarray:
    if value is None:
        raise InputError(
            f"'{name}' must be a number or ({s},) values{v.unit_suffix(unit)} (got None)"
        )
    arr = v.real_array(name, value, unit)
    if arr.shape not in ((), (s,)):
        raise InputError(f"'{name}' must be a number or have shape ({s},) (got {arr.shape})")
    return np.broadcast_to(arr, (s,)).copy()


def web_from_graph(
    positions: Any,
    threads: Any,
    *,
    material: Material | str | None = None,
    thread_diameter: Any = None,
    thread_area: Any = None,
    thread_modulus: Any = None,
    thread_density: Any = None,
    thread_strength: Any = None,
    thread_kind: str | Sequence[str] = "mesh",
    cells: Sequence[Sequence[int]] = (),
    corners: Sequence[int] = (),
    hub: int | None = None,
    node_names: Sequence[str] = (),
) -> WebMesh:
    """A net of any shape: node ``positions`` [m] (n, 3) or (n, 2) (then z = 0) and
    ``threads`` (s, 2) node index pairs.

    Sections: exactly one of ``thread_diameter`` [m] (solid round) or ``thread_area``
    [m^2], and either a ``material`` (E, density and strength from the table) or
    ``thread_modulus`` [Pa] and ``thread_density`` [kg/m^3] (``thread_strength`` [Pa]
    optional, NaN if unknown). Each is a number or one value per thread, as is
    ``thread_kind``.
    """
    pos = v.real_array("positions", positions, "m")
    if pos.ndim == 2 and pos.shape[1] == 2:
        pos = np.column_stack([pos, np.zeros(len(pos))])
    pairs = _thread_pairs(threads)
    s = len(pairs)
    area = _areas(thread_diameter, thread_area, s)
    thread_modulus, thread_density, thread_strength = _constants(
        material, thread_modulus, thread_density, thread_strength
    )
    return WebMesh(
        positions=pos,
        threads=pairs,
        thread_area=area,
        thread_modulus=_per_thread("thread_modulus", thread_modulus, s, "Pa"),
        thread_density=_per_thread("thread_density", thread_density, s, "kg/m^3"),
        thread_strength=_strengths(thread_strength, s),
        thread_kind=_kinds(thread_kind, s),
        cells=tuple(v.node_indices("cells", c) for c in v.records("cells", cells, "polygons")),
        corners=v.node_indices("corners", corners),
        hub=hub,
        node_names=v.strings("node_names", node_names),
    )


def _areas(diameter: Any, area: Any, s: int) -> np.ndarray:
    """Per-thread section areas [m^2] from exactly one of ``diameter`` [m] (solid round)
    or ``area`` [m^2], each a number or (s,) values."""
    if (diameter is None) == (area is None):
        raise InputError(
            "give exactly one of 'thread_diameter' [m] or 'thread_area' [m^2] "
            f"(got thread_diameter={diameter!r}, thread_area={area!r})"
        )
    if diameter is None:
        return _per_thread("thread_area", area, s, "m^2")
    d = _per_thread("thread_diameter", diameter, s, "m")
    if (d <= 0).any():
        raise InputError(f"'thread_diameter' must be > 0 [m] (got {float(d.min())!r})")
    with np.errstate(over="ignore", under="ignore"):  # refused below, by name
        areas = math.pi / 4.0 * d**2
    if not np.all((areas > 0.0) & np.isfinite(areas)):
        raise InputError(
            "'thread_diameter' must give areas pi d^2 / 4 > 0 and finite [m] "
            f"(got {v.short_repr(d)})"
        )
    return areas


def _constants(
    material: Material | str | None, modulus: Any, density: Any, strength: Any
) -> tuple[Any, Any, Any]:
    """(modulus [Pa], density [kg/m^3], strength [Pa]): a material's, or those given."""
    if material is not None:
        if modulus is not None or density is not None or strength is not None:
            raise InputError(
                "give either 'material' or 'thread_modulus' [Pa], 'thread_density' [kg/m^3] and "
                "'thread_strength' [Pa], not both"
            )
        mat = _material(material)
        return mat.youngs_modulus, mat.density, mat.ultimate_strength
    if modulus is None or density is None:
        raise InputError(
            "give a 'material', or both 'thread_modulus' [Pa] and 'thread_density' [kg/m^3] "
            f"(got thread_modulus={modulus!r}, thread_density={density!r})"
        )
    return modulus, density, strength


def _thread_pairs(threads: Any) -> np.ndarray:
    """``threads`` as an (s, 2) integer array, or InputError (ragged, strings, floats)."""
    expected = "an (s, 2) array of node index pairs"
    arr = v.numeric_array("threads", threads, expected)
    raw = np.asarray(threads)
    if arr.ndim != 2 or arr.shape[1] != 2 or raw.dtype.kind not in "iu":
        raise InputError(
            f"'threads' must be {expected} (integers) (got shape {arr.shape}, dtype {raw.dtype})"
        )
    return raw.astype(int)


def _strengths(value: Any, s: int) -> np.ndarray:
    """Per-thread strengths [Pa]: a number, (s,) values, or None / NaN for unknown."""
    if value is None:
        return np.full(s, math.nan)
    arr = v.numeric_array("thread_strength", value, "a number or (s,) values or NaN", "Pa")
    if arr.shape not in ((), (s,)):
        raise InputError(
            f"'thread_strength' must be a number or have shape ({s},) (got {arr.shape})"
        )
    return np.broadcast_to(arr, (s,)).copy()


def _kinds(value: Any, s: int) -> tuple[str, ...]:
    """One thread kind for all threads, or one per thread."""
    return (value,) * s if isinstance(value, str) else v.strings("thread_kind", value)


__all__ = ["square_web", "triangular_web", "web_from_graph"]
