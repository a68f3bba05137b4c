"""Issue 16, section 3 at the files, the command line and the OS: damaged or hostile results
files, OS errors, failing model scripts, contradictory arguments, interrupted runs, the
temporaries of killed saves and file modes. Every refusal is an InputError in Python and
one line ``webmbs: error: ...`` with exit status 2 at the command line."""

from __future__ import annotations

import errno
import io
import json
import os
import stat
import subprocess
import sys
import tempfile
import time
import tracemalloc
import zipfile
from pathlib import Path

import numpy as np
import pytest

import webmbs.results.files as files_module
import webmbs.results.series as results_module
from webmbs.cli.info import describe_file
from webmbs.cli.main import main
from webmbs.errors import InputError
from webmbs.results.files import (
    STALE_AFTER_S,
    atomic_write,
    clean_stale_temporaries,
    make_folder,
    read_header,
    summarize,
)
from webmbs.results.series import Results

ROOT = Path(__file__).resolve().parents[1]
DUMBBELL = ROOT / "models" / "dumbbell_libration.py"
N = 5
TOPOLOGY = {
    "n_nodes": 2,
    "segments": [[0, 1]],
    "rest_lengths_m": [100.0],
    "node_masses_kg": [1.0, 2.0],
}


def _header(**changes) -> dict:
    header = {
        "format": "webmbs-results",
        "version": 2,
        "status": "complete",
        "metadata": {"model": "test", "topology": TOPOLOGY},
        "series": {"psi": {"unit": "rad", "description": "angle", "axes": ["time"]}},
    }
    header.update(changes)
    return {k: v for k, v in header.items() if v is not None}


def _write(path: Path, header: dict, **arrays) -> Path:
    arrays.setdefault("__time__", np.arange(float(N)))
    arrays.setdefault("s:psi", np.linspace(0.0, 1.0, N))
    np.savez(path, __header__=np.array(json.dumps(header)), **arrays)
    return path


def _one_error_line(capsys, *parts: str) -> str:
    """The CLI's stderr is one line ``webmbs: error: ...`` holding every part."""
    err = capsys.readouterr().err
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1, err
    assert lines[0].startswith("webmbs: error: "), err
    for part in parts:
        assert part in lines[0], (part, err)
    return lines[0]


# -- 1. results files -----------------------------------------------------------------------


def test_the_file_helper_writes_a_loadable_file(tmp_path, capsys):
    """The crafted files below differ from this valid one only in what each test changes."""
    path = _write(tmp_path / "ok.npz", _header())
    assert Results.load(path)["psi"].values[-1] == 1.0
    assert main(["info", str(path)]) == 0
    assert "psi [rad]" in capsys.readouterr().out


def test_an_empty_npz_is_an_input_error(tmp_path, capsys):
    """An empty file (EOFError from numpy before) is refused by name; exit 2, one line."""
    path = tmp_path / "empty.npz"
    path.write_bytes(b"")
    with pytest.raises(InputError, match=r"is not a readable \.npz results file.*empty\.npz"):
        Results.load(path)
    assert main(["info", str(path)]) == 2
    _one_error_line(capsys, "empty.npz")
    assert main(["export", str(path), "--format", "glb"]) == 2
    _one_error_line(capsys, "empty.npz")


