"""Argument checks shared by every record.

Each check returns the (converted) value or raises :class:`webmbs.errors.InputError`
with a message that names the argument, the expectation and the received value.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from webmbs.errors import InputError


def unit_suffix(unit: str) -> str:
    """`` [unit]`` for messages, or nothing for a dimensionless value."""
    return f" [{unit}]" if unit else ""


def real(name: str, value: Any, unit: str = "") -> float:
    """A finite real number (ints too large for a float are refused as not finite)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(
            f"'{name}' must be a real number{unit_suffix(unit)} "
            f"(got {type(value).__name__} {short_value(value)})"
        )
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise InputError(f"'{name}' must be finite{unit_suffix(unit)} (got {short_value(value)})")
    return number


def short_value(value: Any, limit: int = 60) -> str:
    """``repr(value)`` cut to ``limit`` characters, for error messages."""
    try:
        text = repr(value)
    except Exception:  # a user's object whose repr fails still gets a message
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def positive(name: str, value: Any, unit: str = "") -> float:
    """A finite number > 0."""
    value = real(name, value, unit)
    if value <= 0.0:
        raise InputError(f"'{name}' must be > 0{unit_suffix(unit)} (got {value!r})")
    return value


def non_negative(name: str, value: Any, unit: str = "") -> float:
    """A finite number >= 0."""
    value = real(name, value, unit)
    if value < 0.0:
        raise InputError(f"'{name}' must be >= 0{unit_suffix(unit)} (got {value!r})")
    return value


def real_or_inf(name: str, value: Any, unit: str = "") -> float:
    """A real number that may be +inf (a time or a bound that never comes); not NaN."""
    if isinstance(value, (float, np.floating)) and value == math.inf:
        return math.inf
    return real(name, value, unit)


def in_range(
    name: str,
    value: Any,
    low: float,
    high: float,
    unit: str = "",
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """A finite number in the interval [low, high] (ends open when asked)."""
    value = real(name, value, unit)
    below = value <= low if low_open else value < low
    above = value >= high if high_open else value > high
    if below or above:
        left = "(" if low_open else "["
        right = ")" if high_open else "]"
        raise InputError(
            f"'{name}' must be in {left}{low!r}, {high!r}{right}{unit_suffix(unit)} (got {value!r})"
        )
    return value


def integer_at_least(name: str, value: Any, minimum: int) -> int:
    """An integer >= minimum (bools are rejected)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InputError(
            f"'{name}' must be an integer >= {minimum} (got {type(value).__name__} {value!r})"
        )
    if value < minimum:
        raise InputError(f"'{name}' must be an integer >= {minimum} (got {value!r})")
    return int(value)


def one_of(name: str, value: Any, choices: Sequence[str]) -> str:
    """One of a fixed set of strings."""
    if not isinstance(value, str) or value not in choices:
        raise InputError(f"'{name}' must be one of {list(choices)} (got {short_value(value)})")
    return value


def flag(name: str, value: Any) -> bool:
    """True or False (numpy bools too; not 0, 1 or strings)."""
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"'{name}' must be True or False (got {short_value(value)})")
    return bool(value)


def short_repr(arr: np.ndarray) -> str:
    """The first six values of an array, for error messages."""
    flat = arr.ravel()
    text = np.array2string(flat[:6], precision=6, separator=", ")
    return text if flat.size <= 6 else text[:-1] + ", ...]"


def numeric_array(name: str, value: Any, expected: str, unit: str = "") -> np.ndarray:
    """``value`` as a float ndarray of any shape, or InputError saying it is not
    ``expected`` (strings, bools, ragged nesting, objects and complex numbers are refused;
    ints beyond a float's range become inf)."""
    if isinstance(value, (str, bytes, bool, np.bool_, dict, set)) or callable(value):
        raise InputError(
            f"'{name}' must be {expected}{unit_suffix(unit)} "
            f"(got {type(value).__name__} {short_value(value)})"
        )
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError, OverflowError):  # ragged nesting, odd objects
        raw = None
    if raw is not None and raw.dtype.kind == "O":
        raw = _object_numbers(raw)
    if raw is None or raw.dtype.kind not in "iuf":
        raise InputError(
            f"'{name}' must be {expected}{unit_suffix(unit)} "
            f"(got {type(value).__name__} {short_value(value)})"
        )
    return raw.astype(float)


def _object_numbers(raw: np.ndarray) -> np.ndarray | None:
    """An object array of plain real numbers (e.g. ints beyond int64) as floats, else None."""
    items = raw.ravel().tolist()
    if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in items):
        return None
    out = []
    for x in items:
        try:
            out.append(float(x))
        except OverflowError:
            out.append(math.inf if x > 0 else -math.inf)
    return np.array(out, dtype=float).reshape(raw.shape)


def real_array(name: str, value: Any, unit: str = "") -> np.ndarray:
    """A finite real scalar or array, returned as a float ndarray."""
    arr = numeric_array(name, value, "a real number or array", unit)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"'{name}' must be finite{unit_suffix(unit)} (got {short_repr(arr)})")
    return arr


