"""Tether material table: validity, derived quantities and the name lookup."""

from __future__ import annotations

import dataclasses
import math

import pytest

from webmbs.catalogue.materials import MATERIALS, Material, circular_area, material
from webmbs.catalogue.table import CONFIDENCE_LEVELS
from webmbs.errors import InputError
from webmbs.orbits.constants import G0

REQUIRED = ("Dyneema SK75", "Kevlar 49", "Zylon HM", "Steel wire 1960", "CNT yarn")


def test_table_holds_the_required_materials() -> None:
    """UHMWPE, aramid, PBO, steel wire and CNT yarn are all present."""
    for name in REQUIRED:
        assert name in MATERIALS


@pytest.mark.parametrize("name", list(MATERIALS))
def test_entries_are_plausible_and_sourced(name: str) -> None:
    """Every entry is in SI (kg/m^3, Pa), has a breaking strain of 0.5-10 % (a fibre) or
    0.1-1 % (a conducting metal, which in this linear model fails near its elastic limit:
    aluminium 1100 at 0.24 %) and a source; a conductor's conductivity is 1e6-1e8 S/m."""
    m = MATERIALS[name]
    assert m.name == name
    assert 500.0 < m.density < 10000.0
    assert 1e10 < m.youngs_modulus < 1e12
    assert 1e8 < m.ultimate_strength < 1e10
    if m.conductivity is None:
        assert 0.005 < m.breaking_strain < 0.10
    else:
        assert 0.001 < m.breaking_strain < 0.01
        assert 1e6 < m.conductivity < 1e8
    assert len(m.source) > 20


def test_confidence_is_a_field_not_prose() -> None:
    """How far each record can be trusted is a validated field, not a word in its source:
    the CNT yarn figures were quoted from memory of the paper (unverified), the others are
    as cited; no source carries an UNCERTAIN marker, and the repr, which model descriptions
    record, shows the confidence of every record that is not cited."""
    for m in MATERIALS.values():
        assert m.confidence in CONFIDENCE_LEVELS
        assert "UNCERTAIN" not in m.source
        assert ("confidence=" in repr(m)) == (m.confidence != "cited")
    assert material("cnt").confidence == "unverified"
    assert "confidence='unverified'" in repr(material("cnt"))
    assert {m.name for m in MATERIALS.values() if m.confidence == "cited"} == set(REQUIRED) - {
        "CNT yarn"
    }
    kevlar = material("kevlar")
    assert repr(kevlar).endswith(f"source={kevlar.source!r})")
    assert dataclasses.replace(kevlar, confidence="illustrative") != kevlar


def test_datasheet_values() -> None:
    """The numbers of the cited datasheets (Kevlar 49, Zylon HM)."""
    kevlar = material("kevlar")
    assert (kevlar.density, kevlar.youngs_modulus, kevlar.ultimate_strength) == (
        1440.0,
        112.4e9,
        3.0e9,
    )
    zylon = material("zylon")
    assert (zylon.density, zylon.youngs_modulus, zylon.ultimate_strength) == (1560.0, 270e9, 5.8e9)


def test_table_is_read_only() -> None:
    """MATERIALS cannot be changed, nor can its records."""
    with pytest.raises(TypeError):
        MATERIALS["foo"] = MATERIALS["Kevlar 49"]  # type: ignore[index]
    with pytest.raises(dataclasses.FrozenInstanceError):
        MATERIALS["Kevlar 49"].density = 1.0  # type: ignore[misc]


def test_characteristic_velocity_of_a_3_gpa_fibre() -> None:
    """sqrt(2 sigma / rho) for 3 GPa and 970 kg/m^3 is about 2.5 km/s (analytic-references)."""
    fibre = Material("test", 970.0, 100e9, 3.0e9, "analytic-references.md")
    assert fibre.characteristic_velocity == pytest.approx(math.sqrt(2 * 3.0e9 / 970.0))
    assert fibre.characteristic_velocity == pytest.approx(2487.0, abs=1.0)


