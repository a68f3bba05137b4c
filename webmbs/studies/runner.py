"""Run a study on Dask: every case of a design through a case function, in parallel.

    table = run_study(web_stability_case, design, "out/study", fixed={"spins": 1.0})

- **Cluster.** ``scheduler=None`` starts a :class:`dask.distributed.LocalCluster` on
  127.0.0.1 with one single-threaded worker process per core (``os.cpu_count()``, or
  ``n_workers``) and closes it at the end; a string is the address of a running scheduler
  (``tcp://host:port``) whose workers do the work, e.g. a cluster started with
  ``dask scheduler`` and ``dask worker tcp://host:8786 --nthreads 1`` on each machine.
  The case results do not depend on which: every case is computed from its parameters,
  the fixed arguments and its own seed alone.
- **Seeds.** A case function with a ``seed`` argument gets
  :meth:`~webmbs.studies.design.Design.case_seed` (from the design's seed and the case's
  index), so its result does not depend on the scheduling.
- **Files** (see :mod:`webmbs.studies.table`): each finished case is written atomically
  to ``out_dir/cases/<case_id>.json`` by this process as its result arrives (so the
  workers need no shared file system); ``study.csv`` and ``study.json`` are rewritten
  atomically at most once a second while cases finish and once at the end, so a study
  killed at any point leaves a consistent (possibly a second stale) table. Before any of
  them (and before a cluster starts) the folder must take a file of :data:`ROOM` bytes:
  a full disk, a quota or a file-size limit (``ulimit -f``) is refused at once with an
  :class:`~webmbs.errors.InputError` naming the folder and the reason ("No space left on
  device", "File too large"), not after the cases have run.
- **Resume.** Cases whose file exists are not recomputed (``retry_failed=True`` reruns
  the failed ones). A folder holding another study (a different design, case function or
  fixed arguments; ``study.json``'s fingerprint) is refused rather than mixed.
- **Failures.** Any exception in a case function, a return value that is not a mapping of
  the declared metrics, or a worker that dies, is recorded as a failed case with its
  error and traceback; the other cases go on.
- **Progress.** A tqdm bar on stderr when it is a terminal
  (:class:`~webmbs.studies.progress.ProgressBar`).
"""

from __future__ import annotations

import contextlib
import logging
import os
import time
import traceback as _traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from webmbs import validators as v
from webmbs.errors import InputError
from webmbs.results.files import make_folder
from webmbs.studies.checks import accepts_seed, check_arguments
from webmbs.studies.design import Case, Design
from webmbs.studies.metrics import Metric, check_metrics
from webmbs.studies.progress import ProgressBar
from webmbs.studies.table import (
    CaseRecord,
    StudyTable,
    load_records,
    metric_columns,
    read_header,
    study_fingerprint,
)
from webmbs.studies.target import as_case_function, case_metrics, case_name

#: Least time between two rewrites of the table while cases finish [s].
TABLE_INTERVAL = 1.0
#: Bytes a study folder must take before a study starts: a case's record with its
#: traceback, the table of a few hundred cases, a map (each a few to some tens of KiB).
ROOM = 64 * 1024


def evaluate_case(
    fn: Callable[..., Any],
    case_id: str,
    index: int,
    values: Mapping[str, Any],
    fixed: Mapping[str, Any],
    seed: int | None,
    declared: Mapping[str, Metric],
) -> CaseRecord:
    """Run one case (on a worker): call ``fn``, check its metrics, catch any exception."""
    kwargs = {**values, **fixed}
    if seed is not None:
        kwargs["seed"] = seed
    start = time.perf_counter()
    status, metrics, error, trace = "ok", {}, "", ""
    try:
        metrics = check_metrics(fn(**kwargs), declared)
    except Exception as exc:  # a failing case is a result of the study, not its end
        status, error, trace = "failed", f"{type(exc).__name__}: {exc}", _traceback.format_exc()
    return CaseRecord(
        case_id,
        index,
        values,
        status,
        metrics,
        seed,
        error,
        trace,
        time.perf_counter() - start,
        _worker_name(),
    )


class _DryStop(BaseException):
    """Raised in place of a run by :func:`dry_first_case` (a BaseException, so a case
    function's ``except Exception`` does not swallow it)."""


def dry_first_case(
    fn: Callable[..., Any], design: Design, fixed: Mapping[str, Any] | None = None
) -> None:
    """Build the first case of ``design`` here, without running it, so that bad fixed
    arguments or parameter values are refused before a cluster starts.

    The case function is called in this process with the first case's values, ``fixed``
    and its seed, while :meth:`webmbs.Simulation.run` is replaced by a stop: its model is
    built and checked (records, network, default solver) but not integrated. A case
    function that never calls ``Simulation.run`` runs to its end once here (its result is
    discarded). An :class:`~webmbs.errors.InputError` refuses the study with a message
    naming the case; any other exception is left for the study to record as that case's
    failure.
    """
    if not design.cases:
        return
    from webmbs.simulation import Simulation

    case = design.cases[0]
    kwargs = {**case.values, **(fixed or {})}
    if accepts_seed(fn):
        kwargs["seed"] = design.case_seed(case.index)

    def stop(self: Any, *args: Any, **kw: Any) -> Any:
        raise _DryStop

    original = Simulation.run
    Simulation.run = stop  # type: ignore[method-assign]
    try:
        fn(**kwargs)
    except _DryStop:
        pass
    except InputError as exc:
        raise InputError(
            f"the study's first case ({case.case_id}: {dict(case.values)}) is refused before "
            f"the study starts (check [fixed] and the parameters): {exc}"
        ) from exc
    except Exception:  # a failing case is a result the study records
        pass
    finally:
        Simulation.run = original  # type: ignore[method-assign]


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except (ImportError, ValueError):
        return f"pid {os.getpid()}"


