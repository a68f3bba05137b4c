"""Statistical studies on Dask: designs, the runner (real local cluster), resume, failures,
spec files, maps and sensitivity tables, and the thesis case functions."""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from webmbs.cli.main import main as webmbs_main
from webmbs.errors import InputError
from webmbs.studies import (
    CaseRecord,
    Metric,
    Parameter,
    StudyTable,
    cli,
    grid,
    latin_hypercube,
    monte_carlo,
    run_study,
)
from webmbs.studies import _testing as cases
from webmbs.studies.maps import stability_maps
from webmbs.studies.sensitivity import sensitivity, write_sensitivity
from webmbs.studies.spec import load_spec

distributed = pytest.importorskip("distributed")

X = Parameter("x", "kg", 0.5, 2.0)
Y = Parameter("y", "rad/s", values=[0.1, 1.0])
PARAMS = [
    Parameter("a", "kg", 0.05, 2.0, log=True),
    Parameter("b", "rad/s", 0.2, 1.0),
    Parameter("c", "", values=[1, 2, 3, 4]),
]


# -- designs ---------------------------------------------------------------------------------


def test_grid_levels_order_and_ids():
    """A grid is every combination, the last parameter fastest, with ids case-0000..."""
    d = grid([X, Y], points=3)
    assert d.kind == "grid" and len(d) == 6
    assert [c.case_id for c in d.cases] == [f"case-{k:04d}" for k in range(6)]
    assert [(c.values["x"], c.values["y"]) for c in d.cases] == [
        (0.5, 0.1),
        (0.5, 1.0),
        (1.25, 0.1),
        (1.25, 1.0),
        (2.0, 0.1),
        (2.0, 1.0),
    ]
    log = grid([Parameter("m", "kg", 0.01, 1.0, log=True)], points=3)
    assert [c.values["m"] for c in log.cases] == pytest.approx([0.01, 0.1, 1.0])


@pytest.mark.parametrize("make", [monte_carlo, latin_hypercube])
def test_random_designs_reproducible_by_seed(make):
    """The same seed gives bit-identical cases; another seed gives others; values stay in
    their ranges and value lists."""
    one, two, other = make(PARAMS, 50, 7), make(PARAMS, 50, 7), make(PARAMS, 50, 8)
    assert one.to_json() == two.to_json() and one.fingerprint() == two.fingerprint()
    assert one.to_json()["cases"] != other.to_json()["cases"]
    a = np.array([c.values["a"] for c in one.cases])
    assert a.min() >= 0.05 and a.max() <= 2.0
    assert {c.values["c"] for c in one.cases} <= {1, 2, 3, 4}
    assert all(isinstance(c.values["c"], int) for c in one.cases)


def test_latin_hypercube_fills_every_stratum_once():
    """Each of the n equal-probability strata of each parameter holds exactly one case
    (linear range, log range), and a 4-value list gets each value n/4 times."""
    n = 40
    d = latin_hypercube(PARAMS, n, seed=2010)
    a = np.array([c.values["a"] for c in d.cases])
    b = np.array([c.values["b"] for c in d.cases])
    strata_a = np.floor((np.log(a) - np.log(0.05)) / (np.log(2.0) - np.log(0.05)) * n)
    strata_b = np.floor((b - 0.2) / 0.8 * n)
    assert sorted(strata_a.astype(int)) == list(range(n))
    assert sorted(strata_b.astype(int)) == list(range(n))
    counts = np.bincount([c.values["c"] for c in d.cases])
    assert counts[1:].tolist() == [10, 10, 10, 10]
    # Monte Carlo has no such guarantee: with this seed some stratum is empty
    mc = monte_carlo(PARAMS, n, seed=2010)
    b_mc = np.array([c.values["b"] for c in mc.cases])
    assert len(set(np.floor((b_mc - 0.2) / 0.8 * n).astype(int))) < n


