"""Study designs: named parameters with units, and the ordered cases to run.

- :class:`Parameter`: a name, a unit and either a range ``[low, high]`` (optionally on a
  log scale) or an explicit list of ``values``.
- :class:`Design`: the ordered cases (each a :class:`Case`: a stable id such as
  ``case-0007`` and a mapping of parameter values), the design kind and its seed.
- Constructors: :func:`grid` (every combination; a range gives ``points`` levels),
  :func:`monte_carlo` (independent uniform draws, log-uniform on a log scale; a value list
  is drawn from uniformly) and :func:`latin_hypercube` (every parameter's range cut into
  ``n`` equal-probability strata, one draw in each, strata paired by independent random
  permutations; a value list gets its values in equal shares).

Random designs use ``numpy.random.default_rng(seed)`` with a fixed order of draws, so the
same seed gives bit-identical designs. The seed of a grid only seeds the per-case seeds the
runner passes to case functions that take one (:meth:`Design.case_seed`).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from webmbs import validators as v
from webmbs.errors import InputError

KINDS = ("grid", "monte_carlo", "latin_hypercube")

Value = float | int


def _number(name: str, value: Any, unit: str) -> Value:
    """A finite real; ints stay ints (a mesh's divisions), others become floats."""
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return int(value)
    return v.real(name, value, unit)


@dataclass(frozen=True)
class Parameter:
    """A named study parameter.

    Args:
        name: the keyword the case function takes (a Python identifier).
        unit: its SI unit, e.g. ``"kg"``; ``""`` if dimensionless.
        low: the range's lower end in ``unit``, < ``high`` (give both, or ``values``).
        high: the range's upper end in ``unit``.
        values: an explicit list of values instead of a range (numbers, distinct).
        log: spread a range on a log scale (needs low > 0).
    """

    name: str
    unit: str
    low: float | None = None
    high: float | None = None
    values: tuple[Value, ...] | None = None
    log: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise InputError(f"'name' must be a Python identifier (got {self.name!r})")
        where = f"parameter {self.name!r}"
        if not isinstance(self.unit, str):
            raise InputError(
                f"{where}: 'unit' must be a string, '' if dimensionless (got {self.unit!r})"
            )
        if not isinstance(self.log, bool):
            raise InputError(f"{where}: 'log' must be True or False (got {self.log!r})")
        has_range = self.low is not None or self.high is not None
        if self.values is not None:
            if has_range:
                raise InputError(
                    f"{where}: give either 'low' and 'high' or 'values', not both "
                    f"(got low={self.low!r}, high={self.high!r}, values={self.values!r})"
                )
            if isinstance(self.values, (str, bytes)) or not isinstance(
                self.values, (Sequence, np.ndarray)
            ):
                raise InputError(
                    f"{where}: 'values' must be a list of numbers (got {self.values!r})"
                )
            values = tuple(_number(f"{self.name}.values", x, self.unit) for x in self.values)
            if not values:
                raise InputError(f"{where}: 'values' must hold at least one number (got [])")
            if len(set(values)) != len(values):
                raise InputError(f"{where}: 'values' must be distinct (got {list(values)})")
            if self.log and min(values) <= 0:
                raise InputError(f"{where}: 'log' needs values > 0 (got {list(values)})")
            object.__setattr__(self, "values", values)
            return
        if self.low is None or self.high is None:
            raise InputError(
                f"{where}: give 'low' and 'high' (a range) or 'values' (a list) "
                f"(got low={self.low!r}, high={self.high!r})"
            )
        low = v.real(f"{self.name}.low", self.low, self.unit)
        high = v.real(f"{self.name}.high", self.high, self.unit)
        if not low < high:
            raise InputError(
                f"{where}: 'low' must be < 'high'{v.unit_suffix(self.unit)} "
                f"(got low={low!r}, high={high!r})"
            )
        if self.log and low <= 0.0:
            raise InputError(
                f"{where}: 'log' needs low > 0{v.unit_suffix(self.unit)} (got {low!r})"
            )
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)

    @property
    def header(self) -> str:
        """The table column's header, ``name [unit]``."""
        return f"{self.name}{v.unit_suffix(self.unit)}"

    @property
    def bounds(self) -> tuple[float, float]:
        """(smallest, largest) value [unit]."""
        if self.values is not None:
            return float(min(self.values)), float(max(self.values))
        return float(self.low), float(self.high)  # type: ignore[arg-type]

    def levels(self, points: int) -> tuple[Value, ...]:
        """The grid levels: ``values``, or ``points`` evenly spaced over the range (log-
        spaced on a log scale), ends included."""
        if self.values is not None:
            return self.values
        points = v.integer_at_least(f"points of {self.name!r}", points, 1)
        if points == 1:
            mid = math.sqrt(self.low * self.high) if self.log else 0.5 * (self.low + self.high)
            return (float(mid),)
        space = np.geomspace if self.log else np.linspace
        return tuple(float(x) for x in space(self.low, self.high, points))

    def from_unit(self, u: np.ndarray) -> list[Value]:
        """Map fractions ``u`` in [0, 1) to values: the range (linear or log), or an index
        into ``values`` (``floor(u * len)``: equal shares)."""
        if self.values is not None:
            idx = np.minimum((u * len(self.values)).astype(int), len(self.values) - 1)
            return [self.values[i] for i in idx]
        if self.log:
            lo, hi = math.log(self.low), math.log(self.high)
            return [float(x) for x in np.exp(lo + u * (hi - lo))]
        return [float(x) for x in self.low + u * (self.high - self.low)]

    def to_json(self) -> dict[str, Any]:
        """The record as JSON-ready data (``Parameter(**data)`` rebuilds it)."""
        out: dict[str, Any] = {"name": self.name, "unit": self.unit, "log": self.log}
        if self.values is not None:
            out["values"] = list(self.values)
        else:
            out["low"], out["high"] = self.low, self.high
        return out


