"""Runtime cases: faults during a run (issue sections 1 and 2): events across frames,
accuracy guards, degenerate equilibria, user callbacks that return NaN or raise, divergence
between samples, runs that cannot proceed, memory."""

from __future__ import annotations

from edge_cases import Case, case

SPIN = (
    "def model():\n"
    "    return dumbbell(length=20*km, n=2, psi=-60*deg, psi_rate=0.01, mass_a=1000.0,\n"
    "                    mass_b=200.0, diameter=2e-3, releases=[wm.Release('end_b', angle={a})])\n"
)
FRAMES = {
    "orbital": "frame='orbital'",
    "hill": "frame='hill'",
    "corotating": "frame='orbital', solver=wm.SolverSettings(method='GeneralizedAlpha', "
    "step=0.5, output_interval=5.0, co_rotation_rate=0.01)",
}
RELEASE = """
ref = release_outcome(simulate(model(), 300.0, frame="inertial"))
got = release_outcome(simulate(model(), 300.0, {frame}))
check(abs(ref[1] - {a}) < 0.02, f"inertial release at psi = {{ref[1]:.4f}} rad, asked {a}")
check(abs(got[1] - ref[1]) < 0.012, f"release psi {{got[1]:.4f}} rad vs {{ref[1]:.4f}} inertial")
check(abs(got[2] - ref[2]) < 1e-3 * ref[2], f"apogee {{got[2]:.0f}} m vs {{ref[2]:.0f}} m")
"""


def frames() -> list[Case]:
    """The same spinning release in every frame: same psi, same apogee."""
    out = []
    for a_name, a in (("0", "0.0"), ("30deg", "30*deg"), ("m30deg", "-30*deg")):
        for f_name, frame in FRAMES.items():
            code = SPIN.format(a=a) + RELEASE.format(frame=frame, a=a)
            out.append(
                case(
                    f"runtime/release_angle/{f_name}_{a_name}",
                    code,
                    ("release", "frame"),
                    allow=("accepted",),
                    note="Release angle in non-inertial frames",
                )
            )
    return out


CROSS_FRAME = [
    (
        "positions_orbital",
        """
s = wm.SolverSettings(method="RK44", step=0.02, output_interval=30.0)
a = simulate(dumbbell(), 300.0, frame="inertial", solver=s)
b = simulate(dumbbell(), 300.0, frame="orbital", solver=s)
n = min(len(a.time), len(b.time))
check(np.allclose(a.time[:n], b.time[:n]), "sample times differ")
d = np.max(np.abs(a["position"].values[:n] - b["position"].values[:n]))
check(d < 1.0, f"inertial positions differ by {d:.3g} m between frames")
""",
    ),
    (
        "positions_hill",
        """
s = wm.SolverSettings(method="RK44", step=0.02, output_interval=30.0)
a = simulate(dumbbell(), 300.0, frame="orbital", solver=s)
b = simulate(dumbbell(), 300.0, frame="hill", solver=s)
n = min(len(a.time), len(b.time))
d = np.max(np.abs(a["relative_position"].values[:n] - b["relative_position"].values[:n]))
check(d < 1.0, f"relative positions differ by {d:.3g} m between orbital and Hill")
""",
    ),
    (
        "psi_hill",
        """
a = simulate(dumbbell(), 300.0, frame="orbital")
b = simulate(dumbbell(), 300.0, frame="hill")
check(angle_error(a["psi"](b.time), b["psi"].values) < 1e-3, "psi differs across frames")
""",
    ),
    (
        "mmet_release_orbital",
        """
def model():
    return mmet(releases=[wm.Release("payload_b", angle=0.0)], psi_rate=0.05)
ref = simulate(model(), 150.0, frame="inertial")
got = simulate(model(), 150.0, frame="orbital")
tr, tg = (min(r.metadata["cut_times_s"].values()) for r in (ref, got))
check(abs(tr - tg) < 1.0, f"MMET release at {tg:.2f} s (orbital) vs {tr:.2f} s (inertial)")
""",
    ),
    (
        "web_stability_inertial",
        """
from webmbs.web.stability import web_stability
w = web()
runs = [simulate(w, 0.1 * w.spin_period, frame=f, solver=w.solver(f))
        for f in ("orbital", "inertial")]
v = [web_stability(r, w.network().masses, w.mesh.hub) for r in runs]
a, b = (float(np.max(x.com_offset_in_plane)) for x in v)
check(abs(a - b) < 1e-3 + 0.05 * max(a, b), f"CoM offset {a:.3g} m (orbital) vs {b:.3g} m")
check(v[0].stable == v[1].stable, "the verdict differs between frames")
""",
    ),
]


