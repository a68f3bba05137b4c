"""Shared pieces of the analytic references: array argument checks and integrator output.

Scalar checks live in :mod:`webmbs.validators`; these add the array forms the analytic
functions accept (angles and rates sampled over time, time grids), with messages in the
same style: ``'t_eval' must be strictly increasing [s] (got ...)``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from webmbs.errors import InputError, SimulationError
from webmbs.orbits.constants import MU_EARTH  # noqa: F401  (re-exported default of the references)
from webmbs.results.series import Results
from webmbs.validators import real_array, unit_suffix
from webmbs.validators import short_repr as _short


def non_negative_array(name: str, value: Any, unit: str = "") -> np.ndarray:
    """A finite array with every entry >= 0."""
    arr = real_array(name, value, unit)
    if np.any(arr < 0.0):
        raise InputError(f"'{name}' must be >= 0{unit_suffix(unit)} (got {_short(arr)})")
    return arr


def time_grid(name: str, value: Any, unit: str = "s") -> np.ndarray:
    """A 1-D, strictly increasing, finite grid of at least two samples."""
    arr = real_array(name, value, unit)
    if arr.ndim != 1 or arr.size < 2:
        raise InputError(
            f"'{name}' must be a 1-D array of at least 2 samples{unit_suffix(unit)} "
            f"(got shape {arr.shape})"
        )
    if np.any(np.diff(arr) <= 0.0):
        raise InputError(
            f"'{name}' must be strictly increasing{unit_suffix(unit)} (got {_short(arr)})"
        )
    return arr


def state_vector(name: str, value: Any, size: int) -> np.ndarray:
    """A finite 1-D state vector of ``size`` entries."""
    arr = real_array(name, value)
    if arr.shape != (size,):
        raise InputError(f"'{name}' must have shape ({size},) (got shape {arr.shape})")
    return arr


def callable_or_none(name: str, value: Any) -> Callable[..., Any] | None:
    """A callable, or None."""
    if value is not None and not callable(value):
        raise InputError(
            f"'{name}' must be a callable or None (got {type(value).__name__} {value!r})"
        )
    return value


def results_or_raise(
    sol: Any,
    entries: Mapping[str, tuple[np.ndarray, str, str, tuple[str, ...]]],
    metadata: Mapping[str, Any],
    what: str,
) -> Results:
    """Results of a finished ``solve_ivp`` run, or SimulationError carrying them as partial
    results when the integrator failed (``what`` names the model in the message)."""
    if sol.status == 0:
        return Results.from_arrays(sol.t, entries, metadata)
    stop = sol.t[-1] if sol.t.size else float("nan")
    message = f"{what} integration stopped at t = {stop:g}: {sol.message}"
    partial = Results.from_arrays(sol.t, entries, metadata, f"integrator stopped: {sol.message}")
    raise SimulationError(message, partial=partial)
