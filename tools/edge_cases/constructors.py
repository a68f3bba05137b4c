"""Constructor cases: every public constructor argument with zero, negative, NaN, inf, a huge
value, a wrong type, None and a string (the issue's section 4), plus the named cases of
section 3 (``web_from_graph`` with a string strength or ragged threads, a robot path
``'01'``, ...)."""

from __future__ import annotations

from edge_cases import Case, case

BAD = ("zero", "negative", "nan", "inf", "huge", "wrong_type", "none", "string")

#: value expressions by value shape
VALUES = {
    "scalar": ("0.0", "-1.0", "NAN", "INF", "1e300", "[1.0, 2.0]", "None", "'abc'"),
    "int": ("0", "-3", "NAN", "INF", "10**12", "2.5", "None", "'abc'"),
    "bool": ("0", "-1", "NAN", "INF", "1e300", "[True]", "None", "'yes'"),
    "name": ("0", "-1", "NAN", "INF", "'x' * 100000", "b'abc'", "None", "''"),
    "enum": ("0", "-1", "NAN", "INF", "'x' * 100000", "b'abc'", "None", "'bogus'"),
    "obj": ("0", "-1", "NAN", "INF", "1e300", "[object()]", "None", "'abc'"),
    "vec": (
        "(0.0, 0.0, 0.0)",
        "(-1.0, -2.0, -3.0)",
        "(NAN, 0.0, 1.0)",
        "(INF, 0.0, 1.0)",
        "(1e300, 1e300, 1e300)",
        "1.0",
        "None",
        "'abc'",
    ),
    "points": (
        "np.zeros((3, 2))",
        "-np.ones((3, 2))",
        "[(NAN, 0.0), (1.0, 0.0), (0.0, 1.0)]",
        "[(INF, 0.0), (1.0, 0.0), (0.0, 1.0)]",
        "[(1e300, 0.0), (1.0, 0.0), (0.0, 1.0)]",
        "5.0",
        "None",
        "'abc'",
    ),
    "pairs": (
        "np.zeros((2, 2), int)",
        "[(-1, 1), (0, 2)]",
        "[(NAN, 1), (0, 2)]",
        "[(INF, 1), (0, 2)]",
        "[(0, 10**12), (0, 2)]",
        "5.0",
        "None",
        "'abc'",
    ),
}

#: kind: (value shape, bad values that may also be accepted)
KINDS = {
    "pos": ("scalar", {"huge"}),
    "per_thread": ("scalar", {"huge", "wrong_type"}),  # [1.0, 2.0]: one value per thread
    "per_thread0": ("scalar", {"zero", "huge", "wrong_type"}),
    "pos_inf": ("scalar", {"huge", "inf"}),
    "pos_strict": ("scalar", set()),
    "nonneg": ("scalar", {"zero", "huge"}),
    "nonneg_inf": ("scalar", {"zero", "huge", "inf"}),
    "real": ("scalar", {"zero", "negative", "huge"}),
    "frac": ("scalar", {"zero"}),
    "unit": ("scalar", set()),
    "unit0": ("scalar", {"zero"}),
    "spin": ("scalar", {"zero", "negative"}),
    "tension": ("scalar", {"zero", "huge"}),
    "opt_pos": ("scalar", {"huge", "none"}),
    "opt_nonneg": ("scalar", {"zero", "huge", "none"}),
    "opt_real": ("scalar", {"zero", "negative", "huge", "none"}),
    "nan_ok": ("scalar", {"huge", "nan", "none"}),
    "nan_ok_thread": ("scalar", {"huge", "nan", "none", "wrong_type"}),
    "int1": ("int", {"huge"}),
    "int0": ("int", {"zero", "huge"}),
    "opt_int0": ("int", {"zero", "huge", "none"}),
    "int_strict": ("int", set()),
    "bool": ("bool", {"zero", "negative", "huge", "inf"}),
    "name": ("name", {"string", "huge"}),
    "ident": ("name", {"huge"}),
    "enum": ("enum", set()),
    "obj": ("obj", set()),
    "obj_opt": ("obj", {"none"}),
    "seq": ("obj", set()),
    "vec": ("vec", {"negative", "huge"}),
    "vec_pos": ("vec", {"huge"}),
    "vel": ("vec", {"zero", "negative", "huge"}),
    "points": ("points", set()),
    "pairs": ("pairs", set()),
}

