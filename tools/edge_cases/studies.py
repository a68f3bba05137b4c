"""Study cases: bad study specs for ``webmbs study`` (checked before the cluster starts,
exit 2 naming the key), ``--scheduler`` with ``--workers``, and designs too large to build
(a 10^9-case design, ``n = 1000000000``) through the Python API."""

from __future__ import annotations

from edge_cases import Case, case

CASE = 'case = "cases_module.py:square"\n'
WEB = 'case = "webmbs.studies.cases:web_stability_case"\n'
DESIGN = '[design]\nkind = "grid"\npoints = 2\n'
PARAM = '[parameters.x]\nunit = "m"\nlow = 1.0\nhigh = 2.0\n'
WEB_PARAMS = (
    '[design]\nkind = "monte_carlo"\nn = 2\nseed = 1\n'
    '[parameters.web_mass]\nunit = "kg"\nlow = 0.5\nhigh = 1.0\n'
    '[parameters.robot_mass]\nunit = "kg"\nvalues = [0.0]\n'
    '[parameters.spin_rate]\nunit = "rad/s"\nvalues = [0.5]\n'
    '[parameters.satellite_mass]\nunit = "kg"\nvalues = [1.0]\n'
)
RUN = (
    "write('s.toml', {spec!r})\n"
    "(TMP / 'cases_module.py').write_text((FIX / 'cases_module.py').read_text())\n"
    "cli('study', TMP / 's.toml', '--no-progress', '--out', TMP / 'out', {args})\n"
)

