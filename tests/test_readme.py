"""The README: its two commands, its API script, its tables and links, and its length."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
MAX_LINES = 200


def readme() -> str:
    return README.read_text()


def load_tables():
    """tools/readme_tables.py, which writes the README's tables."""
    spec = importlib.util.spec_from_file_location("readme_tables", ROOT / "tools/readme_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_readme_is_short():
    """At most 200 lines: the rest lives on the documentation site."""
    assert len(readme().splitlines()) <= MAX_LINES


def test_readme_starts_with_the_two_commands():
    """The first block installs and runs the demo, then installs and runs the tests as CI does."""
    first = re.search(r"```bash\n(.*?)```", readme(), re.S)
    assert first is not None and readme().index(first.group(0)) < 40
    lines = first.group(1).splitlines()
    assert lines[0].startswith("pip install -e . && webmbs demo")
    assert lines[1].startswith("pip install -e '.[test]' && python -m pytest -q")
    ci = (ROOT / ".ci/run").read_text()
    assert "pip install -e '.[test]'" in ci and "python -m pytest -q" in ci


def test_readme_demo_command_exists():
    """`webmbs demo` is a command of the installed entry point."""
    from webmbs.cli.main import main

    with pytest.raises(SystemExit) as exit_info:
        main(["demo", "--help"])
    assert exit_info.value.code == 0


def test_readme_python_blocks_run(tmp_path, monkeypatch):
    """Every python block of the README executes as written and its run is complete."""
    blocks = re.findall(r"```python\n(.*?)```", readme(), re.S)
    assert len(blocks) >= 1
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        namespace: dict = {}
        exec(compile(block, "README.md", "exec"), namespace)
        assert namespace["res"].complete


def test_readme_tables_match_the_data():
    """The headline tables are what tools/readme_tables.py makes from docs/data/*.json."""
    tables = load_tables()
    text = readme()
    assert tables.render(text) == text, "run: python tools/readme_tables.py"
    for marker in ("validation headline", "bench headline"):
        block = text.split(f"<!-- {marker} -->")[1].split(f"<!-- /{marker} -->")[0]
        assert "\n| `" in block, f"no table rows under <!-- {marker} -->"


def test_readme_names_every_folder():
    """The folder table has a line for every package folder and every top-level folder."""
    text = readme()
    folders = [p.name for p in (ROOT / "webmbs").iterdir() if (p / "__init__.py").is_file()]
    missing = [f for f in folders if f"| `webmbs/{f}/` |" not in text]
    missing += [
        f for f in ("models", "validation", "tests", "tools", "docs") if f"| `{f}/` |" not in text
    ]
    assert not missing


def test_readme_links_exist():
    """Every relative link of the README points at a file of the repository."""
    links = re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", readme())
    assert links
    assert [link for link in links if not (ROOT / link).exists()] == []
