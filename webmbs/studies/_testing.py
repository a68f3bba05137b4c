"""Cheap case functions for the tests of :mod:`webmbs.studies` (importable by Dask workers).

Each is a closed-form function of its parameters, so a test can compute what the table
must hold; ``call_log`` makes every call leave a file, so a test can count calls across
worker processes.
"""

from __future__ import annotations

import math
import os
import time
import uuid
from pathlib import Path

import numpy as np

from webmbs.studies.metrics import declare_metrics


def _log(call_log: str | None, **values: float) -> None:
    if call_log:
        (Path(call_log) / f"{tag(**values)}__{os.getpid()}_{uuid.uuid4().hex}").touch()


def calls(call_log: str | Path) -> dict[str, int]:
    """How many times each parameter point was called, by its tag (``x=1.0_y=2.0``)."""
    counts: dict[str, int] = {}
    for path in Path(call_log).iterdir():
        tag = path.name.split("__")[0]
        counts[tag] = counts.get(tag, 0) + 1
    return counts


def tag(**values: float) -> str:
    """The call-log tag of a parameter point."""
    return "_".join(f"{k}={v!r}" for k, v in sorted(values.items()))


@declare_metrics(
    product=("kg rad/s", "x * y"),
    stable=("", "x * y < 1"),
    noise=("", "a standard normal draw from the per-case seed"),
)
def product_case(
    x: float,
    y: float,
    *,
    fail_above: float = math.inf,
    call_log: str | None = None,
    delay: float = 0.0,
    seed: int = 0,
) -> dict[str, float | bool]:
    """x [kg] * y [rad/s]; raises ``ValueError`` if x > ``fail_above``; takes ``delay`` [s]."""
    _log(call_log, x=x, y=y)
    time.sleep(delay)
    if x > fail_above:
        raise ValueError(f"x = {x} is above {fail_above}")
    noise = float(np.random.default_rng(seed).standard_normal())
    return {"product": x * y, "stable": x * y < 1.0, "noise": noise}


def undeclared_case(x: float) -> dict[str, float]:
    """Returns a metric it does not declare (unit unknown)."""
    return {"square": x * x}


@declare_metrics(value=("m", "a value"))
def wrong_return_case(x: float) -> dict[str, float]:
    """Returns the wrong metric name for x > 1, a non-mapping for x < 0."""
    if x < 0:
        return [x]  # type: ignore[return-value]
    return {"valeu": x} if x > 1 else {"value": x}


def crash_case(x: float) -> dict[str, float]:
    """Kills its worker process for x > 1 (as a segfault in the engine would)."""
    if x > 1.0:
        os._exit(3)
    return {"x": x}
