"""End bodies that a tether connects.

An end body only describes itself; how it becomes Exudyn objects is the engine's business.
Point masses are the end bodies of the foundation models; a rigid body (the MMET motor
facility) is another record of the same kind with an inertia tensor and attachment points,
and the discretisation dispatches on the record type, so adding it needs no redesign.
"""

from __future__ import annotations

from dataclasses import dataclass

from webmbs import validators as v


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
        try:
            moments = tuple(float(x) for x in self.inertia)
        except (TypeError, ValueError):
            raise v.InputError(
                f"'inertia' must be three principal moments [kg m^2] (got {self.inertia!r})"
            ) from None
        if len(moments) != 3:
            raise v.InputError(
                f"'inertia' must be three principal moments [kg m^2] (got {self.inertia!r})"
            )
        for axis, value in zip("xyz", moments, strict=True):
            v.positive(f"inertia[{axis}]", value, "kg m^2")
        a, b, c = moments
        if a > b + c or b > a + c or c > a + b:
            raise v.InputError(
                f"'inertia' must satisfy the triangle inequality of a physical body (got {moments})"
            )
        object.__setattr__(self, "inertia", moments)
        points = []
        for item in self.attachments:
            label, point = item
            xyz = v.vector3(f"attachments[{label!r}]", point, "m")
            points.append((str(label), tuple(float(x) for x in xyz)))
        names = [p[0] for p in points]
        if len(set(names)) != len(names):
            raise v.InputError(f"'attachments' must have distinct names (got {names})")
        object.__setattr__(self, "attachments", tuple(points))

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
        radius = v.positive("radius", radius, "m")
        thickness = v.non_negative("thickness", thickness, "m")
        izz = 0.5 * mass * radius**2
        ixx = mass * (3.0 * radius**2 + thickness**2) / 12.0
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
        izz = 0.5 * mass * radius**2 + n * boom_mass * length**2 / 3.0
        ixx = 0.25 * mass * radius**2 + 0.5 * n * boom_mass * length**2 / 3.0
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
