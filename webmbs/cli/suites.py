"""``webmbs validate`` and ``webmbs bench``: the validation cases and the benchmarks.

``validate`` exits with status 1 if any check fails; its JSON lists one object per check
with ``name, quantity, measured, reference, rel_error, tolerance, passed``. ``bench`` JSON
lists one object per case with ``name, wall_s, sim_time_s, steps, real_time_factor,
ratio_vs_scipy_analytic``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from webmbs.errors import InputError


def validate_command(args: argparse.Namespace) -> int:
    """Run the validation cases, write the report and the JSON list of checks.

    Returns:
        The exit status: 0 if every check passed, else 1.
    """
    from webmbs.validate import runner

    out = Path(args.out)
    cases = Path(args.cases) if args.cases else None
    stems = [path.stem for path in runner.discover(cases or runner.default_cases_dir())]
    check_patterns("validation case module", args.k, stems, glob=True)
    outcomes = runner.run_cases(out, cases, args.quick, args.k or ())
    report = runner.write_report(outcomes, out, args.quick)
    runner.write_json(outcomes, Path(args.json) if args.json else out / "validation.json")
    results = runner.all_results(outcomes)
    ok = runner.succeeded(outcomes)
    print(f"{sum(r.passed for r in results)}/{len(results)} checks passed; report: {report}")
    return 0 if ok else 1


def bench_command(args: argparse.Namespace) -> int:
    """Run the benchmark cases (and write their JSON list); the exit status (0)."""
    from webmbs.bench import runner as bench

    check_patterns("benchmark case", args.k, [c.name for c in (*bench.CASES, *bench.STUDY_CASES)])
    rows = bench.run_all(args.k or None, repeat=args.repeat)
    if args.json:
        print(f"wrote {bench.write_json(rows, Path(args.json))}")
    return 0


def check_patterns(
    what: str, patterns: Sequence[str] | None, names: Sequence[str], glob: bool = False
) -> None:
    """Check that every ``-k`` pattern matches a name.

    Args:
        what: What the names are, for the message ("benchmark case").
        patterns: The ``-k`` patterns (None: no pattern).
        names: The names to match.
        glob: Match as the ``fnmatch`` pattern ``*PATTERN*`` (how validate picks its
            modules) instead of as a part of a name.

    Raises:
        InputError: Naming the first pattern that matches nothing and the closest names.
    """
    import difflib
    import fnmatch

    for pattern in patterns or ():
        if glob:
            found = any(fnmatch.fnmatch(name, f"*{pattern}*") for name in names)
        else:
            found = any(pattern in name for name in names)
        if not found:
            close = difflib.get_close_matches(pattern, list(names), n=3, cutoff=0.4)
            hint = f"; closest: {close}" if close else ""
            raise InputError(
                f"'-k' {pattern!r} matches no {what}{hint}; the {what}s: {sorted(names)}"
            )


__all__ = ["bench_command", "check_patterns", "validate_command"]
