"""Every model script runs in quick mode; the command line keeps its JSON contracts."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from webmbs.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
MODEL_SCRIPTS = sorted((ROOT / "models").glob("*.py"))
VALIDATION_KEYS = {"name", "quantity", "measured", "reference", "rel_error", "tolerance", "passed"}
BENCH_KEYS = {
    "name",
    "wall_s",
    "sim_time_s",
    "steps",
    "real_time_factor",
    "ratio_vs_scipy_analytic",
    "nodes",
    "memory_rss_mb",
    "rk44_us_per_step",
    "floor_us_per_step",
    "step_ratio_vs_floor",
    "ratio_vs_floor",
}


@pytest.mark.parametrize("script", MODEL_SCRIPTS, ids=lambda p: p.stem)
def test_model_script_runs_quick(script, tmp_path):
    """``python models/NAME.py --quick`` exits 0 and writes its plot."""
    proc = subprocess.run(
        [sys.executable, str(script), "--quick", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert list(tmp_path.rglob("*.png")), "the script wrote no plot"


def test_validate_json_contract(tmp_path):
    """``webmbs validate --json`` lists checks with the contract keys; exit 0 when all pass."""
    path = tmp_path / "v.json"
    code = main(
        ["validate", "--quick", "-k", "libration", "--out", str(tmp_path), "--json", str(path)]
    )
    rows = json.loads(path.read_text())
    assert rows and all(set(r) >= VALIDATION_KEYS for r in rows)
    assert code == (0 if all(r["passed"] for r in rows) else 1)
    assert (tmp_path / "report.md").exists()


def test_validate_fails_on_a_failing_case(tmp_path):
    """A case that fails makes the command exit non-zero and is marked in the JSON."""
    cases = tmp_path / "cases"
    cases.mkdir()
    (cases / "always_wrong.py").write_text(
        "from webmbs.validate.case import CaseResult\n"
        "def run(ctx):\n"
        "    return [CaseResult(name='wrong', quantity='x', measured=2.0, reference=1.0,\n"
        "                       tolerance=0.1, source='test', tolerance_reason='test')]\n"
    )
    path = tmp_path / "v.json"
    assert (
        main(["validate", "--cases", str(cases), "--out", str(tmp_path / "o"), "--json", str(path)])
        == 1
    )
    assert json.loads(path.read_text())[0]["passed"] is False


def test_bench_json_contract(tmp_path):
    """``webmbs bench --json`` writes one object per case with the contract keys."""
    path = tmp_path / "b.json"
    assert (
        main(["bench", "-k", "dumbbell_10_orbits_inertial", "--repeat", "1", "--json", str(path)])
        == 0
    )
    rows = json.loads(path.read_text())
    assert len(rows) == 1 and set(rows[0]) >= BENCH_KEYS
    assert rows[0]["steps"] > 0 and rows[0]["wall_s"] > 0
    # a dumbbell is point masses: the compiled floor applies and costs less per step
    assert rows[0]["nodes"] == 2 and rows[0]["step_ratio_vs_floor"] > 1


def test_readme_demo_command_writes_its_outputs(tmp_path):
    """The README's first command, ``webmbs demo --out DIR``: exit 0 (the comparison with
    the planar Lagrangian passed), the report, the plots, the results and the ParaView
    series."""
    out = tmp_path / "demo"
    proc = subprocess.run(
        [sys.executable, "-m", "webmbs", "demo", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    report = (out / "report.md").read_text()
    assert "**pass**" in report
    assert {"psi.png", "tension.png", "dumbbell.npz"} <= {p.name for p in out.iterdir()}
    assert (out / "vtk" / "dumbbell.pvd").exists()