def test_case_seeds_depend_on_seed_and_index_only():
    """Per-case seeds are a function of (design seed, index): distinct across cases, the
    same for the same design seed, different for another."""
    d1, d2 = grid([X], 5, seed=3), latin_hypercube([X], 5, seed=3)
    seeds = [d1.case_seed(k) for k in range(5)]
    assert len(set(seeds)) == 5
    assert seeds == [d2.case_seed(k) for k in range(5)]
    assert seeds != [grid([X], 5, seed=4).case_seed(k) for k in range(5)]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"name": "x", "unit": "kg", "low": 2.0, "high": 1.0}, "'low' must be < 'high' [kg]"),
        ({"name": "x", "unit": "kg", "low": 0.0, "high": 1.0, "log": True}, "needs low > 0"),
        ({"name": "x", "unit": "kg", "low": 1.0}, "give 'low' and 'high'"),
        ({"name": "x", "unit": "kg", "values": []}, "at least one number"),
        ({"name": "x", "unit": "kg", "low": 0.0, "high": 1.0, "values": [1]}, "not both"),
        ({"name": "x y", "unit": "kg", "values": [1]}, "Python identifier"),
        ({"name": "x", "unit": "kg", "low": "a", "high": 1.0}, "'x.low' must be a real"),
    ],
)
def test_parameter_errors(kwargs, message):
    """Bad parameters raise InputError naming the field and the received value."""
    with pytest.raises(InputError, match=message.replace("[", r"\[").replace("]", r"\]")):
        Parameter(**kwargs)


def test_design_size_errors():
    with pytest.raises(InputError, match=r"'n' must be an integer >= 1 \(got 0\)"):
        latin_hypercube([X], 0, seed=1)
    with pytest.raises(InputError, match="'seed' must be an integer >= 0"):
        monte_carlo([X], 3, seed=-1)
    with pytest.raises(InputError, match="distinct names"):
        grid([X, X])


# -- the runner on a real local cluster --------------------------------------------------------


@pytest.fixture(scope="module")
def scheduler():
    """A real dask.distributed cluster on loopback: 2 single-threaded worker processes."""
    cluster = distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        host="127.0.0.1",
        processes=True,
        dashboard_address="127.0.0.1:0",
    )
    yield cluster.scheduler_address
    cluster.close()


def _read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_study_records_failures_and_writes_the_table(scheduler, tmp_path):
    """Every case is computed on the workers; a failing case is recorded with its error and
    traceback while the others finish; the CSV carries units and the closed-form values."""
    design = grid([X, Y], points=3, seed=11)
    table = run_study(
        cases.product_case,
        design,
        tmp_path,
        fixed={"fail_above": 1.5},
        scheduler=scheduler,
        progress=False,
    )
    assert table.complete and len(table.ok) == 4 and len(table.failed) == 2
    for r in table.failed:
        assert r.parameters["x"] == 2.0
        assert r.error == "ValueError: x = 2.0 is above 1.5"
        assert "raise ValueError" in r.traceback
    for r in table.ok:
        assert r.metrics["product"] == r.parameters["x"] * r.parameters["y"]
        assert r.metrics["stable"] is (r.metrics["product"] < 1.0)
        assert r.worker.startswith("tcp://127.0.0.1:")
    assert len({r.worker for r in table.records}) == 2, "both workers should take cases"
    rows = _read_csv(tmp_path / "study.csv")
    assert list(rows[0])[:6] == [
        "case_id",
        "x [kg]",
        "y [rad/s]",
        "status",
        "product [kg rad/s]",
        "stable",
    ]
    assert [row["status"] for row in rows] == ["ok"] * 4 + ["failed"] * 2
    assert float(rows[3]["product [kg rad/s]"]) == 1.25 and rows[3]["stable"] == "False"
    assert rows[4]["product [kg rad/s]"] == "" and "above 1.5" in rows[4]["error"]
    header = json.loads((tmp_path / "study.json").read_text())
    assert header["units"] == {"x": "kg", "y": "rad/s"}
    assert header["metrics"]["product"] == {"unit": "kg rad/s", "description": "x * y"}
    assert header["n_ok"] == 4 and header["n_failed"] == 2
    case_file = json.loads((tmp_path / "cases" / "case-0004.json").read_text())
    assert case_file["status"] == "failed" and case_file["seed"] == design.case_seed(4)
    loaded = StudyTable.load(tmp_path)
    assert [r.to_json() for r in loaded.records] == [r.to_json() for r in table.records]


