"""The documentation site: it builds strictly, its examples run, its references exist."""

from __future__ import annotations

import ast
import importlib
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = sorted(p for p in DOCS.rglob("*.md") if "api" not in p.parts)


def load_hooks():
    """docs/hooks.py, the site's MkDocs hooks."""
    spec = importlib.util.spec_from_file_location("docs_hooks", DOCS / "hooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.skipif(shutil.which("mkdocs") is None, reason="mkdocs is installed by the docs extra")
def test_mkdocs_build_strict(tmp_path):
    """`mkdocs build --strict` passes: no warning from MkDocs, griffe or mkdocstrings."""
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    wall = time.perf_counter() - start
    warnings = [line for line in proc.stderr.splitlines() if line.startswith(("WARNING", "ERROR"))]
    assert proc.returncode == 0, f"{len(warnings)} warnings in {wall:.0f} s:\n" + "\n".join(
        warnings or [proc.stderr[-3000:]]
    )
    assert (tmp_path / "index.html").is_file()
    assert (tmp_path / "api" / "web" / "index.html").is_file()


def test_design_notes_fill_the_nav():
    """Every docs/design/*.md is in the nav's Design notes section, titled by its H1."""
    hooks = load_hooks()
    section = hooks.design_section()["Design notes"]
    paths = {entry if isinstance(entry, str) else next(iter(entry.values())) for entry in section}
    on_disk = {f"design/{p.name}" for p in (DOCS / "design").glob("*.md")}
    assert paths == on_disk
    for entry in section[1:]:
        ((title, path),) = entry.items()
        assert f"\n# {title}" in "\n" + (DOCS / path).read_text()


def test_api_pages_cover_the_public_packages():
    """Each public package of tests/test_shape.py has its reference page (units: on webmbs's)."""
    tree = ast.parse((ROOT / "tests" / "test_shape.py").read_text())
    public = next(
        ast.literal_eval(node.value)
        for node in tree.body
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "PUBLIC_PACKAGES"
    )
    index = (DOCS / "api" / "index.md").read_text()
    for name in sorted(public):
        page = DOCS / "api" / f"{name}.md"
        assert page.is_file() or f"::: webmbs.{name}\n" in index, name


def python_blocks() -> list:
    """(page, index, code) of every python block in the guide pages, minus the README's."""
    readme = (ROOT / "README.md").read_text()
    blocks = []
    for page in PAGES:
        for i, code in enumerate(re.findall(r"```python\n(.*?)```", page.read_text(), re.S)):
            if code not in readme:
                name = str(page.relative_to(DOCS))
                blocks.append(pytest.param(name, i, code, id=f"{name}:{i}"))
    return blocks


@pytest.mark.parametrize(("page", "index", "code"), python_blocks())
def test_docs_python_blocks_run(page, index, code, tmp_path, monkeypatch):
    """Every python example of the guide runs as written; a run it makes is complete."""
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": f"docs_{index}"}
    exec(compile(code, f"docs/{page}", "exec"), namespace)
    res = namespace.get("res")
    if res is not None:
        assert res.complete


DOTTED = re.compile(r"`(webmbs(?:\.\w+)+)")
PATH = re.compile(r"`((?:models|validation|tools|tests|webmbs|docs)/[\w./-]*)`")


def resolves(dotted: str) -> bool:
    """Whether ``webmbs.a.b.c`` is a module or an attribute reachable from one."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        try:
            for name in parts[cut:]:
                obj = getattr(obj, name)
        except AttributeError:
            return False
        return True
    return False


def test_docs_name_what_exists():
    """Every `webmbs.x.y` and every repository path the pages and README quote exists."""
    missing = []
    for page in [*PAGES, ROOT / "README.md"]:
        text = page.read_text()
        missing += [f"{page.name}: {d}" for d in set(DOTTED.findall(text)) if not resolves(d)]
        paths = {p for p in PATH.findall(text) if "NAME" not in p}
        missing += [f"{page.name}: {p}" for p in paths if not (ROOT / p).exists()]
    assert sorted(missing) == []
