"""The reference models of the benchmark suite (:mod:`webmbs.bench.runner`), built in one place:
a dumbbell, a stiff 100-segment tether, a 20-node chain, an MMET with a motor, a reeled
chain and the reference web with or without crawling robots."""

from __future__ import annotations

import dataclasses

import webmbs as wm
from webmbs.model import reference_dumbbell, reference_mmet
from webmbs.units import deg, km


def dumbbell() -> wm.TetherSystem:
    """The reference dumbbell: a 10 km, E A = 1e6 N massless tether between two 500 kg end
    masses, psi0 = 10 deg."""
    return reference_dumbbell()


def stiff_tether() -> wm.TetherSystem:
    """1 km tether, 100 segments of 10 m, E A = 1e5 N, 3 g/m, 10 kg end masses."""
    tether = wm.Tether(
        length=1 * km, axial_stiffness=1e5, mass_per_length=3e-3, n_segments=100, damping_ratio=0.05
    )
    return reference_dumbbell(tether, end_mass=10.0, psi=5 * deg)


def conducting_tether() -> wm.TetherSystem:
    """The stiff tether above with the cross-section of its 3 g/m as aluminium, 1.11e-6 m^2
    (a 1.19 mm wire), between 100 kg ends: the environment rows' model (drag on its
    diameter, an OML current). With 10 kg ends its EDT force would be half its tension."""
    tether = dataclasses.replace(stiff_tether().tether, area=3e-3 / 2710.0)
    return reference_dumbbell(tether, end_mass=100.0, psi=5 * deg)


def chain20() -> wm.TetherSystem:
    """20 nodes of 1 kg, 1 m apart, k = 100 N/m (the exudyn-notes benchmark chain)."""
    tether = wm.Tether(
        length=19.0, axial_stiffness=100.0, mass_per_length=1.0, n_segments=19, damping_ratio=0.05
    )
    return reference_dumbbell(tether, end_mass=0.5)


def mmet_spinup() -> wm.MMET:
    """The reference MMET (models/mmet_spinup.py's): 1000 kg facility, 2 x 500 m Dyneema,
    maxon RE 40 motor with an eclipse switch, spinning at 5 n."""
    return reference_mmet()


def _deploy_chain(reeled: bool) -> wm.TetherSystem:
    """A 5-segment Dyneema (0.5 mm) chain, 200 kg mother and 20 kg daughter: paid out at
    l' = 0.25 n l from 1 km (``reeled``), or fixed at 1 km (the baseline of the same run)."""
    orbit = wm.Orbit.circular(altitude=400 * km)
    tether = wm.Tether.from_material(
        wm.material("dyneema"), 10 * km, diameter=0.5e-3, n_segments=5, damping_ratio=0.1
    )
    reel = None
    if reeled:
        profile = wm.ExponentialLength(length0=1 * km, c=0.25, n=orbit.mean_motion)
        reel = wm.Reel(1 * km, profile=profile)
    else:
        tether = dataclasses.replace(tether, length=1 * km)
    return wm.TetherSystem(
        orbit, tether, wm.PointMass(200.0, "mother"), wm.PointMass(20.0, "daughter"), reel=reel
    )


def web_400(n_robots: int = 0):
    """20 m square Dyneema web (0.5 mm), 19 x 19 cells (401 nodes, 764 threads), 2 kg
    corners, 10 kg hub, 0.5 rad/s on a 500 km orbit; ``n_robots`` 0.5 kg robots crawling at
    0.1 m/s from the hub toward the corners (symmetric)."""
    return _web(19, n_robots)


def _web(divisions: int, n_robots: int):
    from webmbs.web import graph_route
    from webmbs.web.reference import reference_web

    web = reference_web(divisions)
    if not n_robots:
        return web
    mesh = web.mesh
    routes = [graph_route(mesh, mesh.hub, c) for c in mesh.corners]
    robots = [
        wm.Robot(f"r{k}", 0.5, routes[k % 4], speed=0.1, acceleration=0.02) for k in range(n_robots)
    ]
    return wm.with_robots(web, robots)