#: words a message may name instead of the argument (a zero-length thread, not its ends)
EXTRA = {"points": ("length",)}

DB = "dumbbell()"
SW = "mesh()"
GRAPH = "[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]"
PAIRS = "[(0, 1), (0, 2)]"

# (family, call, [(argument, kind, baseline expression or None: only when varied)], groups)
# Arguments of one group exclude each other: varying one drops the others' baselines.
SPECS: list[tuple[str, str, list[tuple[str, str, str | None]], tuple[tuple[str, ...], ...]]] = [
    ("PointMass", "wm.PointMass", [("mass", "pos", "500.0"), ("name", "name", "'a'")], ()),
    (
        "Attitude",
        "wm.Attitude",
        [
            ("psi", "real", None),
            ("alpha", "real", None),
            ("psi_rate", "real", None),
            ("alpha_rate", "real", None),
            ("prestretch", "bool", None),
        ],
        (),
    ),
    (
        "CentralBody",
        "wm.CentralBody",
        [
            ("name", "name", "'Mars'"),
            ("mu", "pos", "4.28e13"),
            ("radius", "pos", "3.39e6"),
            ("j2", "real", "0.0"),
            ("rotation_rate", "real", "0.0"),
        ],
        (),
    ),
    (
        "ConstantRate",
        "wm.ConstantRate",
        [("length0", "pos", "1000.0"), ("length_rate", "real", "1.0"), ("t0", "real", None)],
        (),
    ),
    ("ConstantTorque", "wm.ConstantTorque", [("value", "real", "1.0")], ()),
    (
        "Eclipse",
        "wm.Eclipse",
        [
            ("sun_direction", "vec", "(1.0, 0.0, 0.0)"),
            ("body_radius", "pos", None),
            ("sun_rate", "real", None),
        ],
        (),
    ),
    (
        "Eclipse.at",
        "wm.Eclipse.at",
        [
            ("epoch", "real", "0.0"),
            ("sun_rate", "real", None),
            ("body_radius", "pos", None),
            ("frame", "enum", None),
        ],
        (),
    ),
    (
        "ExponentialLength",
        "wm.ExponentialLength",
        [
            ("length0", "pos", "1000.0"),
            ("c", "real", "0.25"),
            ("n", "pos", "1.1e-3"),
            ("t0", "real", None),
        ],
        (),
    ),
    (
        "LengthFunction",
        "wm.LengthFunction",
        [
            ("length_function", "obj", "lambda t: 1000.0 + 0.0 * t"),
            ("rate_function", "obj_opt", None),
            ("acceleration_function", "obj_opt", None),
            ("dt", "pos", None),
        ],
        (),
    ),
    (
        "Material",
        "wm.Material",
        [
            ("name", "name", "'x'"),
            ("density", "pos", "1000.0"),
            ("youngs_modulus", "pos", "1e11"),
            ("ultimate_strength", "pos", "3e9"),
            ("source", "name", "'audit'"),
        ],
        (),
    ),
    (
        "Motor",
        "wm.Motor",
        [
            ("name", "name", "'m'"),
            ("stall_torque", "pos", "1.0"),
            ("no_load_speed", "pos", "100.0"),
            ("rated_power", "pos", "20.0"),
            ("mass", "nonneg", "1.0"),
            ("source", "name", "'audit'"),
            ("efficiency", "unit", None),
        ],
        (),
    ),
    (
        "MotorDrive",
        "wm.MotorDrive",
        [
            ("source", "obj", "wm.ConstantTorque(1.0)"),
            ("counter_inertia", "pos", "500.0"),
            ("on_time", "nonneg", None),
            ("off_time", "pos_inf", None),
            ("eclipse", "obj_opt", None),
            ("max_relative_speed", "pos_inf", None),
            ("update_interval", "nonneg", None),
        ],
        (),
    ),
    (
        "Orbit",
        "wm.Orbit",
        [
            ("semi_major_axis", "pos", "7e6"),
            ("eccentricity", "frac", "0.01"),
            ("inclination", "real", "0.0"),
            ("raan", "real", "0.0"),
            ("arg_perigee", "real", "0.0"),
            ("true_anomaly", "real", "0.0"),
            ("body", "obj", None),
        ],
        (),
    ),
    (
        "Orbit.circular",
        "wm.Orbit.circular",
        [
            ("altitude", "nonneg", "400e3"),
            ("inclination", "real", None),
            ("raan", "real", None),
            ("arg_latitude", "real", None),
            ("body", "obj", None),
        ],
        (),
    ),
    (
        "Orbit.from_altitudes",
        "wm.Orbit.from_altitudes",
        [
            ("perigee_altitude", "nonneg", "400e3"),
            ("apogee_altitude", "pos", "800e3"),
            ("inclination", "real", None),
            ("true_anomaly", "real", None),
        ],
        (),
    ),
    (
        "Orbit.from_state",
        "wm.Orbit.from_state",
        [("r", "vec", "(7e6, 0.0, 0.0)"), ("v", "vel", "(0.0, 7.5e3, 0.0)"), ("body", "obj", None)],
        (),
    ),
    (
        "elements_from_state",
        "wm.elements_from_state",
        [
            ("r", "vec", "(7e6, 0.0, 0.0)"),
            ("v", "vel", "(0.0, 7.5e3, 0.0)"),
            ("mu", "pos", None),
            ("body_radius", "nonneg", None),  # 0: altitudes from the centre
        ],
        (),
    ),
    (
        "QuinticLength",
        "wm.QuinticLength",
        [
            ("length_start", "pos", "100.0"),
            ("length_end", "pos", "1000.0"),
            ("t_start", "real", "0.0"),
            ("t_end", "pos", "100.0"),
        ],
        (),
    ),
    (
        "Reel",
        "wm.Reel",
        [
            ("initial_length", "pos", "1000.0"),
            ("profile", "obj", "wm.ConstantRate(1000.0, 1.0)"),
            ("drum", "obj", None),
            ("initial_rate", "real", None),
            ("min_length", "opt_pos", None),
        ],
        (("profile", "drum"),),
    ),
    (
        "ReelDrum",
        "wm.ReelDrum",
        [
            ("inertia", "pos", "0.02"),
            ("radius", "pos", "0.1"),
            ("law", "obj", "wm.ViscousBrake(0.4)"),
        ],
        (),
    ),
    (
        "ViscousBrake",
        "wm.ViscousBrake",
        [
            ("coefficient", "nonneg", "0.4"),
            ("preload", "nonneg", None),
            ("slip_speed", "pos", None),
        ],
        (),
    ),
    (
        "TensionCommand",
        "wm.TensionCommand",
        [("tension", "tension", "5.0"), ("damping", "nonneg", None)],
        (),
    ),
    (
        "Release",
        "wm.Release",
        [
            ("end", "enum", "'end_b'"),
            ("time", "nonneg", "10.0"),
            ("when", "obj", None),
            ("angle", "real", None),
        ],
        (("time", "when", "angle"),),
    ),
    (
        "RigidBody",
        "wm.RigidBody",
        [
            ("mass", "pos", "500.0"),
            ("inertia", "vec_pos", "(100.0, 100.0, 200.0)"),
            ("attachments", "seq", None),
            ("name", "name", None),
        ],
        (),
    ),
    (
        "RigidBody.disc",
        "wm.RigidBody.disc",
        [
            ("mass", "pos", "500.0"),
            ("radius", "pos", "3.0"),
            ("thickness", "nonneg", None),
            ("name", "name", None),
        ],
        (),
    ),
    (
        "RigidBody.disc_with_booms",
        "wm.RigidBody.disc_with_booms",
        [
            ("mass", "pos", "20.0"),
            ("radius", "pos", "0.5"),
            ("boom_mass", "nonneg", "1.0"),
            ("boom_length", "pos", "6.5"),
            ("n_booms", "int1", None),
        ],
        (),
    ),
    (
        "Simulation",
        "wm.Simulation",
        [
            ("model", "obj", DB),
            ("frame", "enum", None),
            ("solver", "obj_opt", None),
            ("samples_per_orbit", "int1", None),
            ("break_overloaded", "bool", None),
        ],
        (),
    ),
    (
        "Simulation.run",
        "wm.Simulation(dumbbell()).run",
        [("duration", "pos_strict", "60.0"), ("orbits", "pos_strict", None)],
        (("duration", "orbits"),),
    ),
    (
        "SolverSettings",
        "wm.SolverSettings",
        [
            ("method", "enum", None),
            ("step", "pos", None),
            ("output_interval", "pos", None),
            ("spectral_radius", "unit0", None),
            ("newton_relative_tolerance", "pos", None),
            ("newton_absolute_tolerance", "pos", None),
            ("threads", "int1", None),
            ("max_strain", "pos", None),
            ("thread_law", "enum", None),
            ("switch_iterations", "int1", None),
            ("jacobian_every_step", "bool", None),
            ("co_rotation_rate", "opt_real", None),
            ("co_rotation_axis", "vec", None),
            ("max_cut_steps", "int1", None),
        ],
        (),
    ),
    (
        "default_solver",
        "wm.default_solver",
        [
            ("highest_frequency", "nonneg", "1.0"),  # 0: a network without segments
            ("orbit_period", "pos", "5500.0"),
            ("frame", "enum", "'orbital'"),
            ("samples_per_orbit", "int1", None),
            ("eccentricity", "frac", None),
            ("coupling_frequency", "nonneg", None),
        ],
        (),
    ),
    (
        "Tether",
        "wm.Tether",
        [
            ("length", "pos", "2000.0"),
            ("axial_stiffness", "pos", "1e5"),
            ("mass_per_length", "nonneg", "1e-3"),
            ("n_segments", "int1", None),
            ("damping_ratio", "nonneg", None),
            ("material", "obj_opt", None),
            ("area", "opt_pos", None),
        ],
        (),
    ),
    (
        "Tether.from_material",
        "wm.Tether.from_material",
        [
            ("material", "obj", "wm.material('dyneema')"),
            ("length", "pos", "2000.0"),
            ("diameter", "pos", "1e-3"),
            ("area", "pos", None),
            ("n_segments", "int1", None),
            ("damping_ratio", "nonneg", None),
        ],
        (("diameter", "area"),),
    ),
    (
        "TetherSystem",
        "wm.TetherSystem",
        [
            ("orbit", "obj", "orbit()"),
            ("tether", "obj", "tether()"),
            ("end_a", "obj", "wm.PointMass(500.0, 'a')"),
            ("end_b", "obj", "wm.PointMass(500.0, 'b')"),
            ("attitude", "obj", None),
            ("releases", "seq", None),
            ("reel", "obj_opt", None),
        ],
        (),
    ),
    (
        "MMET",
        "wm.MMET",
        [
            ("orbit", "obj", "orbit()"),
            ("facility", "obj", "wm.RigidBody.disc(500.0, radius=3.0)"),
            ("tether", "obj", "tether(1000.0, 2, 'kevlar', 1.5e-3)"),
            ("payload_a", "obj_opt", "wm.PointMass(100.0, 'A')"),
            ("payload_b", "obj", "wm.PointMass(100.0, 'B')"),
            ("hub_radius", "pos", "3.0"),
            ("drive", "obj_opt", None),
            ("attitude", "obj", None),
            ("tether_b", "obj_opt", None),
            ("releases", "seq", None),
            ("reel", "obj_opt", None),
        ],
        (),
    ),
    ("material", "wm.material", [("name", "enum", "'dyneema'")], ()),
    ("motor", "wm.motor", [("name", "enum", "'re40'")], ()),
    (
        "Robot",
        "__import__('webmbs.model.robots').model.robots.Robot",
        [
            ("name", "ident", "'r'"),
            ("mass", "pos", "0.5"),
            ("path", "seq", "(0, 1)"),
            ("speed", "nonneg", "0.1"),
            ("start_time", "nonneg", None),
            ("stop_time", "pos_inf", None),
            ("acceleration", "pos_inf", None),
        ],
        (),
    ),
    (
        "square_web",
        "__import__('webmbs.web').web.square_web",
        [
            ("side", "pos", "10.0"),
            ("divisions", "int_strict", "4"),
            ("material", "obj", "'dyneema'"),
            ("thread_diameter", "per_thread", "1e-3"),
            ("diagonals", "bool", None),
            ("radials", "bool", None),
            ("hub_size", "opt_pos", None),
            ("corner_tethers", "bool", None),
            ("tie_diameter", "opt_pos", None),
        ],
        (),
    ),
    (
        "triangular_web",
        "__import__('webmbs.web').web.triangular_web",
        [
            ("side", "pos", "10.0"),
            ("divisions", "int_strict", "4"),
            ("material", "obj", "'dyneema'"),
            ("thread_diameter", "per_thread", "1e-3"),
            ("radials", "bool", None),
            ("corner_tethers", "bool", None),
            ("tie_diameter", "opt_pos", None),
        ],
        (),
    ),
    (
        "web_from_graph",
        "__import__('webmbs.web').web.web_from_graph",
        [
            ("positions", "points", GRAPH),
            ("threads", "pairs", PAIRS),
            ("thread_diameter", "per_thread", "1e-3"),
            ("thread_area", "per_thread", None),
            ("thread_modulus", "per_thread", "1e11"),
            ("thread_density", "per_thread0", "1000.0"),
            ("thread_strength", "nan_ok_thread", "3e9"),
            ("hub", "opt_int0", "0"),
            ("corners", "seq", None),
            ("node_names", "seq", None),
            ("thread_kind", "enum", None),
        ],
        (("thread_diameter", "thread_area"),),
    ),
    (
        "WebSystem",
        "__import__('webmbs.web').web.WebSystem",
        [
            ("orbit", "obj", "orbit(500e3)"),
            ("mesh", "obj", SW),
            ("spin_rate", "spin", "0.5"),
            ("corner_masses", "nonneg", None),
            ("hub_mass", "nonneg", None),
            ("hub", "obj_opt", None),
            ("normal", "vec", None),
            ("damping_ratio", "nonneg", None),
            ("pretension", "bool", None),
            ("hub_radius", "nonneg", None),
            ("motor", "obj_opt", None),
            ("boom_length", "nonneg", None),
        ],
        (),
    ),
    (
        "centrifugal_equilibrium",
        "__import__('webmbs.web').web.centrifugal_equilibrium",
        [
            ("mesh", "obj", SW),
            ("omega", "spin", "0.5"),
            ("tol", "pos", None),
            ("max_iterations", "int1", None),
        ],
        (),
    ),
]

