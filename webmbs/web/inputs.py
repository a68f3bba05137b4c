"""Checks of a :class:`~webmbs.web.WebSystem`'s arguments, each error naming the argument.

Each function checks one group of arguments and returns the values the record keeps (as
floats or tuples); :meth:`WebSystem.__post_init__` calls them in a fixed order, so the first
error a bad record raises does not depend on how the checks are grouped.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.model.bodies import RigidBody
from webmbs.model.mmet import MotorDrive
from webmbs.orbits.orbit import Orbit
from webmbs.web.equilibrium import MAX_OMEGA
from webmbs.web.hub import check_hub_radius
from webmbs.web.mesh import WebMesh


def check_orbit_and_mesh(orbit: Any, mesh: Any) -> None:
    """``orbit`` must be an :class:`Orbit`, ``mesh`` a :class:`WebMesh` with a hub node."""
    for name, value, kind, phrase in [
        ("orbit", orbit, Orbit, "an Orbit"),
        ("mesh", mesh, WebMesh, "a WebMesh"),
    ]:
        if not isinstance(value, kind):
            raise InputError(f"'{name}' must be {phrase} (got {type(value).__name__})")
    if mesh.hub is None:
        raise InputError(
            "'mesh' must have a hub node (the spin centre, at its origin) (got hub=None)"
        )


def spin_rate(value: Any) -> float:
    """The spin rate [rad/s], real and within +-:data:`~webmbs.web.equilibrium.MAX_OMEGA`."""
    rate = v.real("spin_rate", value, "rad/s")
    if abs(rate) > MAX_OMEGA:
        raise InputError(f"'spin_rate' must be within +-{MAX_OMEGA:g} [rad/s] (got {rate!r})")
    return rate


def corner_masses(value: Any, n_corners: int) -> float | tuple[float, ...]:
    """Corner masses [kg], >= 0: one float for every corner, or a tuple of ``n_corners``."""
    given = v.numeric_array("corner_masses", value, "a real number", "kg")
    if given.ndim == 0:
        each = v.non_negative("corner_masses", value, "kg")
        if each > 0.0 and n_corners == 0:
            raise InputError(
                f"'corner_masses' must be 0 [kg]: the mesh has no corners (got {each!r})"
            )
        return each
    arr = v.real_array("corner_masses", value, "kg")
    if arr.shape != (n_corners,):
        raise InputError(
            f"'corner_masses' must be one number or {n_corners} values [kg], one per "
            f"corner of the mesh (got shape {arr.shape})"
        )
    if (arr < 0).any():
        raise InputError(f"'corner_masses' must be >= 0 [kg] (got {float(arr.min())!r})")
    return tuple(float(x) for x in arr)


def hub_mass(value: Any, hub: Any) -> float:
    """The point hub's mass [kg], >= 0; a rigid ``hub`` (a RigidBody) excludes one."""
    mass = v.non_negative("hub_mass", value, "kg")
    if hub is not None:
        if not isinstance(hub, RigidBody):
            raise InputError(f"'hub' must be a RigidBody or None (got {type(hub).__name__})")
        if mass != 0.0:
            raise InputError(
                "give either 'hub' (a RigidBody, its mass on the hub node) or 'hub_mass' "
                f"[kg], not both (got hub_mass={mass!r} with hub {hub.name!r})"
            )
    return mass


def hub_geometry(
    mesh: WebMesh, hub: RigidBody | None, radius: Any, boom: Any
) -> tuple[float, float]:
    """The rigid hub's rim radius and boom length [m], each >= 0, checked against the mesh
    (:func:`~webmbs.web.hub.check_hub_radius`)."""
    radius = v.non_negative("hub_radius", radius, "m")
    if radius > 0.0 and hub is None:
        raise InputError(
            "'hub_radius' > 0 needs a rigid 'hub' (a RigidBody) to anchor the threads "
            f"on (got hub=None, hub_radius={radius!r} m)"
        )
    boom = v.non_negative("boom_length", boom, "m")
    if boom > 0.0 and radius == 0.0:
        raise InputError(
            "'boom_length' > 0 needs a rigid 'hub' with 'hub_radius' > 0 [m] to carry the "
            f"booms (got hub_radius={radius!r}, boom_length={boom!r})"
        )
    if radius > 0.0:
        check_hub_radius(mesh, radius, boom)
    return radius, boom


def check_motor(motor: Any, hub_radius: float) -> None:
    """A ``motor`` must be a :class:`MotorDrive` on a rigid hub (``hub_radius > 0`` [m])."""
    if motor is None:
        return
    if not isinstance(motor, MotorDrive):
        raise InputError(f"'motor' must be a MotorDrive or None (got {type(motor).__name__})")
    if hub_radius == 0.0:
        raise InputError(
            "'motor' drives a rigid hub: give 'hub' (a RigidBody) and 'hub_radius' > 0 "
            f"[m] (got hub_radius={hub_radius!r})"
        )


def check_start(pretension: Any, spin_rate: float) -> None:
    """``pretension`` is a bool, and a web at rest cannot start pretensioned."""
    if not isinstance(pretension, bool):
        raise InputError(f"'pretension' must be True or False (got {pretension!r})")
    if pretension and spin_rate == 0.0:
        raise InputError(
            "a web at rest (spin_rate=0) has no centrifugal pretension to start from: give "
            "pretension=False to start at the mesh's rest shape (got pretension=True)"
        )


def check_node_masses(mesh: WebMesh, masses: np.ndarray) -> None:
    """Every node needs a mass > 0 [kg] (threads, corner or hub masses)."""
    if not np.all(masses > 0.0):
        k = int(np.argmin(masses))
        raise InputError(
            f"'mesh' node {k} ({mesh.node_names[k]!r}) has no mass (threads of zero density "
            "and no corner or hub mass on it): every node needs mass > 0 [kg]"
        )


__all__ = [
    "check_motor",
    "check_node_masses",
    "check_orbit_and_mesh",
    "check_start",
    "corner_masses",
    "hub_geometry",
    "hub_mass",
    "spin_rate",
]
