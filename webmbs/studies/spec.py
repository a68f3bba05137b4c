"""Study specs: a TOML file naming the case function, the parameters and the design.

    case = "webmbs.studies.cases:web_stability_case"  # or "models/my_cases.py:my_case"
    out = "out/studies/web_maps"       # the study folder (relative to the working folder)
    # scheduler = "tcp://10.0.0.5:8786" # optional: a running Dask scheduler
    # workers = 2                       # optional: local worker processes (default: cores)
    description = "..."                 # optional

    [design]
    kind = "latin_hypercube"           # "grid", "monte_carlo" or "latin_hypercube"
    n = 40                             # cases (random designs)
    seed = 2010                        # >= 0; the same seed gives the same design
    # points = 3                       # grid: levels per range (or a table name -> levels)

    [parameters.web_mass]              # one table per parameter: a keyword of the case
    unit = "kg"                        # required ("" if dimensionless)
    low = 0.05                         # a range ...
    high = 2.0
    log = true                         # optional
    [parameters.spin_rate]
    unit = "rad/s"
    values = [0.3, 0.5, 0.8]           # ... or explicit values

    [fixed]                            # keywords passed unchanged to every case
    divisions = 4

    [maps]                             # optional
    pairs = [["web_mass", "spin_rate"]]  # default: every pair of parameters
    metric = "stable"                  # the metric the maps colour by
    verdict = "stable"                 # the bool metric of the sensitivity bins
    bins = 4                           # quantile bins per parameter

    [quick]                            # optional: what --quick changes
    n = 4
    points = 2
    fixed = { spins = 0.25 }           # merged over [fixed]

A relative ``file.py`` in ``case`` is looked up beside the spec file first, then in the
working folder. Without a ``[quick]`` table, ``--quick`` keeps at most 4 cases of a random
design and 2 levels per range of a grid, and writes to ``<out>-quick``.

Every key is checked, those of ``[quick]`` and ``[maps]`` too whether or not ``--quick`` is
given or there are pairs to map: an unknown key, or a parameter or fixed argument the case
function does not take, raises :class:`~webmbs.errors.InputError` naming the closest valid
names; so do values of the wrong type and a file that cannot be read or is not valid TOML.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from webmbs.errors import InputError
from webmbs.studies.checks import check_arguments, unknown_name
from webmbs.studies.design import KINDS, Design, Parameter, grid, latin_hypercube, monte_carlo
from webmbs.studies.maps import check_pairs
from webmbs.studies.target import CaseFunction, case_metrics

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

TOP_KEYS = (
    "case",
    "out",
    "scheduler",
    "workers",
    "description",
    "design",
    "parameters",
    "fixed",
    "maps",
    "quick",
)
DESIGN_KEYS = ("kind", "n", "seed", "points")
PARAMETER_KEYS = ("unit", "low", "high", "values", "log")
MAPS_KEYS = ("pairs", "metric", "verdict", "bins")
QUICK_KEYS = ("n", "points", "fixed")
QUICK_N = 4
QUICK_POINTS = 2


@dataclass(frozen=True)
class StudySpec:
    """A checked study spec.

    Attributes:
        path: the spec file.
        case: the case function's target string, as written.
        function: the case function, ready for :func:`~webmbs.studies.run_study`.
        design: the cases.
        fixed: the fixed keyword arguments.
        out: the study folder.
        scheduler: a scheduler address, or None (a local cluster).
        workers: local worker processes, or None (one per core).
        pairs: the parameter pairs to map.
        metric: the metric the maps colour by.
        verdict: the bool metric of the sensitivity bins (None: none).
        bins: quantile bins per parameter.
        description: free text.
        quick: the spec was read with ``quick=True``.
    """

    path: Path
    case: str
    function: Callable[..., Any]
    design: Design
    fixed: Mapping[str, Any] = field(default_factory=dict)
    out: Path = Path("out/studies")
    scheduler: str | None = None
    workers: int | None = None
    pairs: tuple[tuple[str, str], ...] = ()
    metric: str = "stable"
    verdict: str | None = "stable"
    bins: int = 4
    description: str = ""
    quick: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "fixed", MappingProxyType(dict(self.fixed)))


def _table(where: str, value: Any, keys: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise InputError(f"'{where}' must be a table (got {type(value).__name__} {value!r})")
    for key in value:
        if key not in keys:
            raise unknown_name(f"key in [{where}]" if where else "key", key, keys)
    return value


def _typed(where: str, value: Any, kinds: tuple[type, ...], expected: str) -> Any:
    if isinstance(value, bool) and bool not in kinds:
        raise InputError(f"'{where}' must be {expected} (got bool {value!r})")
    if not isinstance(value, kinds):
        raise InputError(f"'{where}' must be {expected} (got {type(value).__name__} {value!r})")
    return value


def _int(where: str, value: Any, minimum: int) -> int:
    _typed(where, value, (int,), f"an integer >= {minimum}")
    if value < minimum:
        raise InputError(f"'{where}' must be an integer >= {minimum} (got {value!r})")
    return value


def read_toml(path: str | Path) -> dict[str, Any]:
    """The TOML file at ``path`` as a dict; :class:`InputError` if unreadable or invalid."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(
            f"cannot read the study spec {str(path)!r}: {exc.strerror or exc}"
        ) from exc
    try:
        return tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(f"the study spec {str(path)!r} is not UTF-8 text: {exc}") from exc
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"the study spec {str(path)!r} is not valid TOML: {exc}") from exc


