"""CLI cases: ``webmbs run/export/info/demo/validate/bench`` with bad arguments and faulty
model scripts (exit 2, one ``webmbs: error:`` line naming the fault), and Ctrl-C / SIGTERM
during a run (status ``interrupted``, exit 130)."""

from __future__ import annotations

from edge_cases import Case, case

RUN = "cli('run', FIX / '{model}', '--no-progress', '--no-exports', '--out', TMP / 'o', {args})"
OK = "ok_model.py"

#: name: (model script, extra arguments, words)
RUNS = {
    "script_import_error": ("bad_import.py", "", ("no_such_module_xyz",)),
    "script_raises_in_build": ("raises_in_build.py", "", ("boom in build",)),
    "script_raises_at_import": ("raises_at_import.py", "", ("fails at import",)),
    "script_no_build": ("no_build.py", "", ("build",)),
    "script_syntax_error": ("syntax_error.py", "", ("syntax_error.py", "SyntaxError")),
    "script_no_parameters": ("no_parameters.py", "", ("PARAMETERS",)),
    "script_build_returns_none": ("build_returns_none.py", "", ("build",)),
    "script_missing": ("nope.py", "", ("nope.py",)),
    "script_is_directory": (".", "", ("model", "fixtures")),
    "script_is_npz": ("base.npz", "", ("base.npz",)),
    "param_duplicated": (OK, "'--param', 'psi0=0.1', '--param', 'psi0=0.2'", ("psi0",)),
    "param_length_1e9": (OK, "'--param', 'length=1e9'", ("length",)),
    "param_length_negative": (OK, "'--param', 'length=-5'", ("length",)),
    "param_length_nan": (OK, "'--param', 'length=nan'", ("length",)),
    "param_length_inf": (OK, "'--param', 'length=inf'", ("length",)),
    "param_unknown": (OK, "'--param', 'lenght=5'", ("lenght",)),
    "param_int_text": (OK, "'--param', 'n_segments=two'", ("n_segments",)),
    "param_int_zero": (OK, "'--param', 'n_segments=0'", ("n_segments",)),
    "param_int_float": (OK, "'--param', 'n_segments=2.5'", ("n_segments",)),
    "param_int_1e7": (OK, "'--param', 'n_segments=10000000'", ("n_segments",)),
    "param_psi_nan": (OK, "'--param', 'psi0=nan'", ("psi0", "psi")),
    "param_mass_zero": (OK, "'--param', 'mass_b=0'", ("mass_b", "mass")),
    "param_material_unknown": (OK, "'--param', 'material=unobtainium'", ("unobtainium",)),
    "param_no_equals": (OK, "'--param', 'length'", ("param", "length")),
    "param_empty_name": (OK, "'--param', '=5'", ("param",)),
    "orbits_negative": (OK, "'--orbits', '-1'", ("orbits",)),
    "orbits_zero": (OK, "'--orbits', '0'", ("orbits",)),
    "orbits_nan": (OK, "'--orbits', 'nan'", ("orbits",)),
    "orbits_inf": (OK, "'--orbits', 'inf'", ("orbits",)),
    "orbits_text": (OK, "'--orbits', 'many'", ("orbits",)),
    "orbits_1e9": (OK, "'--orbits', '1e9'", ("orbits", "duration", "output_interval")),
    "t_end_negative": (OK, "'--t-end', '-5'", ("t-end", "t_end", "duration")),
    "t_end_nan": (OK, "'--t-end', 'nan'", ("t-end", "t_end", "duration")),
    "t_end_1e12": (OK, "'--t-end', '1e12'", ("t-end", "t_end", "duration", "output_interval")),
    "orbits_and_t_end": (OK, "'--orbits', '1', '--t-end', '5'", ("orbits", "t-end")),
    "every_zero": (OK, "'--t-end', '30', '--every', '0'", ("every",)),
    "every_negative": (OK, "'--t-end', '30', '--every', '-2'", ("every",)),
}