def _check_scheduler(scheduler: Any) -> str | None:
    if scheduler is None:
        return None
    if not isinstance(scheduler, str) or "://" not in scheduler:
        raise InputError(
            "'scheduler' must be None (a local cluster) or a scheduler address like "
            f"'tcp://host:8786' (got {scheduler!r})"
        )
    return scheduler


def _start_client(scheduler: str | None, n_workers: int | None) -> tuple[Any, Any]:
    """A Dask client, and the local cluster it runs on (None for an address)."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as exc:
            raise InputError(f"cannot connect to the scheduler {scheduler!r}: {exc}") from exc
    cluster = LocalCluster(
        n_workers=n_workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address="127.0.0.1:0",  # any free port: never clash
        silence_logs=logging.ERROR,
    )
    return Client(cluster), cluster


def check_room(out: Path, size: int = ROOM) -> None:
    """Write (and fsync, then remove) a probe file of ``size`` bytes in ``out``; an
    :class:`InputError` naming ``out`` and the reason if the disk, a quota or the process's
    file-size limit cannot take it. (Python ignores SIGXFSZ, so a file-size limit is an
    ``OSError`` of errno EFBIG here, not a killed process.)"""
    import tempfile

    probe: str | None = None
    try:
        fd, probe = tempfile.mkstemp(dir=out, prefix=f".room.webmbs-{os.getpid()}-")
        try:
            block = bytes(min(size, 16 * 1024))
            left = size
            while left > 0:
                left -= os.write(fd, block[:left])
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError as exc:
        reason = exc.strerror or str(exc) or type(exc).__name__
        raise InputError(
            f"cannot write {str(out)!r}: {reason} (a study folder must take a file of "
            f"{size // 1024} KiB before the study starts: free some space or choose another "
            "folder)"
        ) from exc
    finally:
        if probe is not None:
            with contextlib.suppress(OSError):
                os.unlink(probe)


def _check_out_dir(out: Path, fingerprint: str) -> None:
    header = read_header(out)
    if header is not None and header.get("fingerprint") != fingerprint:
        raise InputError(
            f"'out_dir' {str(out)!r} holds another study (its design, case function or fixed "
            "arguments differ): use a new folder, or delete this one to start again"
        )


@dataclass
class _Study:
    """One study's checked inputs, folder and records (the records grow as cases finish)."""

    fn: Callable[..., Any]
    design: Design
    fixed: dict[str, Any]
    declared: dict[str, Metric]
    seeded: bool
    name: str
    out: Path
    fingerprint: str
    records: dict[str, CaseRecord] = field(default_factory=dict)

    @property
    def cases_dir(self) -> Path:
        """The folder of the case files."""
        return self.out / "cases"

    def table(self) -> StudyTable:
        """The table of the records so far."""
        recs = tuple(self.records.values())
        return StudyTable(
            self.design, recs, metric_columns(self.declared, recs), self.name, self.fixed
        )

    def write_table(self) -> StudyTable:
        """Write the table of the records so far (``study.csv``, ``study.json``)."""
        table = self.table()
        table.write(self.out)
        return table

    def counts(self) -> tuple[int, int]:
        """Cases finished ok and failed."""
        failed = sum(not r.ok for r in self.records.values())
        return len(self.records) - failed, failed


def _check_options(
    design: Any,
    fixed: Any,
    scheduler: Any,
    n_workers: Any,
    progress: Any,
    retry_failed: Any,
) -> tuple[dict[str, Any], str | None, int | None]:
    """The checked ``fixed``, ``scheduler`` and ``n_workers`` of :func:`run_study`."""
    if not isinstance(design, Design):
        raise InputError(f"'design' must be a Design (got {type(design).__name__})")
    if fixed is None:
        fixed = {}
    if not isinstance(fixed, Mapping) or not all(isinstance(k, str) for k in fixed):
        raise InputError(f"'fixed' must map argument names to values (got {fixed!r})")
    fixed = dict(fixed)
    scheduler = _check_scheduler(scheduler)
    if n_workers is not None:
        n_workers = v.integer_at_least("n_workers", n_workers, 1)
        if scheduler is not None:
            raise InputError(
                f"'n_workers' applies to the local cluster only (got n_workers={n_workers} "
                f"with scheduler {scheduler!r})"
            )
    for name, flag in (("progress", progress), ("retry_failed", retry_failed)):
        if not isinstance(flag, bool):
            raise InputError(f"'{name}' must be True or False (got {flag!r})")
    return fixed, scheduler, n_workers