def test_derived_quantities() -> None:
    """Specific strength, breaking length, breaking strain and wave speed formulas."""
    m = Material("test", 1000.0, 100e9, 2.0e9, "made up")
    assert m.specific_strength == pytest.approx(2.0e6)  # m^2/s^2
    assert m.breaking_length == pytest.approx(2.0e9 / (1000.0 * G0))
    assert m.breaking_strain == pytest.approx(0.02)
    assert m.wave_speed == pytest.approx(1.0e4)


def test_zylon_is_strongest_per_mass_and_steel_weakest() -> None:
    """Ranking by specific strength: Zylon > Dyneema > Kevlar > CNT yarn (conservative) > steel."""
    v = {name: MATERIALS[name].specific_strength for name in REQUIRED}
    assert v["Zylon HM"] > v["Dyneema SK75"] > v["Kevlar 49"] > v["CNT yarn"]
    assert v["Steel wire 1960"] == min(v.values())


@pytest.mark.parametrize(
    ("alias", "name"),
    [
        ("dyneema", "Dyneema SK75"),
        ("Spectra", "Dyneema SK75"),
        ("UHMWPE", "Dyneema SK75"),
        ("kevlar", "Kevlar 49"),
        ("KEVLAR-49", "Kevlar 49"),
        ("kevlar_49", "Kevlar 49"),
        ("zylon", "Zylon HM"),
        ("PBO", "Zylon HM"),
        ("steel", "Steel wire 1960"),
        ("cnt", "CNT yarn"),
        ("cnt yarn", "CNT yarn"),
        ("  Zylon HM ", "Zylon HM"),
    ],
)
def test_aliases_and_case_insensitive_lookup(alias: str, name: str) -> None:
    """Aliases, case, spaces, hyphens and underscores all resolve to the canonical record."""
    assert material(alias) is MATERIALS[name]


def test_unknown_material_lists_names_and_closest_match() -> None:
    """A misspelt name raises InputError listing every material and suggesting the closest."""
    with pytest.raises(InputError) as info:
        material("kevlr")
    text = str(info.value)
    assert "'name'" in text and "'kevlr'" in text
    for name in MATERIALS:
        assert name in text
    assert "did you mean ['Kevlar 49']" in text


def test_material_name_must_be_a_string() -> None:
    """A non-string name raises InputError."""
    with pytest.raises(InputError, match="'name' must be a material name string"):
        material(3)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"density": -970.0}, "'density' must be > 0 [kg/m^3] (got -970.0)"),
        ({"youngs_modulus": 0.0}, "'youngs_modulus' must be > 0 [Pa] (got 0.0)"),
        ({"ultimate_strength": "3 GPa"}, "'ultimate_strength' must be a real number [Pa]"),
        ({"ultimate_strength": 200e9}, "'ultimate_strength' must be < 'youngs_modulus'"),
        ({"source": ""}, "'source' must be a non-empty string"),
        ({"name": None}, "'name' must be a non-empty string"),
        ({"confidence": "guessed"}, "'confidence' must be one of"),
    ],
)
def test_material_validation(kwargs: dict, message: str) -> None:
    """Bad fields raise InputError naming the field, the unit and the value."""
    args = {
        "name": "x",
        "density": 970.0,
        "youngs_modulus": 100e9,
        "ultimate_strength": 3e9,
        "source": "test",
        **kwargs,
    }
    with pytest.raises(InputError) as info:
        Material(**args)
    assert message in str(info.value)


def test_circular_area() -> None:
    """pi d^2 / 4; a non-positive diameter raises."""
    assert circular_area(1e-3) == pytest.approx(math.pi * 0.25e-6)
    with pytest.raises(InputError, match=r"'diameter' must be > 0 \[m\] \(got -1.0\)"):
        circular_area(-1.0)


def test_a_strength_whose_breaking_strain_underflows_is_refused():
    """5e-324 Pa is > 0, but over 1e11 Pa its breaking strain rounds to 0 (found by the
    property test of tests/test_properties.py)."""
    with pytest.raises(InputError, match="'ultimate_strength' must give a breaking strain"):
        Material("test", 970.0, 1e11, 5e-324, "made up")
