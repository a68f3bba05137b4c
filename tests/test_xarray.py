"""Results.to_xarray: every series a labelled data variable with its units and description,
the run's metadata as attributes, and netCDF (netCDF3, scipy) and HDF5 (h5netcdf) files that
read back equal to the run."""

from __future__ import annotations

import json

import numpy as np
import pytest

import webmbs as wm
from webmbs import ConstantTorque, MotorDrive
from webmbs.model import mmet_system
from webmbs.results.dataset import metadata_from_attributes
from webmbs.results.series import Results
from webmbs.units import deg, km
from webmbs.web.reference import reference_web

xr = pytest.importorskip("xarray")


@pytest.fixture(scope="module")
def dumbbell_run(tmp_path_factory) -> Results:
    """A 10 km dumbbell over 600 s."""
    system = wm.TetherSystem(
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether(length=10 * km, axial_stiffness=1e6, mass_per_length=0.0),
        end_a=wm.PointMass(500.0, "a"),
        end_b=wm.PointMass(500.0, "b"),
        attitude=wm.Attitude(psi=10 * deg),
    )
    return _saved(
        wm.Simulation(system, samples_per_orbit=200).run(duration=600.0), tmp_path_factory
    )


@pytest.fixture(scope="module")
def web_run(tmp_path_factory) -> Results:
    """The reference web with 2 cells per edge (9 nodes, 12 threads) for 2 s."""
    web = reference_web(2)
    sim = wm.Simulation(web, frame="orbital", solver=web.solver("orbital"))
    return _saved(sim.run(duration=2.0), tmp_path_factory)


@pytest.fixture(scope="module")
def mmet_run(tmp_path_factory) -> Results:
    """An MMET (a rigid facility, two 2-segment arms, a motor with a stator) for 20 s."""
    system = mmet_system(
        {"facility_mass": 1000.0, "hub_radius": 2.0, "payload_mass": 100.0},
        names=("A", "B"),
        orbit=wm.Orbit.circular(altitude=400 * km),
        tether=wm.Tether(1 * km, 2e5, 2e-3, n_segments=2, damping_ratio=0.1),
        drive=MotorDrive(ConstantTorque(2.0), counter_inertia=1e3),
        attitude=wm.Attitude(psi_rate=0.01),
    )
    return _saved(wm.Simulation(system, frame="inertial").run(duration=20.0), tmp_path_factory)


def _saved(res: Results, tmp_path_factory) -> Results:
    """The run as a user reads it back from its file (the metadata in its JSON form)."""
    return Results.load(res.save(tmp_path_factory.mktemp("run") / "run.npz"))


def _check_variables(res: Results, ds) -> None:
    """Every series is a data variable over its axes, with its values, units and description."""
    assert set(ds.data_vars) == set(res)
    for name, s in res.items():
        var = ds[name]
        assert var.dims == s.axes
        assert np.array_equal(var.values, s.values)
        assert var.attrs == {"units": s.unit, "description": s.description}
    assert np.array_equal(ds["time"].values, res.time)
    assert ds["time"].attrs["units"] == "s"


def test_dumbbell_dimensions_coordinates_and_values(dumbbell_run):
    """Two nodes, one segment, vectors along ``xyz`` labelled x, y, z; the nodes named."""
    ds = dumbbell_run.to_xarray()
    _check_variables(dumbbell_run, ds)
    assert dict(ds.sizes) == {"time": len(dumbbell_run.time), "node": 2, "xyz": 3, "segment": 1}
    assert ds["xyz"].values.tolist() == ["x", "y", "z"]
    assert ds["node_name"].values.tolist() == ["a", "b"]
    assert ds["position"].sel(xyz="z").shape == (len(dumbbell_run.time), 2)
    assert float(ds["psi"].isel(time=0)) == pytest.approx(10 * deg, rel=1e-9)


