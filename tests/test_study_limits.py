"""Study designs and specs at their limits: a design too big for memory is refused before it
is built, naming the knob and a size that fits; a spec's [fixed] values are checked by
building its first case dry, before any cluster starts."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from webmbs.errors import InputError
from webmbs.studies.design import Parameter, grid, latin_hypercube, monte_carlo
from webmbs.studies.runner import dry_first_case
from webmbs.studies.spec import load_spec

X = Parameter("x", "kg", 0.5, 2.0)
Y = Parameter("y", "", values=[1, 2, 3])


@pytest.mark.parametrize("make", [monte_carlo, latin_hypercube])
def test_a_random_design_of_a_billion_cases_is_refused_at_once(make):
    start = time.perf_counter()
    with pytest.raises(
        InputError, match=r"'n' must be <= (\d+) on this machine \(got 1000000000\)"
    ):
        make([X, Y], 10**9, 1)
    assert time.perf_counter() - start < 1.0


def test_a_grid_too_big_names_points_and_a_count_that_fits():
    with pytest.raises(InputError, match=r"'points' must be <= (\d+) levels per range") as info:
        grid([X, Y, Parameter("z", "", 0.0, 1.0)], 10**5)
    largest = int(info.value.args[0].split("<= ")[1].split()[0])
    assert 1 <= largest < 10**5
    assert len(grid([X, Y, Parameter("z", "", 0.0, 1.0)], min(largest, 4))) > 0


def test_a_grid_beyond_a_floats_range_is_refused_in_one_short_line():
    """10^400 points per range: the memory estimate overflows a float; the refusal still names
    'points' and keeps the count short (found by tests/test_properties.py's hypothesis run)."""
    with pytest.raises(InputError, match=r"'points' must be <= \d+ levels per range") as info:
        grid([X, Y], 10**400)
    assert len(str(info.value)) < 300


SPEC = """
case = "webmbs.studies.cases:release_case"
out = "{out}"

[design]
kind = "latin_hypercube"
n = {n}
seed = 1

[parameters.spin_rate]
unit = "rad/s"
low = 0.01
high = 0.05

[fixed]
tether_length = {length}
payload_mass = 100.0
counterweight_mass = 1000.0

[maps]
metric = "apogee_altitude"
"""


def _spec(tmp_path: Path, n: int = 4, length: str = "20e3") -> Path:
    path = tmp_path / "s.toml"
    path.write_text(SPEC.format(out=tmp_path / "out", n=n, length=length))
    return path


def test_a_spec_with_a_billion_cases_is_refused_naming_its_table(tmp_path):
    start = time.perf_counter()
    with pytest.raises(InputError, match=r"\[design\] 'n' must be <= \d+ on this machine"):
        load_spec(_spec(tmp_path, n=10**9))
    assert time.perf_counter() - start < 2.0


@pytest.mark.parametrize(
    ("length", "message"),
    [
        ("-20e3", r"'tether_length' must be > 0 \[m\] \(got -20000.0\)"),
        ('"long"', "'tether_length'"),
    ],
)
def test_bad_fixed_values_are_refused_before_the_study_starts(tmp_path, length, message):
    with pytest.raises(InputError, match="first case \\(case-0000.*" + message):
        load_spec(_spec(tmp_path, length=length))
    assert not (tmp_path / "out").exists()


def test_good_fixed_values_pass_the_dry_build(tmp_path):
    spec = load_spec(_spec(tmp_path))
    assert len(spec.design) == 4


def test_the_dry_build_stops_at_the_run_and_keeps_the_model_checks(tmp_path):
    """A case that builds a Simulation gets its model checked but never integrated."""
    from webmbs.simulation import Simulation

    calls = []
    original = Simulation.run

    def case(spin_rate: float, frame: str = "orbital") -> dict[str, float]:
        import webmbs as wm

        system = wm.TetherSystem(
            orbit=wm.Orbit.circular(altitude=400e3),
            tether=wm.Tether(1e3, 1e5, 1e-3),
            end_a=wm.PointMass(10.0),
            end_b=wm.PointMass(10.0),
            attitude=wm.Attitude(psi_rate=spin_rate),
        )
        calls.append("built")
        wm.Simulation(system, frame=frame).run(10.0)
        calls.append("ran")
        return {}

    design = grid([Parameter("spin_rate", "rad/s", values=[0.01])])
    dry_first_case(case, design, {"frame": "orbital"})
    assert calls == ["built"] and Simulation.run is original
    with pytest.raises(InputError, match=r"first case \(case-0000.*'frame' must be one of"):
        dry_first_case(case, design, {"frame": "orbtal"})
    assert Simulation.run is original