def vector3(name: str, value: Any, unit: str = "") -> np.ndarray:
    """A finite 3-vector, returned as a read-only float array."""
    arr = numeric_array(name, value, "a 3-vector", unit)
    if arr.shape != (3,):
        raise InputError(f"'{name}' must be a 3-vector{unit_suffix(unit)} (got shape {arr.shape})")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"'{name}' must be finite{unit_suffix(unit)} (got {arr.tolist()})")
    arr = arr.copy()
    arr.setflags(write=False)
    return arr


def records(name: str, value: Any, expected: str) -> tuple[Any, ...]:
    """A list or tuple of records as a tuple (not a string, a mapping or a single record)."""
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, (Sequence, np.ndarray)):
        raise InputError(f"'{name}' must be a list of {expected} (got {short_value(value)})")
    return tuple(value)


def strings(name: str, value: Any) -> tuple[str, ...]:
    """A sequence of strings as a tuple (one string is not a sequence of them)."""
    items = records(name, value, "strings")
    bad = [x for x in items if not isinstance(x, str)]
    if bad:
        raise InputError(f"'{name}' must be a list of strings (got {short_value(bad[0])})")
    return items


def node_indices(name: str, value: Any, minimum_length: int = 0) -> tuple[int, ...]:
    """A sequence of integer node indices >= 0 (not a string, a mapping or a float)."""
    expected = "a sequence of node indices (integer node indices >= 0)"
    if isinstance(value, (str, bytes, Mapping, set)) or not isinstance(
        value, (Sequence, np.ndarray)
    ):
        raise InputError(f"'{name}' must be {expected} (got {type(value).__name__} {value!r})")
    items = list(np.asarray(value).ravel()) if isinstance(value, np.ndarray) else list(value)
    for item in items:
        if isinstance(item, (bool, np.bool_)) or not isinstance(item, (int, np.integer)):
            raise InputError(f"'{name}' must be {expected} (got {short_value(value)})")
        if item < 0:
            raise InputError(f"'{name}' must be {expected} (got {short_value(value)})")
    if len(items) < minimum_length:
        raise InputError(
            f"'{name}' must be {expected} with at least {minimum_length} nodes "
            f"(got {short_value(value)})"
        )
    return tuple(int(i) for i in items)


#: Share of the available memory a model or a design may take (the rest is left to the
#: samples, the results and everything else running).
MEMORY_SHARE = 0.5

#: Bytes of a built, running model per node and per segment: a chain's run peaked at
#: 6.6-8.0 kB per node in Exudyn (RK44, 2 000 to 100 000 nodes; a chain has as many
#: segments as nodes), so 8 kB per item is about twice that, a margin for the implicit
#: solver's sparse Jacobian.
MODEL_BYTES_PER_ITEM = 8.0e3


def available_memory() -> float:
    """Memory the system can give without swapping [bytes]: psutil's ``available``,
    else the free physical pages (``os.sysconf``), else 4 GiB."""
    try:
        import psutil

        return float(psutil.virtual_memory().available)
    except ImportError:
        pass
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 4.0 * 2**30


def gigabytes(n_bytes: float) -> str:
    """``'12.3 GB'``."""
    return f"{n_bytes / 1e9:.3g} GB"


def fits_in_memory(
    name: str,
    value: int,
    need: Callable[[int], float],
    what: str,
    minimum: int = 1,
) -> None:
    """Refuse an integer size knob whose allocation ``need(value)`` [bytes] exceeds
    :data:`MEMORY_SHARE` of :func:`available_memory`, naming the largest value that fits
    (``need`` must grow with the value)."""
    budget = MEMORY_SHARE * available_memory()
    wanted = _bytes(need, value)
    if wanted <= budget:
        return
    largest = largest_fitting(need, budget, minimum, value)
    raise InputError(
        f"'{name}' must be <= {largest} on this machine (got {short_value(value)}): {what} "
        f"needs {_about(wanted)} of memory, more than {MEMORY_SHARE:.0%} of the "
        f"{gigabytes(budget / MEMORY_SHARE)} available"
    )


def largest_fitting(need: Callable[[int], float], budget: float, low: int, high: int) -> int:
    """The largest k in [low, high) with need(k) <= budget (low if none), by bisection."""
    if _bytes(need, low) > budget:
        return low
    while high - low > 1:
        mid = (low + high) // 2
        low, high = (mid, high) if _bytes(need, mid) <= budget else (low, mid)
    return low


def _about(n_bytes: float) -> str:
    return f"about {gigabytes(n_bytes)}" if math.isfinite(n_bytes) else "beyond any amount"


def _bytes(need: Callable[[int], float], value: int) -> float:
    try:
        return float(need(value))
    except OverflowError:
        return math.inf


def model_bytes(items: float) -> float:
    """Memory of a model of ``items`` nodes plus segments [bytes]."""
    return MODEL_BYTES_PER_ITEM * items


def callback_value(name: str, fn: Callable[..., Any], *args: Any, unit: str = "") -> float:
    """``float(fn(*args))`` for a user function evaluated while a model is built (a
    profile's length at t = 0, a reel law's slope): an exception it raises, or a value
    that is not a finite real number, is an InputError naming it, the exception chained."""
    try:
        value = fn(*args)
    except Exception as exc:
        raise InputError(
            f"{name} raised {type(exc).__name__}: {exc} (called with {short_value(args)})"
        ) from exc
    return real(name, value, unit)