def accuracy() -> list[Case]:
    """Steps too coarse for what the run samples: refuse naming 'step', or warn."""
    ga = """
m = dumbbell(length=2*km, n=2, psi=10*deg)
s = wm.SolverSettings(method="{method}", step={step}, output_interval={oi})
res = simulate(m, orbits={orbits}, solver=s)
if not warned(res):
    ref = wm.Simulation(m).run(orbits={orbits})
    err = angle_error(res["psi"].values, ref["psi"](res.time))
    check(err < 1 * deg, f"psi off by {{err / deg:.1f}} deg at step {step} s, no warning")
"""
    out = []
    for name, method, step, oi in (
        ("genalpha_500s", "GeneralizedAlpha", 500.0, 500.0),
        ("genalpha_1000s", "GeneralizedAlpha", 1000.0, 1000.0),
        ("genalpha_200s", "GeneralizedAlpha", 200.0, 400.0),
        ("genalpha_2000s", "GeneralizedAlpha", 2000.0, 2000.0),
    ):
        code = ga.format(method=method, step=step, oi=oi, orbits=3)
        out.append(
            case(
                f"runtime/accuracy/{name}",
                code,
                "step",
                allow=("warning", "accepted"),
                note="generalised-alpha 500 s step on a 2 km dumbbell librating 10 deg",
            )
        )
    rk = """
s = wm.SolverSettings(method="RK44", step={step}, output_interval={oi})
try:
    res = simulate(dumbbell(), {duration}, solver=s)
except wm.SimulationError as e:
    p = partial_of(e)
    check(isinstance(e, wm.DivergenceError), f"stopped, not flagged as divergence: {{e}}")
    check(p is not None and p.time[-1] > 0, "only the t = 0 sample kept")
    raise
check(np.isfinite(res["tension"].values).all(), "non-finite tension in a complete run")
check(np.nanmax(res["strain"].values) < 0.5, "strain beyond 50 % in a complete run")
"""
    for name, step, oi in (
        ("rk44_50s", 50.0, 3000.0),
        ("rk44_5s", 5.0, 3000.0),
        ("rk44_500s", 500.0, 5000.0),
        ("rk44_1s_oi_1e4", 1.0, 1e4),
    ):
        out.append(
            case(
                f"runtime/accuracy/{name}",
                rk.format(step=step, oi=oi, duration=6000.0),
                ("step", "diverg"),
                note="RK44 huge step, samples far apart",
            )
        )
    out.append(
        case(
            "runtime/accuracy/output_interval_below_step",
            "s = wm.SolverSettings(method='GeneralizedAlpha', step=10.0, "
            "output_interval=1.0)\nsimulate(dumbbell(), 600.0, solver=s)",
            ("output_interval", "step"),
            allow=("warning", "accepted"),
        )
    )
    return out


WEB_SPIN = """
w = web(spin={rate})
res = simulate(w, 0.2 * w.spin_period, solver=w.solver("orbital"))
check((res["tension"].values > 0).any(), "a complete run with zero tensions")
check(np.isfinite(res["segment_rate"].values).all(), "NaN segment_rate in a complete run")
sf = series(res, "safety_factor")
check(sf is None or np.isfinite(sf).any(), "NaN safety_factor in a complete run")
"""

EQ = """
from webmbs.web import centrifugal_equilibrium
eq = centrifugal_equilibrium(mesh(), {rate})
span = float(np.ptp(np.asarray(eq.positions)[:, 0]))
check(span > 1.0, f"the equilibrium collapsed to the hub (span {{span:.3g}} m)")
check(np.isfinite(eq.tensions).all() and (eq.tensions > 0).any(), "no taut threads")
"""


