"""Load validation case modules from a folder as a package, without editing ``sys.path``.

The folder (the checkout's ``validation/`` or a user's ``--cases`` folder) is registered
as a package under a private name (:data:`PACKAGE`, or ``PACKAGE_1``, ``PACKAGE_2`` ... for
further folders), so a case imports its folder's helpers with a relative import
(``from ._common import ...``). Each :func:`load_case_module` runs the case module afresh.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

from webmbs.errors import InputError

#: the private package name of the first folder of cases loaded (the checkout's)
PACKAGE = "_webmbs_validation"

# resolved folder -> its package name
_packages: dict[Path, str] = {}


def default_cases_dir() -> Path:
    """The ``validation/`` folder of the checkout this package is installed from."""
    return Path(__file__).resolve().parents[2] / "validation"


def cases_package(cases_dir: Path) -> str:
    """Register ``cases_dir`` as a package (once) and return its module name.

    Its ``__init__.py`` runs if it has one; a folder without one works as well.
    """
    folder = Path(cases_dir).resolve()
    name = _packages.get(folder)
    if name is not None and name in sys.modules:
        return name
    if name is None:
        name = PACKAGE if folder == default_cases_dir() else f"{PACKAGE}_{len(_packages) + 1}"
    init = folder / "__init__.py"
    if init.is_file():
        spec = importlib.util.spec_from_file_location(
            name, init, submodule_search_locations=[str(folder)]
        )
    else:
        spec = importlib.machinery.ModuleSpec(name, None, is_package=True)
        spec.submodule_search_locations = [str(folder)]
    assert spec is not None  # a .py file or a folder always gives one
    package = importlib.util.module_from_spec(spec)
    sys.modules[name] = package
    try:
        if spec.loader is not None:
            spec.loader.exec_module(package)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    _packages[folder] = name
    return name


def load_case_module(name: str, cases_dir: Path | None = None) -> ModuleType:
    """Run the case module ``name`` of ``cases_dir`` and return it.

    Args:
        name: The module's file stem (``"slack_threads"``).
        cases_dir: The folder of cases (default: :func:`default_cases_dir`).

    Returns:
        A fresh module (its top level runs at every call), registered as
        ``PACKAGE.name`` so that its relative imports and its dataclasses work.

    Raises:
        InputError: If the folder has no module ``name``.
    """
    folder = Path(cases_dir) if cases_dir is not None else default_cases_dir()
    path = folder / f"{name}.py"
    if not path.is_file():
        raise InputError(
            f"'name' must be a case module of {str(folder)!r} (got {name!r}: no {path.name})"
        )
    full = f"{cases_package(folder)}.{name}"
    spec = importlib.util.spec_from_file_location(full, path)
    assert spec is not None and spec.loader is not None  # a .py file always has one
    module = importlib.util.module_from_spec(spec)
    sys.modules[full] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(full, None)
        raise
    return module


__all__ = ["PACKAGE", "cases_package", "default_cases_dir", "load_case_module"]
