"""Refuse, before it starts, a run whose stored samples would not fit in memory."""

from __future__ import annotations

import os

from webmbs.errors import InputError


def _available_memory() -> float:
    """Memory the process can still take without swapping [bytes]."""
    try:
        import psutil  # a dependency of dask.distributed

        return float(psutil.virtual_memory().available)
    except ImportError:  # pragma: no cover - psutil comes with webmbs's dependencies
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))


def check_sample_memory(n_samples: int, n_nodes: int, interval: float) -> None:
    """Refuse a run whose stored samples would not fit in memory, before it starts.

    Each sample keeps every node's position and velocity (48 bytes a node), and assembling
    the trajectory copies them once more; so the samples may take at most half the memory
    available (a run that does not fit is killed by the kernel with nothing saved).

    Args:
        n_samples: the samples the run will store.
        n_nodes: the nodes of each sample.
        interval: the output interval [s] (named in the error with one that fits).

    Raises:
        InputError: the samples would not fit.
    """
    need = float(n_samples) * n_nodes * 48.0
    have = _available_memory()
    if 2.0 * need > have:
        longest = interval * 4.0 * need / have  # samples in a quarter of the memory
        raise InputError(
            f"'output_interval' {interval:.6g} s: the run would store {n_samples:.4g} samples "
            f"of {n_nodes} nodes' positions and velocities ({need / 1e9:.3g} GB, twice that "
            f"while the trajectory is assembled), but only {have / 1e9:.3g} GB of memory "
            f"is available; store fewer samples (output_interval >= {longest:.3g} s, or "
            "fewer samples per spin), or give a shorter 'duration' (fewer 'orbits')"
        )