BASE = "FIX / 'base.npz'"
EXPORTS = {
    "png_out_txt": ("'--format', 'png', '--out', TMP / 'x.txt'", ("x.txt", "out", "png")),
    "glb_out_txt": ("'--format', 'glb', '--out', TMP / 'x.txt'", ("x.txt", "out", "glb")),
    "ply_out_txt": ("'--format', 'ply', '--out', TMP / 'x.txt'", ("x.txt", "out", "ply")),
    "gif_out_png": ("'--format', 'gif', '--out', TMP / 'x.png'", ("x.png", "out", "gif")),
    "format_unknown": ("'--format', 'obj'", ("format", "obj")),
    "frame_huge": ("'--format', 'ply', '--frame', '1000000', '--out', TMP / 'x.ply'", ("frame",)),
    "frame_negative_huge": (
        "'--format', 'ply', '--frame', '-1000', '--out', TMP / 'x.ply'",
        ("frame",),
    ),
    "frame_text": ("'--format', 'ply', '--frame', 'last'", ("frame",)),
    "every_zero": ("'--format', 'pvd', '--every', '0', '--out', TMP / 'v'", ("every",)),
    "every_negative": ("'--format', 'pvd', '--every', '-1', '--out', TMP / 'v'", ("every",)),
    "max_frames_zero": (
        "'--format', 'gif', '--max-frames', '0', '--out', TMP / 'x.gif'",
        ("max-frames", "max_frames"),
    ),
    "max_frames_negative": (
        "'--format', 'gif', '--max-frames', '-3', '--out', TMP / 'x.gif'",
        ("max-frames", "max_frames"),
    ),
    "coordinates_unknown": ("'--format', 'ply', '--coordinates', 'polar'", ("coordinates",)),
    "format_missing": ("", ("format",)),
}
OTHER = {
    "info_missing_file": ("cli('info', TMP / 'none.npz')", ("none.npz",)),
    "info_no_argument": ("cli('info')", ("result",)),
    "unknown_command": ("cli('simulate')", ("simulate", "choice")),
    "validate_unknown_k": (
        "cli('validate', '-k', 'zzz_no_such_case', '--out', TMP / 'v')",
        ("zzz_no_such_case",),
    ),
    "bench_unknown_k": ("cli('bench', '-k', 'zzz_no_such_case')", ("zzz_no_such_case",)),
    "bench_repeat_zero": ("cli('bench', '--repeat', '0', '-k', 'zzz')", ("repeat",)),
    "demo_unknown_option": ("cli('demo', '--fast')", ("--fast",)),
}
INTERRUPT = """
r = cli('run', FIX / 'slow_model.py', '--no-progress', '--no-exports', '--out', TMP / 'o',
        signal_after=6.0, sig=signal.{sig})
check(r.rc == 130, f"exit {{r.rc}} after {sig} (want 130): {{r.err.strip()[-200:]}}")
files = list((TMP / 'o').glob('*.npz'))
check(files, "nothing saved after {sig}")
st = wm.Results.load(files[0]).status
check(st.startswith('interrupted'), f"saved with status {{st!r}}, want 'interrupted'")
lines = [x for x in r.err.strip().splitlines() if x.strip()]
check(len(lines) <= 2, f"{{len(lines)}} lines on stderr after {sig}")
clean("exit 130, results saved with status interrupted")
"""


def cases() -> list[Case]:
    out = []
    for name, (model, args, words) in RUNS.items():
        code = RUN.format(model=model, args=args or "'--t-end', '30'")
        out.append(case(f"cli/run/{name}", code, words, family="cli/run"))
    for name, (args, words) in EXPORTS.items():
        code = f"cli('export', {BASE}{', ' + args if args else ''})"
        out.append(case(f"cli/export/{name}", code, words, family="cli/export"))
    for name, (code, words) in OTHER.items():
        out.append(case(f"cli/other/{name}", code, words, family="cli/other"))
    for sig in ("SIGINT", "SIGTERM"):
        code = "import signal\n" + INTERRUPT.format(sig=sig)
        out.append(
            case(
                f"cli/interrupt/{sig.lower()}",
                code,
                ("interrupted",),
                note="Ctrl-C or SIGTERM during webmbs run",
            )
        )
    return out
