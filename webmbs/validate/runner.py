"""Discover and run the validation cases, write the Markdown report and the JSON list.

Cases live in the repository's ``validation/`` folder, one module per topic, each with a
function ``run(ctx: Context) -> list[CaseResult]``. The folder is found next to the
installed package (an editable install from a checkout) or given with ``--cases``, and
loaded as a package (:mod:`webmbs.validate.loading`).
"""

from __future__ import annotations

import fnmatch
import json
import time
import traceback
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from webmbs.errors import InputError
from webmbs.results.files import atomic_write
from webmbs.validate.case import CaseResult, Context
from webmbs.validate.loading import default_cases_dir, load_case_module


def discover(cases_dir: Path) -> list[Path]:
    """Case modules in ``cases_dir`` (files ``*.py`` not starting with an underscore)."""
    if not cases_dir.is_dir():
        raise InputError(
            f"'cases' must be a folder of validation cases (got {str(cases_dir)!r}, which does "
            "not exist); run from a source checkout installed with pip install -e, or pass "
            "--cases PATH"
        )
    return sorted(p for p in cases_dir.glob("*.py") if not p.name.startswith("_"))


@dataclass(frozen=True)
class ModuleOutcome:
    """What one case module gave: its checks, its wall time [s], and its traceback if it
    failed."""

    module: str
    results: tuple[CaseResult, ...]
    seconds: float
    error: str = ""


def run_cases(
    out_dir: Path,
    cases_dir: Path | None = None,
    quick: bool = False,
    patterns: Sequence[str] = (),
    progress=print,
    modules: Sequence[str] = (),
) -> list[ModuleOutcome]:
    """Run every case module, or those whose file stem contains one of ``patterns``, or
    exactly those named in ``modules``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    outcomes = []
    for path in discover(cases_dir or default_cases_dir()):
        if patterns and not any(fnmatch.fnmatch(path.stem, f"*{p}*") for p in patterns):
            continue
        if modules and path.stem not in modules:
            continue
        t0 = time.perf_counter()
        try:
            results = tuple(
                load_case_module(path.stem, path.parent).run(Context(out_dir=out_dir, quick=quick))
            )
            error = ""
        except Exception:  # a broken case is reported as a failure, the others still run
            results, error = (), traceback.format_exc()
        outcome = ModuleOutcome(path.stem, results, time.perf_counter() - t0, error)
        outcomes.append(outcome)
        if progress:
            for r in results:
                flag = "PASS" if r.passed else "FAIL"
                progress(
                    f"{flag} {r.name}: {r.quantity} = {r.measured:.6g} (ref {r.reference:.6g}"
                    f", rel err {r.rel_error:.2e} <= {r.tolerance:.1e}?)"
                )
            if error:
                progress(f"ERROR in {path.name}:\n{error}")
    return outcomes


def all_results(outcomes: Sequence[ModuleOutcome]) -> list[CaseResult]:
    """Every check of every module, in order."""
    return [r for o in outcomes for r in o.results]


def succeeded(outcomes: Sequence[ModuleOutcome]) -> bool:
    """True if every case ran and passed."""
    return all(not o.error and all(r.passed for r in o.results) for o in outcomes) and bool(
        all_results(outcomes)
    )


def write_json(outcomes: Sequence[ModuleOutcome], path: Path) -> Path:
    """The JSON list of checks (see :mod:`webmbs.validate.case` for the keys)."""
    payload = [r.as_dict() for r in all_results(outcomes)]
    payload += [
        {
            "name": f"{o.module}: module error",
            "quantity": "case module ran",
            "measured": 0.0,
            "reference": 1.0,
            "rel_error": 1.0,
            "tolerance": 0.0,
            "passed": False,
            "detail": o.error,
        }
        for o in outcomes
        if o.error
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, lambda fh: fh.write(json.dumps(payload, indent=2)), mode="w")
    return path


def markdown_cell(text: str) -> str:
    """Escape the pipes of a Markdown table cell."""
    return text.replace("|", "\\|")


def write_report(outcomes: Sequence[ModuleOutcome], out_dir: Path, quick: bool) -> Path:
    """A Markdown report with a summary table, one section per module and its plots."""
    results = all_results(outcomes)
    n_pass = sum(r.passed for r in results)
    lines = [
        "# webmbs validation report",
        "",
        f"{n_pass} of {len(results)} checks passed"
        + (" (quick mode: shortened runs)" if quick else "")
        + ".",
        "",
        "| check | quantity | measured | reference | rel. error | tolerance | result |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r.name} | {markdown_cell(r.quantity)} | {r.measured:.6g} {r.unit} | "
            f"{r.reference:.6g} {r.unit}"
            f" | {r.rel_error:.2e} | {r.tolerance:.1e} | {'pass' if r.passed else '**FAIL**'} |"
        )
    for o in outcomes:
        lines += ["", f"## {o.module} ({o.seconds:.1f} s)", ""]
        if o.error:
            lines += ["**The case module failed:**", "", "```", o.error, "```"]
        for r in o.results:
            lines += [
                f"### {r.name}",
                "",
                f"- quantity: {r.quantity}",
                f"- measured {r.measured:.8g} {r.unit}, reference {r.reference:.8g} "
                f"{r.unit}, relative error {r.rel_error:.3e}, tolerance {r.tolerance:.1e}: "
                f"**{'pass' if r.passed else 'FAIL'}**",
                f"- reference: {r.source}",
                f"- tolerance: {r.tolerance_reason}",
            ]
            if r.detail:
                lines.append(f"- detail: {r.detail}")
            lines += [f"\n![{Path(p).stem}]({Path(p).name})" for p in r.plots]
            lines.append("")
    path = out_dir / "report.md"
    atomic_write(path, lambda fh: fh.write("\n".join(lines) + "\n"), mode="w")
    return path
