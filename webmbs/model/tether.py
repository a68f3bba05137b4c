"""The tether record: a uniform cable cut into N spring-damper segments.

A tether is described by its rest length, axial stiffness E A and mass per length, or built
from a material and a cross-section with :meth:`Tether.from_material`. The discretisation
(:mod:`webmbs.model.network`) lumps the tether's mass onto the N + 1 nodes and turns every
segment into a tension-only spring-damper of stiffness ``k = E A / l_segment``.

Damping is given as a per-segment damping ratio ``zeta``: a segment joining node masses
``m_i`` and ``m_j`` gets the viscous coefficient ``d = 2 zeta sqrt(k m_i m_j / (m_i + m_j))``,
which is exactly the damping ratio of its axial mode when the segment is a two-mass
dumbbell (N = 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from webmbs import validators as v
from webmbs.catalogue.materials import Material, circular_area
from webmbs.errors import InputError


@dataclass(frozen=True)
class Tether:
    """A uniform tether.

    Args:
        length: unstretched length [m], > 0.
        axial_stiffness: E A [N], > 0.
        mass_per_length: linear density [kg/m], >= 0 (0 is a massless tether, allowed only
            with one segment: interior nodes need mass).
        n_segments: number of spring-damper segments N, >= 1 (N = 1 with a stiff E A is the
            rigid dumbbell limit), and few enough for the model to fit in memory
            (:func:`webmbs.validators.fits_in_memory`: 8 kB per node and per segment, at
            most half the available memory).
        damping_ratio: axial damping ratio of every segment, >= 0 [-].
        material: the material, if the tether was built from one (for stress and strength).
        area: cross-section area [m^2] if known (for stress).
    """

    length: float
    axial_stiffness: float
    mass_per_length: float
    n_segments: int = 1
    damping_ratio: float = 0.0
    material: Material | None = None
    area: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", v.positive("length", self.length, "m"))
        object.__setattr__(
            self, "axial_stiffness", v.positive("axial_stiffness", self.axial_stiffness, "N")
        )
        object.__setattr__(
            self,
            "mass_per_length",
            v.non_negative("mass_per_length", self.mass_per_length, "kg/m"),
        )
        object.__setattr__(self, "n_segments", v.integer_at_least("n_segments", self.n_segments, 1))
        v.fits_in_memory(
            "n_segments",
            self.n_segments,
            lambda n: v.model_bytes(2 * n + 1),
            "a tether of that many segments",
        )
        object.__setattr__(
            self, "damping_ratio", v.non_negative("damping_ratio", self.damping_ratio)
        )
        if self.area is not None:
            object.__setattr__(self, "area", v.positive("area", self.area, "m^2"))
        if self.material is not None and not isinstance(self.material, Material):
            raise InputError(
                f"'material' must be a webmbs Material or None (got {type(self.material).__name__})"
            )
        if self.mass_per_length == 0.0 and self.n_segments > 1:
            raise InputError(
                "'mass_per_length' must be > 0 [kg/m] when 'n_segments' > 1, because interior "
                "nodes carry only tether mass "
                f"(got mass_per_length=0.0, n_segments={self.n_segments})"
            )

    @classmethod
    def from_material(
        cls,
        material: Material,
        length: float,
        *,
        diameter: float | None = None,
        area: float | None = None,
        n_segments: int = 1,
        damping_ratio: float = 0.0,
    ) -> Tether:
        """A solid round (``diameter`` [m]) or given-area (``area`` [m^2]) tether of a material."""
        if not isinstance(material, Material):
            raise InputError(
                f"'material' must be a webmbs Material (got {type(material).__name__} "
                f"{material!r}); look one up with webmbs.catalogue.materials.material(name)"
            )
        if (diameter is None) == (area is None):
            raise InputError(
                f"give exactly one of 'diameter' [m] or 'area' [m^2] (got diameter={diameter!r}, "
                f"area={area!r})"
            )
        if diameter is not None:
            d = v.positive("diameter", diameter, "m")
            try:  # pi / 4 d**2 in this order: the validated values keep every digit
                area = math.pi / 4.0 * d**2
            except OverflowError:
                area = math.inf
            if not 0.0 < area < math.inf:
                circular_area(d)  # refuses it, naming 'diameter'

        area = v.positive("area", area, "m^2")
        for name, value in (
            ("axial_stiffness", material.youngs_modulus * area),
            ("mass_per_length", material.density * area),
        ):
            if not 0.0 < value < math.inf:
                raise InputError(
                    f"'{'diameter' if diameter is not None else 'area'}' gives {name} "
                    f"{value!r} for {material.name}: it must be > 0 and finite (got "
                    f"diameter={diameter!r}, area={area!r} m^2)"
                )
        return cls(
            length=length,
            axial_stiffness=material.youngs_modulus * area,
            mass_per_length=material.density * area,
            n_segments=n_segments,
            damping_ratio=damping_ratio,
            material=material,
            area=area,
        )

    def with_segments(self, n_segments: int) -> Tether:
        """The same tether cut into ``n_segments`` segments."""
        return replace(self, n_segments=n_segments)

    @property
    def mass(self) -> float:
        """Tether mass [kg]."""
        return self.mass_per_length * self.length

    @property
    def segment_length(self) -> float:
        """Unstretched segment length [m]."""
        return self.length / self.n_segments

    @property
    def segment_stiffness(self) -> float:
        """Axial spring constant of one segment, E A / l_segment [N/m]."""
        return self.axial_stiffness / self.segment_length

    @property
    def breaking_force(self) -> float | None:
        """Ultimate tensile force [N], if material and area are known."""
        if self.material is None or self.area is None:
            return None
        return self.material.ultimate_strength * self.area
