"""Studies at their edges: a full disk (or a file-size limit) is refused before the study
starts, with one line naming the folder, and leaves no half-written file; the ``[maps]``
pairs and the ``[quick]`` table are checked in every spec, not only where they are used; the
progress bar is drawn on a terminal only."""

from __future__ import annotations

import io
import os
import resource
import signal
import subprocess
import sys
from pathlib import Path

import pytest

import webmbs.studies.runner as runner
from webmbs.errors import InputError
from webmbs.studies import Parameter, grid
from webmbs.studies._testing import product_case
from webmbs.studies.progress import ProgressBar
from webmbs.studies.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
CASE = 'case = "webmbs.studies._testing:product_case"\n'
GRID = '[design]\nkind = "grid"\npoints = 2\n'
RANDOM = '[design]\nkind = "monte_carlo"\nn = 3\nseed = 1\n'
X = '[parameters.x]\nunit = "kg"\nlow = 0.5\nhigh = 2.0\n'
Y = '[parameters.y]\nunit = ""\nvalues = [1.0, 2.0]\n'
FIXED_Y = "[fixed]\ny = 1.0\n"


def _spec(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "s.toml"
    path.write_text(f'out = "{tmp_path / "out"}"\n' + text)
    return path


def _small_disk() -> None:
    """Files beyond 4 KiB fail to grow (EFBIG), as on a full disk."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, resource.RLIM_INFINITY))


# -- a full disk ---------------------------------------------------------------------------------
def test_webmbs_study_on_a_full_disk_exits_2_with_one_line_naming_the_folder(tmp_path):
    """Every file of this small study fits in 4 KiB, yet a folder that cannot take a 64 KiB
    file cannot hold a failed case's traceback or a map: refused before the cluster starts,
    nothing written."""
    spec = _spec(tmp_path, CASE + GRID + X + FIXED_Y)
    out = tmp_path / "full"
    env = {**os.environ, "PYTHONPATH": f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    argv = [sys.executable, "-m", "webmbs", "study", str(spec), "--workers", "1"]
    done = subprocess.run(
        [*argv, "--no-progress", "--out", str(out)],
        preexec_fn=_small_disk,
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=120,
    )
    err = done.stderr.strip()
    assert done.returncode == 2, (done.stdout, err)
    assert "\n" not in err and "Traceback" not in err
    assert err.startswith(f"webmbs study: error: cannot write {str(out)!r}: File too large")
    assert [p.name for p in out.rglob("*") if p.is_file()] == []  # no table, no temporary


def test_run_study_refuses_a_full_folder_before_a_cluster_starts(tmp_path, monkeypatch):
    def no_cluster(*args, **kwargs):
        raise AssertionError("a cluster was started on a full disk")

    monkeypatch.setattr(runner, "_start_client", no_cluster)
    design = grid([Parameter("x", "kg", 0.5, 2.0)], 2)
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, hard))
    try:
        with pytest.raises(InputError, match=r"cannot write '.*/out': File too large") as info:
            runner.run_study(product_case, design, tmp_path / "out", fixed={"y": 1.0})
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
    assert isinstance(info.value.__cause__, OSError)
    assert [p.name for p in (tmp_path / "out").rglob("*") if p.is_file()] == []


def test_check_room_leaves_no_probe_behind(tmp_path):
    runner.check_room(tmp_path)
    assert list(tmp_path.iterdir()) == []


# -- [maps] pairs ------------------------------------------------------------------------------
def test_a_map_pair_naming_no_parameter_is_refused_with_one_parameter(tmp_path):
    spec = _spec(tmp_path, CASE + GRID + X + FIXED_Y + '[maps]\npairs = [["x", "w"]]\n')
    with pytest.raises(InputError, match=r"unknown parameter in a 'maps.pairs' map pair 'w'"):
        load_spec(spec, dry=False)
    one = _spec(tmp_path, CASE + GRID + X + FIXED_Y + "[maps]\npairs = []\n")
    assert load_spec(one, dry=False).pairs == ()
    two = _spec(tmp_path, CASE + GRID + X + Y + '[maps]\npairs = [["y", "x"]]\n')
    assert load_spec(two, dry=False).pairs == (("y", "x"),)


@pytest.mark.parametrize(
    "pairs",
    ['[["x", "w"]]', '[["x", "x"]]', '[["x", 1.5]]', "[1]", '[["x"]]', '[["x", "y", "x"]]'],
)
def test_bad_map_pairs_name_maps_pairs(tmp_path, pairs):
    spec = _spec(tmp_path, CASE + GRID + X + Y + f"[maps]\npairs = {pairs}\n")
    with pytest.raises(InputError, match=r"'maps\.pairs'"):
        load_spec(spec, dry=False)


# -- [quick] -------------------------------------------------------------------------------------
QUICK_ERRORS = {
    'n = "four"': r"'quick\.n' must be an integer >= 1 \(got str 'four'\)",
    "n = 0": r"'quick\.n' must be an integer >= 1 \(got 0\)",
    "n = true": r"'quick\.n' must be an integer >= 1 \(got bool True\)",
    "points = 1.5": r"'quick\.points' must be an integer >= 1",
    "points = { x = -1 }": r"'quick\.points\.x' must be an integer >= 1",
    'fixed = "x"': r"'quick\.fixed' must be a table",
    "fixed = { zzz = 1 }": r"unknown fixed argument of the case function 'zzz'",
    "m = 4": r"unknown key in \[quick\] 'm'",
}


@pytest.mark.parametrize("design", [GRID, RANDOM])
@pytest.mark.parametrize(("table", "message"), QUICK_ERRORS.items())
def test_a_bad_quick_table_is_refused_without_quick(tmp_path, design, table, message):
    spec = _spec(tmp_path, CASE + design + X + FIXED_Y + f"[quick]\n{table}\n")
    with pytest.raises(InputError, match=message):
        load_spec(spec, dry=False)


@pytest.mark.parametrize(
    ("design", "table"),
    [(GRID, 'n = "four"'), (GRID, "n = 0"), (GRID, "n = true")]
    + [(d, t) for d in (GRID, RANDOM) for t in ("points = 1.5", "points = { x = -1 }")],
)
def test_a_quick_key_the_design_does_not_use_is_still_checked(tmp_path, design, table):
    spec = _spec(tmp_path, CASE + design + X + FIXED_Y + f"[quick]\n{table}\n")
    with pytest.raises(InputError, match=QUICK_ERRORS[table]):
        load_spec(spec, quick=True, dry=False)


def test_a_good_quick_table_is_checked_always_and_applies_only_with_quick(tmp_path):
    quick = "[quick]\nn = 2\npoints = 2\nfixed = { delay = 0.0 }\n"
    bad = _spec(tmp_path, CASE + RANDOM + X + FIXED_Y + quick.replace("delay", "dealy"))
    with pytest.raises(InputError, match=r"'dealy'; closest: \['delay'\]"):
        load_spec(bad, dry=False)
    spec = _spec(tmp_path, CASE + RANDOM + X + FIXED_Y + quick)
    full, fast = load_spec(spec, dry=False), load_spec(spec, quick=True, dry=False)
    assert (len(full.design), dict(full.fixed)) == (3, {"y": 1.0})
    assert (len(fast.design), dict(fast.fixed)) == (2, {"y": 1.0, "delay": 0.0})
    assert fast.out.name == "out-quick"


# -- the progress bar ----------------------------------------------------------------------------
class _Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_the_progress_bar_draws_counts_and_failures_on_a_terminal():
    stream = _Terminal()
    bar = ProgressBar(4, stream=stream)
    bar.update(0, 0)
    bar.update(2, 1)
    bar.close()
    text = stream.getvalue()
    assert "3/4" in text and "1 failed" in text
    assert text.endswith("\n")  # the line is ended for what the study prints next


@pytest.mark.parametrize(
    ("stream", "enabled"), [(io.StringIO(), True), (_Terminal(), False)], ids=["file", "off"]
)
def test_the_progress_bar_is_quiet_off_a_terminal_and_when_disabled(stream, enabled):
    bar = ProgressBar(4, enabled=enabled, stream=stream)
    bar.update(1, 1)
    bar.close()
    assert stream.getvalue() == ""
