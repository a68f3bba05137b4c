"""The environment inside runs: what it changes, what it leaves alone, and what it refuses.

The closed-form checks of every part are the validation cases (validation/environment.py);
these are the contracts around them: an environment that is off changes nothing, the same
physics in every frame, the update interval's effect, every model kind, and clear errors.
"""

from __future__ import annotations

import dataclasses
from datetime import datetime

import numpy as np
import pytest

import webmbs as wm
from webmbs.bench.models import conducting_tether
from webmbs.environment import (
    BareTether,
    ConstantCurrent,
    Drag,
    Electrodynamic,
    Environment,
    IgrfField,
    MsisAtmosphere,
    SolarPressure,
    ZonalGravity,
)
from webmbs.model import reference_mmet
from webmbs.units import deg, km


def _dumbbell(**changes) -> wm.TetherSystem:
    """Two 100 kg ends on a 1 km, 3-segment wire of 1 mm^2 at 300 km."""
    args = {
        "orbit": wm.Orbit.circular(altitude=300 * km),
        "tether": wm.Tether(
            length=1 * km, axial_stiffness=1e4, mass_per_length=3e-3, n_segments=3, area=1e-6
        ),
        "end_a": wm.PointMass(100.0, "lower"),
        "end_b": wm.PointMass(100.0, "upper"),
        "attitude": wm.Attitude(psi=5 * deg),
    }
    return wm.TetherSystem(**{**args, **changes})


DRAG = Environment(drag=Drag(areas={"lower": 2.0, "upper": 2.0}))


def _drop(res: wm.Results) -> float:
    """The fall of the CoM's osculating semi-major axis over the run [m]."""
    r, v = res["com_position"].values, res["com_velocity"].values
    first, last = (wm.elements_from_state(r[k], v[k]).semi_major_axis for k in (0, -1))
    return first - last


def test_no_environment_and_an_empty_one_give_the_same_bits():
    system = _dumbbell()
    base = wm.Simulation(system).run(orbits=0.05)
    for env in (Environment(), Environment(drag=Drag(areas={}, tether_diameter=0.0))):
        res = wm.Simulation(system, environment=env).run(orbits=0.05)
        assert np.array_equal(res["position"].values, base["position"].values)


def test_drag_decays_the_orbit_alike_in_the_inertial_and_orbital_frames():
    """The same drag in two frames: the drops agree to 1e-3 (the frames' integrators and
    steps differ: RK44 inertial, generalised-alpha orbital; measured 2e-5)."""
    drops = [
        _drop(wm.Simulation(_dumbbell(), frame=f, environment=DRAG).run(orbits=0.3))
        for f in ("inertial", "orbital")
    ]
    assert drops[0] > 0
    assert drops[1] == pytest.approx(drops[0], rel=1e-3)


def test_the_default_update_interval_changes_the_decay_by_less_than_1e_4():
    """Held for a five-hundredth of an orbit (11 s), evaluated at its middle: measured
    5.4e-5 of the drop against every step (the librating ends' wind and density held over
    the interval), far below any density model's uncertainty (tens of per cent)."""
    every = dataclasses.replace(DRAG, update_interval=0.0)
    drops = [
        _drop(wm.Simulation(_dumbbell(), environment=e).run(orbits=0.3)) for e in (every, DRAG)
    ]
    assert drops[1] == pytest.approx(drops[0], rel=1e-4)


def test_drag_opposes_the_motion_and_the_series_carry_it():
    res = wm.Simulation(_dumbbell(), environment=DRAG).run(orbits=0.05)
    total = res["drag_force_total"].values  # orbital frame axes: y is along-track
    assert np.all(total[:, 1] < 0)
    assert np.allclose(res["environment_force"].values.sum(axis=1), total, rtol=1e-12, atol=0)
    assert res.metadata["environment"]["type"] == "Environment"


def test_rigid_bodies_feel_zonal_gravity_and_drag():
    """An MMET: its facility is a rigid body with a drag area."""
    mmet = reference_mmet()
    env = Environment(gravity=ZonalGravity(j_max=4), drag=Drag(areas={mmet.facility.name: 4.0}))
    res = wm.Simulation(mmet, environment=env).run(orbits=0.01)
    body = res["environment_body_force"].values
    assert body.shape[1] == 1 and np.all(np.isfinite(body)) and np.any(body != 0)


def test_a_web_with_robots_runs_co_rotating_under_drag():
    from webmbs.bench.models import web_400

    web = web_400(1)
    res = wm.Simulation(
        web, solver=web.solver("orbital"), environment=Environment(drag=Drag(tether_diameter=1e-3))
    ).run(duration=0.2 * web.spin_period)
    assert res.complete and np.all(res["drag_force_total"].values[:, 1] < 0)


