"""What a case function returns: named scalar metrics, with their units declared once.

A case function returns a mapping ``{metric name: value}`` whose values are numbers or
booleans (``stable``). It declares the unit and meaning of each metric with
:func:`declare_metrics`, which stores them on the function (``fn.metrics``) without
wrapping it, so the function stays a plain module-level function that pickles by
reference to the Dask workers::

    @declare_metrics(apogee=("m", "apogee altitude"), stable=("", "verdict"))
    def my_case(x, y):
        return {"apogee": ..., "stable": ...}

A function that declares its metrics must return exactly those names (a typo is an error
of the case, recorded as a failure); one that declares none may return any names, whose
units are then unknown (``""``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from webmbs.errors import InputError

F = TypeVar("F", bound=Callable[..., Any])

MetricValue = float | bool


@dataclass(frozen=True)
class Metric:
    """A scalar output of a case function.

    Attributes:
        name: its key in the returned mapping (a Python identifier).
        unit: SI unit string, e.g. ``"m"``; ``""`` for a verdict or a dimensionless ratio.
        description: one line saying what it is.
    """

    name: str
    unit: str = ""
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise InputError(f"'name' must be a Python identifier (got {self.name!r})")
        if not isinstance(self.unit, str):
            raise InputError(f"metric {self.name!r}: 'unit' must be a string (got {self.unit!r})")
        if not isinstance(self.description, str):
            raise InputError(
                f"metric {self.name!r}: 'description' must be a string (got {self.description!r})"
            )

    @property
    def header(self) -> str:
        """The table column's header, ``name [unit]`` (just ``name`` without a unit)."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name


def declare_metrics(**metrics: tuple[str, str] | str) -> Callable[[F], F]:
    """Decorator: declare a case function's metrics as ``name=(unit, description)`` or
    ``name=unit``; sets ``fn.metrics`` (a dict of :class:`Metric`) and returns ``fn``."""
    table: dict[str, Metric] = {}
    for name, spec in metrics.items():
        if isinstance(spec, str):
            table[name] = Metric(name, spec)
        elif isinstance(spec, tuple) and len(spec) == 2:
            table[name] = Metric(name, *spec)
        else:
            raise InputError(
                f"metric {name!r} must be declared as a unit string or (unit, description) "
                f"(got {spec!r})"
            )

    def mark(fn: F) -> F:
        fn.metrics = table  # type: ignore[attr-defined]
        return fn

    return mark


def declared_metrics(fn: Any) -> dict[str, Metric]:
    """The metrics ``fn`` declares (empty if it declares none)."""
    table = getattr(fn, "metrics", None)
    if table is None:
        return {}
    if not isinstance(table, Mapping) or not all(isinstance(m, Metric) for m in table.values()):
        raise InputError(
            f"case function {getattr(fn, '__name__', fn)!r}: 'metrics' must map names to "
            "Metric records (use @declare_metrics)"
        )
    return dict(table)


def check_metrics(returned: Any, declared: Mapping[str, Metric]) -> dict[str, MetricValue]:
    """The returned metrics as plain floats and bools; an :class:`InputError` if they are
    not a mapping of names to scalars, or (when ``declared``) not exactly those names."""
    if not isinstance(returned, Mapping):
        raise InputError(
            "a case function must return a mapping of metric name -> number or bool "
            f"(got {type(returned).__name__})"
        )
    out: dict[str, MetricValue] = {}
    for name, value in returned.items():
        if not isinstance(name, str):
            raise InputError(f"metric names must be strings (got {name!r})")
        if isinstance(value, (bool, np.bool_)):
            out[name] = bool(value)
        elif isinstance(value, (int, float, np.integer, np.floating)):
            out[name] = float(value)
        elif value is None:
            out[name] = math.nan
        else:
            raise InputError(
                f"metric {name!r} must be a number or a bool (got {type(value).__name__} {value!r})"
            )
    if declared:
        unknown = sorted(set(out) - set(declared))
        missing = sorted(set(declared) - set(out))
        if unknown or missing:
            raise InputError(
                f"the case returned metrics {sorted(out)}, not the declared {sorted(declared)} "
                f"(unknown: {unknown}; missing: {missing})"
            )
    return out


__all__ = ["Metric", "MetricValue", "check_metrics", "declare_metrics", "declared_metrics"]
