"""A web row's cost over a window of spins, and against the taut web in the same run.

A robot run's first spin is its start-up (the robots leave the hub, the threads near them
settle), and a long run's later spins cost more as the robots crawl out; the rows with a
window (``BenchCase.timed_after_spins``) time the spins after the first ones, and those with
a taut baseline (``BenchCase.taut_build``) also run the same web without robots over the
same spins with its default (taut) solver:

* ``timed_spins``: ``[first, last]`` spin periods of the window (None: the whole run);
* ``wall_per_spin_s``: the window's wall time per spin [s] (the whole run's elsewhere);
* ``taut_wall_per_spin_s``: the taut web's, over the same window [s];
* ``ratio_vs_taut``: the first over the second (issue 18's goal for the 401-node web with
  four robots over spins 2 to 10 is at most 3).
"""

from __future__ import annotations

from typing import Any

import numpy as np

WINDOW_KEYS = ("timed_spins", "taut_wall_per_spin_s", "ratio_vs_taut")


def window_wall_per_spin(traj: Any, spin_period: float, first_spin: float) -> float:
    """Wall time per spin [s] of ``traj`` from ``first_spin`` spin periods to its end.

    Args:
        traj: an :class:`webmbs.engine.Trajectory` with a sample at ``first_spin`` periods
            (its samples' wall clock ``sample_wall_times`` [s] and ``time`` [s]).
        spin_period: the web's spin period [s].
        first_spin: where the window starts [spin periods], before the run's end.

    Returns:
        The window's wall time over its simulated time, times the spin period [s].
    """
    time = np.asarray(traj.time, dtype=float)
    start = first_spin * spin_period
    k = int(np.searchsorted(time, start - 1e-9 * spin_period))
    if k >= len(time) - 1 or abs(time[k] - start) > 1e-6 * spin_period:
        raise ValueError(
            f"no sample at the window's start, {first_spin} spins ({start:.6g} s), before "
            f"the run's end at {time[-1]:.6g} s"
        )
    wall = float(traj.sample_wall_times[-1] - traj.sample_wall_times[k])
    return wall * spin_period / float(time[-1] - time[k])


def window_keys(
    first_spin: float, sim_time: float, spin_period: float, wall: float, taut_wall: float | None
) -> dict[str, Any]:
    """The row's window keys: the window ``[first_spin, end]`` [spins], its ``wall`` per
    spin [s] and the taut web's ``taut_wall`` per spin [s] (None: no baseline)."""
    return {
        "timed_spins": [first_spin, sim_time / spin_period],
        "wall_per_spin_s": wall,
        "taut_wall_per_spin_s": taut_wall,
        "ratio_vs_taut": None if taut_wall is None else wall / taut_wall,
    }


__all__ = ["WINDOW_KEYS", "window_keys", "window_wall_per_spin"]
