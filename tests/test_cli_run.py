"""``webmbs run / export / info``, the model-script convention and self-describing result
files: versions, parameters and integrator settings travel with the results; bad input gets
errors that name the parameter (and the closest names) or the file."""

from __future__ import annotations

import importlib.metadata
import json
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

import webmbs as wm
from webmbs.cli.main import main
from webmbs.cli.modelscript import ModelScript, parse_value, resolve_parameters
from webmbs.results.files import read_header
from webmbs.results.series import Results
from webmbs.viz.figures import model_family, write_standard_figures

MODELS = Path(__file__).resolve().parents[1] / "models"
DUMBBELL = MODELS / "dumbbell_libration.py"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """``webmbs run models/dumbbell_libration.py`` with two parameters and --t-end 600."""
    out = tmp_path_factory.mktemp("run")
    code = main(
        [
            "run",
            str(DUMBBELL),
            "--param",
            "n_segments=3",
            "--param",
            "psi0=0.2",
            "--param",
            "material=dyneema",
            "--t-end",
            "600",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    return out


def test_run_writes_a_self_describing_result_file(run_dir):
    """The result file loads back, ran for --t-end, and carries the versions, the parameters
    (as given and as the model record), the integrator and the topology."""
    res = Results.load(run_dir / "dumbbell_libration.npz")
    assert res.complete and 600.0 <= res.time[-1] < 600.0 + res.metadata["solver"]["step"] + 1e-9
    meta = res.metadata
    assert meta["versions"]["webmbs"] == importlib.metadata.version("webmbs")
    assert meta["versions"]["exudyn"] == importlib.metadata.version("exudyn")
    script = meta["script"]["parameters"]
    assert script["n_segments"]["value"] == 3 and script["psi0"]["value"] == 0.2
    assert script["psi0"]["unit"] == "rad" and script["length"]["value"] == 5000.0
    record = meta["parameters"]
    assert record["type"] == "TetherSystem" and record["tether"]["n_segments"] == 3
    assert record["attitude"]["psi"] == 0.2 and record["tether"]["material"]["name"].startswith(
        "Dyneema"
    )
    assert meta["solver"]["method"] in ("RK44", "GeneralizedAlpha") and meta["solver"]["step"] > 0
    assert len(meta["topology"]["segments"]) == 3 == res["tension"].values.shape[1]
    assert res["psi"].values[0] == pytest.approx(0.2, abs=1e-9)
    header = read_header(run_dir / "dumbbell_libration.npz")
    assert header["version"] == 2 and header["written_by"]["exudyn"] == meta["versions"]["exudyn"]


def test_run_writes_figures_and_exports(run_dir):
    """The tether figure set, the ParaView series, the GLB and the PNG are there and open."""
    figures = {p.name for p in (run_dir / "figures").glob("*.png")}
    assert {"phase.png", "alpha.png", "delta_v.png", "tension_stress.png"} <= figures
    assert (run_dir / "vtk" / "dumbbell_libration.pvd").is_file()
    scene = trimesh.load(run_dir / "dumbbell_libration.glb", process=False)
    assert len(scene.geometry["thread_lines"].vertices) == 2 * 3
    with Image.open(run_dir / "dumbbell_libration.png") as im:
        assert im.format == "PNG"


def test_export_and_info_work_from_the_file_alone(run_dir, tmp_path, capsys):
    """``webmbs export`` writes each format from the result file; ``webmbs info`` prints the
    versions, the script's parameters and the series table."""
    result = str(run_dir / "dumbbell_libration.npz")
    assert (
        main(["export", result, "--format", "pvd", "--out", str(tmp_path / "v"), "--every", "5"])
        == 0
    )
    assert main(["export", result, "--format", "ply", "--out", str(tmp_path / "f.ply")]) == 0
    assert (
        main(
            [
                "export",
                result,
                "--format",
                "gif",
                "--out",
                str(tmp_path / "a.gif"),
                "--max-frames",
                "3",
            ]
        )
        == 0
    )
    assert (tmp_path / "v" / "dumbbell_libration.pvd").is_file()
    with Image.open(tmp_path / "a.gif") as im:
        assert im.n_frames == 3
    capsys.readouterr()
    assert main(["info", result]) == 0
    out = capsys.readouterr().out
    assert f"exudyn {importlib.metadata.version('exudyn')}" in out
    assert "n_segments = 3 [-]" in out and "psi0 = 0.2 [rad]" in out
    assert "tension [N]" in out and "integrator:" in out


def test_info_summarises_a_web_in_a_screenful_and_full_adds_the_coordinates(tmp_path, capsys):
    """``webmbs info`` of a web's results is a short summary (counts, masses, lengths, orbit,
    frame, samples, drift: fewer than 40 lines, none over 120 characters, no coordinates);
    ``--full`` adds the model's parameters with every mesh node's coordinates."""
    out = tmp_path / "web"
    script = str(MODELS / "square_web_spin.py")
    argv = ["run", script, "--param", "divisions=4", "--t-end", "0.5", "--out", str(out)]
    assert main([*argv, "--no-exports", "--no-progress"]) == 0
    path = out / "square_web_spin.npz"
    capsys.readouterr()
    assert main(["info", str(path)]) == 0
    summary = capsys.readouterr().out
    lines = summary.splitlines()
    assert len(lines) < 40 and max(len(line) for line in lines) <= 120, summary
    assert "model: WebSystem" in summary and "counts: 25 nodes, 40 segments" in summary
    assert "masses: " in summary and "lengths: 40 segments of 5 m at rest" in summary
    assert "orbit: a = 6878.14 km, e = 0" in summary and "frame: orbital" in summary
    assert "divisions = 4 [-]" in summary and "position [m] (" in summary
    positions = Results.load(path).metadata["parameters"]["mesh"]["positions"]
    assert json.dumps(positions[7]) not in summary
    assert main(["info", str(path), "--full"]) == 0
    full = capsys.readouterr().out
    assert all(json.dumps(p) in full for p in positions)
    assert "model parameters: " in full and "integrator: {" in full


def test_unknown_parameter_names_the_closest(capsys):
    """A mistyped parameter raises InputError naming the closest; the CLI exits 2 with it."""
    spec = {"psi0": (0.1, "rad", "angle"), "length": (5e3, "m", "length")}
    with pytest.raises(wm.InputError, match=r"unknown parameter 'psi'; closest: \['psi0'\]"):
        resolve_parameters(spec, ["psi=0.3"])
    code = main(["run", str(DUMBBELL), "--param", "lenght=3000", "--no-progress"])
    assert code == 2
    assert "unknown parameter 'lenght'; closest: ['length']" in capsys.readouterr().err


def test_parameter_values_are_parsed_to_the_default_type():
    """Values take the default's type; a wrong one names the parameter and the type."""
    assert parse_value("n", "7", 1) == 7 and isinstance(parse_value("x", "1e3", 1.0), float)
    assert parse_value("flag", "no", True) is False and parse_value("m", "kevlar", "x") == "kevlar"
    with pytest.raises(
        wm.InputError,
        match=r"parameter 'n_segments' must be an integer"
        r" \(got 'two'\)",
    ):
        resolve_parameters({"n_segments": (1, "-", "")}, ["n_segments=two"])
    with pytest.raises(wm.InputError, match=r"parameter 'psi0' must be a number \[rad\]"):
        resolve_parameters({"psi0": (0.1, "rad", "")}, ["psi0=ten"])
    with pytest.raises(wm.InputError, match="must look like name=value"):
        resolve_parameters({"psi0": (0.1, "rad", "")}, ["psi0"])


def test_unreadable_result_files_get_clear_errors(tmp_path, capsys):
    """A missing file, a non-npz file and an npz without a webmbs header are refused by
    name; the CLI exits 2."""
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip file")
    other = tmp_path / "other.npz"
    np.savez(other, x=np.arange(3))
    with pytest.raises(wm.InputError, match="names no readable results file"):
        Results.load(tmp_path / "missing.npz")
    with pytest.raises(wm.InputError, match=r"is not a readable \.npz results file"):
        Results.load(junk)
    with pytest.raises(wm.InputError, match="is not a webmbs results file"):
        Results.load(other)
    assert main(["info", str(junk)]) == 2
    assert "junk.npz" in capsys.readouterr().err
    assert main(["export", str(other), "--format", "png"]) == 2


def test_format_version_1_files_still_load_and_newer_are_refused(tmp_path):
    """A version-1 file (no written_by) loads; a version from the future is refused."""
    for version in (1, 99):
        header = {
            "format": "webmbs-results",
            "version": version,
            "status": "complete",
            "metadata": {"model": "old"},
            "series": {"psi": {"unit": "rad", "description": "", "axes": ["time"]}},
        }
        np.savez(
            tmp_path / f"v{version}.npz",
            __time__=np.arange(3.0),
            **{"s:psi": np.ones(3)},
            __header__=np.array(json.dumps(header)),
        )
    assert Results.load(tmp_path / "v1.npz")["psi"].unit == "rad"
    with pytest.raises(wm.InputError, match="format version 99"):
        Results.load(tmp_path / "v99.npz")


def test_a_script_must_follow_the_convention(tmp_path, capsys):
    """A script without PARAMETERS and build() is refused with what it must define."""
    script = tmp_path / "plain.py"
    script.write_text("x = 1\n")
    assert main(["run", str(script), "--out", str(tmp_path)]) == 2
    assert "must define PARAMETERS" in capsys.readouterr().err


def test_web_run_gets_the_web_figure_set(tmp_path):
    """``webmbs run`` on the square web (2 x 2 cells, 1 s): the family is ``web`` and the
    stability figures are written."""
    code = main(
        [
            "run",
            str(MODELS / "square_web_spin.py"),
            "--param",
            "divisions=2",
            "--t-end",
            "1",
            "--out",
            str(tmp_path),
            "--no-exports",
            "--no-progress",
        ]
    )
    assert code == 0
    res = Results.load(tmp_path / "square_web_spin.npz")
    assert model_family(res) == "web"
    paths = write_standard_figures(res, tmp_path / "figs")
    assert {p.name for p in paths} == {
        "com_offset.png",
        "flatness_slack.png",
        "spin_rate.png",
        "tension_stress.png",
    }


# every script that follows the convention: (name, --t-end [s], --param values); a few
# seconds of model time each, so the whole set runs in seconds (the build dominates)
CONVERTED_SCRIPTS = [
    ("dumbbell_libration", 60.0, ()),
    ("square_web_spin", 1.0, ()),
    ("mmet_spinup", 10.0, ()),
    ("hanging_tether", 60.0, ()),
    ("spinning_tether", 60.0, ()),
    ("mmet_inclined", 20.0, ("case=solar_spin_up",)),
    ("mmet_release", 160.0, ()),  # the payload is released at 156 s
    ("deploy_brake", 5.0, ()),
    ("recover_profile", 60.0, ("profile=exponential",)),
    ("deploy_elliptic", 60.0, ()),
    ("web_robots", 1.0, ("case=asymmetric",)),
    ("triangular_web_furoshiki", 1.0, ()),
    ("web_spin_up", 1.0, ("torque=4",)),
    ("edt_deorbit", 60.0, ()),
    ("drag_hanging_tether", 60.0, ()),
    ("j2_mmet", 20.0, ("j_max=6",)),
]


@pytest.mark.parametrize(
    ("name", "t_end", "assignments"), CONVERTED_SCRIPTS, ids=[c[0] for c in CONVERTED_SCRIPTS]
)
def test_webmbs_run_takes_every_converted_script(name, t_end, assignments, tmp_path):
    """``webmbs run models/NAME.py --t-end S`` runs each converted script to S and its
    results file records every parameter of the script (defaults and the --param values)
    in ``metadata["script"]``."""
    path = MODELS / f"{name}.py"
    argv = ["run", str(path), "--t-end", str(t_end), "--out", str(tmp_path)]
    argv += [arg for item in assignments for arg in ("--param", item)]
    assert main([*argv, "--no-exports", "--no-progress"]) == 0
    res = Results.load(tmp_path / f"{name}.npz")
    assert res.complete and res.time[-1] >= t_end
    script = res.metadata["script"]
    assert script["name"] == name and script["duration_s"] == t_end
    assert script["overrides"] == list(assignments)
    spec = ModelScript.load(path).parameters
    expected = dict(resolve_parameters(spec, assignments))
    assert {key: entry["value"] for key, entry in script["parameters"].items()} == expected
    assert {key: entry["unit"] for key, entry in script["parameters"].items()} == {
        key: unit for key, (_, unit, _) in spec.items()
    }