def test_an_oml_tether_collects_current_in_drag_mode():
    """The bench's aluminium wire, prograde: the motional EMF drives the current up (from
    the lower end to the upper), and the Lorentz force opposes the motion."""
    env = Environment(
        electrodynamic=Electrodynamic(current=BareTether(material=wm.material("aluminium")))
    )
    res = wm.Simulation(conducting_tether(), environment=env).run(orbits=0.01)
    assert np.all(res["edt_emf"].values > 0) and np.all(res["edt_current"].values >= 0)
    assert np.all(res["lorentz_force_total"].values[:, 1] < 0)


def test_igrf_and_msis_runs():
    env = Environment(
        drag=Drag(atmosphere=MsisAtmosphere(f107=120.0), areas={"lower": 1.0}),
        electrodynamic=Electrodynamic(current=ConstantCurrent(0.5), field=IgrfField()),
        epoch=datetime(2024, 6, 1),
    )
    res = wm.Simulation(_dumbbell(), environment=env).run(orbits=0.02)
    assert res.complete
    emf = res["edt_emf"].values
    assert np.all(np.abs(emf) > 10) and np.all(np.abs(emf) < 1000)  # V over a 1 km tether


def test_srp_is_off_in_the_shadow():
    env = Environment(solar_pressure=SolarPressure(areas={"lower": 1.0}))
    res = wm.Simulation(_dumbbell(), environment=env).run(orbits=1.0)
    force = np.linalg.norm(res["srp_force_total"].values, axis=1)
    assert np.any(force == 0) and np.any(force > 0)


def test_a_failing_current_function_stops_the_run_with_its_cause():
    def current(t: float) -> float:
        if t > 100.0:
            raise RuntimeError("no more current")
        return 0.1

    env = Environment(electrodynamic=Electrodynamic(current=ConstantCurrent(current)))
    with pytest.raises(wm.SimulationError) as info:
        wm.Simulation(_dumbbell(), environment=env).run(orbits=0.1)
    assert "no more current" in str(info.value.__cause__) or "no more current" in str(info.value)
    assert info.value.partial is not None


@pytest.mark.parametrize(
    ("build", "names"),
    [
        (lambda: Environment(gravity="J2"), "'gravity'"),
        (lambda: Environment(update_interval=-1.0), "'update_interval'"),
        (lambda: SolarPressure(areas={"lower": 1.0}, reflectivity=3.0), "'reflectivity'"),
        (lambda: Drag(areas={"lower": -1.0}), "areas['lower']"),
        (lambda: BareTether(), "'conductivity'"),
        (lambda: BareTether(material=wm.material("kevlar")), "'conductivity'"),
        (lambda: MsisAtmosphere(f107=-5.0), "'f107'"),
        (lambda: ZonalGravity(j_max=7), "'j_max'"),
    ],
)
def test_bad_records_name_their_argument(build, names):
    with pytest.raises(wm.InputError, match=names.replace("[", r"\[").replace("]", r"\]")):
        build()


@pytest.mark.parametrize(
    ("env", "frame", "names"),
    [
        (Environment(gravity=ZonalGravity()), "hill", "frame 'hill'"),
        (Environment(drag=Drag(areas={"capsule": 1.0})), "orbital", "'capsule'"),
        (Environment(drag=Drag()), "orbital", "'tether_diameter'"),
        (
            Environment(electrodynamic=Electrodynamic(ConstantCurrent(1.0), chain="arm_c")),
            "orbital",
            "'chain'",
        ),
        (
            Environment(
                electrodynamic=Electrodynamic(ConstantCurrent(1.0), field=IgrfField()),
                epoch=datetime(2040, 1, 1),
            ),
            "orbital",
            "'epoch'",
        ),
        (
            Environment(
                drag=Drag(atmosphere=MsisAtmosphere(), tether_diameter=0.0),
                epoch=datetime(1900, 1, 1),
            ),
            "orbital",
            "'epoch'",
        ),
    ],
)
def test_a_simulation_refuses_what_its_model_cannot_take(env, frame, names):
    system = _dumbbell(tether=wm.Tether(length=1 * km, axial_stiffness=1e4, mass_per_length=0))
    with pytest.raises(wm.InputError, match=names):
        wm.Simulation(system, frame=frame, environment=env)


def test_robots_feel_the_harmonics_through_their_nodes():
    """A web with a robot: the total zonal force is the whole mass's (nodes and robot) at
    the centre of mass, to the harmonics' gradient across a 10 m web (3 x 10 m / 7e6 m)."""
    from webmbs.bench.models import web_400
    from webmbs.environment.gravity import ZonalGravity as Zonal

    web = web_400(1)
    env = Environment(gravity=ZonalGravity(j_max=2))
    res = wm.Simulation(web, solver=web.solver("orbital"), environment=env).run(
        duration=0.1 * web.spin_period
    )
    com = res["com_position"].values[-1]
    total = web.network().total_mass
    expected = total * Zonal(j_max=2).acceleration(com[None], wm.MU_EARTH, wm.R_EARTH)[0]
    rotation = wm.Simulation(web).frame.axes_to_inertial(res.time[-1])
    measured = rotation @ res["zonal_force_total"].values[-1]
    assert np.linalg.norm(measured - expected) < 1e-5 * np.linalg.norm(expected)