def degenerate() -> list[Case]:
    """A web spun faster than its threads can carry: no taut equilibrium."""
    out = [
        case(
            f"runtime/web_spin/{name}",
            WEB_SPIN.format(rate=rate),
            ("spin", "equilibrium"),
            note="web spun at 1e3 rad/s",
        )
        for name, rate in (("1e3", "1e3"), ("1e4", "1e4"), ("3e2", "3e2"))
    ]
    out += [
        case(
            f"runtime/web_equilibrium/{name}",
            EQ.format(rate=rate),
            ("omega", "spin"),
            allow=("accepted",),
            note="centrifugal_equilibrium converging onto the hub",
        )
        for name, rate in (("1e3", "1e3"), ("1e4", "1e4"))
    ]
    return out


def _cb(name: str, code: str, expect, kind: str | None = None, **kw) -> Case:
    """A user callback fault: a SimulationError naming the callback, chained, partial."""
    tail = (
        f"    chained(e, {kind})\n"
        if kind
        else "    check(partial_of(e) is not None, 'no partial results')\n"
    )
    wrapped = f"try:\n{code}except wm.SimulationError as e:\n{tail}    raise\n"
    return case(f"runtime/callback/{name}", wrapped, expect, note="user callback NaN/raise", **kw)


REEL = "    reel = wm.Reel(1000.0, profile=wm.LengthFunction({f}))\n"
DEPLOY = (
    "    res = simulate(dumbbell(length=20*km, n=4, reel=reel, mass_a=200.0, mass_b=20.0, "
    "diameter=0.5e-3, damping=0.1), 60.0)\n"
)
DRUM = (
    "    reel = wm.Reel(200.0, drum=wm.ReelDrum(0.02, 0.1, {law}), initial_rate=3.0, "
    "min_length=200.0)\n"
)
LAW = "    class Law:\n        def force(self, t, length, rate, tension):\n            {body}\n"
SRC = (
    "    class Src:\n        calls = 0\n        def torque(self, speed):\n"
    "            Src.calls += 1\n            {body}\n            return 1.0 + 0.0 * speed\n"
)
MOTOR = (
    "    res = simulate(mmet(wm.MotorDrive({src}, counter_inertia=500.0, "
    "update_interval=0.0)), 20.0, frame='inertial')\n"
)


def callbacks() -> list[Case]:
    """User callbacks that fail at run time: each names its callback."""
    return [*_callbacks_of_events(), *_callbacks_of_laws()]


def _callbacks_of_events() -> list[Case]:
    """Release conditions and length profiles that give NaN, raise or return an array."""
    nan_f = "lambda t: np.where(np.asarray(t) < 30.0, 1000.0 + 0.5 * np.asarray(t), np.nan)"
    raise_f = "lambda t: 1000.0 + 0.5 * np.asarray(t) + (1 / 0 if np.max(t) > 30.0 else 0.0)"
    words_len = ("length_function", "profile", "LengthFunction")
    cond = "    res = simulate(dumbbell(releases=[wm.Release('end_b', when={w})]), 60.0)\n"
    nan_cond = cond.format(w="lambda t, *a: float('nan')") + (
        "    check(not res.metadata['cut_times_s'], "
        "f\"a NaN condition fired: {res.metadata['cut_times_s']}\")\n"
    )
    return [
        _cb("release_when_nan", nan_cond, ("when", "condition", "release")),
        _cb(
            "release_when_raises",
            cond.format(w="lambda *a: (1 / 0) if when_time(*a) > 20.0 else False"),
            ("when", "condition", "release"),
            "ZeroDivisionError",
        ),
        _cb(
            "release_when_returns_array",
            cond.format(w="lambda t, *a: np.array([True, False])"),
            ("when", "condition", "release"),
        ),
        _cb("length_profile_nan", REEL.format(f=nan_f) + DEPLOY, words_len),
        _cb(
            "length_profile_raises", REEL.format(f=raise_f) + DEPLOY, words_len, "ZeroDivisionError"
        ),
        _cb(
            "length_rate_raises",
            REEL.format(f="lambda t: 1000.0 + 0.5 * np.asarray(t), rate_function=lambda t: 1 / 0")
            + DEPLOY,
            ("rate_function", "profile", "LengthFunction"),
            "ZeroDivisionError",
        ),
    ]


