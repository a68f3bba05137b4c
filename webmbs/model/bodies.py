"""End bodies that a tether connects.

An end body only describes itself; how it becomes Exudyn objects is the engine's business.
Point masses are the end bodies of the foundation models; a rigid body (the MMET motor
facility) is another record of the same kind with an inertia tensor and attachment points,
and the discretisation dispatches on the record type, so adding it needs no redesign.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from webmbs import validators as v

#: Relative round-off allowed on the triangle inequality of the principal moments.
TRIANGLE_TOLERANCE = 1e-12

#: Most booms a hub may carry (a rule against overflow; real hubs have a handful).
MAX_BOOMS = 1000


def _attachments(items: Any) -> tuple[tuple[str, tuple[float, float, float]], ...]:
    """``((label, (x, y, z)), ...)`` with distinct string labels, checked."""
    expected = "a sequence of (name, (x, y, z)) pairs [m]"
    if isinstance(items, (str, bytes, Mapping)) or not isinstance(items, Sequence):
        raise v.InputError(f"'attachments' must be {expected} (got {v.short_value(items)})")
    points = []
    for item in items:
        if isinstance(item, (str, bytes)) or not isinstance(item, Sequence) or len(item) != 2:
            raise v.InputError(f"'attachments' must be {expected} (got {v.short_value(item)})")
        label, point = item
        if not isinstance(label, str) or not label:
            raise v.InputError(
                f"'attachments' names must be non-empty strings (got {v.short_value(label)})"
            )
        xyz = v.vector3(f"attachments[{label!r}]", point, "m")
        points.append((label, (float(xyz[0]), float(xyz[1]), float(xyz[2]))))
    names = [p[0] for p in points]
    if len(set(names)) != len(names):
        raise v.InputError(f"'attachments' must have distinct names (got {names})")
    return tuple(points)


def _derived(names: str, values: tuple[float, ...]) -> None:
    """Refuse inputs whose derived inertia or mass under- or overflows."""
    if not all(0.0 < x < math.inf for x in values):
        raise v.InputError(
            f"{names} must give moments of inertia and a mass > 0 and finite "
            f"[kg m^2], [kg] (got {[float(x) for x in values]})"
        )


@dataclass(frozen=True)
class PointMass:
    """A point mass at the end of a tether (a satellite, a payload, a daughter craft).

    Args:
        mass: mass [kg], > 0.
        name: label used in results.
    """

    mass: float
    name: str = "end"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", v.positive("mass", self.mass, "kg"))
        if not isinstance(self.name, str) or not self.name:
            raise v.InputError(f"'name' must be a non-empty string (got {self.name!r})")


@dataclass(frozen=True)
class RigidBody:
    """A rigid body (the MMET motor facility, a hub), with tether attachment points.

    Args:
        mass: mass [kg], > 0.
        inertia: principal moments of inertia (Ixx, Iyy, Izz) about the centre of mass in
            body axes [kg m^2], each > 0 and satisfying the triangle inequality.
        attachments: named attachment points in body axes [m], e.g. the rotor's rim points.
        name: label used in results.
    """

    mass: float
    inertia: tuple[float, float, float]
    attachments: tuple[tuple[str, tuple[float, float, float]], ...] = ()
    name: str = "facility"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mass", v.positive("mass", self.mass, "kg"))
        moments = v.numeric_array("inertia", self.inertia, "three principal moments", "kg m^2")
        if moments.shape != (3,):
            raise v.InputError(
                f"'inertia' must be three principal moments [kg m^2] (got {self.inertia!r})"
            )
        for axis, value in zip("xyz", moments, strict=True):
            v.positive(f"inertia[{axis}]", float(value), "kg m^2")
        a, b, c = (float(x) for x in moments)
        slack = 1.0 + TRIANGLE_TOLERANCE  # a flat disc sits on the bound, up to round-off
        if a > (b + c) * slack or b > (a + c) * slack or c > (a + b) * slack:
            raise v.InputError(
                f"'inertia' must satisfy the triangle inequality of a physical body "
                f"(got {(a, b, c)})"
            )
        object.__setattr__(self, "inertia", (a, b, c))
        object.__setattr__(self, "attachments", _attachments(self.attachments))
        if not isinstance(self.name, str) or not self.name:
            raise v.InputError(f"'name' must be a non-empty string (got {self.name!r})")

    @classmethod
    def disc(
        cls,
        mass: float,
        radius: float,
        thickness: float = 0.0,
        name: str = "facility",
        attachments: tuple[tuple[str, tuple[float, float, float]], ...] = (),
    ) -> RigidBody:
        """A uniform solid disc spinning about its z axis [kg], [m]."""
        mass = v.positive("mass", mass, "kg")
        radius = v.positive("radius", radius, "m")
        thickness = v.non_negative("thickness", thickness, "m")
        izz = 0.5 * mass * radius * radius
        ixx = mass * (3.0 * radius * radius + thickness * thickness) / 12.0
        _derived("'mass', 'radius' and 'thickness'", (ixx, izz))
        return cls(mass=mass, inertia=(ixx, ixx, izz), attachments=attachments, name=name)

    @classmethod
    def disc_with_booms(
        cls,
        mass: float,
        radius: float,
        boom_mass: float,
        boom_length: float,
        n_booms: int = 4,
        name: str = "hub",
    ) -> RigidBody:
        """A uniform disc (``mass`` [kg], ``radius`` [m], thin) carrying ``n_booms`` >= 3
        uniform rods (``boom_mass`` [kg] each) from its centre out to ``boom_length`` [m],
        evenly spaced in its plane: the hub of a web spun up by booms
        (``WebSystem(boom_length=...)``). Each rod adds m L^2 / 3 about z and, the rods
        being evenly spread, half that about every in-plane axis."""
        mass = v.positive("mass", mass, "kg")
        radius = v.positive("radius", radius, "m")
        boom_mass = v.non_negative("boom_mass", boom_mass, "kg")
        length = v.positive("boom_length", boom_length, "m")
        n = v.integer_at_least("n_booms", n_booms, 3)
        if n > MAX_BOOMS:
            raise v.InputError(f"'n_booms' must be <= {MAX_BOOMS} (got {v.short_value(n)})")
        izz = 0.5 * mass * radius * radius + n * boom_mass * length * length / 3.0
        ixx = 0.25 * mass * radius * radius + 0.5 * n * boom_mass * length * length / 3.0
        _derived(
            "'mass', 'radius', 'boom_mass' and 'boom_length'", (ixx, izz, mass + n * boom_mass)
        )
        return cls(mass=mass + n * boom_mass, inertia=(ixx, ixx, izz), name=name)

    def attachment(self, label: str) -> tuple[float, float, float]:
        """The body-axes position of attachment ``label`` [m]."""
        for name, point in self.attachments:
            if name == label:
                return point
        raise v.InputError(
            f"'{label}' is not an attachment of {self.name} (got one of "
            f"{[n for n, _ in self.attachments]})"
        )