CHECK = """
if hasattr(OBJ, "__dataclass_fields__"):
    for _name in OBJ.__dataclass_fields__:
        _v = getattr(OBJ, _name)
        check(not (isinstance(_v, float) and _v != _v), f"built with {_name} = nan")
"""


def _call(call: str, args: list, groups: tuple, name: str, value: str) -> str:
    dropped = {m for g in groups if name in g for m in g if m != name}
    parts = []
    for arg, _kind, base in args:
        if arg == name:
            parts.append(f"{arg}={value}")
        elif base is not None and arg not in dropped:
            parts.append(f"{arg}={base}")
    return f"OBJ = {call}({', '.join(parts)})\n" + CHECK


def systematic() -> list[Case]:
    """Every argument of every spec with every bad value."""
    out = []
    for family, call, args, groups in SPECS:
        for name, kind, _ in args:
            shape, ok = KINDS[kind]
            for label, value in zip(BAD, VALUES[shape], strict=True):
                out.append(
                    case(
                        f"constructors/{family}/{name}={label}",
                        _call(call, args, groups, name, value),
                        (name, *EXTRA.get(kind, ())),
                        allow=("accepted",) if label in ok else (),
                        family=f"constructors/{family}",
                        note=f"{family}({name}={value})",
                    )
                )
    return out


