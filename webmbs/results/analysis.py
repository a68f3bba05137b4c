"""Measurements on time series: periods, drifts, convergence orders.

Plain numpy on arrays or :class:`~webmbs.results.series.Series`; used by the validation cases and
useful in user scripts.
"""

from __future__ import annotations

import numpy as np

from webmbs.errors import InputError


def zero_crossings(t: np.ndarray, y: np.ndarray, direction: str = "up") -> np.ndarray:
    """Times where ``y`` crosses zero.

    Crossings are located by inverse quadratic interpolation through three samples (linear
    at the ends), which is exact to O(h^3) for smooth signals.

    Args:
        t: sample times [s].
        y: the signal at ``t``.
        direction: ``"up"`` (from below), ``"down"`` or ``"both"``.

    Returns:
        The crossing times [s].

    Raises:
        InputError: ``direction`` is none of the three.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    s = np.sign(y)
    idx = np.nonzero(s[:-1] * s[1:] < 0)[0]
    if direction == "up":
        idx = idx[y[idx] < 0]
    elif direction == "down":
        idx = idx[y[idx] > 0]
    elif direction != "both":
        raise InputError(f"'direction' must be one of ['up', 'down', 'both'] (got {direction!r})")
    out = []
    for i in idx:
        j = i - 1 if i > 0 else i
        if j + 2 < len(t):
            # inverse quadratic interpolation t(y) through three samples around the crossing
            ys, ts = y[j : j + 3], t[j : j + 3]
            if len(set(ys)) == 3:
                root = sum(
                    ts[a] * np.prod([(0.0 - ys[b]) / (ys[a] - ys[b]) for b in range(3) if b != a])
                    for a in range(3)
                )
                if t[i] <= root <= t[i + 1]:
                    out.append(root)
                    continue
        out.append(t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i]))
    return np.array(out)


def mean_period(t: np.ndarray, y: np.ndarray, offset: float | None = None) -> float:
    """Mean period of an oscillation from its upward crossings of its mean.

    Args:
        t: sample times [s].
        y: the oscillating signal at ``t``.
        offset: the level whose crossings count (default: the mean of ``y``).

    Returns:
        The mean period [s].

    Raises:
        InputError: fewer than two upward crossings are found.
    """
    y = np.asarray(y, dtype=float)
    centre = float(np.mean(y)) if offset is None else offset
    ups = zero_crossings(t, y - centre, "up")
    if len(ups) < 2:
        raise InputError(
            f"need at least two upward crossings to measure a period (got {len(ups)}); "
            "run longer or sample finer"
        )
    return float((ups[-1] - ups[0]) / (len(ups) - 1))


def drift_per_period(t: np.ndarray, y: np.ndarray, period: float) -> float:
    """The secular drift of ``y`` per period: the slope of a least-squares line, times ``period``.

    Args:
        t: sample times [s].
        y: the signal at ``t``.
        period: the period [s].

    Returns:
        The drift per period, in the unit of ``y``.
    """
    t = np.asarray(t, dtype=float)
    slope = np.polyfit(t - t[0], np.asarray(y, dtype=float) - y[0], 1)[0]
    return float(slope * period)


def convergence_order(sizes: np.ndarray, errors: np.ndarray) -> float:
    """Observed order p of errors ~ C h^p, from a least-squares fit in log-log.

    Args:
        sizes: the step sizes h.
        errors: the error at each step size.

    Returns:
        The order p.

    Raises:
        InputError: fewer than two errors, or an error that is not positive.
    """
    sizes = np.asarray(sizes, dtype=float)
    errors = np.asarray(errors, dtype=float)
    if len(sizes) < 2 or np.any(errors <= 0):
        raise InputError("need at least two positive errors to fit a convergence order")
    return float(np.polyfit(np.log(sizes), np.log(errors), 1)[0])