def test_local_cluster_and_scheduler_address_give_the_same_results(scheduler, tmp_path):
    """scheduler=None (a LocalCluster started by run_study) and a scheduler address give the
    same metrics, including those drawn from the per-case seed."""
    design = latin_hypercube([X, Parameter("y", "rad/s", 0.1, 1.0)], n=6, seed=5)
    remote = run_study(
        cases.product_case, design, tmp_path / "remote", scheduler=scheduler, progress=False
    )
    local = run_study(cases.product_case, design, tmp_path / "local", n_workers=2, progress=False)
    assert [dict(r.metrics) for r in local.records] == [dict(r.metrics) for r in remote.records]
    noise = [r.metrics["noise"] for r in local.records]
    assert noise == [
        float(np.random.default_rng(design.case_seed(k)).standard_normal()) for k in range(6)
    ]
    assert len(set(noise)) == 6


def test_resume_does_not_recompute_finished_cases(scheduler, tmp_path):
    """A restart computes only the cases without a file; finished case files are kept as
    they were; the table is complete again."""
    log = tmp_path / "log"
    log.mkdir()
    design = grid([X, Y], points=3)
    fixed = {"call_log": str(log)}
    run_study(
        cases.product_case, design, tmp_path / "s", fixed=fixed, scheduler=scheduler, progress=False
    )
    assert set(cases.calls(log).values()) == {1} and len(cases.calls(log)) == 6
    folder = tmp_path / "s" / "cases"
    (folder / "case-0001.json").unlink()  # as if killed before these two finished
    (folder / "case-0004.json").unlink()
    kept = {p.name: p.read_bytes() for p in folder.iterdir()}
    table = run_study(
        cases.product_case, design, tmp_path / "s", fixed=fixed, scheduler=scheduler, progress=False
    )
    counts = cases.calls(log)
    again = {
        cases.tag(x=c.values["x"], y=c.values["y"])
        for c in design.cases
        if c.case_id in ("case-0001", "case-0004")
    }
    assert {t for t, k in counts.items() if k == 2} == again
    assert all(k == 1 for t, k in counts.items() if t not in again)
    assert {p.name: p.read_bytes() for p in folder.iterdir() if p.name in kept} == kept
    assert table.complete and len(_read_csv(tmp_path / "s" / "study.csv")) == 6


def test_killed_study_leaves_a_consistent_table_and_resumes(scheduler, tmp_path):
    """A study process killed (SIGKILL) mid-way leaves a table listing only cases with a
    file; restarted, it does not call the case function again for those."""
    log, out = tmp_path / "log", tmp_path / "s"
    log.mkdir()
    script = tmp_path / "run.py"
    script.write_text(
        textwrap.dedent(f"""
        from webmbs.studies import Parameter, grid, run_study
        from webmbs.studies._testing import product_case
        if __name__ == "__main__":
            design = grid([Parameter("x", "kg", 0.5, 2.0)], points=12)
            run_study(product_case, design, {str(out)!r}, scheduler={scheduler!r},
                      fixed={{"y": 1.0, "call_log": {str(log)!r}, "delay": 0.25}},
                      progress=False)
    """)
    )
    proc = subprocess.Popen([sys.executable, str(script)], start_new_session=True)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and len(list((out / "cases").glob("*.json"))) < 3:
        time.sleep(0.05)
    assert proc.poll() is None, "the study process ended before it was killed"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    time.sleep(0.6)  # tasks already running on the workers may still finish
    done = {p.stem for p in (out / "cases").glob("*.json")}
    assert 3 <= len(done) < 12, "the study should have been killed mid-way"
    listed = {row["case_id"] for row in _read_csv(out / "study.csv")}
    assert listed <= done
    before = cases.calls(log)
    design = grid([Parameter("x", "kg", 0.5, 2.0)], points=12)
    table = run_study(
        cases.product_case,
        design,
        out,
        scheduler=scheduler,
        progress=False,
        fixed={"y": 1.0, "call_log": str(log), "delay": 0.25},
    )
    after = cases.calls(log)
    assert table.complete and len(table.ok) == 12
    for c in design.cases:
        if c.case_id in done:
            point = cases.tag(x=c.values["x"], y=1.0)
            assert after[point] == before[point]


