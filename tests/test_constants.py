"""Earth, Sun and Moon constants and the CentralBody record."""

from __future__ import annotations

import dataclasses
import math

import pytest

from webmbs.errors import InputError
from webmbs.orbits import constants as c
from webmbs.orbits.constants import EARTH, CentralBody


def test_earth_constants_match_their_sources() -> None:
    """WGS 84 GM, radius and rotation rate, IAU 2012 au, as published."""
    assert c.MU_EARTH == 3.986004418e14
    assert c.R_EARTH == 6378137.0
    assert c.OMEGA_EARTH == 7.292115e-5
    assert c.AU == 1.495978707e11
    assert c.MU_MOON == 4.9028e12
    assert c.EARTH_MOON_DISTANCE == 384400e3
    assert c.G0 == 9.80665


def test_j2_is_unnormalised_egm2008_c20() -> None:
    """J2 = -sqrt(5) C20 with the EGM2008 normalised C20 gives 1.08262617e-3."""
    j2 = c.J2_EARTH
    assert j2 == pytest.approx(-math.sqrt(5.0) * -4.84165143790815e-4, rel=1e-15)
    assert j2 == pytest.approx(1.0826261738e-3, rel=1e-9)
    # Close to the textbook 1.0826267e-3 (EGM96), within the 7th digit.
    assert j2 == pytest.approx(1.0826267e-3, rel=1e-6)


def test_obliquity_is_23_44_degrees() -> None:
    """84381.406 arcsec is 23.4393 deg."""
    assert math.degrees(c.OBLIQUITY_J2000) == pytest.approx(23.439279, abs=1e-6)


def test_earth_record_bundles_the_constants() -> None:
    """EARTH carries GM, radius, J2 and rotation rate of the module constants."""
    assert EARTH.name == "Earth"
    assert EARTH.mu == c.MU_EARTH
    assert EARTH.radius == c.R_EARTH
    assert EARTH.j2 == c.J2_EARTH
    assert EARTH.rotation_rate == c.OMEGA_EARTH


def test_central_body_is_frozen_and_hashable() -> None:
    """Bodies are immutable values usable as dict keys."""
    with pytest.raises(dataclasses.FrozenInstanceError):
        EARTH.mu = 1.0  # type: ignore[misc]
    assert {EARTH: 1}[CentralBody("Earth", c.MU_EARTH, c.R_EARTH, c.J2_EARTH, c.OMEGA_EARTH)]


def test_central_body_converts_integers_to_float() -> None:
    """Integer inputs are stored as floats."""
    body = CentralBody("Ball", 10, 2)
    assert isinstance(body.mu, float) and isinstance(body.radius, float)
    assert body.j2 == 0.0 and body.rotation_rate == 0.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mu": -1.0}, "'mu' must be > 0 [m^3/s^2] (got -1.0)"),
        ({"radius": 0.0}, "'radius' must be > 0 [m] (got 0.0)"),
        ({"j2": float("nan")}, "'j2' must be finite"),
        ({"rotation_rate": "fast"}, "'rotation_rate' must be a real number [rad/s]"),
        ({"name": ""}, "'name' must be a non-empty string"),
    ],
)
def test_central_body_rejects_bad_values(kwargs: dict, message: str) -> None:
    """Each bad field raises InputError naming the field."""
    args = {"name": "X", "mu": 1.0, "radius": 1.0, **kwargs}
    with pytest.raises(InputError) as info:
        CentralBody(**args)
    assert message in str(info.value)