@dataclass(frozen=True)
class Case:
    """One case of a design: its position, stable id and parameter values (read-only)."""

    index: int
    case_id: str
    values: Mapping[str, Value]

    def __post_init__(self) -> None:
        object.__setattr__(self, "values", MappingProxyType(dict(self.values)))


@dataclass(frozen=True)
class Design:
    """The ordered cases of a study.

    Attributes:
        kind: ``"grid"``, ``"monte_carlo"`` or ``"latin_hypercube"``.
        parameters: the parameters, in column order.
        cases: one :class:`Case` per run, ids ``case-0000``, ``case-0001``, ...
        seed: the design's seed (also seeds the per-case seeds).
    """

    kind: str
    parameters: tuple[Parameter, ...]
    cases: tuple[Case, ...]
    seed: int
    points: Mapping[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        v.one_of("kind", self.kind, KINDS)
        object.__setattr__(self, "parameters", _check_parameters(self.parameters))
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)):
            raise InputError(
                f"'seed' must be an integer (got {type(self.seed).__name__} {self.seed!r})"
            )
        object.__setattr__(self, "seed", int(self.seed))
        object.__setattr__(self, "points", MappingProxyType(dict(self.points)))
        object.__setattr__(self, "cases", tuple(self.cases))
        names = set(self.names)
        for k, case in enumerate(self.cases):
            if case.index != k or set(case.values) != names:
                raise InputError(
                    f"case {k} must have index {k} and a value for each of "
                    f"{sorted(names)} (got {case!r})"
                )

    def __len__(self) -> int:
        return len(self.cases)

    @property
    def names(self) -> tuple[str, ...]:
        """The parameter names, in column order."""
        return tuple(p.name for p in self.parameters)

    def parameter(self, name: str) -> Parameter:
        """The parameter called ``name``."""
        for p in self.parameters:
            if p.name == name:
                return p
        raise InputError(f"'name' must be one of the parameters {list(self.names)} (got {name!r})")

    def case_seed(self, index: int) -> int:
        """The seed of case ``index``: a 32-bit integer derived from the design's seed and
        the index only (``numpy.random.SeedSequence``), so it does not depend on which
        worker runs the case, or when."""
        seq = np.random.SeedSequence(entropy=self.seed % 2**63, spawn_key=(int(index),))
        return int(seq.generate_state(1, dtype=np.uint32)[0])

    def to_json(self) -> dict[str, Any]:
        """The design as JSON-ready data (:meth:`from_json` rebuilds it)."""
        return {
            "kind": self.kind,
            "seed": self.seed,
            "points": dict(self.points),
            "parameters": [p.to_json() for p in self.parameters],
            "cases": [{"id": c.case_id, **c.values} for c in self.cases],
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Design:
        """The design written by :meth:`to_json`."""
        params = tuple(Parameter(**p) for p in data["parameters"])
        names = [p.name for p in params]
        cases = tuple(
            Case(k, row["id"], {n: row[n] for n in names}) for k, row in enumerate(data["cases"])
        )
        return cls(data["kind"], params, cases, data["seed"], data.get("points", {}))

    def fingerprint(self) -> str:
        """A short hash of the design's kind, seed, parameters and case values."""
        text = json.dumps(self.to_json(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _check_parameters(parameters: Any) -> tuple[Parameter, ...]:
    if isinstance(parameters, Parameter) or not isinstance(parameters, (Sequence, tuple)):
        raise InputError(f"'parameters' must be a list of Parameter records (got {parameters!r})")
    params = tuple(parameters)
    if not params:
        raise InputError("'parameters' must hold at least one Parameter (got none)")
    for p in params:
        if not isinstance(p, Parameter):
            raise InputError(f"'parameters' must hold Parameter records (got {p!r})")
    names = [p.name for p in params]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise InputError(f"'parameters' must have distinct names (repeated: {dupes})")
    return params


def _cases(names: Sequence[str], rows: Sequence[Sequence[Value]]) -> tuple[Case, ...]:
    width = max(4, len(str(max(len(rows) - 1, 0))))
    return tuple(
        Case(k, f"case-{k:0{width}d}", dict(zip(names, row, strict=True)))
        for k, row in enumerate(rows)
    )


#: Memory of a design per case and per parameter value [bytes], with the same margin again
#: for the table and its JSON (how they were measured: docs/design/studies.md).
CASE_BYTES = 400.0
VALUE_BYTES = 100.0


def design_bytes(cases: int, parameters: int) -> float:
    """Memory to build and tabulate a design [bytes] (see :data:`CASE_BYTES`); ``inf`` for a
    case count beyond a float's range (a grid of 10^400 points fits no memory)."""
    try:
        return 2.0 * cases * (CASE_BYTES + VALUE_BYTES * parameters)
    except OverflowError:
        return math.inf


def _fits(name: str, cases: int, parameters: int) -> None:
    """Refuse ``cases`` random cases that would not fit in memory, naming ``name``."""
    v.fits_in_memory(name, cases, lambda k: design_bytes(k, parameters), "a design that big")


def _count(n: int) -> str:
    """A case count for a message: exact up to 10^15, then in three digits."""
    if n < 10**15:
        return str(n)
    return f"{float(n):.3g}" if n < 10**308 else "more than 1e308"


def _grid_fits(params: tuple[Parameter, ...], per: Mapping[str, int]) -> None:
    """Refuse a grid that would not fit in memory, naming 'points' and the largest common
    number of levels per range that fits (or the value lists, if they alone are too many)."""
    listed = math.prod(len(p.values) for p in params if p.values is not None)
    ranges = [p.name for p in params if p.values is None]
    cases = listed * math.prod(per[n] for n in ranges)

    def need(k: int) -> float:
        return design_bytes(listed * k ** len(ranges), len(params))

    budget = v.MEMORY_SHARE * v.available_memory()
    if design_bytes(cases, len(params)) <= budget:
        return
    what = (
        f"a grid of {_count(cases)} cases needs about "
        f"{v.gigabytes(design_bytes(cases, len(params)))} of memory, "
        f"more than {v.MEMORY_SHARE:.0%} of the "
        f"{v.gigabytes(budget / v.MEMORY_SHARE)} available"
    )
    if not ranges or need(1) > budget:
        raise InputError(f"the parameters' 'values' lists must be shorter: {what}")
    largest = v.largest_fitting(need, budget, 1, max(per[n] for n in ranges))
    raise InputError(f"'points' must be <= {largest} levels per range on this machine: {what}")


def _seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"'seed' must be an integer >= 0 (got {type(seed).__name__} {seed!r})")
    return int(seed)


def grid(
    parameters: Sequence[Parameter], points: int | Mapping[str, int] = 3, *, seed: int = 0
) -> Design:
    """Every combination of the parameters' levels (the last parameter varies fastest).

    Args:
        parameters: the parameters; a value list gives its values, a range ``points``
            levels.
        points: levels per range, >= 1: one number, or one per parameter name.
        seed: seeds the per-case seeds only (a grid has no random draws), >= 0.
    """
    params = _check_parameters(parameters)
    seed = _seed(seed)
    if isinstance(points, Mapping):
        unknown = sorted(set(points) - {p.name for p in params})
        if unknown:
            raise InputError(
                f"'points' names unknown parameters {unknown}; parameters: "
                f"{[p.name for p in params]}"
            )
        per = {p.name: points.get(p.name, 3) for p in params}
    else:
        per = dict.fromkeys((p.name for p in params), points)
    per = {n: v.integer_at_least(f"points of {n!r}", k, 1) for n, k in per.items()}
    _grid_fits(params, per)
    levels = [p.levels(per[p.name]) for p in params]
    rows = list(itertools.product(*levels))
    used = {p.name: per[p.name] for p in params if p.values is None}
    return Design("grid", params, _cases([p.name for p in params], rows), seed, used)


def monte_carlo(parameters: Sequence[Parameter], n: int, seed: int) -> Design:
    """``n`` independent draws: uniform over each range (log-uniform on a log scale),
    uniform over a value list; with ``numpy.random.default_rng(seed)``, one ``random(n)``
    per parameter in order."""
    params = _check_parameters(parameters)
    n = v.integer_at_least("n", n, 1)
    _fits("n", n, len(params))
    rng = np.random.default_rng(_seed(seed))
    columns = [p.from_unit(rng.random(n)) for p in params]
    return Design(
        "monte_carlo",
        params,
        _cases([p.name for p in params], list(zip(*columns, strict=True))),
        int(seed),
    )


def latin_hypercube(parameters: Sequence[Parameter], n: int, seed: int) -> Design:
    """``n`` Latin-hypercube draws: for each parameter (in order) a random permutation of
    the strata 0..n-1 and a uniform offset in each, u = (stratum + offset) / n, mapped to
    the range (linear or log) or to a value list in equal shares; with
    ``numpy.random.default_rng(seed)``. Each of the n equal-probability strata of every
    parameter holds exactly one case."""
    params = _check_parameters(parameters)
    n = v.integer_at_least("n", n, 1)
    _fits("n", n, len(params))
    rng = np.random.default_rng(_seed(seed))
    columns = []
    for p in params:
        strata = rng.permutation(n)
        u = (strata + rng.random(n)) / n
        columns.append(p.from_unit(u))
    return Design(
        "latin_hypercube",
        params,
        _cases([p.name for p in params], list(zip(*columns, strict=True))),
        int(seed),
    )


__all__ = ["KINDS", "Case", "Design", "Parameter", "grid", "latin_hypercube", "monte_carlo"]