def _named(what: str, code: str, expect, allow=(), note: str = "") -> Case:
    return case(f"constructors/named/{what}", code, expect, allow=allow, family="named", note=note)


WFG = "from webmbs.web import web_from_graph\n"
WFG_ARGS = "thread_diameter=1e-3, thread_modulus=1e11, thread_density=1000.0, hub=0"
ROBOT = "from webmbs.model.robots import Robot\n"


def named() -> list[Case]:
    """The constructor cases the issue names, and a few more of the same kind."""
    return [*_named_web_graphs(), *_named_robots_and_solvers(), *_named_records()]


def _named_web_graphs() -> list[Case]:
    """web_from_graph with bad threads, positions, diameters, kinds, hub or cells."""
    g = f"web_from_graph({GRAPH}, {PAIRS}, {WFG_ARGS}"
    return [
        _named(
            "web_from_graph_string_strength",
            f"{WFG}{g}, thread_strength='strong')",
            "thread_strength",
            note="web_from_graph with a string strength",
        ),
        _named(
            "web_from_graph_string_strength_list",
            f"{WFG}{g}, thread_strength=['a', 'b'])",
            "thread_strength",
        ),
        _named(
            "web_from_graph_ragged_threads",
            f"{WFG}web_from_graph({GRAPH}, [(0, 1), (0, 2, 1)], {WFG_ARGS})",
            "threads",
            note="web_from_graph with ragged threads",
        ),
        _named(
            "web_from_graph_ragged_positions",
            f"{WFG}web_from_graph([(0.0, 0.0), (1.0, 0.0, 0.0), (0.0,)], {PAIRS}, {WFG_ARGS})",
            "positions",
        ),
        _named(
            "web_from_graph_float_threads",
            f"{WFG}web_from_graph({GRAPH}, [(0, 1.5), (0, 2)], {WFG_ARGS})",
            "threads",
        ),
        _named(
            "web_from_graph_thread_out_of_range",
            f"{WFG}web_from_graph({GRAPH}, [(0, 1), (0, 7)], {WFG_ARGS})",
            "thread",
        ),
        _named(
            "web_from_graph_string_diameter",
            f"{WFG}web_from_graph({GRAPH}, {PAIRS}, "
            "thread_diameter='thin', thread_modulus=1e11, thread_density=1000.0, hub=0)",
            "thread_diameter",
        ),
        _named(
            "web_from_graph_diameter_wrong_length",
            f"{WFG}web_from_graph({GRAPH}, {PAIRS}, "
            "thread_diameter=[1e-3] * 5, thread_modulus=1e11, thread_density=1000.0, hub=0)",
            "thread_diameter",
        ),
        _named(
            "web_from_graph_kind_list_wrong_length",
            f"{WFG}{g}, thread_kind=['mesh'] * 3)",
            "thread_kind",
        ),
        _named(
            "web_from_graph_hub_out_of_range",
            f"{WFG}web_from_graph({GRAPH}, {PAIRS}, "
            "thread_diameter=1e-3, thread_modulus=1e11, thread_density=1000.0, hub=9)",
            "hub",
        ),
        _named("web_from_graph_string_cells", f"{WFG}{g}, cells='abc')", "cells"),
    ]