@pytest.mark.parametrize(
    ("changes", "arrays", "message"),
    [
        ({"series": []}, {}, r"header\['series'\] must be a dict, got list"),
        ({"metadata": None}, {}, r"header\['metadata'\] must be a dict, got nothing"),
        ({"metadata": [1, 2]}, {}, r"header\['metadata'\] must be a dict, got list"),
        ({"status": None}, {}, r"header\['status'\] must be a str, got nothing"),
        ({"status": 3}, {}, r"header\['status'\] must be a str, got int"),
        ({"series": {"psi": "rad"}}, {}, "series 'psi' must have a unit, a description and axes"),
        ({"series": {"psi": {"unit": "rad", "description": ""}}}, {}, "series 'psi' must have"),
        (
            {"series": {"psi": {"unit": "rad", "description": "", "axes": ["time", "x"]}}},
            {},
            r"series 'psi' has shape \(5,\), not 2 axes",
        ),
        ({}, {"s:psi": np.zeros(4)}, r"series 'psi' has shape \(4,\), not 1 axes"),
        (
            {"series": {"tension": {"unit": "N", "description": "", "axes": ["time"]}}},
            {},
            "series 'tension' has no array 's:tension'",
        ),
        ({}, {"__time__": np.zeros((N, 2))}, "no 1-D numeric '__time__' array"),
        (
            {"metadata": {"topology": {**TOPOLOGY, "segments": [[0, 7]]}}},
            {},
            r"metadata\['topology'\] does not read back",
        ),
        (
            {"metadata": {"topology": {"segments": "abc"}}},
            {},
            r"metadata\['topology'\] does not read back",
        ),
        ({"metadata": {"topology": [1]}}, {}, r"metadata\['topology'\] does not read back"),
    ],
)
def test_crafted_headers_are_input_errors(tmp_path, capsys, changes, arrays, message):
    """Headers that do not describe their arrays are refused by load, info and export."""
    path = _write(tmp_path / "crafted.npz", _header(**changes), **arrays)
    with pytest.raises(InputError, match=message):
        Results.load(path)
    with pytest.raises(InputError, match=message):
        read_header(path)
    assert main(["info", str(path)]) == 2
    _one_error_line(capsys, "crafted.npz", "damaged")
    assert main(["export", str(path), "--format", "ply", "--out", str(tmp_path / "x.ply")]) == 2
    _one_error_line(capsys, "crafted.npz")


def _npy_header(shape: tuple[int, ...], dtype: str = "<f8") -> bytes:
    buffer = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buffer, {"descr": dtype, "fortran_order": False, "shape": shape}
    )
    return buffer.getvalue()  # the magic string, then the header


def _huge_file(path: Path, member: str) -> Path:
    """A valid file but for ``member``, whose .npy header declares 4 GiB of float64 while
    the entry holds 80 bytes."""
    _write(path, _header())
    with zipfile.ZipFile(path) as zf:
        entries = {name: zf.read(name) for name in zf.namelist()}
    entries[f"{member}.npy"] = _npy_header((2**29,)) + bytes(80)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, data in entries.items():
            zf.writestr(name, data)
    assert path.stat().st_size < 10_000
    return path


@pytest.mark.parametrize("member", ["s:psi", "__time__", "__header__"])
def test_a_small_file_declaring_a_huge_array_is_refused_unallocated(tmp_path, capsys, member):
    """A 4 GiB array declared in a small file is refused from its .npy header against the
    entry's size: load, info and export raise InputError and never allocate it."""
    path = _huge_file(tmp_path / "huge.npz", member)
    tracemalloc.start()
    try:
        for call in (Results.load, summarize):
            with pytest.raises(InputError, match=r"declares an array of shape \(536870912,\)"):
                call(path)
        assert main(["info", str(path)]) == 2
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 50e6
    _one_error_line(capsys, "huge.npz", "holds 80 bytes")


def test_an_entry_declaring_more_than_its_bytes_can_expand_to_is_refused(tmp_path):
    """An entry whose zip record claims more bytes than its compressed bytes can expand to
    (a zip bomb's claim) is refused before it is read."""
    path = _write(tmp_path / "bomb.npz", _header())  # np.savez stores, uncompressed
    raw = bytearray(path.read_bytes())
    name = b"s:psi.npy"
    central = raw.index(b"PK\x01\x02")  # the central directory: 46 bytes, then the name
    while raw[central + 46 : central + 46 + len(name)] != name:
        central = raw.index(b"PK\x01\x02", central + 4)
    raw[central + 24 : central + 28] = (2**31).to_bytes(4, "little")  # uncompressed size
    path.write_bytes(bytes(raw))
    with pytest.raises(InputError, match="'s:psi' declares 2147483648 bytes in"):
        Results.load(path)


def test_load_refuses_arrays_larger_than_the_memory_available(tmp_path, monkeypatch):
    """An honest file whose arrays exceed the available memory is refused by load, with
    the sizes; info still describes it (it loads nothing)."""
    path = _write(tmp_path / "big.npz", _header())
    monkeypatch.setattr(results_module, "_available_memory", lambda: 10.0)
    with pytest.raises(InputError, match=r"holds arrays of .* GB, but only 1e-08 GB"):
        Results.load(path)
    assert "psi [rad]" in describe_file(path)


