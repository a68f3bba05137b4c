"""MkDocs hooks of the webmbs site (declared in mkdocs.yml ``hooks:``).

- ``on_config``: the nav's "Design notes" entry becomes a section of docs/design/index.md
  and every other docs/design/*.md, titled by its ``# H1`` (up to a colon), so a note added
  or removed never breaks the build; and a Markdown preprocessor turns the reST roles still
  found in docstrings (``:class:`~webmbs.web.mesh.WebMesh` ``) into code spans (`WebMesh`), and a
  line's closing ``::`` into ``:``, so they read as Markdown.
- ``on_page_markdown``: fills the page's markers:
  ``<!-- validation table -->`` and the other markers of ``tools/readme_tables.py``
  (tables from docs/data/*.json, made by the same code as the README's);
  ``<!-- submodules webmbs.PKG -->`` (one ``:::`` block per public module of the package,
  found on disk, so the API reference follows the code);
  ``<!-- top-level names -->`` (``webmbs.__all__`` and the module each name comes from,
  read statically from webmbs/__init__.py);
  ``<!-- design notes -->`` (the list of design notes and their titles).

Nothing here imports webmbs: the site builds from the source files alone.
"""

from __future__ import annotations

import ast
import importlib.util
import logging
import re
from pathlib import Path
from types import ModuleType

from markdown import Extension, Markdown
from markdown.preprocessors import Preprocessor
from mkdocs.plugins import event_priority

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
DESIGN = DOCS / "design"
PACKAGE = ROOT / "webmbs"
NAV_ENTRY = "Design notes"

log = logging.getLogger("mkdocs.plugins.webmbs")