def test_bad_returns_and_undeclared_metrics(scheduler, tmp_path):
    """A case returning a wrong metric name or a non-mapping fails with a clear error; a
    function declaring no metrics gets its returned names with unknown units."""
    design = grid([Parameter("x", "m", values=[-1.0, 0.5, 2.0])])
    table = run_study(
        cases.wrong_return_case, design, tmp_path / "w", scheduler=scheduler, progress=False
    )
    errors = [r.error for r in table.records]
    assert "must return a mapping" in errors[0]
    assert errors[1] == "" and table.records[1].metrics == {"value": 0.5}
    assert "unknown: ['valeu']; missing: ['value']" in errors[2]
    free = run_study(
        cases.undeclared_case, design, tmp_path / "u", scheduler=scheduler, progress=False
    )
    assert free.metrics["square"].unit == "" and free.column("square").tolist() == [1, 0.25, 4]


def test_a_case_that_kills_its_worker_is_recorded(scheduler, tmp_path):
    """A case whose worker process dies (KilledWorker after the scheduler's retries) is a
    failed case; the others finish."""
    design = grid([Parameter("x", "m", values=[0.5, 2.0, 0.7])])
    table = run_study(cases.crash_case, design, tmp_path, scheduler=scheduler, progress=False)
    assert [r.status for r in table.records] == ["ok", "failed", "ok"]
    assert "KilledWorker" in table.records[1].error


def test_run_study_argument_errors(tmp_path):
    """Unknown parameter names give the closest ones; bad arguments are named; a folder
    holding another study is refused (no cluster is started for any of these)."""
    with pytest.raises(
        InputError,
        match=r"unknown parameter of the case function 'xx'; "
        r"closest: \['x'\]",
    ):
        run_study(cases.product_case, grid([Parameter("xx", "kg", 0, 1), Y]), tmp_path)
    with pytest.raises(InputError, match=r"needs \['y'\]"):
        run_study(cases.product_case, grid([X]), tmp_path)
    with pytest.raises(InputError, match=r"'n_workers' must be an integer >= 1 \(got 0\)"):
        run_study(cases.product_case, grid([X, Y]), tmp_path, n_workers=0)
    with pytest.raises(InputError, match="'scheduler' must be None"):
        run_study(cases.product_case, grid([X, Y]), tmp_path, scheduler="localhost")
    with pytest.raises(InputError, match="'seed' cannot be a fixed argument"):
        run_study(cases.product_case, grid([X, Y]), tmp_path, fixed={"seed": 1})
    records = tuple(
        CaseRecord(c.case_id, c.index, c.values, "ok", {"product": 1.0})
        for c in grid([X, Y], 2).cases
    )
    StudyTable(grid([X, Y], 2), records, {}, "other:fn").write(tmp_path)
    with pytest.raises(InputError, match="holds another study"):
        run_study(cases.product_case, grid([X, Y], 2), tmp_path, progress=False)


# -- spec files and the command ---------------------------------------------------------------

SPEC = """
case = "webmbs.studies._testing:product_case"
out = "{out}"
scheduler = "{scheduler}"

[design]
kind = "latin_hypercube"
n = 6
seed = 3

[parameters.x]
unit = "kg"
low = 0.5
high = 2.0

[parameters.y]
unit = "rad/s"
low = 0.1
high = 1.0
log = true

[fixed]
fail_above = 1.7

[maps]
pairs = [["x", "y"]]

[quick]
n = 2
"""


