"""The records of a study: one :class:`CaseRecord` per finished case, gathered in a
:class:`StudyTable` that writes ``study.csv`` (units in the headers) and ``study.json``.

Files in a study folder:

- ``cases/<case_id>.json``: one per finished case (:meth:`CaseRecord.to_json`); the
  source of truth for resuming.
- ``study.csv``: one row per finished case in design order: ``case_id``, the parameters
  (``web_mass [kg]``), ``status`` (``ok`` or ``failed``), the metrics (``peak_stress [Pa]``;
  empty for a failed case), ``seed``, ``wall_time [s]``, ``worker`` and ``error``.
- ``study.json``: the case function, the design (kind, seed, parameters with units, every
  case), the fixed arguments, the metrics' units and descriptions, and the counts.

Non-finite metrics (``nan``, ``inf``) are written as ``NaN`` / ``Infinity`` in the JSON
files (Python's ``json`` reads them back) and as ``nan`` / ``inf`` in the CSV.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from webmbs.errors import InputError
from webmbs.results.files import atomic_write
from webmbs.studies.design import Design
from webmbs.studies.metrics import Metric, MetricValue

FORMAT = "webmbs-study"
VERSION = 1
STATUSES = ("ok", "failed")


@dataclass(frozen=True)
class CaseRecord:
    """A finished case.

    Attributes:
        case_id: the design's id, e.g. ``case-0007``.
        index: its position in the design.
        parameters: its parameter values [their units].
        status: ``"ok"`` or ``"failed"`` (the case function raised, returned something
            that is not a metrics mapping, or its worker died).
        metrics: the returned metrics (empty when failed).
        seed: the seed passed to the case function, or None if it takes none.
        error: ``"ExceptionType: message"`` of a failure (``""`` when ok).
        traceback: the failure's traceback text (``""`` when ok).
        wall_time: time spent in the case function [s].
        worker: address of the Dask worker that ran it.
    """

    case_id: str
    index: int
    parameters: Mapping[str, Any]
    status: str
    metrics: Mapping[str, MetricValue] = field(default_factory=dict)
    seed: int | None = None
    error: str = ""
    traceback: str = ""
    wall_time: float = 0.0
    worker: str = ""

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise InputError(f"'status' must be one of {list(STATUSES)} (got {self.status!r})")
        object.__setattr__(self, "parameters", MappingProxyType(dict(self.parameters)))
        object.__setattr__(self, "metrics", MappingProxyType(dict(self.metrics)))

    @property
    def ok(self) -> bool:
        """True if the case ran and returned its metrics."""
        return self.status == "ok"

    def to_json(self) -> dict[str, Any]:
        """The record as JSON-ready data."""
        return {
            "case_id": self.case_id,
            "index": self.index,
            "parameters": dict(self.parameters),
            "status": self.status,
            "metrics": dict(self.metrics),
            "seed": self.seed,
            "error": self.error,
            "traceback": self.traceback,
            "wall_time": self.wall_time,
            "worker": self.worker,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> CaseRecord:
        """The record written by :meth:`to_json`."""
        return cls(**{k: data[k] for k in cls.__dataclass_fields__ if k in data})

    def write(self, folder: Path) -> Path:
        """Write ``folder/<case_id>.json`` atomically."""
        path = Path(folder) / f"{self.case_id}.json"
        text = json.dumps(self.to_json(), indent=1)
        atomic_write(path, lambda fh: fh.write(text), mode="w")
        return path


@dataclass(frozen=True)
class StudyTable:
    """The finished cases of a study, in design order.

    Attributes:
        design: the study's design.
        records: one :class:`CaseRecord` per finished case.
        metrics: the metrics, declared or (undeclared) as returned, in column order.
        case_function: ``module:name`` of the case function.
        fixed: the fixed arguments passed to every case.
    """

    design: Design
    records: tuple[CaseRecord, ...]
    metrics: Mapping[str, Metric]
    case_function: str = ""
    fixed: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        records = tuple(sorted(self.records, key=lambda r: r.index))
        object.__setattr__(self, "records", records)
        object.__setattr__(self, "metrics", MappingProxyType(dict(self.metrics)))
        object.__setattr__(self, "fixed", MappingProxyType(dict(self.fixed)))

    def __len__(self) -> int:
        return len(self.records)

    @property
    def ok(self) -> tuple[CaseRecord, ...]:
        """The cases that ran."""
        return tuple(r for r in self.records if r.ok)

    @property
    def failed(self) -> tuple[CaseRecord, ...]:
        """The cases that failed."""
        return tuple(r for r in self.records if not r.ok)

    @property
    def complete(self) -> bool:
        """True if every case of the design has finished (ok or failed)."""
        return len(self.records) == len(self.design)

    def record(self, case_id: str) -> CaseRecord:
        """The record of ``case_id``."""
        for r in self.records:
            if r.case_id == case_id:
                return r
        raise InputError(f"'case_id' names no finished case (got {case_id!r})")

    def column(self, name: str) -> np.ndarray:
        """A parameter's or a metric's values over the records, as floats (bools as 0/1;
        NaN where a case failed)."""
        if name in self.design.names:
            return np.array([float(r.parameters[name]) for r in self.records])
        if name in self.metrics:
            return np.array([float(r.metrics.get(name, math.nan)) for r in self.records])
        from webmbs.studies.checks import unknown_name

        raise unknown_name("column", name, [*self.design.names, *self.metrics])

    def summary(self) -> str:
        """``n/N cases finished: k ok, m failed``."""
        return (
            f"{len(self.records)}/{len(self.design)} cases finished: {len(self.ok)} ok, "
            f"{len(self.failed)} failed"
        )

    # -- files ---------------------------------------------------------------------------------

    def to_csv(self) -> str:
        """The table as CSV text (module notes)."""
        params = self.design.parameters
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(
            [
                "case_id",
                *(p.header for p in params),
                "status",
                *(m.header for m in self.metrics.values()),
                "seed",
                "wall_time [s]",
                "worker",
                "error",
            ]
        )
        for r in self.records:
            writer.writerow(
                [
                    r.case_id,
                    *(r.parameters[p.name] for p in params),
                    r.status,
                    *(_cell(r.metrics.get(m)) for m in self.metrics),
                    "" if r.seed is None else r.seed,
                    f"{r.wall_time:.3f}",
                    r.worker,
                    r.error,
                ]
            )
        return buffer.getvalue()

    def header_json(self) -> dict[str, Any]:
        """The contents of ``study.json``."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "case_function": self.case_function,
            "fingerprint": study_fingerprint(self.design, self.case_function, self.fixed),
            "design": self.design.to_json(),
            "units": {p.name: p.unit for p in self.design.parameters},
            "fixed": _jsonable(dict(self.fixed)),
            "metrics": {
                m.name: {"unit": m.unit, "description": m.description}
                for m in self.metrics.values()
            },
            "n_cases": len(self.design),
            "n_ok": len(self.ok),
            "n_failed": len(self.failed),
        }

    def write(self, out_dir: str | Path) -> dict[str, Path]:
        """Write ``study.csv`` and ``study.json`` into ``out_dir`` atomically."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = {"csv": out / "study.csv", "json": out / "study.json"}
        table, header = self.to_csv(), json.dumps(self.header_json(), indent=1)
        atomic_write(paths["csv"], lambda fh: fh.write(table), mode="w")
        atomic_write(paths["json"], lambda fh: fh.write(header), mode="w")
        return paths

    @classmethod
    def load(cls, out_dir: str | Path) -> StudyTable:
        """The study in ``out_dir``: its ``study.json`` and every ``cases/*.json`` file."""
        out = Path(out_dir)
        header = read_header(out)
        if header is None:
            raise InputError(f"'out_dir' holds no study.json (got {str(out)!r})")
        design = Design.from_json(header["design"])
        records = load_records(out / "cases", design)
        metrics = {n: Metric(n, m["unit"], m["description"]) for n, m in header["metrics"].items()}
        return cls(
            design,
            tuple(records.values()),
            metrics,
            header["case_function"],
            header.get("fixed", {}),
        )


def _cell(value: Any) -> Any:
    if value is None:
        return ""
    return value


def _jsonable(value: Any) -> Any:
    """``value`` if JSON can hold it, else its repr."""
    try:
        json.dumps(value)
    except (TypeError, ValueError):
        if isinstance(value, Mapping):
            return {str(k): _jsonable(x) for k, x in value.items()}
        return repr(value)
    return value


def study_fingerprint(design: Design, case_function: str, fixed: Mapping[str, Any]) -> str:
    """What makes two runs the same study: the design, the case function and the fixed
    arguments (a hash, so a restart can tell it is resuming the same study)."""
    import hashlib

    text = json.dumps([design.fingerprint(), case_function, _jsonable(dict(fixed))], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def read_header(out_dir: Path) -> dict[str, Any] | None:
    """``out_dir/study.json``, or None if there is none."""
    path = Path(out_dir) / "study.json"
    if not path.exists():
        return None
    try:
        header = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read {str(path)!r}: {exc}") from exc
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise InputError(f"{str(path)!r} is not a webmbs study file")
    return header


def load_records(folder: Path, design: Design) -> dict[str, CaseRecord]:
    """The finished cases of ``design`` in ``folder`` (``<case_id>.json``), by id; a file
    whose parameters differ from the design's case raises :class:`InputError`."""
    records: dict[str, CaseRecord] = {}
    for case in design.cases:
        path = Path(folder) / f"{case.case_id}.json"
        if not path.exists():
            continue
        try:
            record = CaseRecord.from_json(json.loads(path.read_text()))
        except (OSError, ValueError, TypeError, KeyError) as exc:
            raise InputError(f"cannot read the case file {str(path)!r}: {exc}") from exc
        if dict(record.parameters) != dict(case.values) or record.index != case.index:
            raise InputError(
                f"the case file {str(path)!r} holds parameters {dict(record.parameters)}, "
                f"not those of the design's {case.case_id} {dict(case.values)}: the folder "
                "holds another study"
            )
        records[case.case_id] = record
    return records


def metric_columns(
    declared: Mapping[str, Metric], records: Sequence[CaseRecord]
) -> dict[str, Metric]:
    """The declared metrics, or (none declared) every name returned, unit unknown."""
    if declared:
        return dict(declared)
    names: dict[str, Metric] = {}
    for r in records:
        for name in r.metrics:
            names.setdefault(name, Metric(name, "", "undeclared"))
    return names


__all__ = ["CaseRecord", "StudyTable", "load_records", "read_header", "study_fingerprint"]