def test_web_has_node_and_segment_dimensions(web_run):
    """A web's series lie on ``node`` (9) and ``segment`` (12) dimensions with indices."""
    ds = web_run.to_xarray()
    _check_variables(web_run, ds)
    assert ds.sizes["node"] == 9 and ds.sizes["segment"] == 12
    assert ds["segment"].values.tolist() == list(range(12))
    assert ds["tension"].dims == ("time", "segment")
    assert ds["relative_position"].dims == ("time", "node", "xyz")
    assert len(ds["node_name"]) == 9


def test_mmet_has_body_and_motor_dimensions(mmet_run):
    """An MMET adds the rigid facility (``body``, named) and its motor (``motor``)."""
    ds = mmet_run.to_xarray()
    _check_variables(mmet_run, ds)
    assert ds.sizes["body"] == 1 and ds.sizes["motor"] == 1
    assert ds["body_name"].values.tolist() == mmet_run.metadata["network"]["body_names"]
    assert ds["body_spin_momentum"].dims == ("time", "body", "xyz")
    assert np.all(ds["motor_torque"].values == 2.0)


def test_metadata_become_attributes(dumbbell_run):
    """Strings and numbers stay as they are; records, lists, None and booleans are JSON
    text that decodes back to the metadata; the status has its own attribute."""
    ds = dumbbell_run.to_xarray()
    meta = dumbbell_run.metadata
    assert ds.attrs["model"] == "TetherSystem" and ds.attrs["frame"] == meta["frame"]
    assert ds.attrs["steps"] == meta["steps"] and isinstance(ds.attrs["steps"], int)
    assert ds.attrs["orbit_period_s"] == meta["orbit_period_s"]
    assert json.loads(ds.attrs["parameters"]) == meta["parameters"]
    assert json.loads(ds.attrs["diverged"]) is False
    encoded = json.loads(ds.attrs["webmbs_json_attributes"])
    assert {"parameters", "solver", "topology", "diverged"} <= set(encoded)
    assert ds.attrs["webmbs_status"] == "complete"
    assert all(isinstance(v, str | int | float) for v in ds.attrs.values())
    assert metadata_from_attributes(ds.attrs) == meta


@pytest.mark.parametrize("engine", ["scipy", "h5netcdf"])
def test_files_read_back_equal(dumbbell_run, mmet_run, web_run, tmp_path, engine):
    """netCDF3 (scipy) and HDF5 (h5netcdf) files read back identical: values, coordinates,
    units, descriptions and metadata."""
    if engine == "h5netcdf":
        pytest.importorskip("h5netcdf")
        pytest.importorskip("h5py")
    for k, res in enumerate((dumbbell_run, mmet_run, web_run)):
        ds = res.to_xarray()
        path = tmp_path / f"run{k}.nc"
        ds.to_netcdf(path, engine=engine)
        back = xr.load_dataset(path, engine=engine)
        assert back.identical(ds)
        for name in res:
            assert np.array_equal(back[name].values, res[name].values)
        assert metadata_from_attributes(back.attrs) == res.metadata


def test_npz_stays_the_native_format(dumbbell_run, tmp_path):
    """A run saved to .npz again loads back to the same dataset."""
    back = Results.load(dumbbell_run.save(tmp_path / "again.npz"))
    assert back.to_xarray().identical(dumbbell_run.to_xarray())


def test_inconsistent_dimensions_are_refused():
    """Two series giving one dimension different sizes raise an error naming both."""
    t = np.arange(3.0)
    res = Results.from_arrays(
        t,
        {
            "a": (np.zeros((3, 2)), "N", "", ("time", "segment")),
            "b": (np.zeros((3, 4)), "N", "", ("time", "segment")),
        },
    )
    with pytest.raises(wm.InputError, match="'b' gives dimension 'segment' 4 entries"):
        res.to_xarray()


def test_import_webmbs_does_not_import_xarray():
    """xarray is imported by to_xarray only, so ``import webmbs`` stays light."""
    import subprocess
    import sys

    code = "import sys, webmbs, webmbs.results.series; print('xarray' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