def _spec(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _args(spec: Path, **kw) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    cli.add_arguments(parser)
    extra = [f"--{k.replace('_', '-')}={v}" for k, v in kw.items() if v is not True]
    extra += [f"--{k.replace('_', '-')}" for k, v in kw.items() if v is True]
    return parser.parse_args([str(spec), *extra])


def test_spec_runs_through_the_command(scheduler, tmp_path, capsys):
    """`webmbs study SPEC`: the study, its map and sensitivity tables are written; a failed
    case makes the exit status 1; --quick applies the [quick] table."""
    out = tmp_path / "study"
    spec = _spec(tmp_path, SPEC.format(out=out, scheduler=scheduler))
    assert webmbs_main(["study", str(spec), "--no-progress"]) == 1  # through `webmbs`
    table = StudyTable.load(out)
    design = latin_hypercube([X, Parameter("y", "rad/s", 0.1, 1.0, log=True)], 6, seed=3)
    assert table.design.to_json() == design.to_json()
    assert len(table.failed) == sum(c.values["x"] > 1.7 for c in design.cases) == 1
    assert (out / "map_stable_y_vs_x.png").stat().st_size > 0
    assert "| x |" in (out / "sensitivity.md").read_text()
    assert "failed:" in capsys.readouterr().out
    quick = load_spec(spec, quick=True)
    assert len(quick.design) == 2 and quick.out == tmp_path / "study-quick"


def test_spec_with_a_script_file_case(scheduler, tmp_path):
    """A case function in a script beside the spec ('my_cases.py:fn') runs on the workers."""
    (tmp_path / "my_cases.py").write_text("def double(x):\n    return {'twice': 2 * x}\n")
    text = SPEC.replace("webmbs.studies._testing:product_case", "my_cases.py:double")
    text = (
        text.replace('[parameters.y]\nunit = "rad/s"\nlow = 0.1\nhigh = 1.0\nlog = true\n', "")
        .replace("fail_above = 1.7", "")
        .replace('pairs = [["x", "y"]]', "")
    )
    spec = _spec(tmp_path, text.format(out=tmp_path / "o", scheduler=scheduler))
    assert cli.run(_args(spec, no_progress=True)) == 0
    table = StudyTable.load(tmp_path / "o")
    assert table.column("twice").tolist() == (2 * table.column("x")).tolist()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("[design]", "[desing]"), r"unknown key 'desing'; closest: \['design'"),
        (
            ("[parameters.y]", "[parameters.yy]"),
            r"unknown parameter of the case function 'yy'; closest: \['y'\]",
        ),
        (
            ("high = 2.0", "hihg = 2.0"),
            r"unknown key in \[parameters.x\] 'hihg'; closest: "
            r"\['high'\]",
        ),
        (("n = 6", 'n = "6"'), r"'design.n' must be an integer >= 1 \(got str '6'\)"),
        (("n = 6", "n = 0"), r"'design.n' must be an integer >= 1 \(got 0\)"),
        (('kind = "latin_hypercube"', 'kind = "latin"'), r"unknown design kind 'latin'"),
        (("fail_above = 1.7", "fail_abve = 1.7"), r"closest: \['fail_above'\]"),
        (('unit = "kg"', "unit = 1"), r"'parameters.x.unit' must be a string \(got int 1\)"),
        (('pairs = [["x", "y"]]', 'pairs = [["x", "z"]]'), r"map pair 'z'; valid: \['x', 'y'\]"),
        (("seed = 3", "seed = [3"), "is not valid TOML"),
        (
            ('case = "webmbs.studies._testing:product_case"', 'case = "nowhere.py:f"'),
            "names no readable file",
        ),
    ],
)
def test_spec_errors_name_the_key_and_the_closest(tmp_path, change, message):
    """Unknown keys and parameter names come with the closest valid names; wrong types and
    invalid TOML are reported with the key and the value received."""
    text = SPEC.format(out=tmp_path, scheduler="tcp://127.0.0.1:1").replace(*change)
    with pytest.raises(InputError, match=message):
        load_spec(_spec(tmp_path, text))


def test_unreadable_spec_gives_exit_status_2(tmp_path, capsys):
    assert cli.run(_args(tmp_path / "missing.toml")) == 2
    assert "cannot read the study spec" in capsys.readouterr().err


# -- maps and sensitivity -------------------------------------------------------------------


