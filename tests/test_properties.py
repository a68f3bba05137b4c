"""Property-based tests of the public constructors (hypothesis).

Every model record, generator and setting either builds a valid object or raises a
:class:`webmbs.errors.WebmbsError` whose message names the argument it was given: for any
value (zero, negative, NaN, inf, huge, wrong type, strings), one argument at a time, the
others valid. Never another exception type (a raw TypeError, ValueError, OverflowError,
numpy error or MemoryError).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import webmbs as wm
from webmbs.errors import WebmbsError
from webmbs.model.robots import Robot, with_robots
from webmbs.studies.design import Parameter, grid, latin_hypercube, monte_carlo
from webmbs.web import WebMesh, WebSystem, square_web, triangular_web, web_from_graph

EXAMPLES = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])

#: Values no constructor should choke on: edge numbers, wrong types, strings, containers.
ODD_VALUES = [
    0,
    0.0,
    -0.0,
    -1,
    -1.0,
    1,
    2,
    1e-300,
    -1e-300,
    1e300,
    -1e300,
    10**30,
    10**400,
    -(10**400),
    math.nan,
    math.inf,
    -math.inf,
    np.float64(math.nan),
    np.int64(3),
    np.float32(2.5),
    True,
    False,
    None,
    "",
    "1",
    "abc",
    "nan",
    b"x",
    [],
    [1.0],
    [1.0, "a"],
    [[1.0, 2.0], [3.0]],
    (1.0, 2.0, 3.0),
    {},
    {"a": 1},
    1j,
    object(),
    np.array([1.0, 2.0]),
    np.array([]),
    print,
]

ODD = st.one_of(
    st.sampled_from(ODD_VALUES),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**12), max_value=10**12),
    st.text(max_size=4),
)


def odd_sizes(largest: int) -> st.SearchStrategy:
    """Odd values for a size knob, with the plain integers kept small (a design of a million
    cases fits in memory but takes half a minute to build)."""
    return st.one_of(
        st.sampled_from(ODD_VALUES),
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(min_value=-largest, max_value=largest),
        st.text(max_size=4),
        st.sampled_from([10**9, 10**15]),
    )


def build_or_refuse(build: Callable[..., Any], kwargs: dict[str, Any], name: str) -> Any:
    """``build(**kwargs)``, or None if it raised a webmbs error whose message names ``name``
    (any other exception fails the test)."""
    try:
        return build(**kwargs)
    except WebmbsError as exc:
        assert name in str(exc), f"{type(exc).__name__} for {name!r} does not name it: {exc}"
        return None


def mutate(base: dict[str, Any], names: list[str] | None = None) -> st.SearchStrategy:
    """(kwargs, name): ``base`` with one argument replaced by an odd value."""
    keys = names if names is not None else list(base)
    return st.tuples(st.sampled_from(keys), ODD).map(lambda kv: ({**base, kv[0]: kv[1]}, kv[0]))


def finite_fields(obj: Any, names: list[str]) -> None:
    for name in names:
        value = getattr(obj, name)
        assert isinstance(value, float) and math.isfinite(value), (name, value)


# -- orbits and elements ------------------------------------------------------------------------

ORBIT = {
    "semi_major_axis": 7.0e6,
    "eccentricity": 0.01,
    "inclination": 0.5,
    "raan": 0.1,
    "arg_perigee": 0.2,
    "true_anomaly": 0.3,
}


@EXAMPLES
@given(mutate({**ORBIT, "body": wm.EARTH}))
def test_orbit_builds_or_names_the_argument(case):
    orbit = build_or_refuse(wm.Orbit, *case)
    if orbit is not None:
        finite_fields(orbit, list(ORBIT))
        assert 0.0 <= orbit.eccentricity < 1.0
        assert orbit.perigee_radius > orbit.body.radius
        assert np.all(np.isfinite(orbit.state().position))


CIRCULAR = {"altitude": 400e3, "inclination": 0.5, "raan": 0.0, "arg_latitude": 0.0}


@EXAMPLES
@given(mutate({**CIRCULAR, "body": wm.EARTH}))
def test_circular_orbit_builds_or_names_the_argument(case):
    orbit = build_or_refuse(wm.Orbit.circular, *case)
    if orbit is not None:
        assert orbit.eccentricity == 0.0 and orbit.perigee_altitude > 0.0


ALTITUDES = {
    "perigee_altitude": 400e3,
    "apogee_altitude": 900e3,
    "inclination": 0.5,
    "raan": 0.0,
    "arg_perigee": 0.0,
    "true_anomaly": 0.0,
    "body": wm.EARTH,
}


@EXAMPLES
@given(mutate(ALTITUDES))
def test_orbit_from_altitudes_builds_or_names_the_argument(case):
    orbit = build_or_refuse(wm.Orbit.from_altitudes, *case)
    if orbit is not None:
        assert 0.0 <= orbit.eccentricity < 1.0


STATE = {"r": [7.0e6, 0.0, 0.0], "v": [0.0, 7.5e3, 100.0]}


@EXAMPLES
@given(mutate({**STATE, "body": wm.EARTH}))
def test_orbit_from_state_builds_or_names_the_argument(case):
    orbit = build_or_refuse(wm.Orbit.from_state, *case)
    if orbit is not None:
        assert orbit.eccentricity < 1.0


@EXAMPLES
@given(
    st.sampled_from(["r", "v"]),
    st.lists(ODD, min_size=3, max_size=3),
)
def test_state_vectors_with_odd_components(name, components):
    build_or_refuse(wm.elements_from_state, {**STATE, name: components}, name)


@EXAMPLES
@given(mutate({**STATE, "mu": wm.MU_EARTH, "body_radius": wm.R_EARTH}))
def test_elements_from_state_builds_or_names_the_argument(case):
    elements = build_or_refuse(wm.elements_from_state, *case)
    if elements is not None:
        assert elements.semi_latus_rectum > 0.0


OSCULATING = {
    "semi_latus_rectum": 7.0e6,
    "eccentricity": 1.5,
    "inclination": 0.1,
    "raan": 0.0,
    "arg_perigee": 0.0,
    "true_anomaly": 0.0,
    "mu": wm.MU_EARTH,
    "body_radius": wm.R_EARTH,
}


@EXAMPLES
@given(mutate(OSCULATING))
def test_osculating_elements_build_or_name_the_argument(case):
    build_or_refuse(wm.OsculatingElements, *case)


# -- materials, motors, tethers and bodies ------------------------------------------------------

MATERIAL = {
    "name": "test fibre",
    "density": 970.0,
    "youngs_modulus": 1e11,
    "ultimate_strength": 3e9,
    "source": "a test",
}
DYNEEMA = wm.material("dyneema")


@EXAMPLES
@given(mutate(MATERIAL))
def test_material_builds_or_names_the_argument(case):
    mat = build_or_refuse(wm.Material, *case)
    if mat is not None:
        assert 0.0 < mat.breaking_strain < 1.0


@EXAMPLES
@given(ODD)
def test_catalogue_lookups_name_the_argument(name):
    build_or_refuse(wm.material, {"name": name}, "material")
    build_or_refuse(wm.motor, {"name": name}, "motor")


MOTOR = {
    "name": "test motor",
    "stall_torque": 2.0,
    "no_load_speed": 800.0,
    "rated_power": 100.0,
    "mass": 0.5,
    "source": "a test",
    "efficiency": 0.9,
}


@EXAMPLES
@given(mutate(MOTOR))
def test_motor_builds_or_names_the_argument(case):
    motor = build_or_refuse(wm.Motor, *case)
    if motor is not None:
        assert motor.rated_power <= motor.max_line_power * (1 + 1e-9)


TETHER = {
    "length": 10e3,
    "axial_stiffness": 1e5,
    "mass_per_length": 1e-3,
    "n_segments": 4,
    "damping_ratio": 0.01,
    "material": None,
    "area": None,
}


@EXAMPLES
@given(mutate(TETHER))
def test_tether_builds_or_names_the_argument(case):
    tether = build_or_refuse(wm.Tether, *case)
    if tether is not None:
        finite_fields(tether, ["length", "axial_stiffness", "mass_per_length", "damping_ratio"])
        assert isinstance(tether.n_segments, int) and tether.n_segments >= 1
        assert tether.segment_stiffness > 0.0


FROM_MATERIAL = {
    "material": DYNEEMA,
    "length": 10e3,
    "diameter": 1e-3,
    "n_segments": 2,
    "damping_ratio": 0.0,
}


@EXAMPLES
@given(mutate(FROM_MATERIAL))
def test_tether_from_material_builds_or_names_the_argument(case):
    tether = build_or_refuse(wm.Tether.from_material, *case)
    if tether is not None:
        assert tether.axial_stiffness > 0.0 and tether.mass_per_length > 0.0


@EXAMPLES
@given(mutate({"mass": 500.0, "name": "end"}))
def test_point_mass_builds_or_names_the_argument(case):
    body = build_or_refuse(wm.PointMass, *case)
    if body is not None:
        assert math.isfinite(body.mass) and body.mass > 0.0


RIGID = {"mass": 100.0, "inertia": (10.0, 10.0, 15.0), "attachments": (("a", (1, 0, 0)),)}


@EXAMPLES
@given(mutate({**RIGID, "name": "facility"}))
def test_rigid_body_builds_or_names_the_argument(case):
    build_or_refuse(wm.RigidBody, *case)


@EXAMPLES
@given(mutate({"mass": 100.0, "radius": 1.0, "thickness": 0.1, "name": "disc"}))
def test_rigid_disc_builds_or_names_the_argument(case):
    build_or_refuse(wm.RigidBody.disc, *case)


BOOMS = {"mass": 100.0, "radius": 1.0, "boom_mass": 1.0, "boom_length": 5.0, "n_booms": 4}


@EXAMPLES
@given(mutate(BOOMS))
def test_rigid_disc_with_booms_builds_or_names_the_argument(case):
    build_or_refuse(wm.RigidBody.disc_with_booms, *case)


ATTITUDE = {"psi": 0.1, "alpha": 0.0, "psi_rate": 0.0, "alpha_rate": 0.0, "prestretch": True}


@EXAMPLES
@given(mutate(ATTITUDE))
def test_attitude_builds_or_names_the_argument(case):
    att = build_or_refuse(wm.Attitude, *case)
    if att is not None:
        assert abs(att.alpha) < math.pi / 2
        assert np.all(np.isfinite(att.direction()))


# -- tether systems: the record and its network -------------------------------------------------

ORBIT_400 = wm.Orbit.circular(altitude=400e3)


def tether_system(
    length: float = 10e3,
    n_segments: int = 2,
    diameter: float = 1e-3,
    psi: float = 0.1,
    psi_rate: float = 0.0,
    alpha_rate: float = 0.0,
    mass_a: float = 500.0,
    mass_b: float = 500.0,
    prestretch: bool = True,
) -> wm.TetherSystem:
    """A TetherSystem from plain numbers, each validated where its record takes it."""
    return wm.TetherSystem(
        orbit=ORBIT_400,
        tether=wm.Tether.from_material(DYNEEMA, length, diameter=diameter, n_segments=n_segments),
        end_a=wm.PointMass(mass_a, "a"),
        end_b=wm.PointMass(mass_b, "b"),
        attitude=wm.Attitude(
            psi=psi, psi_rate=psi_rate, alpha_rate=alpha_rate, prestretch=prestretch
        ),
    )


def build_network(**kwargs: Any) -> Any:
    return tether_system(**kwargs).network()


SYSTEM_NUMBERS = {
    "length": st.one_of(ODD, st.floats(1.0, 1e10)),
    "n_segments": st.one_of(ODD, st.integers(1, 12), st.sampled_from([10**7, 10**12])),
    "psi_rate": st.one_of(ODD, st.floats(-1e4, 1e4)),
    "alpha_rate": st.one_of(ODD, st.floats(-1e3, 1e3)),
    "mass_a": st.one_of(ODD, st.floats(1e-9, 1e12)),
}


@EXAMPLES
@given(
    st.sampled_from(list(SYSTEM_NUMBERS)).flatmap(
        lambda k: st.tuples(st.just(k), SYSTEM_NUMBERS[k])
    )
)
# found on CI: a 7944 km tether at rest in LVLH blamed 'psi_rate' 0 for its stretch
@example(("length", 7943937.0))
def test_tether_network_builds_or_names_the_argument(case):
    """The whole chain: record, then network; a spin or length the model cannot start from
    is refused naming the argument the user gave, never an internal name."""
    name, value = case
    named = {"mass_a": "mass"}.get(name, name)  # PointMass(mass) takes it
    net = build_or_refuse(build_network, {name: value}, named)
    if net is not None:
        assert np.all(np.isfinite(net.positions)) and np.all(np.isfinite(net.velocities))
        radii = np.linalg.norm(net.positions, axis=1)
        assert radii.min() > wm.R_EARTH
        strain = np.linalg.norm(np.diff(net.positions, axis=0), axis=1) / net.rest_lengths - 1.0
        assert strain.max() < 0.5


@EXAMPLES
@given(
    mutate(
        {
            "orbit": ORBIT_400,
            "tether": wm.Tether(1e3, 1e5, 1e-3),
            "end_a": wm.PointMass(1.0),
            "end_b": wm.PointMass(1.0),
            "attitude": wm.Attitude(),
            "releases": (),
            "reel": None,
        }
    )
)
def test_tether_system_record_builds_or_names_the_argument(case):
    build_or_refuse(wm.TetherSystem, *case)


# -- deployment, profiles, releases -------------------------------------------------------------


@EXAMPLES
@given(mutate({"coefficient": 1.0, "preload": 0.0, "slip_speed": 1e-3}))
def test_viscous_brake_builds_or_names_the_argument(case):
    build_or_refuse(wm.ViscousBrake, *case)


@EXAMPLES
@given(mutate({"tension": 1.0, "damping": 0.0}))
def test_tension_command_builds_or_names_the_argument(case):
    build_or_refuse(wm.TensionCommand, *case)


@EXAMPLES
@given(mutate({"inertia": 1.0, "radius": 0.1, "law": wm.ViscousBrake(1.0)}))
def test_reel_drum_builds_or_names_the_argument(case):
    build_or_refuse(wm.ReelDrum, *case)


REEL = {
    "initial_length": 100.0,
    "drum": wm.ReelDrum(1.0, 0.1, wm.ViscousBrake(1.0)),
    "initial_rate": 1.0,
    "min_length": 10.0,
}


@EXAMPLES
@given(mutate(REEL))
def test_reel_builds_or_names_the_argument(case):
    build_or_refuse(wm.Reel, *case)


@EXAMPLES
@given(mutate({"length_start": 100.0, "length_end": 1e3, "t_start": 0.0, "t_end": 100.0}))
def test_quintic_length_builds_or_names_the_argument(case):
    build_or_refuse(wm.QuinticLength, *case)


@EXAMPLES
@given(mutate({"length0": 100.0, "c": 1.0, "n": 1e-3, "t0": 0.0}))
def test_exponential_length_builds_or_names_the_argument(case):
    build_or_refuse(wm.ExponentialLength, *case)


@EXAMPLES
@given(mutate({"length0": 100.0, "length_rate": 1.0, "t0": 0.0}))
def test_constant_rate_builds_or_names_the_argument(case):
    build_or_refuse(wm.ConstantRate, *case)


@EXAMPLES
@given(mutate({"length_function": lambda t: 100.0 + 0 * t, "dt": 1e-3}))
def test_length_function_builds_or_names_the_argument(case):
    build_or_refuse(wm.LengthFunction, *case)


@EXAMPLES
@given(st.sampled_from(["time", "angle", "when"]), ODD)
def test_release_builds_or_names_the_argument(name, value):
    build_or_refuse(wm.Release, {"end": "end_b", name: value}, name)


@EXAMPLES
@given(ODD)
def test_release_end_builds_or_names_the_argument(value):
    build_or_refuse(wm.Release, {"end": value, "time": 1.0}, "end")


# -- MMET ---------------------------------------------------------------------------------------


@EXAMPLES
@given(ODD)
def test_constant_torque_builds_or_names_the_argument(value):
    build_or_refuse(wm.ConstantTorque, {"value": value}, "value")


DRIVE = {
    "source": wm.ConstantTorque(1.0),
    "counter_inertia": 10.0,
    "on_time": 0.0,
    "off_time": 100.0,
    "eclipse": None,
    "max_relative_speed": 10.0,
    "update_interval": 0.1,
}


@EXAMPLES
@given(mutate(DRIVE))
def test_motor_drive_builds_or_names_the_argument(case):
    build_or_refuse(wm.MotorDrive, *case)


MMET = {
    "orbit": ORBIT_400,
    "facility": wm.RigidBody(100.0, (10.0, 10.0, 15.0)),
    "tether": wm.Tether(1e3, 1e5, 1e-3, n_segments=2),
    "payload_a": wm.PointMass(10.0),
    "payload_b": wm.PointMass(10.0),
    "hub_radius": 1.0,
    "drive": None,
    "attitude": wm.Attitude(psi_rate=0.01),
    "tether_b": None,
    "releases": (),
    "reel": None,
}


@EXAMPLES
@given(mutate(MMET))
def test_mmet_builds_or_names_the_argument(case):
    mmet = build_or_refuse(wm.MMET, *case)
    if mmet is not None:
        build_or_refuse(lambda: mmet.network(), {}, case[1])


# -- solver -------------------------------------------------------------------------------------

SOLVER = {
    "method": "GeneralizedAlpha",
    "step": 0.5,
    "output_interval": 10.0,
    "spectral_radius": 0.8,
    "newton_relative_tolerance": 1e-8,
    "newton_absolute_tolerance": 1e-6,
    "threads": 1,
    "max_strain": 1.0,
    "thread_law": "auto",
    "switch_iterations": 5,
    "jacobian_every_step": False,
    "co_rotation_rate": None,
    "co_rotation_axis": (0.0, 0.0, 1.0),
    "max_cut_steps": 2000,
}


@EXAMPLES
@given(mutate(SOLVER))
def test_solver_settings_build_or_name_the_argument(case):
    solver = build_or_refuse(wm.SolverSettings, *case)
    if solver is not None:
        assert 1 <= solver.threads <= (__import__("os").cpu_count() or 1)
        assert solver.steps_per_output >= 1


DEFAULT_SOLVER = {
    "highest_frequency": 10.0,
    "orbit_period": 5500.0,
    "frame": "orbital",
    "samples_per_orbit": 200,
    "eccentricity": 0.0,
    "coupling_frequency": 0.0,
}


@EXAMPLES
@given(mutate(DEFAULT_SOLVER))
def test_default_solver_builds_or_names_the_argument(case):
    build_or_refuse(wm.default_solver, *case)


# -- webs ---------------------------------------------------------------------------------------

SQUARE = {
    "side": 20.0,
    "divisions": 2,
    "material": "dyneema",
    "thread_diameter": 5e-4,
    "diagonals": False,
    "radials": False,
    "hub_size": None,
    "corner_tethers": False,
    "tie_diameter": None,
}


@EXAMPLES
@given(mutate(SQUARE))
def test_square_web_builds_or_names_the_argument(case):
    mesh = build_or_refuse(square_web, *case)
    if mesh is not None:
        assert isinstance(mesh, WebMesh) and mesh.n_nodes >= 4


@EXAMPLES
@given(mutate({k: SQUARE[k] for k in ("side", "divisions", "material", "thread_diameter")}))
def test_triangular_web_builds_or_names_the_argument(case):
    build_or_refuse(triangular_web, *case)


@pytest.mark.parametrize("divisions", [10**4, 10**6, 10**9])
def test_huge_webs_are_refused_before_allocating(divisions):
    with pytest.raises(wm.InputError, match=r"'divisions'.*<= \d+"):
        square_web(10.0, divisions, material="dyneema", thread_diameter=1e-3)
    with pytest.raises(wm.InputError, match=r"'divisions'.*<= \d+"):
        triangular_web(10.0, divisions, material="dyneema", thread_diameter=1e-3)


GRAPH = {
    "positions": [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
    "threads": [[0, 1], [0, 2], [1, 2]],
    "material": "dyneema",
    "thread_diameter": 1e-3,
    "thread_kind": "mesh",
    "cells": ((0, 1, 2),),
    "corners": (1, 2),
    "hub": 0,
    "node_names": (),
}
GRAPH_OWN = {
    **{k: v for k, v in GRAPH.items() if k != "material"},
    "thread_modulus": 1e11,
    "thread_density": 1e3,
    "thread_strength": 3e9,
}


@EXAMPLES
@given(mutate(GRAPH))
def test_web_from_graph_builds_or_names_the_argument(case):
    build_or_refuse(web_from_graph, *case)


@EXAMPLES
@given(mutate(GRAPH_OWN, ["thread_modulus", "thread_density", "thread_strength", "threads"]))
def test_web_from_graph_sections_build_or_name_the_argument(case):
    build_or_refuse(web_from_graph, *case)


def test_web_from_graph_string_strength_and_ragged_threads_are_input_errors():
    with pytest.raises(wm.InputError, match="'thread_strength'"):
        web_from_graph(**{**GRAPH_OWN, "thread_strength": "strong"})
    with pytest.raises(wm.InputError, match="'threads'"):
        web_from_graph(**{**GRAPH, "threads": [[0, 1], [0, 2, 1], [1]]})
    with pytest.raises(wm.InputError, match="'positions'"):
        web_from_graph(**{**GRAPH, "positions": [[0.0, 0.0], [1.0], [0.0, 1.0]]})


MESH = web_from_graph(**GRAPH)
WEB = {
    "orbit": ORBIT_400,
    "mesh": MESH,
    "spin_rate": 0.5,
    "corner_masses": 1.0,
    "hub_mass": 1.0,
    "hub": None,
    "normal": (0.0, 0.0, 1.0),
    "damping_ratio": 0.0,
    "pretension": False,
    "hub_radius": 0.0,
    "motor": None,
    "boom_length": 0.0,
}


@EXAMPLES
@given(mutate(WEB))
def test_web_system_builds_or_names_the_argument(case):
    build_or_refuse(WebSystem, *case)


# -- robots -------------------------------------------------------------------------------------

ROBOT = {
    "name": "r0",
    "mass": 1.0,
    "path": (0, 1),
    "speed": 0.1,
    "start_time": 0.0,
    "stop_time": 100.0,
    "acceleration": 1.0,
}


@EXAMPLES
@given(mutate(ROBOT))
def test_robot_builds_or_names_the_argument(case):
    robot = build_or_refuse(Robot, *case)
    if robot is not None:
        assert all(isinstance(i, int) for i in robot.path) and len(robot.path) >= 2


@pytest.mark.parametrize("path", ["01", b"01", "0,1", [0, "1"], [0.5, 1], {0: 1}])
def test_robot_path_must_be_a_sequence_of_node_indices(path):
    with pytest.raises(wm.InputError, match=r"'path' must be a sequence of node indices"):
        Robot("r0", 1.0, path, 0.1)


@EXAMPLES
@given(ODD)
def test_with_robots_builds_or_names_the_argument(robots):
    build_or_refuse(with_robots, {"model": tether_system(), "robots": robots}, "robots")


# -- study designs ------------------------------------------------------------------------------

PARAMETER = {"name": "x", "unit": "kg", "low": 0.5, "high": 2.0, "log": False}


@EXAMPLES
@given(mutate(PARAMETER))
def test_parameter_builds_or_names_the_argument(case):
    build_or_refuse(Parameter, *case)


@EXAMPLES
@given(ODD)
def test_parameter_values_build_or_name_the_argument(values):
    build_or_refuse(Parameter, {"name": "x", "unit": "kg", "values": values}, "values")


X = Parameter("x", "kg", 0.5, 2.0)


@EXAMPLES
@given(st.sampled_from(["n", "seed"]), odd_sizes(1000))
def test_random_designs_build_or_name_the_argument(name, value):
    for make in (monte_carlo, latin_hypercube):
        design = build_or_refuse(make, {"parameters": [X], "n": 3, "seed": 1, name: value}, name)
        if design is not None:
            assert len(design) >= 1


@EXAMPLES
@given(st.sampled_from(["points", "seed"]), odd_sizes(30))
def test_grids_build_or_name_the_argument(name, value):
    kwargs = {"parameters": [X, Parameter("y", "", 0.0, 1.0)], "points": 3, "seed": 0}
    build_or_refuse(grid, {**kwargs, name: value}, name)
