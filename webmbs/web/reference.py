"""The reference web of the examples, studies and benchmarks, built in one place.

A 20 m square Dyneema net (0.5 mm threads) with four 2 kg corner satellites and a 10 kg
hub, spinning at 0.5 rad/s about its normal on a 500 km circular orbit, axial damping
ratio 0.05, pretensioned at its centrifugal equilibrium.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import webmbs as wm
from webmbs.units import km
from webmbs.web.generators import square_web
from webmbs.web.mesh import WebMesh
from webmbs.web.system import WebSystem


def reference_mesh(divisions: int) -> WebMesh:
    """The reference web's mesh: 20 m square, 0.5 mm Dyneema, ``divisions`` per edge."""
    return square_web(20.0, divisions, material="dyneema", thread_diameter=0.5e-3)


# The reference web's knobs for model scripts (webmbs.cli.modelscript): name: (default, unit,
# description), SI; a script adds its own ("divisions", "spins", robots ...).
REFERENCE_PARAMETERS = {
    "altitude": (500 * km, "m", "altitude of the circular orbit"),
    "side": (20.0, "m", "side of the square web"),
    "material": ("dyneema", "-", "thread material (webmbs.catalogue.materials)"),
    "thread_diameter": (0.5e-3, "m", "thread diameter"),
    "spin_rate": (0.5, "rad/s", "spin rate relative to the orbital frame, about the normal"),
    "corner_masses": (2.0, "kg", "mass of each corner satellite"),
    "hub_mass": (10.0, "kg", "hub mass"),
    "damping_ratio": (0.05, "-", "axial damping ratio of the threads"),
}


def square_web_system(p: Mapping[str, Any]) -> WebSystem:
    """The square web of a model script's parameters ``p``: :data:`REFERENCE_PARAMETERS`
    plus ``divisions`` (cells along each side)."""
    mesh = square_web(
        p["side"], p["divisions"], material=p["material"], thread_diameter=p["thread_diameter"]
    )
    return WebSystem(
        wm.Orbit.circular(altitude=p["altitude"]),
        mesh,
        spin_rate=p["spin_rate"],
        corner_masses=p["corner_masses"],
        hub_mass=p["hub_mass"],
        damping_ratio=p["damping_ratio"],
    )


def edge_route(mesh: WebMesh, divisions: int) -> tuple[int, ...]:
    """The robot route of the studies on a square mesh of ``divisions`` cells a side: from
    the hub along the grid to the middle of the edge at x = -side / 2 (node
    ``r{divisions // 2}c0``), mesh node indices."""
    from webmbs.web.topology import graph_route

    return graph_route(mesh, mesh.hub, f"r{divisions // 2}c0")


def reference_web(divisions: int, mesh: WebMesh | None = None, **changes: Any) -> WebSystem:
    """The reference web (module notes) with ``divisions`` cells per edge, or on ``mesh``;
    ``changes`` replace any other :class:`WebSystem` argument."""
    args = {
        "spin_rate": 0.5,  # [rad/s]
        "corner_masses": 2.0,  # [kg]
        "hub_mass": 10.0,  # [kg]
        "damping_ratio": 0.05,
        **changes,
    }
    return WebSystem(
        wm.Orbit.circular(altitude=500 * km),
        reference_mesh(divisions) if mesh is None else mesh,
        **args,
    )


__all__ = [
    "REFERENCE_PARAMETERS",
    "edge_route",
    "reference_mesh",
    "reference_web",
    "square_web_system",
]
