"""The reference web of the examples, studies and benchmarks, built in one place.

A 20 m square Dyneema net (0.5 mm threads) with four 2 kg corner satellites and a 10 kg
hub, spinning at 0.5 rad/s about its normal on a 500 km circular orbit, axial damping
ratio 0.05, pretensioned at its centrifugal equilibrium.
"""

from __future__ import annotations

from typing import Any

import webmbs as wm
from webmbs.units import km
from webmbs.web.generators import square_web
from webmbs.web.mesh import WebMesh
from webmbs.web.system import WebSystem


def reference_mesh(divisions: int) -> WebMesh:
    """The reference web's mesh: 20 m square, 0.5 mm Dyneema, ``divisions`` per edge."""
    return square_web(20.0, divisions, material="dyneema", thread_diameter=0.5e-3)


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


__all__ = ["reference_mesh", "reference_web"]