def test_info_reads_the_headers_only(tmp_path, capsys):
    """``webmbs info`` describes a file whose series data is damaged (load finds the bad
    CRC): it reads the .npy headers, the JSON header and two time values, nothing else."""
    values = np.full((N, 2000), 12345.678)
    series = {"psi": {"unit": "rad", "description": "angle", "axes": ["time", "x"]}}
    path = _write(tmp_path / "crc.npz", _header(series=series), **{"s:psi": values})
    raw = bytearray(path.read_bytes())
    raw[raw.index(values.tobytes()) + values.nbytes - 3] ^= 0xFF  # its last value
    path.write_bytes(bytes(raw))
    with pytest.raises(InputError, match=r"damaged.*Bad CRC-32"):
        Results.load(path)
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "Results: 5 samples, t = 0..4 s" in out and "psi [rad]" in out and "(5, 2000)" in out


def test_info_escapes_control_characters(tmp_path, capsys):
    """Text from the file cannot clear the screen or fake a line of ``webmbs info``."""
    header = _header(
        status="complete\x1b[2J",
        series={"psi": {"unit": "rad\x07", "description": "a\nstatus: ok", "axes": ["time"]}},
    )
    header["metadata"]["model"] = "m\rX"
    path = _write(tmp_path / "ctrl.npz", header)
    for full in ([], ["--full"]):  # the summary shows no description, --full does
        assert main(["info", str(path), *full]) == 0
        out = capsys.readouterr().out
        assert not any(c in out for c in "\x1b\x07\r")
        assert "\\x1b[2J" in out and "rad\\x07" in out and "model: m\\rX" in out
        assert ("a\\nstatus: ok" in out) == bool(full)
        assert "status: ok" not in out.splitlines()


def test_results_files_never_hold_objects(tmp_path):
    """A pickled object array is refused (results files are data, allow_pickle=False)."""
    path = tmp_path / "obj.npz"
    np.savez(
        path,
        __header__=np.array(json.dumps(_header())),
        __time__=np.arange(float(N)),
        **{"s:psi": np.array([object()] * N)},
    )
    with pytest.raises(InputError, match="holds Python objects"):
        Results.load(path)


# -- 2. OS errors ---------------------------------------------------------------------------


def _tiny_results() -> Results:
    return Results.from_arrays(np.arange(3.0), {"x": (np.ones(3), "m", "", ("time",))})


def _read_only(monkeypatch, folder: Path) -> None:
    """``folder`` behaves as read-only (the tests run as root, who ignores modes)."""
    real = tempfile.mkstemp

    def mkstemp(*args, **kw):
        if Path(kw.get("dir", "")).resolve() == folder.resolve():
            raise PermissionError(errno.EACCES, "Permission denied", str(folder / "tmp"))
        return real(*args, **kw)

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp)


def _disk_full(monkeypatch) -> None:
    def fsync(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", fsync)


def test_save_names_the_path_of_every_os_error(tmp_path, monkeypatch):
    """Results.save on a folder that is a file, inside a file, read-only or full raises an
    InputError naming the path, the OSError chained; the old file stays, no temporary."""
    res = _tiny_results()
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(
        InputError,
        match=r"the folder of 'path' must be a folder \(got '.*/file', which is a file\)",
    ):
        res.save(blocker / "r.npz")
    with pytest.raises(
        InputError, match=r"\(got '.*/file/sub', which is inside '.*/file', which is a file\)"
    ):
        res.save(blocker / "sub" / "r.npz")
    old = res.save(tmp_path / "r.npz").read_bytes()
    _disk_full(monkeypatch)
    with pytest.raises(InputError, match=r"cannot write '.*r\.npz': No space left") as info:
        res.save(tmp_path / "r.npz")
    assert isinstance(info.value.__cause__, OSError)
    assert info.value.__cause__.errno == errno.ENOSPC
    assert (tmp_path / "r.npz").read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "r.npz"]
    monkeypatch.undo()
    ro = tmp_path / "ro"
    ro.mkdir()
    _read_only(monkeypatch, ro)
    with pytest.raises(
        InputError, match=r"must be a folder webmbs can write to \(got '.*/ro': Permission denied\)"
    ):
        res.save(ro / "r.npz")
    assert isinstance(make_folder_cause(ro), PermissionError)


