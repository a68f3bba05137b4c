"""One-parameter web stability sweeps: input errors, the table, the files and the physics."""

from __future__ import annotations

import csv
import io
import math

import numpy as np
import pytest

import webmbs as wm
from webmbs.errors import InputError
from webmbs.model.robots import Robot, with_robots
from webmbs.units import km
from webmbs.web import WebSystem, graph_route, square_web
from webmbs.web.study import COLUMNS, StabilitySweep, explicit_solver, stability_sweep

ORBIT = wm.Orbit.circular(altitude=500 * km)
MESH = square_web(20.0, 4, material="dyneema", thread_diameter=0.5e-3)  # 25 nodes
ROUTE = graph_route(MESH, MESH.hub, MESH.corners[0])


def web(corner_masses=2.0, mesh=MESH, pretension: bool = True) -> WebSystem:
    return WebSystem(
        ORBIT,
        mesh,
        spin_rate=0.5,
        corner_masses=corner_masses,
        hub_mass=10.0,
        damping_ratio=0.05,
        pretension=pretension,
    )


WEB = web()


def robot_load(mass: float):
    """One robot of ``mass`` [kg] crawling from the hub toward corner 0 at 0.5 m/s."""
    return with_robots(WEB, [Robot("r0", mass, ROUTE, speed=0.5, acceleration=0.5)])


@pytest.fixture(scope="module")
def robot_sweep() -> StabilitySweep:
    """A light and a heavy robot crawling 4 s (a third of a spin) toward one corner."""
    return stability_sweep("robot mass", "kg", [0.1, 2.0], robot_load, duration=4.0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"parameter": ""}, "'parameter' must be a non-empty name (got '')"),
        ({"unit": 3}, "'unit' must be a string"),
        ({"values": []}, "'values' must hold at least one value"),
        ({"values": 1.0}, "'values' must be a sequence of numbers [kg] (got float 1.0)"),
        ({"values": [1.0, "2"]}, "'values[1]' must be a real number [kg] (got str '2')"),
        ({"values": [1.0, math.nan]}, "'values[1]' must be finite [kg]"),
        ({"build": 3}, "'build' must be a function of the value"),
        ({"duration": 0.0}, "'duration' must be > 0 [s] (got 0.0)"),
        ({"labels": ["a"]}, "'labels' must be 2 strings, one per value"),
        ({"frame": "lab"}, "'frame' must be one of ['orbital', 'hill', 'inertial']"),
        ({"solver": "RK44"}, "'solver' must be a SolverSettings, a function of the model"),
        ({"offset_fraction": -0.1}, "'offset_fraction' must be > 0 (got -0.1)"),
        ({"max_slack_time": 0}, "'max_slack_time' must be > 0 [s] (got 0.0)"),
        ({"progress": 1}, "'progress' must be a function or None"),
    ],
)
def test_bad_input_names_the_argument(kwargs, message):
    """Every bad argument is refused before anything runs, the message naming it."""
    args = {
        "parameter": "robot mass",
        "unit": "kg",
        "values": [1.0, 2.0],
        "build": robot_load,
        "duration": 1.0,
    }
    args.update(kwargs)
    with pytest.raises(InputError) as err:
        stability_sweep(**args)
    assert message in str(err.value)


def test_explicit_solver_steps_within_rk4_stability():
    """RK44 at 3 axial steps: h omega_max = 1.5 (RK4 is stable to 2.83), a whole number of
    steps per sample, 100 samples per spin; a step factor past stability is refused."""
    settings = explicit_solver(WEB)
    omega_max = WEB.network().highest_axial_frequency()
    assert settings.method == "RK44"
    assert settings.output_interval == pytest.approx(WEB.spin_period / 100)
    assert 1.4 < settings.step * omega_max <= 1.5 + 1e-12
    n = settings.output_interval / settings.step
    assert n == pytest.approx(round(n), abs=1e-9)
    with pytest.raises(InputError, match=r"'step_factor' must be in \(0.0, 5.6\]"):
        explicit_solver(WEB, step_factor=6.0)


def test_build_must_give_a_web_model():
    """A builder that returns something other than a web model is named in the error."""
    with pytest.raises(InputError, match=r"'build' must return a web model .* \(got str"):
        stability_sweep("x", "", [1.0], lambda x: "web", duration=1.0)


