"""Figures: headless matplotlib plots of runs (comparisons with the analytic references,
standard figure sets), each written atomically."""

from __future__ import annotations

import importlib
from typing import Any

# name -> submodule, imported on first use (so that ``import webmbs`` stays light)
_WHERE = {
    "save_figure": "plotting",
    "compare_plot": "plotting",
    "series_plot": "plotting",
    "write_figure_set": "figures",
    "write_standard_figures": "figures",
    "write_mmet_figures": "figures",
    "write_web_figure_set": "figures",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
