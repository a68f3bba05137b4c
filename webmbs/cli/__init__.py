"""The ``webmbs`` command line, the demo, and the model-script convention
(``--quick``/``--out`` flags, ``PARAMETERS`` tables, loading user scripts)."""

from __future__ import annotations

import importlib
from typing import Any

# name -> submodule, imported on first use (so that ``import webmbs`` stays light)
_WHERE = {
    "main": "main",
    "script_args": "scripting",
    "resolve_parameters": "modelscript",
    "ModelScript": "modelscript",
    "load_script": "loading",
    "resolve_callable": "loading",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
