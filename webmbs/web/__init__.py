"""Space-webs: planar cable nets, their generators, spin equilibrium, the web model and its
stability.

Model and analysis (pure numpy and scipy; the engine holds Exudyn):

- :mod:`~webmbs.web.mesh`: :class:`WebMesh`, the net in its own plane coordinates (x-y
  plane, +z normal, origin at the hub) with per-thread sections and lumped masses.
- :mod:`~webmbs.web.generators`: :func:`square_web`, :func:`triangular_web` and
  :func:`web_from_graph` for any shape.
- :mod:`~webmbs.web.topology`: the checks a mesh passes when built, shortest routes along
  the threads (:func:`graph_route`) and the threads of a route (:func:`path_threads`).
- :mod:`~webmbs.web.equilibrium`: :func:`centrifugal_equilibrium`, the shape and tensions
  of the net spinning about its hub.
- :mod:`~webmbs.web.system`: :class:`WebSystem`, a web spinning on an orbit, the model
  :class:`webmbs.Simulation` runs; its integrator settings in :mod:`~webmbs.web.solvers`,
  its rigid hub in :mod:`~webmbs.web.hub`.
- :mod:`~webmbs.web.stowed`: :class:`StowedWeb`, a web stowed at its hub and deployed by
  spin on reeled corner tethers (a commanded length or a braked reel, :class:`ReelEndStop`).
- :mod:`~webmbs.web.reference`: the reference web of the examples, studies and benchmarks
  (:func:`reference_web`, :func:`square_web_system` with :data:`REFERENCE_PARAMETERS`).
- :mod:`~webmbs.web.stability`: :func:`web_stability`, the metrics and verdict of a run
  (:class:`OffsetWatch` stops a run once it is decided);
  :mod:`~webmbs.web.study`: :func:`stability_sweep`, a one-parameter study of them.
- :mod:`~webmbs.web.export`: :func:`to_trimesh` (faces) and :func:`threads_path` (lines),
  loaded on first use so that ``import webmbs.web`` does not load trimesh.
"""

from typing import Any

from webmbs.web.equilibrium import (
    EquilibriumError,
    WebEquilibrium,
    centrifugal_equilibrium,
    largest_spin_rate,
)
from webmbs.web.generators import square_web, triangular_web, web_from_graph
from webmbs.web.mesh import THREAD_KINDS, WebMesh
from webmbs.web.plane import web_plane_basis
from webmbs.web.reference import (
    REFERENCE_PARAMETERS,
    edge_route,
    reference_mesh,
    reference_web,
    square_web_system,
)
from webmbs.web.stability import OffsetWatch, WebStability, web_stability
from webmbs.web.stowed import ReelEndStop, StowedWeb
from webmbs.web.study import StabilityCase, StabilitySweep, explicit_solver, stability_sweep
from webmbs.web.system import WebSystem
from webmbs.web.topology import check_topology, graph_route, path_threads

_EXPORTS = ("threads_path", "to_trimesh")  # webmbs.web.export, which loads trimesh


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        from webmbs.web import export

        return getattr(export, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "REFERENCE_PARAMETERS",
    "THREAD_KINDS",
    "EquilibriumError",
    "OffsetWatch",
    "ReelEndStop",
    "StabilityCase",
    "StabilitySweep",
    "StowedWeb",
    "WebEquilibrium",
    "WebMesh",
    "WebStability",
    "WebSystem",
    "centrifugal_equilibrium",
    "check_topology",
    "edge_route",
    "explicit_solver",
    "graph_route",
    "largest_spin_rate",
    "path_threads",
    "reference_mesh",
    "reference_web",
    "square_web",
    "square_web_system",
    "stability_sweep",
    "threads_path",
    "to_trimesh",
    "triangular_web",
    "web_from_graph",
    "web_plane_basis",
    "web_stability",
]