#: name: (spec text, extra CLI arguments, words)
SPECS = {
    "n_1e9": (
        CASE + '[design]\nkind = "monte_carlo"\nn = 1000000000\nseed = 1\n' + PARAM,
        "",
        ("design.n", "n"),
    ),
    "n_string": (
        CASE + '[design]\nkind = "monte_carlo"\nn = "40"\nseed = 1\n' + PARAM,
        "",
        ("design.n",),
    ),
    "n_zero": (
        CASE + '[design]\nkind = "monte_carlo"\nn = 0\nseed = 1\n' + PARAM,
        "",
        ("design.n",),
    ),
    "n_negative": (
        CASE + '[design]\nkind = "latin_hypercube"\nn = -4\nseed = 1\n' + PARAM,
        "",
        ("design.n",),
    ),
    "n_float": (
        CASE + '[design]\nkind = "monte_carlo"\nn = 1.5\nseed = 1\n' + PARAM,
        "",
        ("design.n",),
    ),
    "n_bool": (
        CASE + '[design]\nkind = "monte_carlo"\nn = true\nseed = 1\n' + PARAM,
        "",
        ("design.n",),
    ),
    "grid_points_1e9": (
        CASE + '[design]\nkind = "grid"\npoints = 1000000000\n' + PARAM,
        "",
        ("points",),
    ),
    "grid_1e9_cases": (
        CASE
        + '[design]\nkind = "grid"\npoints = 1000\n'
        + PARAM
        + '[parameters.y0]\nunit = "m"\nlow = 1.0\nhigh = 2.0\n'
        + '[parameters.z0]\nunit = "m"\nlow = 1.0\nhigh = 2.0\n',
        "",
        ("points", "cases", "design"),
    ),
    "kind_unknown": (CASE + '[design]\nkind = "sobol"\nn = 4\n' + PARAM, "", ("kind",)),
    "key_typo": (CASE + DESIGN.replace("[design]", "[desing]") + PARAM, "", ("desing",)),
    "case_missing": (DESIGN + PARAM, "", ("case",)),
    "case_module_missing": (
        'case = "no_such_mod_q:f"\n' + DESIGN + PARAM,
        "",
        ("no_such_mod_q", "case"),
    ),
    "case_function_missing": ('case = "cases_module.py:nope"\n' + DESIGN + PARAM, "", ("nope",)),
    "case_not_callable": ('case = "math:pi"\n' + DESIGN + PARAM, "", ("case", "pi")),
    "low_above_high": (
        CASE + DESIGN + '[parameters.x]\nunit = "m"\nlow = 2.0\nhigh = 1.0\n',
        "",
        ("low", "high"),
    ),
    "low_nan": (
        CASE + DESIGN + '[parameters.x]\nunit = "m"\nlow = nan\nhigh = 1.0\n',
        "",
        ("low",),
    ),
    "high_inf": (
        CASE + DESIGN + '[parameters.x]\nunit = "m"\nlow = 1.0\nhigh = inf\n',
        "",
        ("high",),
    ),
    "log_negative_low": (
        CASE + DESIGN + '[parameters.x]\nunit = "m"\nlow = -1.0\nhigh = 1.0\nlog = true\n',
        "",
        ("low", "log"),
    ),
    "unit_missing": (CASE + DESIGN + "[parameters.x]\nlow = 1.0\nhigh = 2.0\n", "", ("unit",)),
    "values_empty": (CASE + DESIGN + '[parameters.x]\nunit = "m"\nvalues = []\n', "", ("values",)),
    "values_and_range": (
        CASE + DESIGN + '[parameters.x]\nunit = "m"\nvalues = [1.0]\nlow = 1.0\nhigh = 2.0\n',
        "",
        ("values", "low"),
    ),
    "parameter_not_taken": (CASE + DESIGN + PARAM.replace(".x]", ".q]"), "", ("q",)),
    "no_parameters": (CASE + DESIGN, "", ("parameters",)),
    "seed_string": (
        CASE + '[design]\nkind = "monte_carlo"\nn = 2\nseed = "x"\n' + PARAM,
        "",
        ("seed",),
    ),
    "invalid_toml": ("case = = 3\n", "", ("toml",)),
    "maps_unknown_pair": (
        CASE + DESIGN + PARAM + '[maps]\npairs = [["x", "w"]]\n',
        "",
        ("pairs", "w"),
    ),
    "maps_unknown_metric": (
        CASE + DESIGN + PARAM + '[maps]\nmetric = "zzz"\n',
        "",
        ("metric", "zzz"),
    ),
    "quick_bad_n": (CASE + DESIGN + PARAM + '[quick]\nn = "four"\n', "", ("quick",)),
    "fixed_unknown_key": (CASE + DESIGN + PARAM + "[fixed]\nzzz = 1\n", "", ("zzz",)),
    "fixed_divisions_negative": (
        WEB + WEB_PARAMS + "[fixed]\ndivisions = -1\nspins = 0.02\n",
        "",
        ("divisions",),
    ),
    "fixed_divisions_string": (
        WEB + WEB_PARAMS + '[fixed]\ndivisions = "4"\nspins = 0.02\n',
        "",
        ("divisions",),
    ),
    "fixed_divisions_1e9": (
        WEB + WEB_PARAMS + "[fixed]\ndivisions = 1000000000\nspins = 0.02\n",
        "",
        ("divisions",),
    ),
    "fixed_spins_negative": (WEB + WEB_PARAMS + "[fixed]\nspins = -1.0\n", "", ("spins",)),
    "fixed_spins_nan": (WEB + WEB_PARAMS + "[fixed]\nspins = nan\n", "", ("spins",)),
    "fixed_frame_unknown": (
        WEB + WEB_PARAMS + '[fixed]\nframe = "polar"\nspins = 0.02\n',
        "",
        ("frame", "polar"),
    ),
    "fixed_hub_mass_string": (
        WEB + WEB_PARAMS + '[fixed]\nhub_mass = "heavy"\nspins = 0.02\n',
        "",
        ("hub_mass",),
    ),
    "scheduler_with_workers": (
        CASE + DESIGN + PARAM,
        "'--scheduler', 'tcp://127.0.0.1:8786', '--workers', '2'",
        ("scheduler", "workers"),
    ),
    "scheduler_bad_address": (
        CASE + DESIGN + PARAM,
        "'--scheduler', 'not an address'",
        ("scheduler",),
    ),
    "scheduler_nobody_listening": (
        CASE + DESIGN + PARAM,
        "'--scheduler', 'tcp://127.0.0.1:9'",
        ("scheduler", "127.0.0.1"),
    ),
    "workers_zero": (CASE + DESIGN + PARAM, "'--workers', '0'", ("workers",)),
    "workers_negative": (CASE + DESIGN + PARAM, "'--workers', '-2'", ("workers",)),
    "workers_text": (CASE + DESIGN + PARAM, "'--workers', 'all'", ("workers",)),
}
FILE_FAULTS = {
    "spec_missing": ("cli('study', TMP / 'none.toml')", ("none.toml",)),
    "spec_directory": ("cli('study', TMP)", ("spec", "case_")),
    "spec_not_utf8": (
        "(TMP / 's.toml').write_bytes(b'\\xff\\xfe\\x00')\ncli('study', TMP / 's.toml')",
        ("s.toml", "utf-8"),
    ),
}
PY = "from webmbs.studies import Parameter, grid, latin_hypercube, monte_carlo\n"
P3 = "[Parameter('x', 'm', 0.0, 1.0), Parameter('y', 'm', 0.0, 1.0), Parameter('z', 'm', 0.0, 1.0)]"
API = {
    "latin_hypercube_n_1e9": (f"latin_hypercube({P3}, n=10**9, seed=1)", ("n",)),
    "monte_carlo_n_1e9": (f"monte_carlo({P3}, n=10**9, seed=1)", ("n",)),
    "grid_1e9_cases": (f"grid({P3}, points=1000)", ("points", "cases")),
    "monte_carlo_n_zero": (f"monte_carlo({P3}, n=0, seed=1)", ("n",)),
    "monte_carlo_n_nan": (f"monte_carlo({P3}, n=NAN, seed=1)", ("n",)),
    "monte_carlo_n_string": (f"monte_carlo({P3}, n='4', seed=1)", ("n",)),
    "monte_carlo_seed_nan": (f"monte_carlo({P3}, n=4, seed=NAN)", ("seed",)),
    "parameter_low_nan": ("Parameter('x', 'm', NAN, 1.0)", ("low",)),
    "parameter_high_inf": ("Parameter('x', 'm', 0.0, INF)", ("high",)),
    "parameter_low_above_high": ("Parameter('x', 'm', 2.0, 1.0)", ("low", "high")),
    "parameter_values_empty": ("Parameter('x', 'm', values=[])", ("values",)),
    "parameter_values_nan": ("Parameter('x', 'm', values=[NAN])", ("values",)),
    "parameter_name_empty": ("Parameter('', 'm', 0.0, 1.0)", ("name",)),
    "parameter_unit_none": ("Parameter('x', None, 0.0, 1.0)", ("unit",)),
    "parameter_log_zero": ("Parameter('x', 'm', 0.0, 1.0, log=True)", ("low", "log")),
}


def cases() -> list[Case]:
    out = []
    for name, (spec, args, words) in SPECS.items():
        code = RUN.format(spec=spec, args=args or "'--workers', '1'")
        out.append(
            case(
                f"studies/spec/{name}",
                code,
                words,
                family="studies/spec",
                note="a study spec checked before the cluster starts",
            )
        )
    for name, (code, words) in FILE_FAULTS.items():
        out.append(case(f"studies/file/{name}", code, words, family="studies/file"))
    for name, (code, words) in API.items():
        out.append(case(f"studies/api/{name}", PY + code, words, family="studies/api"))
    return out