def make_folder_cause(folder: Path) -> BaseException | None:
    try:
        make_folder(folder)
    except InputError as exc:
        return exc.__cause__
    return None


def _model(tmp_path: Path, body: str = "", orbits: float = 0.01) -> Path:
    """A small dumbbell model script in ``tmp_path``."""
    script = tmp_path / "tiny_model.py"
    script.write_text(
        "import webmbs as wm\n"
        "PARAMETERS = {'length': (5000.0, 'm', 'tether length'),\n"
        "              'interval': (30.0, 's', 'output interval')}\n"
        f"{body}\n"
        "def build(p):\n"
        "    system = wm.TetherSystem(\n"
        "        orbit=wm.Orbit.circular(altitude=400e3),\n"
        "        tether=wm.Tether.from_material(wm.material('kevlar'), p['length'],\n"
        "                                       diameter=1.5e-3, n_segments=1),\n"
        "        end_a=wm.PointMass(800.0, 'a'), end_b=wm.PointMass(200.0, 'b'),\n"
        "        attitude=wm.Attitude(psi=0.2))\n"
        "    solver = wm.SolverSettings(output_interval=p['interval'])\n"
        "    sim = wm.Simulation(system, frame='orbital', solver=solver)\n"
        f"    return sim, {orbits} * sim.orbit_period\n"
    )
    return script


@pytest.mark.parametrize("where", ["file", "inside_file", "read_only"])
def test_every_writing_command_names_the_folder_it_cannot_write(
    tmp_path, monkeypatch, capsys, where
):
    """run, demo, export and study with an --out that is a file, inside a file or
    read-only: exit 2 and one line naming the path, before any work."""
    blocker = tmp_path / "blocker"
    blocker.write_text("x")
    out = {"file": blocker, "inside_file": blocker / "out", "read_only": tmp_path / "ro"}[where]
    if where == "read_only":
        out.mkdir()
        _read_only(monkeypatch, out)
    result = _write(tmp_path / "r.npz", _header())
    spec = tmp_path / "s.toml"
    spec.write_text(STUDY_SPEC.format(out=out))
    commands = [
        ["run", str(_model(tmp_path)), "--out", str(out), "--no-progress"],
        ["demo", "--quick", "--out", str(out)],
        ["export", str(result), "--format", "pvd", "--out", str(out)],
        ["export", str(result), "--format", "png", "--out", str(out / "x.png")],
        ["study", str(spec), "--no-progress"],
    ]
    for argv in commands:
        code = main(argv)
        err = capsys.readouterr().err
        assert code == 2, (argv, err)
        line = err.strip()
        assert "\n" not in line and line.startswith("webmbs"), (argv, err)
        assert str(out.name if where == "read_only" else blocker.name) in line, (argv, err)


STUDY_SPEC = """
case = "webmbs.studies._testing:product_case"
out = "{out}"

[design]
kind = "latin_hypercube"
n = 2
seed = 3

[parameters.x]
unit = "kg"
low = 0.5
high = 2.0

[fixed]
y = 0.5
"""