def _named_robots_and_solvers() -> list[Case]:
    """Robots with bad paths or speeds; solver threads; releases."""
    return [
        _named(
            "robot_path_string_01",
            f"{ROBOT}Robot('r', 0.5, '01', 0.1)",
            "path",
            note="a robot path given as a string '01' (refuse: a sequence of node indices)",
        ),
        _named("robot_path_string_long", f"{ROBOT}Robot('r', 0.5, '0123', 0.1)", "path"),
        _named("robot_path_bytes", f"{ROBOT}Robot('r', 0.5, b'01', 0.1)", "path"),
        _named("robot_path_floats", f"{ROBOT}Robot('r', 0.5, (0.0, 1.5), 0.1)", "path"),
        _named(
            "robot_path_negative",
            f"{ROBOT}Robot('r', 0.5, (-1, 0), 0.1)",
            "path",
            allow=("accepted",),
        ),
        _named("robot_speed_nan", f"{ROBOT}Robot('r', 0.5, (0, 1), NAN)", "speed"),
        _named("robot_speed_inf", f"{ROBOT}Robot('r', 0.5, (0, 1), INF)", "speed"),
        _named(
            "solver_threads_1000",
            "s = wm.SolverSettings(threads=1000, step=0.01, output_interval=10.0)\n"
            "simulate(dumbbell(), 30.0, solver=s)",
            "threads",
            allow=("warning",),
            note="SolverSettings(threads=1000): more than the cores, refuse or clamp and warn",
        ),
        _named("solver_threads_bool", "wm.SolverSettings(threads=True)", "threads"),
        _named(
            "release_time_and_angle", "wm.Release('end_b', time=1.0, angle=0.0)", ("time", "angle")
        ),
        _named(
            "release_unknown_end",
            "simulate(dumbbell(releases=[wm.Release('end_c', time=1.0)]), 10.0)",
            ("end", "end_c"),
        ),
    ]