def _open_study(
    fn: Callable[..., Any], design: Design, fixed: dict[str, Any], out: Path, retry_failed: bool
) -> _Study:
    """Check the arguments against ``fn``, prepare the folder and load its finished cases."""
    check_arguments(fn, design.names, fixed)
    declared = case_metrics(fn)
    seeded = accepts_seed(fn)
    name = case_name(fn)
    make_folder(out / "cases", "the study's 'out_dir' cases folder")
    fingerprint = study_fingerprint(design, name, fixed)
    _check_out_dir(out, fingerprint)
    check_room(out)
    study = _Study(fn, design, fixed, declared, seeded, name, out, fingerprint)
    records = load_records(study.cases_dir, design)
    if retry_failed:
        records = {k: r for k, r in records.items() if r.ok}
    study.records = records
    return study


def run_study(
    case_function: Callable[..., Mapping[str, Any]] | str,
    design: Design,
    out_dir: str | Path,
    *,
    fixed: Mapping[str, Any] | None = None,
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress: bool = True,
    retry_failed: bool = False,
) -> StudyTable:
    """Run every case of ``design`` through ``case_function`` on Dask (module notes).

    Args:
        case_function: a module-level function taking the design's parameters (and
            ``fixed``) as keywords and returning ``{metric: number or bool}``, its metrics
            declared with :func:`~webmbs.studies.metrics.declare_metrics`; or a
            ``"file.py:function"`` / ``"package.module:function"`` string.
        design: the cases (:mod:`webmbs.studies.design`).
        out_dir: the study folder (created if needed).
        fixed: keyword arguments passed unchanged to every case (JSON-able values, so
            they can be recorded).
        scheduler: None (a local cluster) or a scheduler address ``tcp://host:port``.
        n_workers: worker processes of the local cluster, >= 1 (default: one per core);
            only with ``scheduler=None``.
        progress: draw the progress bar on stderr (on a terminal only).
        retry_failed: rerun the cases that failed in an earlier run of this study.

    Returns:
        The :class:`~webmbs.studies.table.StudyTable` of every case.

    Raises:
        InputError: a bad argument, a folder holding another study, or a folder that
            cannot take :data:`ROOM` bytes.
    """
    fn = as_case_function(case_function)
    fixed, scheduler, n_workers = _check_options(
        design, fixed, scheduler, n_workers, progress, retry_failed
    )
    study = _open_study(fn, design, fixed, Path(out_dir), retry_failed)
    study.write_table()
    pending = [c for c in design.cases if c.case_id not in study.records]
    bar = ProgressBar(len(design), enabled=progress)

    def count() -> None:
        bar.update(*study.counts())

    count()
    if pending:
        _run_pending(study, pending, scheduler, n_workers, count)
    bar.close()
    return study.write_table()


def _submit(client: Any, study: _Study, pending: list[Case]) -> dict[Any, tuple[Case, int | None]]:
    """Submit every pending case; the futures with their case and seed."""
    futures: dict[Any, tuple[Case, int | None]] = {}
    for case in pending:
        seed = study.design.case_seed(case.index) if study.seeded else None
        future = client.submit(
            evaluate_case,
            study.fn,
            case.case_id,
            case.index,
            dict(case.values),
            study.fixed,
            seed,
            study.declared,
            key=f"webmbs-study-{study.fingerprint}-{case.case_id}",
            pure=False,
            retries=0,
        )
        futures[future] = (case, seed)
    return futures


def _lost_case(case: Case, seed: int | None, exc: Exception) -> CaseRecord:
    """The failed record of a case whose worker died or whose result could not be read."""
    return CaseRecord(
        case.case_id,
        case.index,
        case.values,
        "failed",
        {},
        seed,
        f"{type(exc).__name__}: {exc}",
        _traceback.format_exc(),
        0.0,
        "",
    )


def _run_pending(
    study: _Study,
    pending: list[Case],
    scheduler: str | None,
    n_workers: int | None,
    count: Callable[[], None],
) -> None:
    """Submit the pending cases and record each as it completes."""
    from distributed import as_completed

    client, cluster = _start_client(scheduler, n_workers)
    try:
        futures = _submit(client, study, pending)
        last_write = time.monotonic()
        for future in as_completed(list(futures)):
            case, seed = futures.pop(future)
            try:
                record = future.result()
            except Exception as exc:  # the worker died (KilledWorker) or could not unpickle
                record = _lost_case(case, seed, exc)
            record.write(study.cases_dir)
            study.records[record.case_id] = record
            count()
            if time.monotonic() - last_write >= TABLE_INTERVAL:
                study.write_table()
                last_write = time.monotonic()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


__all__ = ["ROOM", "TABLE_INTERVAL", "check_room", "dry_first_case", "evaluate_case", "run_study"]