def _resolve_case(target: Any, spec_dir: Path) -> tuple[str, Callable[..., Any]]:
    target = _typed("case", target, (str,), "'file.py:function' or 'package.module:function'")
    if target.count(":") != 1:
        raise InputError(
            f"'case' must look like 'file.py:function' or "
            f"'package.module:function' (got {target!r})"
        )
    where, name = target.split(":")
    if not where.endswith(".py"):
        from webmbs.cli.loading import resolve_callable

        return target, resolve_callable(target)
    candidates = [Path(where)] if Path(where).is_absolute() else [spec_dir / where, Path(where)]
    for path in candidates:
        if path.is_file():
            fn = CaseFunction(f"{path}:{name}")
            fn.function  # noqa: B018 - import now, so a bad name fails here, not on a worker
            return target, fn
    raise InputError(
        f"'case' names no readable file: looked for {[str(p) for p in candidates]} (got {target!r})"
    )


def _parameters(raw: Any) -> list[Parameter]:
    table = _typed("parameters", raw, (dict,), "a table of parameter tables")
    if not table:
        raise InputError("'parameters' must define at least one parameter (got none)")
    params = []
    for name, body in table.items():
        where = f"parameters.{name}"
        body = _table(where, body, PARAMETER_KEYS)
        if "unit" not in body:
            raise InputError(f"'{where}.unit' is required (a string, \"\" if dimensionless)")
        _typed(f"{where}.unit", body["unit"], (str,), "a string")
        for key in ("low", "high"):
            if key in body:
                _typed(f"{where}.{key}", body[key], (int, float), "a number")
        if "values" in body:
            values = _typed(f"{where}.values", body["values"], (list,), "a list of numbers")
            for x in values:
                _typed(f"{where}.values", x, (int, float), "a list of numbers")
        if "log" in body:
            _typed(f"{where}.log", body["log"], (bool,), "true or false")
        params.append(Parameter(name=name, **body))
    return params


def _points(where: str, points: Any) -> int | dict[str, int]:
    """A grid's levels: an integer >= 1, or a table of parameter name -> integer >= 1."""
    if isinstance(points, dict):
        return {k: _int(f"{where}.{k}", x, 1) for k, x in points.items()}
    return _int(where, points, 1)


def _quick_table(raw: Any) -> dict[str, Any]:
    """The ``[quick]`` table, checked whether or not ``--quick`` is given (a bad value is
    an error of the spec, not a surprise on the first quick run)."""
    body = _table("quick", raw, QUICK_KEYS)
    if "n" in body:
        _int("quick.n", body["n"], 1)
    if "points" in body:
        _points("quick.points", body["points"])
    if "fixed" in body:
        _typed("quick.fixed", body["fixed"], (dict,), "a table")
    return body


def _design(raw: Any, params: list[Parameter], quick: Mapping[str, Any] | None) -> Design:
    body = _table("design", raw, DESIGN_KEYS)
    if "kind" not in body:
        raise InputError(f"'design.kind' is required: one of {list(KINDS)}")
    kind = _typed("design.kind", body["kind"], (str,), f"one of {list(KINDS)}")
    if kind not in KINDS:
        raise unknown_name("design kind", kind, KINDS)
    seed = _int("design.seed", body.get("seed", 0), 0)
    if kind == "grid":
        if "n" in body:
            raise InputError("'design.n' is for random designs; a grid takes 'points'")
        points = _points("design.points", body.get("points", 3))
        if quick is not None:
            points = quick.get("points", _cap(points, QUICK_POINTS))
        return _in_design_table(lambda: grid(params, points, seed=seed))
    if "points" in body:
        raise InputError(f"'design.points' is for a grid; a {kind} design takes 'n'")
    if "n" not in body:
        raise InputError(f"'design.n' is required for a {kind} design (an integer >= 1)")
    n = _int("design.n", body["n"], 1)
    if quick is not None:
        n = quick.get("n", min(n, QUICK_N))
    make = monte_carlo if kind == "monte_carlo" else latin_hypercube
    return _in_design_table(lambda: make(params, n, seed))


