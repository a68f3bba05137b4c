"""Results: named series with units, helpful errors for unknown names, atomic files."""

from __future__ import annotations

import numpy as np
import pytest

import webmbs as wm
from webmbs.results.files import atomic_write
from webmbs.results.series import Results


def _results() -> Results:
    t = np.linspace(0.0, 10.0, 11)
    return Results.from_arrays(
        t,
        {
            "psi": (np.sin(t), "rad", "angle", ("time",)),
            "tension": (np.outer(t, [1.0, 2.0]), "N", "segment tension", ("time", "segment")),
        },
        {"model": "test"},
    )


def test_unknown_name_lists_closest():
    """A mistyped name raises UnknownResultError naming the closest series."""
    with pytest.raises(wm.UnknownResultError, match=r"closest: \['tension'"):
        _results()["tensoin"]


def test_series_interpolate_and_label():
    """Series are callable for linear interpolation, per column, and carry their label."""
    res = _results()
    assert res["tension"](2.5) == pytest.approx([2.5, 5.0])
    assert res["psi"].label == "psi [rad]"


def test_axes_must_name_every_dimension():
    """A series whose axes do not match its shape is refused."""
    with pytest.raises(wm.InputError, match="'axes' must name all 2 axes"):
        Results.from_arrays(np.arange(3.0), {"x": (np.zeros((3, 2)), "m", "", ("time",))})


def test_save_and_load_round_trip(tmp_path):
    """Saved files carry values, units, axes, metadata and status."""
    res = _results()
    path = res.save(tmp_path / "r.npz")
    back = Results.load(path)
    assert np.array_equal(back["tension"].values, res["tension"].values)
    assert back["tension"].unit == "N" and back["tension"].axes == ("time", "segment")
    assert back.metadata["model"] == "test" and back.complete


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    """A write that fails half way leaves the previous file intact and no temporary file."""
    path = tmp_path / "data.txt"
    path.write_text("old")

    def broken(fh):
        fh.write("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        atomic_write(path, broken, mode="w")
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["data.txt"]


def test_file_names_live_in_files_only():
    """The files' names have one import path, ``webmbs.results.files`` (and the lazy
    ``webmbs.results`` names for the public ones); ``webmbs.results.series`` holds the series."""
    import webmbs.results
    from webmbs.results import files, series

    moved = [
        "FileSummary",
        "STALE_AFTER_S",
        "atomic_path",
        "clean_stale_temporaries",
        "jsonable",
        "read_header",
        "summarize",
    ]
    for name in moved:
        assert hasattr(files, name) and not hasattr(series, name), name
    for name in ("FileSummary", "read_header", "summarize", "atomic_write", "make_folder"):
        assert getattr(webmbs.results, name) is getattr(files, name), name


def test_outputs_come_family_by_family(dumbbell):
    """build_outputs runs the family providers in order: the centre of mass and nodes,
    segments, energy, strength, then each chain's attitude."""
    from webmbs.results import outputs

    kept = "build_outputs robot_states cut_segments anchor_states segment_state SegmentLaw"
    kept += " energy_terms tether_outputs body_spin_momentum body_energy_and_momentum"
    assert [n for n in kept.split() if not hasattr(outputs, n)] == []
    res = wm.Simulation(dumbbell, samples_per_orbit=100).run(duration=60.0)
    names = list(res)
    assert names[:8] == [
        "position",
        "velocity",
        "relative_position",
        "com_position",
        "com_velocity",
        "R",
        "inclination",
        "theta",
    ]
    assert names[8:12] == ["segment_length", "segment_rate", "tension", "strain"]
    assert names[12:19] == [
        "energy",
        "kinetic_energy",
        "potential_energy",
        "elastic_energy",
        "angular_momentum",
        "angular_momentum_normal",
        "jacobi",
    ]
    assert names.index("psi") > names.index("jacobi")
