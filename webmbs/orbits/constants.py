"""Physical constants of the Earth, Moon and Sun, in SI units, with their sources.

Every constant is a plain float in SI units (m, s, rad, m^3/s^2). :data:`EARTH` bundles the
Earth's constants in a :class:`CentralBody` record that orbits refer to.

Sources:
    - WGS 84: NIMA TR8350.2, *Department of Defense World Geodetic System 1984*, 3rd ed. (2000),
      table 3.1 (defining parameters) and section 3.
    - IERS: *IERS Conventions (2010)*, IERS Technical Note 36, table 1.1.
    - EGM2008: Pavlis, Holmes, Kenyon & Factor, *J. Geophys. Res.* 117, B04406 (2012); the
      tide-free fully normalised coefficient C20 as published with the model.
    - IAU 2012 Resolution B2 (the astronomical unit as a defined length).
    - IAU 2015 Resolution B3 (nominal solar radius).
    - IAU 2006 precession (P03, Capitaine et al. 2003): obliquity of the ecliptic at J2000.0.
    - JPL planetary ephemeris DE405 (Standish 1998): heliocentric gravitational parameter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from webmbs import validators as check
from webmbs.errors import InputError

# ---------------------------------------------------------------------------------------------
# Earth
# ---------------------------------------------------------------------------------------------

#: Earth's gravitational parameter GM [m^3/s^2] (WGS 84, incl. atmosphere; same value in IERS 2010).
MU_EARTH: float = 3.986004418e14

#: Earth's equatorial radius, semi-major axis of the WGS 84 ellipsoid [m].
R_EARTH: float = 6378137.0

#: EGM2008 fully normalised zonal coefficient C20 [-] (tide-free).
C20_EARTH_NORMALISED: float = -4.84165143790815e-4

#: Earth's second zonal harmonic J2 = -sqrt(5) * C20 (unnormalised from the EGM2008
#: normalised C20) [-] = 1.0826261738e-3. (The often-quoted 1.0826267e-3 comes from the
#: EGM96 / JGM-3 C20 = -4.84165371736e-4; the two differ in the 7th digit.)
J2_EARTH: float = -math.sqrt(5.0) * C20_EARTH_NORMALISED

#: Earth's mean angular velocity about its axis [rad/s] (WGS 84).
OMEGA_EARTH: float = 7.292115e-5

#: Standard acceleration of gravity g0 [m/s^2] (3rd CGPM, 1901; exact by definition).
G0: float = 9.80665

# ---------------------------------------------------------------------------------------------
# Sun (for eclipse models)
# ---------------------------------------------------------------------------------------------

#: Astronomical unit [m] (exact by definition, IAU 2012 Resolution B2).
AU: float = 1.495978707e11

#: Nominal solar radius [m] (IAU 2015 Resolution B3).
R_SUN: float = 6.957e8

#: Sun's gravitational parameter GM [m^3/s^2] (JPL DE405).
MU_SUN: float = 1.32712440018e20

#: Obliquity of the ecliptic at J2000.0, 84381.406 arcsec [rad] (IAU 2006, P03).
OBLIQUITY_J2000: float = 84381.406 / 3600.0 * math.pi / 180.0

# ---------------------------------------------------------------------------------------------
# Moon (for a later lunar transfer)
# ---------------------------------------------------------------------------------------------

#: Moon's gravitational parameter GM [m^3/s^2] (4902.8 km^3/s^2, rounded from the JPL
#: DE-series value 4902.800 km^3/s^2).
MU_MOON: float = 4.9028e12

#: Moon's mean radius [m] (IAU Working Group on Cartographic Coordinates and Rotational
#: Elements, report 2009: 1737.4 km).
R_MOON: float = 1.7374e6

#: Mean Earth-Moon distance [m] (384 400 km, the conventional mean centre-to-centre distance).
EARTH_MOON_DISTANCE: float = 3.844e8


@dataclass(frozen=True)
class CentralBody:
    """A central attracting body: a point mass with an optional J2 oblateness term.

    Attributes:
        name: A label, e.g. ``"Earth"``.
        mu: Gravitational parameter GM [m^3/s^2], > 0.
        radius: Reference (equatorial) radius [m], > 0; orbits must keep their perigee above it.
        j2: Second zonal harmonic J2 [-] (unnormalised; 0 for a sphere).
        rotation_rate: Angular velocity of the body about its axis [rad/s].
    """

    name: str
    mu: float
    radius: float
    j2: float = 0.0
    rotation_rate: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError(f"'name' must be a non-empty string (got {self.name!r})")
        object.__setattr__(self, "mu", check.positive("mu", self.mu, "m^3/s^2"))
        object.__setattr__(self, "radius", check.positive("radius", self.radius, "m"))
        object.__setattr__(self, "j2", check.real("j2", self.j2))
        object.__setattr__(
            self, "rotation_rate", check.real("rotation_rate", self.rotation_rate, "rad/s")
        )


#: The Earth: WGS 84 GM, equatorial radius and rotation rate, EGM2008 J2.
EARTH: CentralBody = CentralBody(
    name="Earth", mu=MU_EARTH, radius=R_EARTH, j2=J2_EARTH, rotation_rate=OMEGA_EARTH
)

__all__ = [
    "AU",
    "C20_EARTH_NORMALISED",
    "EARTH",
    "EARTH_MOON_DISTANCE",
    "G0",
    "J2_EARTH",
    "MU_EARTH",
    "MU_MOON",
    "MU_SUN",
    "OBLIQUITY_J2000",
    "OMEGA_EARTH",
    "R_EARTH",
    "R_MOON",
    "R_SUN",
    "CentralBody",
]
