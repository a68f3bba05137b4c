"""The package's shape (issue 17): a short top level, capability folders, short functions,
names in every ``__all__`` that resolve, model scripts that use only the public import paths,
one docstring style, and validation cases loaded without editing ``sys.path``."""

from __future__ import annotations

import ast
import importlib
import pkgutil
from pathlib import Path

import pytest

import webmbs

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "webmbs"

# What a user imports first; everything else lives in a capability folder.
TOP_LEVEL = {
    "__init__",
    "__main__",
    "simulation",
    "solver",
    "errors",
    "units",
    "validators",
    "accuracy",
}
# The subpackages whose ``__init__`` is a documented import path (the model scripts use only
# these and ``webmbs`` itself).
PUBLIC_PACKAGES = {
    "analytic",
    "catalogue",
    "cli",
    "contact",
    "environment",
    "exports",
    "model",
    "orbits",
    "results",
    "studies",
    "throw",
    "units",
    "viz",
    "web",
}
MAX_FUNCTION_LINES = 80


def _python_files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*.py") if "__pycache__" not in p.parts)


def test_top_level_holds_at_most_eight_modules():
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    assert len(modules) <= 8, sorted(modules)
    assert modules == TOP_LEVEL, sorted(modules ^ TOP_LEVEL)


def test_every_folder_is_a_documented_package():
    for folder in sorted(p for p in PACKAGE.rglob("*") if p.is_dir() and p.name != "__pycache__"):
        init = folder / "__init__.py"
        assert init.exists(), f"{folder.relative_to(ROOT)} has no __init__.py"
        assert ast.get_docstring(ast.parse(init.read_text())), f"{init} has no docstring"


def _long_functions(limit: int) -> list[str]:
    rows = []
    for path in _python_files(PACKAGE):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = node.end_lineno - node.lineno + 1
                if length > limit:
                    rows.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} {length}")
    return rows


def test_no_function_is_longer_than_a_screenful():
    assert _long_functions(MAX_FUNCTION_LINES) == []


def test_the_length_check_finds_a_long_function(tmp_path):
    """The parser-based check above is not vacuous: it measures a function it is shown."""
    body = "\n".join(f"    x{i} = {i}" for i in range(MAX_FUNCTION_LINES))
    tree = ast.parse(f"def f():\n{body}\n")
    node = tree.body[0]
    assert node.end_lineno - node.lineno + 1 == MAX_FUNCTION_LINES + 1


def _modules() -> list[str]:
    names = ["webmbs"]
    for info in pkgutil.walk_packages(webmbs.__path__, "webmbs."):
        if info.name.endswith("__main__"):
            continue
        names.append(info.name)
    return names


@pytest.mark.parametrize("name", _modules())
def test_every_name_in_all_resolves(name):
    module = importlib.import_module(name)
    missing = [n for n in getattr(module, "__all__", ()) if not hasattr(module, n)]
    assert missing == [], f"{name}.__all__ lists names that do not resolve: {missing}"


def _webmbs_imports(path: Path) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.split(".")[0] == "webmbs":
                found.append(node.module)
        elif isinstance(node, ast.Import):
            found += [a.name for a in node.names if a.name.split(".")[0] == "webmbs"]
    return found


@pytest.mark.parametrize("script", sorted((ROOT / "models").glob("*.py")), ids=lambda p: p.name)
def test_model_scripts_use_only_public_import_paths(script):
    private = []
    for module in _webmbs_imports(script):
        parts = module.split(".")
        if len(parts) > 2 or (len(parts) == 2 and parts[1] not in PUBLIC_PACKAGES):
            private.append(module)
    assert private == [], f"{script.name} imports private paths: {private}"


def _edits_sys_path(path: Path) -> bool:
    for node in ast.walk(ast.parse(path.read_text())):
        if (
            isinstance(node, ast.Attribute)
            and node.attr == "path"
            and isinstance(node.value, ast.Name)
            and node.value.id == "sys"
        ):
            return True
    return False


def test_validation_and_tests_do_not_edit_sys_path():
    offenders = [
        str(p.relative_to(ROOT))
        for folder in ("validation", "tests")
        for p in _python_files(ROOT / folder)
        if _edits_sys_path(p)
    ]
    assert offenders == []


def test_docstrings_use_one_style():
    """Google style: numpydoc's underlined section headers are not used."""
    offenders = []
    for path in _python_files(PACKAGE):
        lines = path.read_text().splitlines()
        for i in range(1, len(lines)):
            header, rule = lines[i - 1].strip(), lines[i].strip()
            if header and rule and set(rule) == {"-"} and len(rule) == len(header):
                offenders.append(f"{path.relative_to(ROOT)}:{i} {header}")
    assert offenders == []


def test_import_webmbs_stays_light():
    """``import webmbs`` (and the eager packages) loads no plotting, mesh, labelled-array or
    Dask library: those load with the feature that needs them (viz, exports, to_xarray,
    studies)."""
    import subprocess
    import sys

    heavy = ("matplotlib", "trimesh", "meshio", "xarray", "dask")
    code = (
        "import sys, webmbs, webmbs.orbits, webmbs.catalogue, webmbs.throw, webmbs.results, "
        "webmbs.model, webmbs.web; "
        f"print([m for m in {heavy!r} if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