def test_a_full_disk_is_one_line_naming_the_file(tmp_path, monkeypatch, capsys):
    """export, run, study and demo when the disk fills up (ENOSPC at fsync): exit 2, one
    line naming the file being written (the demo prints its run's summary first)."""
    main(["run", str(_model(tmp_path)), "--out", str(tmp_path / "run"), "--no-progress"])
    capsys.readouterr()
    result = tmp_path / "run" / "tiny_model.npz"
    _disk_full(monkeypatch)
    assert main(["export", str(result), "--format", "glb", "--out", str(tmp_path / "a.glb")]) == 2
    _one_error_line(capsys, "a.glb", "No space left on device")
    argv = ["run", str(_model(tmp_path)), "--out", str(tmp_path / "o"), "--no-exports"]
    assert main([*argv, "--no-progress"]) == 2
    _one_error_line(capsys, "tiny_model.npz", "No space left on device")
    spec = tmp_path / "s.toml"
    spec.write_text(STUDY_SPEC.format(out=tmp_path / "study"))
    assert main(["study", str(spec), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "study" in err and "No space left on device" in err
    assert main(["demo", "--quick", "--out", str(tmp_path / "demo")]) == 2
    line = capsys.readouterr().err.strip().split("\n")[-1]
    assert line.startswith("webmbs: error: cannot write '") and "No space left" in line


def test_model_scripts_make_their_out_folder_or_say_why(tmp_path, capsys):
    """``python models/NAME.py --out FILE``: one argparse-style line, exit 2."""
    from webmbs.cli.scripting import script_args

    blocker = tmp_path / "f"
    blocker.write_text("x")
    with pytest.raises(SystemExit) as info:
        script_args("demo", ["--out", str(blocker / "sub")])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "'--out' must be a folder" in err and "which is a file" in err


# -- 3. model scripts and arguments ----------------------------------------------------------


@pytest.mark.parametrize(
    ("source", "line", "text"),
    [
        ("import webmbs\nx = 1\ny = 1 / 0\n", 3, "ZeroDivisionError: division by zero"),
        ("PARAMETERS = {\n", 1, "SyntaxError:"),
        ("import no_such_module_webmbs\n", 1, "ModuleNotFoundError: No module named"),
    ],
)
def test_a_script_that_fails_to_import_gets_its_own_line(tmp_path, capsys, source, line, text):
    """A script that raises on import: exit 2, one line with the script's file:line and the
    exception."""
    script = tmp_path / "broken.py"
    script.write_text(source)
    assert main(["run", str(script), "--out", str(tmp_path / "o")]) == 2
    _one_error_line(capsys, "failed to import", f"{script}:{line}", text)


def test_a_script_whose_build_raises_gets_its_own_line(tmp_path, capsys):
    """build() raising deep in the script: the line in the script, the exception."""
    script = tmp_path / "bad_build.py"
    script.write_text(
        "PARAMETERS = {'n': (1, '-', 'n')}\n\n"
        "def helper(n):\n"
        "    return {}['missing']\n\n"
        "def build(p):\n"
        "    return helper(p['n'])\n"
    )
    assert main(["run", str(script), "--out", str(tmp_path / "o"), "--param", "n=2"]) == 2
    _one_error_line(capsys, "failed in build with --param n=2", f"{script}:4", "KeyError")


def test_a_refused_parameter_is_named(capsys, tmp_path):
    """``--param length=1e9``: the model's refusal names the parameter given."""
    argv = ["run", str(DUMBBELL), "--param", "length=1e9", "--out", str(tmp_path)]
    assert main([*argv, "--no-progress"]) == 2
    line = _one_error_line(capsys, "length=1e9", "dumbbell_libration.py:")
    assert "InputError" in line


def test_a_duplicated_param_is_an_error(capsys, tmp_path):
    argv = ["run", str(DUMBBELL), "--param", "length=1000", "--param", "length=2000"]
    assert main([*argv, "--out", str(tmp_path), "--no-progress"]) == 2
    _one_error_line(capsys, "'--param' sets 'length' once", "'length=1000'", "'length=2000'")


@pytest.mark.parametrize("fmt", ["png", "gif", "glb", "ply"])
def test_export_out_must_end_in_the_format(tmp_path, capsys, fmt):
    result = _write(tmp_path / "r.npz", _header())
    assert main(["export", str(result), "--format", fmt, "--out", str(tmp_path / "x.txt")]) == 2
    _one_error_line(capsys, f"'--out' must end in .{fmt} for --format {fmt}", "x.txt")
    assert not (tmp_path / "x.txt").exists()


# -- 4. study arguments -----------------------------------------------------------------------


def test_study_scheduler_and_workers_exclude_each_other(tmp_path, capsys):
    """Both given: exit 2, one line, before the spec is read or a cluster starts."""
    from webmbs.studies.cli import run_spec
    from webmbs.studies.spec import load_spec

    spec = tmp_path / "s.toml"
    spec.write_text(STUDY_SPEC.format(out=tmp_path / "study"))
    argv = ["study", str(spec), "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "give '--scheduler' or '--workers', not both" in err
    with pytest.raises(InputError, match="not both"):
        run_spec(load_spec(spec), scheduler="local", workers=1)
    assert not (tmp_path / "study").exists()


# -- 5. interrupted runs ------------------------------------------------------------------------


def test_an_interrupted_run_is_saved_and_exits_130(tmp_path, monkeypatch, capsys):
    """The engine returns the partial results with status 'interrupted ...': the CLI saves
    them, prints one line and exits 130 (the engine's side is stubbed here)."""
    from webmbs.simulation import Simulation

    real = Simulation.run

    def interrupted(self, duration, **kw):
        res = real(self, 120.0, **kw)
        return Results(res.time, res.series, res.metadata, "interrupted (KeyboardInterrupt)")

    monkeypatch.setattr(Simulation, "run", interrupted)
    out = tmp_path / "o"
    assert main(["run", str(_model(tmp_path)), "--out", str(out)]) == 130
    err = capsys.readouterr().err
    last = err.strip().split("\n")[-1]
    assert last.startswith("webmbs: interrupted at t = 120 of ") and "tiny_model.npz" in last
    back = Results.load(out / "tiny_model.npz")
    assert back.status.startswith("interrupted") and back.time[-1] == 120.0
    assert back.metadata["script"]["name"] == "tiny_model"
    assert not (out / "vtk").exists()


def test_a_signal_the_run_reported_otherwise_still_counts_as_interrupted(
    tmp_path, monkeypatch, capsys
):
    """A KeyboardInterrupt raised inside Exudyn's C++ can come back as another error (a
    SystemError 'returned a result with an exception set'): if a signal arrived, the run
    is saved as interrupted by it, and exits 130."""
    import signal

    import webmbs.cli.guard as guard
    from webmbs.simulation import Simulation

    real = Simulation.run

    def stopped(self, duration, **kw):
        res = real(self, 90.0, **kw)
        guard.received["signal"] = signal.SIGTERM
        status = "stopped at t = 90 s: SolveSteps returned a result with an exception set"
        return Results(res.time, res.series, res.metadata, status)

    monkeypatch.setattr(Simulation, "run", stopped)
    out = tmp_path / "o"
    assert main(["run", str(_model(tmp_path)), "--out", str(out), "--no-progress"]) == 130
    assert capsys.readouterr().err.startswith("webmbs: interrupted at t = 90 of ")
    assert Results.load(out / "tiny_model.npz").status == "interrupted at t = 90 s (SIGTERM)"


def test_a_run_refused_before_its_first_sample_prints_one_line(tmp_path, monkeypatch, capsys):
    """No progress bar line is left before the error of a run refused at its start."""
    from webmbs.simulation import Simulation

    def refused(self, duration, **kw):
        raise InputError("'output_interval' 1 s: the run would store too many samples")

    monkeypatch.setattr(Simulation, "run", refused)
    assert main(["run", str(_model(tmp_path)), "--out", str(tmp_path / "o")]) == 2
    _one_error_line(capsys, "'output_interval' 1 s")


def test_an_interrupt_that_escapes_exits_130_with_one_line(tmp_path, monkeypatch, capsys):
    """Ctrl-C while building (nothing to save): one line, exit 130, no traceback."""
    script = _model(tmp_path, body="import signal, os\nos.kill(os.getpid(), signal.SIGTERM)")
    assert main(["run", str(script), "--out", str(tmp_path / "o"), "--no-progress"]) == 130
    err = capsys.readouterr().err.strip()
    assert err == "webmbs: interrupted (run); nothing more was saved"


def _read_until(proc: subprocess.Popen, needle: bytes, timeout: float) -> bytes:
    """stderr of ``proc`` up to ``needle`` (the progress bar has no newline)."""
    import selectors

    seen = b""
    sel = selectors.DefaultSelector()
    sel.register(proc.stderr, selectors.EVENT_READ)
    end = time.monotonic() + timeout
    while needle not in seen and time.monotonic() < end and proc.poll() is None:
        if sel.select(timeout=1.0):
            seen += os.read(proc.stderr.fileno(), 4096)
    return seen


def test_sigterm_during_webmbs_run_saves_the_results_so_far(tmp_path):
    """SIGTERM to ``webmbs run`` after its first progress output: the results so far are
    saved with status 'interrupted', one line, exit status 130."""
    script = _model(tmp_path, orbits=20000.0)
    out = tmp_path / "o"
    cmd = [sys.executable, "-m", "webmbs", "run", str(script), "--out", str(out)]
    proc = subprocess.Popen(
        [*cmd, "--param", "interval=600", "--no-exports"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=tmp_path,
    )
    try:
        seen = _read_until(proc, b"% ", timeout=120.0)
        assert b"% " in seen, seen.decode(errors="replace")
        time.sleep(0.5)
        proc.terminate()
        _, rest = proc.communicate(timeout=120.0)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    err = (seen + rest).decode(errors="replace")
    assert proc.returncode == 130, err
    lines = [line for line in err.replace("\r", "\n").split("\n") if line.startswith("webmbs")]
    assert len(lines) == 1 and lines[0].startswith("webmbs: interrupted at t = "), err
    assert "Traceback" not in err
    res = Results.load(out / "tiny_model.npz")
    assert res.status.startswith("interrupted") and 0 < res.time[-1] < 20000 * 5000.0
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


# -- 6. temporaries of killed saves, file modes ------------------------------------------------


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_stale_temporaries_of_killed_saves_are_cleaned(tmp_path):
    """A save removes the temporaries of killed saves in its folder: those of a process
    that is gone and older than STALE_AFTER_S, and old ones of older webmbs; it keeps a
    live process's, recent ones and other hidden files."""
    dead, live = _dead_pid(), os.getpid()
    old = time.time() - STALE_AFTER_S - 60
    names = {
        f".r.npz.webmbs-{dead}-abcdefgh.tmp": old,  # stale: removed
        f".frame_0001.webmbs-{dead}-abc_efgh.vtu": old,  # stale (atomic_path): removed
        ".r.npz.x1y2z3w4.tmp": old,  # older webmbs, old: removed
        f".r.npz.webmbs-{live}-abcdefgh.tmp": old,  # its writer lives: kept
        f".r.npz.webmbs-{dead}-bbcdefgh.tmp": time.time(),  # recent: kept
        ".r.npz.x1y2z3w5.tmp": time.time(),  # older webmbs, recent: kept
        ".keep.tmp": old,  # not a webmbs temporary: kept
    }
    for name, mtime in names.items():
        (tmp_path / name).write_bytes(b"x" * 100)
        os.utime(tmp_path / name, (mtime, mtime))
    _tiny_results().save(tmp_path / "other.npz")
    left = {p.name for p in tmp_path.iterdir()}
    assert left == {"other.npz", *list(names)[3:]}
    assert clean_stale_temporaries(tmp_path) == []


def test_a_save_killed_midway_leaves_a_temporary_the_next_save_removes(tmp_path):
    """A save process killed while writing leaves its hidden temporary; once it is older
    than STALE_AFTER_S, the next save into the folder removes it."""
    code = (
        "import os, signal, sys\n"
        "from webmbs.results.series import atomic_write\n"
        "def killed(fh):\n"
        "    fh.write(b'half')\n"
        "    fh.flush()\n"
        "    os.kill(os.getpid(), signal.SIGKILL)\n"
        "atomic_write(sys.argv[1], killed)\n"
    )
    subprocess.run([sys.executable, "-c", code, str(tmp_path / "r.npz")], check=False)
    (left,) = list(tmp_path.iterdir())
    assert left.name.startswith(".r.npz.webmbs-") and left.name.endswith(".tmp")
    _tiny_results().save(tmp_path / "r.npz")
    assert left.exists()  # recent: it might be another machine's save in progress
    old = time.time() - STALE_AFTER_S - 1
    os.utime(left, (old, old))
    files_module._cleaned.clear()
    _tiny_results().save(tmp_path / "r.npz")
    assert [p.name for p in tmp_path.iterdir()] == ["r.npz"]


@pytest.fixture
def umask():
    """Set the umask for a test, restore it after."""
    saved = os.umask(0o022)
    yield os.umask
    os.umask(saved)


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def test_new_result_files_follow_the_umask(tmp_path, umask):
    """A new file gets 0o666 less the umask, as open() gives (mkstemp alone gives 0o600)."""
    umask(0o022)
    assert _mode(_tiny_results().save(tmp_path / "a.npz")) == 0o644
    umask(0o027)
    assert _mode(_tiny_results().save(tmp_path / "b.npz")) == 0o640
    atomic_write(tmp_path / "c.txt", lambda fh: fh.write("x"), mode="w")
    assert _mode(tmp_path / "c.txt") == 0o640


def test_an_overwritten_file_keeps_its_mode(tmp_path, umask):
    """Overwriting keeps the replaced file's mode (a 0o644 file stays 0o644, a private
    0o600 one stays private), whatever the umask."""
    umask(0o077)
    path = tmp_path / "r.npz"
    path.write_bytes(b"old")
    path.chmod(0o644)
    _tiny_results().save(path)
    assert _mode(path) == 0o644
    path.chmod(0o600)
    umask(0o000)
    _tiny_results().save(path)
    assert _mode(path) == 0o600


def test_exports_follow_the_umask(tmp_path, umask):
    """The atomic_path writers (meshio's .vtu) get the umask too."""
    from webmbs.exports import write_pvd

    umask(0o022)
    main(["run", str(_model(tmp_path)), "--out", str(tmp_path / "o"), "--no-progress"])
    folder = tmp_path / "o" / "vtk"
    modes = {_mode(p) for p in folder.iterdir()}
    assert modes == {0o644}
    umask(0o002)
    res = Results.load(tmp_path / "o" / "tiny_model.npz")
    write_pvd(res, tmp_path / "v", name="t", every=10)
    assert {_mode(p) for p in (tmp_path / "v").iterdir()} == {0o664}


# -- 7. the README says what is code and what is data -----------------------------------------


def test_readme_says_scripts_and_specs_are_code_and_results_are_data():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Trust and safety") :].split("\n## ")[0]
    assert "model scripts" in section and "study spec" in section and "`case`" in section
    assert "allow_pickle=False" in section and "never run code" in section


# -- the other commands' arguments -------------------------------------------------------------


@pytest.mark.parametrize("command", ["validate", "bench"])
def test_a_k_pattern_that_matches_nothing_is_an_error(tmp_path, capsys, command):
    """``-k`` naming no case is refused with the closest names before anything runs (it
    ran nothing and exited 1 or 0 without a word)."""
    extra = ["--out", str(tmp_path / "v")] if command == "validate" else []
    typo = {"validate": ("libratoin", "libration"), "bench": ("dumbell_10", "dumbbell_10")}
    assert main([command, "-k", typo[command][0], *extra]) == 2
    _one_error_line(
        capsys, f"'-k' '{typo[command][0]}' matches no", f"closest: ['{typo[command][1]}"
    )
    assert not (tmp_path / "v").exists()


def test_bench_repeat_must_be_positive(capsys):
    with pytest.raises(SystemExit) as info:
        main(["bench", "--repeat", "0"])
    assert info.value.code == 2
    assert "argument --repeat: must be an integer >= 1 (got '0')" in capsys.readouterr().err


def test_warnings_take_one_line(tmp_path):
    """A warning shown while a command runs is one line (Python's shows the source line
    too): ``webmbs: warning: Class: message`` for webmbs's, with file:line for others."""
    body = (
        "import warnings\n"
        "from webmbs.errors import AccuracyWarning\n"
        "warnings.warn(AccuracyWarning('step = 1 s is coarse\\nreally'))\n"
        "warnings.warn('a plain one')\n"
    )
    script = _model(tmp_path, body=body)
    argv = ["run", str(script), "--out", str(tmp_path / "o"), "--no-progress", "--no-exports"]
    proc = subprocess.run(
        [sys.executable, "-m", "webmbs", *argv, "--t-end", "60"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stderr.strip().split("\n")
    assert lines[0] == "webmbs: warning: AccuracyWarning: step = 1 s is coarse\\nreally"
    assert lines[1] == f"warning: {script}:7: UserWarning: a plain one"  # body from line 4
    assert len(lines) == 2, proc.stderr
