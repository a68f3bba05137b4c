"""Load user code named on the command line or in a study spec: a script path or a module.

    module = load_script("models/square_web_spin.py")      # runs the file's top level
    build = resolve_callable("models/web_cases.py:build")  # a function from a file
    build = resolve_callable("webmbs.web.reference:reference_web")  # ... or from a module

A script is imported under a private module name, so running it again gives a fresh module
and its ``if __name__ == "__main__"`` block does not run.
"""

from __future__ import annotations

import importlib
import importlib.util
import itertools
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

from webmbs.errors import InputError

_counter = itertools.count()


def load_script(path: str | Path) -> ModuleType:
    """Import the Python file at ``path`` as a fresh module and return it."""
    path = Path(path)
    if path.suffix != ".py":
        raise InputError(f"'path' must be a .py file (got {str(path)!r})")
    if not path.is_file():
        raise InputError(f"'path' names no readable file (got {str(path)!r})")
    name = f"_webmbs_script_{path.stem}_{next(_counter)}"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise InputError(f"'path' cannot be imported as Python (got {str(path)!r})")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses and pickling look modules up by name
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    return module


def resolve_callable(target: str) -> Callable[..., Any]:
    """Return the callable named by ``"file.py:name"`` or ``"package.module:name"``."""
    if not isinstance(target, str) or target.count(":") != 1:
        raise InputError(
            f"'target' must look like 'file.py:function' or 'package.module:function' "
            f"(got {target!r})"
        )
    where, name = target.split(":")
    if where.endswith(".py"):
        module = load_script(where)
    else:
        try:
            module = importlib.import_module(where)
        except ImportError as exc:
            raise InputError(f"'target' names a module that cannot be imported: {exc}") from exc
    obj = getattr(module, name, None)
    if not callable(obj):
        public = sorted(n for n in vars(module) if not n.startswith("_"))
        raise InputError(
            f"'target': {where!r} has no callable {name!r} (it defines: {', '.join(public)})"
        )
    return obj