def _named_records() -> list[Case]:
    """Materials, motors, attitudes, tethers, orbits, profiles, reels, drives and webs."""
    return [
        _named("material_unknown", "wm.material('unobtainium')", "unobtainium"),
        _named("motor_unknown", "wm.motor('warp')", "warp"),
        _named("attitude_prestretch_string", "wm.Attitude(prestretch='no')", "prestretch"),
        _named(
            "tether_n_segments_float", "wm.Tether(2000.0, 1e5, 1e-3, n_segments=2.5)", "n_segments"
        ),
        _named("tether_n_segments_1e7", "tether(n=10**7)", "n_segments", allow=("accepted",)),
        _named("orbit_below_surface", "wm.Orbit.circular(altitude=-100e3)", "altitude"),
        _named("orbit_eccentricity_one", "wm.Orbit(7e6, 1.0, 0, 0, 0, 0)", "eccentricity"),
        _named(
            "orbit_perigee_inside_earth",
            "wm.Orbit(7e6, 0.5, 0, 0, 0, 0)",
            ("perigee", "eccentricity", "semi_major_axis"),
        ),
        _named("quintic_end_before_start", "wm.QuinticLength(100.0, 1000.0, 50.0, 10.0)", "t_end"),
        _named(
            "reel_profile_mismatch",
            "wm.Reel(500.0, profile=wm.ConstantRate(1000.0, 1.0))",
            "initial_length",
        ),
        _named(
            "reel_more_than_cable",
            "dumbbell(reel=wm.Reel(5000.0, profile=wm.ConstantRate(5000.0, 1.0)))",
            ("initial_length", "length"),
        ),
        _named(
            "motordrive_off_before_on",
            "wm.MotorDrive(wm.ConstantTorque(1.0), 1.0, on_time=5.0, off_time=1.0)",
            "off_time",
        ),
        _named(
            "websystem_corner_masses_wrong_count",
            "from webmbs.web import WebSystem\nWebSystem(orbit(500e3), mesh(), 0.5, "
            "corner_masses=(1.0, 2.0))",
            "corner_masses",
        ),
        _named("square_web_hub_size_bad", "mesh(hub_size=3.3)", "hub_size"),
        _named(
            "square_web_divisions_1e4",
            "mesh(10.0, 10**4)",
            "divisions",
            note="square_web(10, 10**4): estimate memory first",
        ),
        _named(
            "triangular_web_divisions_1e5",
            "from webmbs.web import triangular_web\n"
            "triangular_web(10.0, 10**5, material='dyneema', thread_diameter=1e-3)",
            "divisions",
        ),
    ]


def cases() -> list[Case]:
    return systematic() + named()
