"""A run's results: the labelled series (:class:`Results`, :class:`Series`), their files,
and measurements on time series."""

from __future__ import annotations

import importlib
from typing import Any

# name -> submodule, imported on first use (so that ``import webmbs`` stays light)
_WHERE = {
    "Results": "series",
    "Series": "series",
    "FileSummary": "files",
    "read_header": "files",
    "summarize": "files",
    "atomic_write": "files",
    "make_folder": "files",
    "zero_crossings": "analysis",
    "mean_period": "analysis",
    "drift_per_period": "analysis",
    "convergence_order": "analysis",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
