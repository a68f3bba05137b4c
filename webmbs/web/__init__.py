"""Space-webs: planar cable nets, their generators, graph routes, export and spin equilibrium.

Pure numpy, scipy and trimesh (no Exudyn):

- :mod:`~webmbs.web.mesh`: :class:`WebMesh`, the net in its own plane coordinates (x-y
  plane, +z normal, origin at the hub) with per-thread sections and lumped masses.
- :mod:`~webmbs.web.generators`: :func:`square_web`, :func:`triangular_web` and
  :func:`web_from_graph` for any shape.
- :mod:`~webmbs.web.topology`: the checks a mesh passes when built, shortest routes along
  the threads (:func:`graph_route`) and the threads of a route (:func:`path_threads`).
- :mod:`~webmbs.web.export`: :func:`to_trimesh` (faces) and :func:`threads_path` (lines).
- :mod:`~webmbs.web.equilibrium`: :func:`centrifugal_equilibrium`, the shape and tensions
  of the net spinning about its hub.
- :mod:`~webmbs.web.system`: :class:`WebSystem`, a web spinning on an orbit: the model
  :class:`webmbs.Simulation` runs (it only builds the network; the engine holds Exudyn).
"""

from webmbs.web.equilibrium import (
    EquilibriumError,
    WebEquilibrium,
    centrifugal_equilibrium,
    largest_spin_rate,
)
from webmbs.web.export import threads_path, to_trimesh
from webmbs.web.generators import square_web, triangular_web, web_from_graph
from webmbs.web.mesh import THREAD_KINDS, WebMesh
from webmbs.web.system import WebSystem, web_plane_basis
from webmbs.web.topology import check_topology, graph_route, path_threads

__all__ = [
    "THREAD_KINDS",
    "EquilibriumError",
    "WebEquilibrium",
    "WebMesh",
    "WebSystem",
    "centrifugal_equilibrium",
    "check_topology",
    "graph_route",
    "largest_spin_rate",
    "path_threads",
    "square_web",
    "threads_path",
    "to_trimesh",
    "triangular_web",
    "web_from_graph",
    "web_plane_basis",
]