def _callbacks_of_laws() -> list[Case]:
    """Drum laws, tension commands, motor sources, shadows and progress callbacks that fail."""
    words_law = ("law", "force", "drum")
    words_src = ("torque", "motor", "source")
    return [
        _cb(
            "drum_law_nan",
            LAW.format(body="return float('nan') if t > 10.0 else 0.4 * rate")
            + DRUM.format(law="Law()")
            + DEPLOY,
            words_law,
        ),
        _cb(
            "drum_law_raises",
            LAW.format(body="return 1 / 0 if t > 10.0 else 0.4 * rate")
            + DRUM.format(law="Law()")
            + DEPLOY,
            words_law,
            "ZeroDivisionError",
        ),
        _cb(
            "drum_law_string",
            LAW.format(body="return 'brake'") + DRUM.format(law="Law()") + DEPLOY,
            words_law,
        ),
        _cb(
            "tension_command_raises",
            DRUM.format(law="wm.TensionCommand(lambda t: 1 / 0 if t > 5.0 else 5.0)") + DEPLOY,
            ("tension", "law"),
            "ZeroDivisionError",
        ),
        _cb(
            "tension_command_nan",
            DRUM.format(law="wm.TensionCommand(lambda t: float('nan') if t > 5.0 else 5.0)")
            + DEPLOY,
            ("tension", "law"),
        ),
        _cb(
            "motor_torque_nan",
            SRC.format(body="if Src.calls > 5: return float('nan')") + MOTOR.format(src="Src()"),
            words_src,
        ),
        _cb(
            "motor_torque_raises",
            SRC.format(body="if Src.calls > 5: raise ValueError('x')") + MOTOR.format(src="Src()"),
            words_src,
            "ValueError",
        ),
        _cb(
            "eclipse_shadow_raises",
            "    class Sh:\n        def shadow(self, t, r):\n"
            "            return 1 / 0 if np.max(t) > 5.0 else False\n"
            + MOTOR.format(src="wm.ConstantTorque(1.0), eclipse=Sh()"),
            ("eclipse", "shadow"),
            "ZeroDivisionError",
        ),
        _cb(
            "progress_raises",
            "    wm.Simulation(dumbbell()).run(60.0, progress=lambda t, d: 1 / 0)\n",
            ("progress",),
            "ZeroDivisionError",
        ),
    ]


_DB = "simulate(dumbbell({kw}), {dur})"
# name, code, the words its error names, the other outcomes allowed, a timeout [s] (None: default)
_LIMITS = [
    ("psi_rate_100", _DB.format(kw="psi_rate=100.0", dur="10.0"), "psi_rate", (), None),
    ("psi_rate_1e3", _DB.format(kw="psi_rate=1e3", dur="10.0"), "psi_rate", (), None),
    ("psi_rate_1e6", _DB.format(kw="psi_rate=1e6", dur="10.0"), "psi_rate", (), None),
    (
        "run_1e12",
        "wm.Simulation(dumbbell()).run(1e12)",
        ("duration", "output_interval"),
        (),
        None,
    ),
    (
        "run_orbits_1e9",
        "wm.Simulation(dumbbell()).run(orbits=1e9)",
        ("orbits", "duration", "output_interval"),
        (),
        None,
    ),
    ("n_segments_1e7", _DB.format(kw="n=10**7", dur="60.0"), "n_segments", (), None),
    ("n_segments_1e6", _DB.format(kw="n=10**6", dur="60.0"), "n_segments", (), None),
    (
        "n_segments_1e4_default_solver",
        _DB.format(kw="length=20*km, n=10**4", dur="5600.0"),
        ("n_segments", "step", "solver", "output_interval"),
        ("accepted",),
        90.0,
    ),
    (
        "release_time_1e9",
        "simulate(dumbbell(releases=[wm.Release('end_b', time=1e9)]), 60.0)",
        "time",
        ("warning",),
        None,
    ),
    (
        "release_time_past_end",
        "simulate(dumbbell(releases=[wm.Release('end_b', time=61.0)]), 60.0)",
        "time",
        ("warning",),
        None,
    ),
    (
        "tether_below_surface",
        _DB.format(kw="length=1500*km, psi=0.0, n=2", dur="60.0"),
        ("surface", "length", "altitude", "radius"),
        (),
        None,
    ),
    (
        "hill_eccentric",
        "m = wm.TetherSystem(wm.Orbit(7e6, 0.3, 0, 0, 0, 0), tether(), wm.PointMass(500.0), "
        "wm.PointMass(500.0, 'b'))\nsimulate(m, 60.0, frame='hill')",
        ("hill", "eccentric"),
        (),
        None,
    ),
    (
        "co_rotation_rigid",
        "simulate(mmet(), 10.0, solver=wm.SolverSettings(method='GeneralizedAlpha', step=0.01, "
        "output_interval=1.0, co_rotation_rate=0.05))",
        ("co_rotat", "rigid"),
        (),
        None,
    ),
    (
        "co_rotation_rate_1e6",
        "simulate(dumbbell(), 10.0, solver=wm.SolverSettings(method='GeneralizedAlpha', "
        "step=0.5, output_interval=5.0, co_rotation_rate=1e6))",
        "co_rotation_rate",
        ("warning",),
        None,
    ),
    (
        "profile_below_min_length",
        "reel = wm.Reel(1000.0, profile=wm.ConstantRate(1000.0, -100.0), min_length=500.0)\n"
        "res = simulate(dumbbell(length=20*km, n=4, reel=reel, mass_a=200.0, mass_b=20.0, "
        "diameter=0.5e-3), 60.0)",
        ("min_length", "length"),
        (),
        None,
    ),
]


