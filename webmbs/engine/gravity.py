"""Inverse-square gravity in the Exudyn system: point sources pulling every node and body.

A source is an ``ObjectGround`` with one ``ObjectConnectorGravity`` to every point mass and
rigid body (exact inverse-square gravity, all in C++). The Earth's centre is the source, at
the origin (inertial frame), at (-R0, 0, 0) (orbital frame) or moving (co-rotating
coordinates, which add a far source standing for the origin's free fall; both are moved
once per step by :func:`co_rotation_hook`). The Hill frame has none: its linearised field
is a frame term (:mod:`webmbs.engine.frame_terms`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs.engine._exudyn import items
from webmbs.model.network import PointMassNetwork
from webmbs.orbits.frames import CoRotatingFrame, InertialFrame, OrbitalFrame

FAR_SOURCE_DISTANCE = 1e14  # [m]: see co_rotating_far_source


def co_rotating_far_source(frame: CoRotatingFrame, earth: np.ndarray) -> tuple[list[float], float]:
    """Position [m] and gravitational parameter [m^3/s^2] of a point source that acts as the
    uniform field ``-a_O = -mu E / R0^3`` (the origin's free fall) when the Earth's centre
    is at ``earth`` = E [m] (:meth:`~webmbs.orbits.frames.CoRotatingFrame.earth_position`).

    The field is uniform, but Exudyn has no load that is uniform over many point masses and
    can move with time at the cost of one call per step; a source ``D`` = 1e14 m away on the
    far side of the origin, of strength ``n^2 R0 D^2``, pulls every node by ``m n^2 R0``
    along ``-E / R0``, with a gradient ``n^2 R0 / D`` that is 1e-7 of the real tide and a
    rounding of ``x - S`` (ulp 0.016 m at 1e14 m) that moves its magnitude by 3e-16.
    Updated together with the Earth's position, the two cancel to the tidal field exactly
    where the frozen Earth and frozen uniform term agree."""
    far = -np.asarray(earth, dtype=float) / frame.radius * FAR_SOURCE_DISTANCE
    return far.tolist(), frame.mean_motion**2 * frame.radius * FAR_SOURCE_DISTANCE**2


def add_point_source(
    mbs: Any, attracted: list[tuple[int, float]], position: list[float], mu: float
) -> tuple[int, list[int]]:
    """A ground point at ``position`` [m] pulling every (marker, mass) by inverse-square
    gravity of parameter ``mu`` [m^3/s^2]; returns the ground object and the connectors."""
    ground = mbs.AddObject(
        items.ObjectGround(
            referencePosition=position, visualization=items.VObjectGround(show=False)
        )
    )
    ground_marker = mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=ground))
    connectors = [
        mbs.AddObject(
            items.ObjectConnectorGravity(
                markerNumbers=[ground_marker, mk],
                gravitationalConstant=mu,
                mass0=1.0,
                mass1=float(mass),
                visualization=items.VObjectConnectorGravity(show=False),
            )
        )
        for mk, mass in attracted
    ]
    return ground, connectors


def earth_centre(frame: InertialFrame | OrbitalFrame | CoRotatingFrame) -> list[float]:
    """Where the Earth's centre is at t = 0 in the engine's coordinates [m]."""
    if isinstance(frame, CoRotatingFrame):
        return frame.earth_position(0.0)
    if isinstance(frame, OrbitalFrame):
        return [-frame.radius, 0.0, 0.0]
    return [0.0] * 3


def add_gravity(
    mbs: Any,
    network: PointMassNetwork,
    frame: InertialFrame | OrbitalFrame | CoRotatingFrame,
    node_markers: list[int],
    body_markers: list[int],
) -> tuple[list[int], list[int]]:
    """The gravity sources of ``frame`` pulling every node (``node_markers``) and body
    (``body_markers``, at its centre of mass): the Earth's centre and, in co-rotating
    coordinates, the far source (:func:`co_rotating_far_source`); none in the Hill frame.

    Returns:
        The gravity connectors (every node's, then every body's, per source) and the
        sources' ground objects.
    """
    gravity_objects: list[int] = []
    grounds: list[int] = []
    if isinstance(frame, OrbitalFrame) and frame.linear:
        return gravity_objects, grounds
    centre = earth_centre(frame)
    attracted = list(zip(node_markers, network.masses, strict=True))
    attracted += list(zip(body_markers, [b.mass for b in network.bodies], strict=True))
    sources = [(list(map(float, centre)), network.mu)]
    if isinstance(frame, CoRotatingFrame):
        sources.append(co_rotating_far_source(frame, centre))
    for position, mu in sources:
        ground, connectors = add_point_source(mbs, attracted, position, mu)
        grounds.append(ground)
        gravity_objects += connectors
    return gravity_objects, grounds


def co_rotation_hook(built: Any, frame: CoRotatingFrame, grounds: list[int]):
    """The pre-step hook moving the Earth and the far source to where they are at the
    step's midpoint (second order in the step for their motion, n - W ~ W about z)."""
    mbs = built.mbs
    earth, far = grounds

    def hook(t: float) -> None:
        centre = frame.earth_position(t + 0.5 * built.step_size)
        mbs.SetObjectParameter(earth, "referencePosition", centre.tolist())
        mbs.SetObjectParameter(far, "referencePosition", co_rotating_far_source(frame, centre)[0])

    return hook


def add_uniform_field(built: Any, acceleration: np.ndarray) -> None:
    """A uniform ``acceleration`` [m/s^2], constant in the engine's axes, on every node
    and rigid body of ``built``: a ``LoadMassProportional`` on each one's mass marker (C++;
    it follows the node masses that length drives change)."""
    mbs = built.mbs
    for obj in [*built.mass_objects, *built.body_objects]:
        marker = mbs.AddMarker(items.MarkerBodyMass(bodyNumber=obj))
        mbs.AddLoad(
            items.LoadMassProportional(markerNumber=marker, loadVector=acceleration.tolist())
        )