def _table() -> StudyTable:
    """A 3 x 3 x 2 grid with metric = x (monotone in x, independent of y), stable = x < 1.5,
    and the cases at x = 2 with z = 1 failed."""
    design = grid(
        [X, Parameter("y", "rad/s", 0.1, 1.0, log=True), Parameter("z", "", values=[1, 2])],
        points=3,
    )
    records = []
    for c in design.cases:
        x, z = c.values["x"], c.values["z"]
        if x == 2.0 and z == 1:
            records.append(CaseRecord(c.case_id, c.index, c.values, "failed", error="E: no"))
        else:
            records.append(
                CaseRecord(c.case_id, c.index, c.values, "ok", {"metric": x, "stable": x < 1.5})
            )
    metrics = {"metric": Metric("metric", "m"), "stable": Metric("stable")}
    return StudyTable(design, tuple(records), metrics, "t:f")


def test_sensitivity_ranks_and_stable_fractions(tmp_path):
    """Spearman's rho is +1 for a metric rising with x, 0 for an unrelated parameter (a
    balanced grid); the stable fraction per x level is 1, 1, 0 and failures are counted
    apart."""
    table = _table()
    s = sensitivity(table)
    assert s.rho("x", "metric") == pytest.approx(1.0)
    assert s.rho("y", "metric") == pytest.approx(0.0, abs=1e-12)
    x_bins = [b for b in s.fractions if b.parameter == "x"]
    assert [(b.low, b.cases, b.failed, b.fraction) for b in x_bins] == [
        (0.5, 6, 0, 1.0),
        (1.25, 6, 0, 1.0),
        (2.0, 3, 3, 0.0),
    ]
    paths = write_sensitivity(table, tmp_path)
    assert set(paths) == {"markdown", "correlations", "fractions"}
    rows = _read_csv(paths["correlations"])
    assert {(r["parameter"], r["metric"]) for r in rows} == {
        (p, m) for p in "xyz" for m in ("metric", "stable")
    }


def test_maps_for_each_pair(tmp_path):
    """One PNG per pair (by default every pair), for a verdict or a numeric metric."""
    table = _table()
    paths = stability_maps(table, tmp_path)
    assert [p.name for p in paths] == [
        "map_stable_y_vs_x.png",
        "map_stable_z_vs_x.png",
        "map_stable_z_vs_y.png",
    ]
    assert all(p.stat().st_size > 1000 for p in paths)
    (numeric,) = stability_maps(table, tmp_path, pairs=[("y", "x")], metric="metric")
    assert numeric.name == "map_metric_x_vs_y.png"
    with pytest.raises(InputError, match=r"closest: \['metric'\]"):
        stability_maps(table, tmp_path, metric="metrik")


# -- the thesis case functions ----------------------------------------------------------------


def test_web_stability_case_feels_the_robot():
    """Without a robot the symmetric web's centre of mass stays on the hub and it is stable;
    a 2 kg robot crawling out moves it; metrics are the declared ones."""
    from webmbs.studies.cases import web_stability_case

    kw = {"web_mass": 0.2, "spin_rate": 0.5, "satellite_mass": 2.0, "divisions": 2, "spins": 0.5}
    bare = web_stability_case(robot_mass=0.0, **kw)
    loaded = web_stability_case(robot_mass=2.0, **kw)
    assert set(bare) == set(web_stability_case.metrics)
    assert bare["stable"] is True and bare["completed"] is True
    assert bare["max_com_offset"] < 1e-3
    assert loaded["max_com_offset"] > 100 * max(bare["max_com_offset"], 1e-6)
    assert bare["peak_stress"] == pytest.approx(bare["peak_tension"] / (math.pi * 0.25e-3**2))


def test_release_case_seeded_jitter():
    """The release case: apogee above the release altitude for a throw from the top; the
    timing jitter is reproducible by seed and changes with it."""
    from webmbs.studies.cases import release_case

    kw = {
        "spin_rate": 0.02,
        "tether_length": 40e3,
        "payload_mass": 500.0,
        "counterweight_mass": 500.0,
    }
    nominal = release_case(**kw)
    assert nominal["apogee_altitude"] > 400e3 + 20e3 and nominal["escaped"] is False
    assert nominal["release_time"] == 0.0
    a, b = (
        release_case(**kw, timing_jitter=0.1, seed=1),
        release_case(**kw, timing_jitter=0.1, seed=1),
    )
    c = release_case(**kw, timing_jitter=0.1, seed=2)
    assert a == b and a["release_time"] != c["release_time"] != 0.0
    assert set(a) == set(release_case.metrics)
