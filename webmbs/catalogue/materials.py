"""Tether materials: a small table of fibres and wire with their sources.

Each :class:`Material` holds the density, Young's modulus and ultimate tensile strength in SI
units, with the datasheet or paper they come from. Values are nominal room-temperature
figures for the *fibre or yarn* (not a braided rope, which is weaker per area and has a lower
effective modulus); apply your own knock-down factors for knots, braiding, creep, atomic
oxygen and temperature.

Look a material up by name, case-insensitively, with :func:`material` (``material("kevlar")``);
:data:`MATERIALS` maps the canonical names to the records and cannot be modified. Each record
says how far its numbers can be trusted in :attr:`Material.confidence` (one of
:data:`~webmbs.catalogue.table.CONFIDENCE_LEVELS`), so a caller can refuse figures that were
not checked against their source.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from webmbs import validators as check
from webmbs.catalogue.table import check_confidence, lookup, record_repr
from webmbs.errors import InputError
from webmbs.orbits.constants import G0


@dataclass(frozen=True)
class Material:
    """An isotropic, linearly elastic tether material (axial properties only).

    Attributes:
        name: Canonical name, e.g. ``"Kevlar 49"``.
        density: Mass density rho [kg/m^3], > 0.
        youngs_modulus: Axial Young's modulus E [Pa], > 0.
        ultimate_strength: Ultimate tensile strength sigma_u [Pa], > 0 and below E.
        source: Where the numbers come from (datasheet or paper), with any caveat.
        confidence: How far the numbers can be trusted: ``"cited"`` (default; as given in
            ``source``), ``"unverified"`` (recalled from ``source``, not rechecked) or
            ``"illustrative"``; see :data:`~webmbs.catalogue.table.CONFIDENCE_LEVELS`. The
            repr shows it when it is not ``"cited"``.
        conductivity: Electrical conductivity [S/m], > 0, for a conducting (electrodynamic)
            tether; None (default) for an insulator or when not known.
    """

    name: str
    density: float
    youngs_modulus: float
    ultimate_strength: float
    source: str
    confidence: str = field(default="cited", repr=False)
    conductivity: float | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError(f"'name' must be a non-empty string (got {self.name!r})")
        density = check.positive("density", self.density, "kg/m^3")
        modulus = check.positive("youngs_modulus", self.youngs_modulus, "Pa")
        strength = check.positive("ultimate_strength", self.ultimate_strength, "Pa")
        if not strength / modulus > 0.0:
            # a strength so far below the modulus that the breaking strain underflows to 0
            raise InputError(
                f"'ultimate_strength' must give a breaking strain above 0 against "
                f"'youngs_modulus' {modulus!r} [Pa] (got {strength!r}): check the units"
            )
        if strength >= modulus:
            # A breaking strain above 100 % is not a tether fibre; usually a unit mix-up.
            raise InputError(
                f"'ultimate_strength' must be < 'youngs_modulus' {modulus!r} [Pa] "
                f"(got {strength!r}): check the units"
            )
        if not isinstance(self.source, str) or not self.source.strip():
            raise InputError(f"'source' must be a non-empty string (got {self.source!r})")
        check_confidence(self.confidence)
        if self.conductivity is not None:
            sigma = check.positive("conductivity", self.conductivity, "S/m")
            object.__setattr__(self, "conductivity", sigma)
        object.__setattr__(self, "density", density)
        object.__setattr__(self, "youngs_modulus", modulus)
        object.__setattr__(self, "ultimate_strength", strength)

    def __repr__(self) -> str:
        return record_repr(self)

    @property
    def specific_strength(self) -> float:
        """sigma_u / rho [m^2/s^2 = Pa/(kg/m^3) = N m/kg]."""
        return self.ultimate_strength / self.density

    @property
    def characteristic_velocity(self) -> float:
        """sqrt(2 sigma_u / rho) [m/s]: the highest tip speed of an untapered spinning tether
        with no payload (the root stress then reaches sigma_u)."""
        return math.sqrt(2.0 * self.ultimate_strength / self.density)

    @property
    def breaking_length(self) -> float:
        """sigma_u / (rho g0) [m]: the length of a uniform line that breaks under its own
        weight in standard gravity g0 = 9.80665 m/s^2."""
        return self.ultimate_strength / (self.density * G0)

    @property
    def breaking_strain(self) -> float:
        """sigma_u / E [-]: the strain at break of a linearly elastic fibre."""
        return self.ultimate_strength / self.youngs_modulus

    @property
    def wave_speed(self) -> float:
        """sqrt(E / rho) [m/s]: the speed of axial (longitudinal) waves along the tether."""
        return math.sqrt(self.youngs_modulus / self.density)


def circular_area(diameter: float) -> float:
    """Cross-section area pi d^2 / 4 [m^2] of a round tether of ``diameter`` [m] (> 0)."""
    d = check.positive("diameter", diameter, "m")
    area = math.pi * d * d / 4.0
    if not 0.0 < area < math.inf:
        raise InputError(
            f"'diameter' must give an area pi d^2 / 4 > 0 and finite [m] (got {d!r}: "
            f"area {area!r} m^2)"
        )
    return area


_TABLE: tuple[Material, ...] = (
    Material(
        name="Dyneema SK75",
        density=970.0,
        youngs_modulus=116e9,
        ultimate_strength=3.3e9,
        source=(
            "DSM Dyneema, 'Dyneema fact sheet: UHMWPE fiber from DSM Dyneema' (ref. CIS YA100, "
            "2010): SK75/SK78 tensile strength 3.3-3.9 GPa (lower end taken), modulus "
            "109-132 GPa, density 0.97 g/cm^3. Gel-spun UHMWPE; Honeywell Spectra 2000 is a "
            "comparable fibre. Creeps under sustained load."
        ),
    ),
    Material(
        name="Kevlar 49",
        density=1440.0,
        youngs_modulus=112.4e9,
        ultimate_strength=3.0e9,
        source=(
            "DuPont, 'Kevlar aramid fiber technical guide' (H-77848): Kevlar 49 yarn, "
            "density 1.44 g/cm^3, tensile strength 3.0 GPa, tensile modulus 112.4 GPa, "
            "elongation at break 2.4 %."
        ),
    ),
    Material(
        name="Zylon HM",
        density=1560.0,
        youngs_modulus=270e9,
        ultimate_strength=5.8e9,
        source=(
            "Toyobo, 'PBO fiber ZYLON technical information' (2005): Zylon HM, density "
            "1.56 g/cm^3, tensile strength 5.8 GPa, tensile modulus 270 GPa, elongation 2.5 %. "
            "Degrades under UV light and humidity."
        ),
    ),
    Material(
        name="Steel wire 1960",
        density=7850.0,
        youngs_modulus=200e9,
        ultimate_strength=1.96e9,
        source=(
            "EN 10264-2 (steel wire for ropes, cold-drawn non-alloy wire): tensile grade "
            "1960 N/mm^2; density 7850 kg/m^3 and modulus 200 GPa, typical carbon steel."
        ),
    ),
    Material(
        name="CNT yarn",
        density=1300.0,
        youngs_modulus=120e9,
        ultimate_strength=1.0e9,
        source=(
            "Behabtu et al., 'Strong, light, multifunctional fibers of carbon nanotubes with "
            "ultrahigh conductivity', Science 339, 182-186 (2013): wet-spun CNT fibre, "
            "strength about 1.0 GPa, modulus about 120 GPa, density about 1.3 g/cm^3. "
            "Measured CNT yarns scatter widely (about 0.5-4 GPa, tens to 250 GPa across "
            "processes and gauge lengths); these are deliberately conservative, not "
            "individual-nanotube figures."
        ),
        confidence="unverified",  # quoted from memory, not rechecked against the paper
    ),
    Material(
        name="Aluminium 1100-H19",
        density=2710.0,
        youngs_modulus=69e9,
        ultimate_strength=0.165e9,
        source=(
            "ASM Handbook vol. 2 (1990), aluminium 1100 (99.0 % Al), hard temper: density "
            "2.71 g/cm^3, modulus 69 GPa, tensile strength about 165 MPa, conductivity about "
            "57-59 % IACS (3.3-3.4e7 S/m). The bare tapes and wires of electrodynamic "
            "deorbit tethers are of this kind."
        ),
        confidence="unverified",  # recalled from the handbook, not rechecked
        conductivity=3.4e7,
    ),
)

#: Canonical name -> :class:`Material` (read-only).
MATERIALS: Mapping[str, Material] = MappingProxyType({m.name: m for m in _TABLE})

# Short names accepted by :func:`material`, in normalised form
# (see webmbs.catalogue.table.normalise).
_ALIASES: Mapping[str, str] = MappingProxyType(
    {
        "dyneema": "Dyneema SK75",
        "sk75": "Dyneema SK75",
        "spectra": "Dyneema SK75",
        "spectra2000": "Dyneema SK75",
        "uhmwpe": "Dyneema SK75",
        "kevlar": "Kevlar 49",
        "aramid": "Kevlar 49",
        "zylon": "Zylon HM",
        "pbo": "Zylon HM",
        "steel": "Steel wire 1960",
        "steelwire": "Steel wire 1960",
        "cnt": "CNT yarn",
        "aluminium": "Aluminium 1100-H19",
        "aluminum": "Aluminium 1100-H19",
        "al1100": "Aluminium 1100-H19",
        "carbonnanotube": "CNT yarn",
        "carbonnanotubeyarn": "CNT yarn",
    }
)


def material(name: str) -> Material:
    """The material called ``name``: a canonical name or an alias, case-insensitive.

    Spaces, hyphens and underscores are ignored (``"kevlar-49"`` works). Aliases:
    ``dyneema``, ``spectra``, ``uhmwpe``, ``kevlar``, ``aramid``, ``zylon``, ``pbo``, ``steel``,
    ``cnt``. An unknown name raises :class:`~webmbs.errors.InputError` that lists the available
    names and the closest matches.
    """
    return lookup(name, MATERIALS, _ALIASES, "material")


__all__ = ["MATERIALS", "Material", "circular_area", "material"]
