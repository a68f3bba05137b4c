"""Calling user code from inside a run: release conditions, length profiles, reel laws and
motor torque laws.

Exudyn calls webmbs's pre-step function from C++; an exception escaping it would be printed
by Exudyn and surface as an unrelated solver error, and a NaN would reach a force law (a
NaN length shows up as Exudyn's "length = 0"). Every call of user code therefore goes
through :func:`call_real` or :func:`call_bool`, which turn an exception, a NaN or a value
of the wrong kind into a :class:`CallbackError` naming the callback and the time; the
engine stops the run there, keeps what it computed, and the simulation raises a
:class:`~webmbs.errors.SimulationError` chained to the original exception.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from typing import Any

import numpy as np


class CallbackError(Exception):
    """A user callback raised or returned a value that cannot be used.

    Attributes:
        name: what the callback is (``"release end_b condition"``).
        time: the simulation time of the call [s].
        cause: the original exception (also ``__cause__``).
    """

    def __init__(self, name: str, time: float, cause: BaseException) -> None:
        super().__init__(f"{name} failed at t = {time:.6g} s: {type(cause).__name__}: {cause}")
        self.name = name
        self.time = float(time)
        self.cause = cause
        self.__cause__ = cause


def _call(name: str, fn: Callable[..., Any], t: float, args: tuple) -> Any:
    try:
        return fn(*args)
    except CallbackError:
        raise
    except Exception as exc:
        raise CallbackError(name, t, exc) from exc


def call_real(name: str, fn: Callable[..., Any], t: float, *args: Any) -> float:
    """``float(fn(*args))``, refusing an exception, NaN, an infinity or a non-number.

    ``t`` [s] is the simulation time reported with a failure."""
    value = _call(name, fn, t, args)
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise CallbackError(
            name, t, TypeError(f"returned {value!r}, expected a real number")
        ) from exc
    if not math.isfinite(number):
        raise CallbackError(name, t, ValueError(f"returned {value!r}, expected a finite number"))
    return number


def call_bool(name: str, fn: Callable[..., Any], t: float, *args: Any) -> bool:
    """``bool(fn(*args))`` for a bool or a real number, refusing an exception, NaN or
    anything else (``bool(nan)`` is True, which once fired a release at t = 0)."""
    value = _call(name, fn, t, args)
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (numbers.Real, np.floating, np.integer)):
        if math.isnan(float(value)):
            raise CallbackError(name, t, ValueError("returned nan, expected True or False"))
        return bool(value)
    raise CallbackError(name, t, TypeError(f"returned {value!r}, expected True or False"))


def motor_name(k: int) -> str:
    """How a failing motor torque is named: the law, its schedule or its eclipse switch."""
    return f"motor {k} torque (its torque law, schedule or eclipse shadow)"
