"""Shared fixtures: small, fast models."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

import webmbs as wm
from webmbs.model import reference_dumbbell
from webmbs.units import km


@pytest.fixture
def orbit() -> wm.Orbit:
    return wm.Orbit.circular(altitude=400 * km)


@pytest.fixture
def dumbbell() -> wm.TetherSystem:
    """The reference dumbbell: a 10 km, E A = 1e6 N massless tether between two 500 kg end
    masses at psi0 = 10 deg on the 400 km orbit."""
    return reference_dumbbell()


def load_tool(name: str):
    """Import ``tools/NAME.py`` (the sympy derivations); skip if sympy is missing."""
    pytest.importorskip("sympy")
    path = Path(__file__).resolve().parents[1] / "tools" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"_tools_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
