"""The argument parser of ``webmbs``: one subparser per command, each bound to its function."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from webmbs.cli.export import EXPORT_FORMATS, export_command
from webmbs.cli.info import info_command
from webmbs.cli.run import run_command
from webmbs.cli.scripting import positive_int
from webmbs.cli.suites import bench_command, validate_command


def build_parser(description: str = "") -> argparse.ArgumentParser:
    """The argument parser of every subcommand (``args.func`` runs the command).

    Args:
        description: The text of ``webmbs --help``.
    """
    parser = argparse.ArgumentParser(prog="webmbs", description=description)
    sub = parser.add_subparsers(dest="command", required=True)
    _add_validate(sub)
    _add_bench(sub)
    _add_demo(sub)
    _add_run(sub)
    _add_export(sub)
    _add_info(sub)
    from webmbs.studies import cli as studies_cli

    p = sub.add_parser("study", help="run a study spec on Dask; write table, maps, sensitivity")
    studies_cli.add_arguments(p)
    p.set_defaults(func=studies_cli.run)
    return parser


def positive_float(text: str) -> float:
    """An argparse type: a finite number > 0 (``--orbits``, ``--t-end``)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number (got {text!r})") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be > 0 (got {text!r})")
    return value


def _add_validate(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("validate", help="run the validation cases, write report and JSON")
    p.add_argument("--out", default="out/validation", help="report folder (default %(default)s)")
    p.add_argument("--json", help="path of the JSON list of checks")
    p.add_argument("--quick", action="store_true", help="shortened runs")
    p.add_argument("-k", action="append", help="run only case modules matching this")
    p.add_argument("--cases", help="folder of case modules (default: the checkout's validation/)")
    p.set_defaults(func=validate_command)


def _add_bench(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="run the benchmarks")
    p.add_argument("--json", help="path of the JSON list of cases")
    p.add_argument(
        "--repeat", type=positive_int, default=3, help="best of N runs (default %(default)s)"
    )
    p.add_argument("-k", action="append", help="run only cases whose name contains this")
    p.set_defaults(func=bench_command)


def _add_demo(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="dumbbell demo: simulate, validate, plot, export")
    p.add_argument("--out", default="out/demo", help="output folder (default %(default)s)")
    p.add_argument("--quick", action="store_true", help="shortened run")
    p.set_defaults(func=_demo)


def _demo(args: argparse.Namespace) -> int:
    from webmbs.cli import demo

    return demo.main(Path(args.out), quick=args.quick)


def _add_run(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run a model script; write results, figures and exports")
    p.add_argument("model", help="model script (models/NAME.py or any path)")
    p.add_argument(
        "--param", action="append", metavar="NAME=VALUE", help="set a parameter (repeatable)"
    )
    length = p.add_mutually_exclusive_group()
    length.add_argument("--orbits", type=positive_float, help="run for N orbit periods")
    length.add_argument("--t-end", type=positive_float, metavar="S", help="run for S seconds")
    p.add_argument("--out", default="out/run", help="output folder (default %(default)s)")
    p.add_argument("--every", type=positive_int, help="VTK frame stride (default: <= 200 frames)")
    p.add_argument("--gif", action="store_true", help="also write an animation (GIF)")
    p.add_argument("--no-exports", action="store_true", help="results file only")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run_command)


def _add_export(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("export", help="export a results file for visual inspection")
    p.add_argument("result", help="a results file (.npz) written by webmbs")
    p.add_argument("--format", required=True, choices=EXPORT_FORMATS)
    p.add_argument("--out", help="output path (pvd: a folder); default beside RESULT")
    p.add_argument("--frame", type=int, default=-1, help="sample index for glb/ply/png (-1: last)")
    p.add_argument("--every", type=positive_int, default=1, help="pvd sample stride")
    p.add_argument("--max-frames", type=positive_int, default=60, help="gif frames")
    p.add_argument("--coordinates", choices=("relative", "inertial"), default="relative")
    p.set_defaults(func=export_command)


def _add_info(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("info", help="print a summary of a results file's model, run and series")
    p.add_argument("result", help="a results file (.npz) written by webmbs")
    p.add_argument(
        "--full",
        action="store_true",
        help="also the integrator, the model's parameters and the series table",
    )
    p.set_defaults(func=info_command)


__all__ = ["build_parser", "positive_float"]