def load_tables() -> ModuleType:
    """tools/readme_tables.py, the one place that turns the JSON files into tables."""
    spec = importlib.util.spec_from_file_location("readme_tables", ROOT / "tools/readme_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


TABLES = load_tables()


# -- design notes --------------------------------------------------------------------------


def note_title(path: Path, short: bool = True) -> str:
    """The note's first ``# H1`` (``short``: up to a colon, for the nav), else its file name."""
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("# "):
            title = line[2:].strip()
            return title.split(":")[0].strip() if short else title
    return path.stem.replace("-", " ").capitalize()


def design_notes() -> list[Path]:
    """docs/design/*.md except the index, the reliability note first, then by file name."""
    notes = sorted(p for p in DESIGN.glob("*.md") if p.name != "index.md")
    return sorted(notes, key=lambda p: p.name != "reliability.md")


def design_section() -> dict:
    """The nav section: the index, then every note titled by its H1."""
    entries: list = ["design/index.md"]
    entries += [{note_title(p): f"design/{p.name}"} for p in design_notes()]
    return {NAV_ENTRY: entries}


# -- reST roles in docstrings --------------------------------------------------------------

ROLE = re.compile(r":(?:py:)?(?:mod|class|func|meth|attr|data|exc|obj|const):`(~?)([^`]+)`")
LITERAL = re.compile(r"(\S)::$")


def role_to_code(match: re.Match[str]) -> str:
    """``:class:`a.b.C` `` -> `` `a.b.C` ``; with ``~``, the last name only (as Sphinx)."""
    tilde, target = match.groups()
    return f"`{target.rsplit('.', 1)[-1] if tilde else target}`"


class ReSTRoles(Preprocessor):
    """Sphinx roles become code spans, a closing ``::`` a colon."""

    def run(self, lines: list[str]) -> list[str]:
        return [LITERAL.sub(r"\1:", ROLE.sub(role_to_code, line)) for line in lines]


class ReSTRolesExtension(Extension):
    """Registers :class:`ReSTRoles` before every other preprocessor."""

    def extendMarkdown(self, md: Markdown) -> None:  # noqa: N802 (Markdown's name)
        md.preprocessors.register(ReSTRoles(md), "webmbs_rest_roles", 40)


# -- config --------------------------------------------------------------------------------


@event_priority(100)  # before mkdocstrings reads the Markdown extensions
def on_config(config):
    """Fill the Design notes section; add the reST-role preprocessor to every page's Markdown."""
    config.markdown_extensions.append(ReSTRolesExtension())
    nav = config.nav or []
    for i, entry in enumerate(nav):
        if isinstance(entry, dict) and NAV_ENTRY in entry:
            nav[i] = design_section()
            return config
    log.warning("mkdocs.yml's nav has no %r entry for the hook to fill", NAV_ENTRY)
    return config


def notes_list() -> str:
    """A Markdown list of the design notes with their whole titles."""
    return "\n".join(f"- [{note_title(p, short=False)}]({p.name})" for p in design_notes())


# -- the API reference ---------------------------------------------------------------------


def public_modules(package: str) -> list[str]:
    """Dotted names of the package's public modules and subpackages, depth first, on disk."""
    folder = ROOT.joinpath(*package.split("."))
    names = []
    for path in sorted(folder.iterdir()):
        if path.name.startswith("_"):
            continue
        if path.suffix == ".py":
            names.append(f"{package}.{path.stem}")
        elif (path / "__init__.py").is_file():
            names.append(f"{package}.{path.name}")
            names += public_modules(f"{package}.{path.name}")
    return names


def submodule_blocks(package: str) -> str:
    """One mkdocstrings block per public module of ``package``."""
    return "\n\n".join(f"::: {name}" for name in public_modules(package))


def top_level_names() -> dict[str, str]:
    """``webmbs.__all__`` -> the module each name is imported (or lazily loaded) from."""
    tree = ast.parse((PACKAGE / "__init__.py").read_text(encoding="utf-8"))
    source: dict[str, str] = {}
    exported: list[str] = []
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module:
            source.update({a.asname or a.name: node.module for a in node.names})
        elif isinstance(node, ast.Assign) and isinstance(node.value, (ast.List, ast.Dict)):
            target = node.targets[0]
            if isinstance(target, ast.Name) and target.id == "__all__":
                exported = list(ast.literal_eval(node.value))
            elif isinstance(target, ast.Name) and target.id == "_LAZY":
                source.update(ast.literal_eval(node.value))
    return {name: defining_module(name, source.get(name, "webmbs")) for name in exported}


def defining_module(name: str, module: str, depth: int = 5) -> str:
    """The module that defines ``name``, following ``from X import name`` from ``module``."""
    parts = module.split(".")
    path = ROOT.joinpath(*parts).with_suffix(".py")
    if not path.is_file():
        path = ROOT.joinpath(*parts, "__init__.py")
    if depth == 0 or not path.is_file():
        return module
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        imported = isinstance(node, ast.ImportFrom) and node.module and node.level == 0
        if imported and any((a.asname or a.name) == name for a in node.names):
            return defining_module(name, node.module, depth - 1)
    return module


def names_table() -> str:
    """The top-level names, each linked to the reference of its module."""
    lines = ["| name | from |", "|---|---|"]
    for name, module in sorted(top_level_names().items(), key=lambda kv: kv[0].lower()):
        lines.append(f"| `webmbs.{name}` | [`{module}`][{module}] |")
    return "\n".join(lines)


# -- markers -------------------------------------------------------------------------------

SUBMODULES = re.compile(r"<!-- submodules ([\w.]+) -->")


def on_page_markdown(markdown: str, page, config, files) -> str:
    """Fill the page's markers (see the module docstring)."""
    try:
        markdown = TABLES.render(markdown)
    except (OSError, ValueError, KeyError) as error:
        log.warning("%s: the tables could not be made from docs/data: %s", page.file.src_uri, error)
    markdown = SUBMODULES.sub(lambda m: submodule_blocks(m.group(1)), markdown)
    markdown = markdown.replace("<!-- top-level names -->", names_table())
    return markdown.replace("<!-- design notes -->", notes_list())