def test_heavier_asymmetric_robot_moves_the_web_more(robot_sweep):
    """A robot crawling toward one corner pulls the web's centre of mass off the hub
    (its centrifugal load deforms the tension-only net): the effect grows with its mass."""
    light, heavy = robot_sweep.rows()
    assert light["verdict"] == "stable" and light["offset_start"] < 1e-6
    assert heavy["offset_max"] > 5.0 * light["offset_max"] > 0.0
    # the robot's centrifugal load adds to the threads' tension
    assert heavy["peak_tension"] > light["peak_tension"]
    assert all(row["steps"] > 0 and row["wall_time"] > 0 for row in (light, heavy))


def test_table_has_every_column(robot_sweep):
    """Markdown: a header naming the parameter and every column with its unit, a row per
    value, the rule below; CSV: the same columns in SI units."""
    md = robot_sweep.table_markdown()
    lines = md.splitlines()
    heads = [h.strip() for h in lines[0].strip("|").split("|")]
    assert heads[0] == "robot mass [kg]"
    assert heads[1:] == [
        "web mass [kg]",
        "in-plane CoM offset at t=0 [m]",
        "max in-plane CoM offset [m]",
        "in-plane CoM offset at end [m]",
        "max normal CoM offset [m]",
        "max flatness [m]",
        "slack fraction at t=0",
        "max slack fraction",
        "longest slack [s]",
        "spin rate at t=0 [rad/s]",
        "spin rate at end [rad/s]",
        "peak tension [N]",
        "peak stress [MPa]",
        "broken threads",
        "verdict",
        "wall time [s]",
    ]
    assert lines[2].startswith("| 0.1 kg |") and lines[3].startswith("| 2 kg |")
    assert "Rule: stable if |CoM - hub|" in md
    rows = list(csv.DictReader(io.StringIO(robot_sweep.table_csv())))
    assert len(rows) == 2 and rows[1]["robot mass [kg]"] == "2.0"
    assert set(rows[0]) == {
        "robot mass [kg]",
        "label",
        "reason",
        "steps",
        *(f"{key} [{unit}]" if unit else key for key, _, unit, _ in COLUMNS),
    }
    stress = float(rows[1]["peak_stress [Pa]"])
    assert stress == pytest.approx(float(rows[1]["peak_tension [N]"]) / MESH.thread_area[0])


def test_write_is_atomic_and_complete(robot_sweep, tmp_path, monkeypatch):
    """The plot and both tables are written; a write that fails half-way leaves the old
    file and no temporary file behind."""
    paths = robot_sweep.write(tmp_path / "new", "study")
    assert {k: p.name for k, p in paths.items()} == {
        "plot": "study.png",
        "markdown": "study.md",
        "csv": "study.csv",
    }
    assert paths["plot"].read_bytes().startswith(b"\x89PNG")
    assert paths["markdown"].read_text() == robot_sweep.table_markdown()
    assert paths["csv"].read_text() == robot_sweep.table_csv()

    monkeypatch.setattr(StabilitySweep, "table_csv", lambda self: 12345)  # not text
    before = paths["csv"].read_text()
    with pytest.raises(TypeError):  # raised inside the temporary file's write
        robot_sweep.write(tmp_path / "new", "study")
    assert paths["csv"].read_text() == before
    assert sorted(p.name for p in paths["csv"].parent.iterdir()) == [
        "study.csv",
        "study.md",
        "study.png",
    ]
    with pytest.raises(InputError, match="'stem' must be a non-empty file name"):
        robot_sweep.write(tmp_path, "a/b")


def test_no_equilibrium_is_a_row_not_a_crash(tmp_path):
    """A plain grid with unequal corners has no centrifugal equilibrium: that value is a
    row with the verdict "no equilibrium" and no metrics; the balanced web runs."""
    sweep = stability_sweep(
        "corner 0 extra mass",
        "kg",
        [0.0, 1.0],
        lambda dm: web(corner_masses=(2.0 + dm, 2.0, 2.0, 2.0)),
        duration=0.5,
    )
    balanced, uneven = sweep.rows()
    assert balanced["verdict"] == "stable" and np.isfinite(balanced["offset_max"])
    assert uneven["verdict"] == "no equilibrium" and math.isnan(uneven["offset_max"])
    assert "equilibrium" in uneven["reason"] and uneven["steps"] == 0
    assert "| 1 kg |" in sweep.table_markdown() and "| - |" in sweep.table_markdown()
    assert sweep.write(tmp_path, "uneven")["plot"].exists()  # the missing case is left out