def _in_design_table(build: Callable[[], Design]) -> Design:
    """``build()``, its InputError (e.g. a design too big for memory) prefixed with the
    table its keys are in."""
    try:
        return build()
    except InputError as exc:
        raise InputError(f"[design] {exc}") from None


def _cap(points: Any, cap: int) -> Any:
    if isinstance(points, dict):
        return {k: min(x, cap) if isinstance(x, int) else x for k, x in points.items()}
    return min(points, cap) if isinstance(points, int) and not isinstance(points, bool) else points


def load_spec(path: str | Path, *, quick: bool = False, dry: bool = True) -> StudySpec:
    """Read and check the study spec at ``path`` (module notes); ``quick`` applies its
    ``[quick]`` table (or the default quick limits). With ``dry`` the first case is built
    here without being run (:func:`webmbs.studies.runner.dry_first_case`), so bad
    ``[fixed]`` values are refused before a cluster starts."""
    path = Path(path)
    raw = _table("", read_toml(path), TOP_KEYS)
    for key in ("case", "design", "parameters"):
        if key not in raw:
            raise InputError(f"the study spec {str(path)!r} needs a '{key}' entry")
    quick_raw = _quick_table(raw.get("quick", {}))
    quick_table = quick_raw if quick else None
    case, fn = _resolve_case(raw["case"], path.parent)
    params = _parameters(raw["parameters"])
    fixed = dict(_typed("fixed", raw.get("fixed", {}), (dict,), "a table"))
    # the quick fixed arguments must be the case function's too, --quick or not
    check_arguments(fn, [p.name for p in params], {**fixed, **quick_raw.get("fixed", {})})
    if quick_table is not None:
        fixed.update(quick_table.get("fixed", {}))
    design = _design(raw["design"], params, quick_table)
    if dry:
        from webmbs.studies.runner import dry_first_case

        dry_first_case(fn, design, fixed)

    pair_list, metric, verdict, bins = _maps(raw.get("maps", {}), [p.name for p in params], fn)
    out, scheduler, workers, description = _where(raw, path, quick)
    return StudySpec(
        path,
        case,
        fn,
        design,
        fixed,
        out,
        scheduler,
        workers,
        pair_list,
        metric,
        verdict,
        bins,
        description,
        quick,
    )


def _maps(
    raw: Any, names: list[str], fn: Callable[..., Any]
) -> tuple[tuple[tuple[str, str], ...], str, str | None, int]:
    """The ``[maps]`` table checked: the pairs, the metric, the verdict (None: the case
    function declares no such metric) and the bins."""
    maps = _table("maps", raw, MAPS_KEYS)
    pairs = maps.get("pairs")
    if pairs is not None:
        _typed("maps.pairs", pairs, (list,), "a list of [x, y] parameter-name pairs")
        pair_list = tuple(check_pairs(pairs, names, where="maps.pairs"))
    else:  # every pair (none with one parameter)
        pair_list = tuple(check_pairs(None, names))
    declared = case_metrics(fn)
    metric = _typed("maps.metric", maps.get("metric", "stable"), (str,), "a metric name")
    verdict = _typed("maps.verdict", maps.get("verdict", "stable"), (str,), "a metric name")
    if declared:
        for where, name in (("maps.metric", metric), ("maps.verdict", verdict)):
            if name not in declared and (where == "maps.metric" or "verdict" in maps):
                raise unknown_name(f"metric in '{where}'", name, declared)
        if verdict not in declared:
            verdict = None
    bins = _int("maps.bins", maps.get("bins", 4), 1)
    return pair_list, metric, verdict, bins


def _where(
    raw: Mapping[str, Any], path: Path, quick: bool
) -> tuple[Path, str | None, int | None, str]:
    """The study folder (``-quick`` appended with ``quick``), the scheduler, the local
    workers and the description."""
    out = Path(_typed("out", raw.get("out", f"out/studies/{path.stem}"), (str,), "a folder"))
    if quick:
        out = out.with_name(out.name + "-quick")
    scheduler = raw.get("scheduler")
    if scheduler is not None:
        _typed("scheduler", scheduler, (str,), "an address like 'tcp://host:8786'")
    workers = raw.get("workers")
    if workers is not None:
        workers = _int("workers", workers, 1)
    description = _typed("description", raw.get("description", ""), (str,), "a string")
    return out, scheduler, workers, description


__all__ = ["StudySpec", "load_spec", "read_toml"]