def limits() -> list[Case]:
    """Sizes and rates a run cannot take: refuse with the knob's name, within seconds."""
    spec = _LIMITS
    return [
        case(
            f"runtime/limits/{name}",
            code,
            expect,
            allow=allow,
            timeout=t,
            note="sizes and rates a run cannot take",
        )
        for name, code, expect, allow, t in spec
    ]


PRESTRETCH = """
att = wm.Attitude(psi_rate={rate}, prestretch=False)
m = wm.TetherSystem(orbit(), wm.Tether(2000.0, 1e5, 1e-3, n_segments=2), wm.PointMass(500.0),
                   wm.PointMass(500.0, "b"), attitude=att)
s = wm.SolverSettings(method="RK44", step=0.002, output_interval=0.05)
res = simulate(m, 10.0, solver=s)
if not warned(res):
    strain = np.nanmax(res["strain"].values)
    check(strain < 0.5, f"segments at {{1 + strain:.2f}} times their rest length, no warning")
"""

ROBOT = """
from webmbs.model.robots import Robot, with_robots
from webmbs.web import graph_route
w = web()
r = Robot("r", 0.5, {path}, speed={speed})
res = simulate(with_robots(w, [r]), 0.05 * w.spin_period, solver=w.solver("orbital", slack=True))
"""


def stretch_and_robots() -> list[Case]:
    out = [
        case(
            f"runtime/prestretch_false/psi_rate_{name}",
            PRESTRETCH.format(rate=rate),
            ("psi_rate", "strain", "stretch", "prestretch"),
            allow=("warning", "accepted"),
            note="prestretch=False at psi_rate=1",
        )
        for name, rate in (("1", "1.0"), ("0.3", "0.3"), ("0.1", "0.1"))
    ]
    path = "graph_route(w.mesh, w.mesh.hub, w.mesh.corners[0])"
    for name, speed in (("1e3", "1e3"), ("1e5", "1e5"), ("1e2", "1e2")):
        out.append(
            case(
                f"runtime/robot/speed_{name}",
                ROBOT.format(path=path, speed=speed),
                "speed",
                allow=("warning",),
                note="fast robot speeds",
            )
        )
    out.append(
        case("runtime/robot/path_not_joined", ROBOT.format(path="(0, 24)", speed="0.1"), "path")
    )
    out.append(
        case("runtime/robot/path_out_of_range", ROBOT.format(path="(0, 999)", speed="0.1"), "path")
    )
    out.append(
        case(
            "runtime/robot/path_string_01",
            ROBOT.format(path="'01'", speed="0.1"),
            "path",
            note="robot path '01'",
        )
    )
    return out


def cases() -> list[Case]:
    cross = [
        case(f"runtime/frames/{n}", c, ("frame",), allow=("accepted",)) for n, c in CROSS_FRAME
    ]
    return (
        frames() + cross + accuracy() + degenerate() + callbacks() + limits() + stretch_and_robots()
    )
