"""``webmbs study SPEC [--out DIR] [--scheduler ADDRESS | --workers N] [--quick]``.

Reads the study spec (:mod:`webmbs.studies.spec`), runs it on Dask
(:func:`webmbs.studies.run_study`; a killed study started again resumes), then writes the
stability maps (:mod:`webmbs.studies.maps`) and the sensitivity tables
(:mod:`webmbs.studies.sensitivity`) into the study folder. Exit status 0 when every case
ran, 1 when some failed (their errors are in the table), 2 for a bad spec or argument.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from webmbs.cli.scripting import positive_int
from webmbs.errors import InputError

if TYPE_CHECKING:  # Dask and matplotlib load only when a study runs
    from webmbs.studies.spec import StudySpec
    from webmbs.studies.table import StudyTable


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``study`` command's arguments to ``parser``."""
    parser.add_argument("spec", metavar="SPEC", help="the study spec (a TOML file)")
    parser.add_argument("--out", help="study folder (default: the spec's 'out')")
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="a running Dask scheduler, tcp://host:port ('local': a local cluster; "
        "default: the spec's 'scheduler', else local)",
    )
    parser.add_argument(
        "--workers",
        type=positive_int,
        metavar="N",
        help="local worker processes (default: one per core); runs locally even if the spec "
        "names a scheduler",
    )
    parser.add_argument("--quick", action="store_true", help="the spec's small quick design")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")


def _one_cluster(scheduler: str | None, workers: int | None) -> None:
    """``--scheduler`` names a running cluster, ``--workers`` starts one: not both."""
    if scheduler is not None and workers is not None:
        raise InputError(
            f"give '--scheduler' or '--workers', not both (got --scheduler {scheduler!r} "
            f"and --workers {workers!r}): --workers N starts a local cluster of N workers, "
            "--scheduler ADDRESS uses a running one"
        )


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc) or type(exc).__name__


def run_spec(
    spec: StudySpec,
    *,
    out: str | Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool = True,
) -> tuple[StudyTable, dict[str, Any]]:
    """Run ``spec`` and write its maps and sensitivity tables; ``out``, ``scheduler``
    (``"local"``: a local cluster) and ``workers`` override the spec's. Returns the table
    and the written paths by kind."""
    _one_cluster(scheduler, workers)
    from webmbs.results.files import make_folder

    folder = make_folder(Path(out) if out is not None else spec.out, "the study folder")
    address = spec.scheduler if scheduler is None else scheduler
    if address == "local" or (workers is not None and scheduler is None):
        address = None
    from webmbs.studies.maps import stability_maps
    from webmbs.studies.runner import run_study
    from webmbs.studies.sensitivity import write_sensitivity

    table = run_study(
        spec.function,
        spec.design,
        folder,
        fixed=spec.fixed,
        scheduler=address,
        n_workers=workers if workers is not None else (spec.workers if address is None else None),
        progress=progress,
    )
    paths: dict[str, Any] = {"csv": folder / "study.csv", "json": folder / "study.json"}
    if spec.pairs and spec.metric in table.metrics:
        paths["maps"] = stability_maps(table, folder, pairs=spec.pairs, metric=spec.metric)
    paths.update(write_sensitivity(table, folder, verdict=spec.verdict, bins=spec.bins))
    return table, paths


def run(args: argparse.Namespace) -> int:
    """Run the ``study`` command; returns the exit status (module notes)."""
    from webmbs.cli.guard import printable

    try:
        from webmbs.studies.spec import load_spec

        _one_cluster(args.scheduler, args.workers)
        spec = load_spec(args.spec, quick=bool(args.quick))
        table, paths = run_spec(
            spec,
            out=args.out,
            scheduler=args.scheduler,
            workers=args.workers,
            progress=not getattr(args, "no_progress", False),
        )
    except InputError as exc:
        print(f"webmbs study: error: {printable(exc)}", file=sys.stderr)
        return 2
    except OSError as exc:  # a writer that does not name its path (they mostly do)
        where = f"{str(exc.filename)!r}: " if exc.filename else ""
        print(f"webmbs study: error: {printable(where + _reason(exc))}", file=sys.stderr)
        return 2
    print(table.summary())
    for record in table.failed:
        print(f"  {record.case_id} failed: {record.error}")
    for kind, path in paths.items():
        shown = ", ".join(map(str, path)) if isinstance(path, list) else str(path)
        print(f"{kind}: {shown}")
    return 0 if not table.failed else 1


def main(argv: list[str] | None = None) -> int:
    """``python -m webmbs.studies.cli SPEC ...`` (until ``webmbs study`` is wired)."""
    parser = argparse.ArgumentParser(prog="webmbs study", description=__doc__.split("\n\n")[0])
    add_arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
