"""Named, labelled time series: the result of every simulation and analytic reference.

A :class:`Results` maps a name (``"psi"``, ``"tension"``) to a :class:`Series` that carries
its unit, a description and the names of its array axes, so no column is known only by
its position. Unknown names raise :class:`~webmbs.errors.UnknownResultError` listing the
closest names. Results are saved to ``.npz`` atomically (written to a temporary file in the
same folder, then renamed), with units and model metadata stored beside the arrays.

**File format** (``FORMAT_VERSION`` 2; version 1 files are still read): an ``.npz`` holding
``__time__`` [s], one array ``s:NAME`` per series, and ``__header__``, a JSON document with
``format`` (``"webmbs-results"``), ``version``, ``status``, ``written_by`` (the versions of
webmbs, Exudyn, numpy and Python that wrote the file, and the UTC time), ``metadata`` (the
run's: model parameters, frame, integrator settings, network topology, ... see
:class:`webmbs.Simulation`) and ``series`` (unit, description and axis names of each).
:func:`read_header` reads the header alone; :meth:`Results.load` gives back the series.
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime
import json
import os
import platform
import tempfile
import zipfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from webmbs.errors import InputError, UnknownResultError

FORMAT_VERSION = 2
#: every version :meth:`Results.load` reads
READABLE_VERSIONS = (1, 2)


@dataclass(frozen=True)
class Series:
    """One named quantity sampled at the times ``time``.

    ``values`` has the time along its first axis; ``axes`` names every axis, e.g.
    ``("time", "segment")`` or ``("time", "node", "xyz")``.
    """

    name: str
    unit: str
    description: str
    time: np.ndarray
    values: np.ndarray
    axes: tuple[str, ...] = ("time",)

    def __post_init__(self) -> None:
        values = np.asarray(self.values)
        if values.ndim != len(self.axes):
            raise InputError(
                f"series '{self.name}': 'axes' must name all {values.ndim} axes (got {self.axes!r})"
            )
        if values.shape[0] != np.shape(self.time)[0]:
            raise InputError(
                f"series '{self.name}': first axis must match the {np.shape(self.time)[0]} "
                f"time samples (got {values.shape[0]})"
            )
        object.__setattr__(self, "values", values)

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """Linear interpolation in time (per column for multi-column series)."""
        t = np.asarray(t, dtype=float)
        flat = self.values.reshape(self.values.shape[0], -1)
        out = np.stack([np.interp(t, self.time, col) for col in flat.T], axis=-1)
        return out.reshape(t.shape + self.values.shape[1:])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        return np.asarray(self.values, dtype=dtype)

    @property
    def label(self) -> str:
        """Axis label for plots, e.g. ``psi [rad]``."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    def __repr__(self) -> str:
        return f"Series({self.label}, shape={self.values.shape}, axes={self.axes})"


@dataclass(frozen=True)
class Results(Mapping[str, Series]):
    """A set of series sharing one time grid, with metadata about the run.

    ``status`` is ``"complete"`` or a sentence saying why the run stopped early; the
    series then hold what was computed up to that point.
    """

    time: np.ndarray
    series: Mapping[str, Series]
    metadata: Mapping[str, Any] = field(default_factory=dict)
    status: str = "complete"

    @classmethod
    def from_arrays(
        cls,
        time: np.ndarray,
        entries: Mapping[str, tuple[np.ndarray, str, str, tuple[str, ...]]],
        metadata: Mapping[str, Any] | None = None,
        status: str = "complete",
    ) -> Results:
        """Build from ``{name: (values, unit, description, axes)}``."""
        time = np.asarray(time, dtype=float)
        series = {
            name: Series(name, unit, desc, time, np.asarray(values), tuple(axes))
            for name, (values, unit, desc, axes) in entries.items()
        }
        return cls(time=time, series=series, metadata=dict(metadata or {}), status=status)

    # Mapping protocol -------------------------------------------------------------------
    def __getitem__(self, name: str) -> Series:
        try:
            return self.series[name]
        except KeyError:
            raise UnknownResultError.for_name("result", name, sorted(self.series)) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self.series)

    def __len__(self) -> int:
        return len(self.series)

    @property
    def complete(self) -> bool:
        """True if the run reached its end time."""
        return self.status == "complete"

    def units(self) -> dict[str, str]:
        """Unit of every series."""
        return {name: s.unit for name, s in self.series.items()}

    def describe(self) -> str:
        """One line per series: name, unit, shape and description."""
        lines = [f"Results: {len(self.time)} samples, t = {self.time[0]:g}..{self.time[-1]:g} s"]
        lines += [
            f"  {s.label:<28} {s.values.shape!s:<16} {s.description}" for s in self.series.values()
        ]
        return "\n".join(lines)

    # Persistence ------------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write to ``path`` (``.npz``) atomically; return the final path."""
        path = Path(path)
        if path.suffix != ".npz":
            raise InputError(f"'path' must end in .npz (got {str(path)!r})")
        header = {
            "format": "webmbs-results",
            "version": FORMAT_VERSION,
            "written_by": {
                **software_versions(),
                "time_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(
                    timespec="seconds"
                ),
            },
            "status": self.status,
            "metadata": self.metadata,
            "series": {
                name: {"unit": s.unit, "description": s.description, "axes": list(s.axes)}
                for name, s in self.series.items()
            },
        }
        arrays = {"__time__": self.time}
        arrays.update({f"s:{name}": s.values for name, s in self.series.items()})
        arrays["__header__"] = np.array(json.dumps(header, default=_json_default))
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(path, lambda fh: np.savez_compressed(fh, **arrays))
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Results:
        """Read a file written by :meth:`save` (format version 1 or 2).

        Raises :class:`~webmbs.errors.InputError` naming the path if the file is missing,
        is not a webmbs results file, is damaged, or was written by a newer format.
        """
        with _open_results(path) as (data, header):
            try:
                time = data["__time__"]
                entries = {
                    name: (
                        data[f"s:{name}"],
                        info["unit"],
                        info["description"],
                        tuple(info["axes"]),
                    )
                    for name, info in header["series"].items()
                }
            except (KeyError, TypeError, ValueError, zipfile.BadZipFile, OSError) as exc:
                raise InputError(
                    f"'path' is a damaged webmbs results file (got {str(path)!r}: {exc})"
                ) from None
        return cls.from_arrays(time, entries, header["metadata"], header["status"])


def read_header(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON header of a results file (format, version, written_by, status, metadata,
    series) without loading its arrays."""
    with _open_results(path) as (_, header):
        return header


@contextlib.contextmanager
def _open_results(path: str | os.PathLike[str]) -> Iterator[tuple[Any, dict[str, Any]]]:
    """Open a results file and check its header; errors name the path."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"'path' names no readable results file (got {str(path)!r})")
    try:
        data = np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise InputError(
            f"'path' is not a readable .npz results file (got {str(path)!r}: {exc})"
        ) from None
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise InputError(f"'path' is a bare .npy array, not a results file (got {str(path)!r})")
    with data:
        try:
            header = json.loads(str(data["__header__"]))
        except (KeyError, ValueError, zipfile.BadZipFile, OSError):
            header = None
        if not isinstance(header, dict) or header.get("format") != "webmbs-results":
            raise InputError(f"'path' is not a webmbs results file (got {str(path)!r})")
        version = header.get("version")
        if version not in READABLE_VERSIONS:
            raise InputError(
                f"'path' has results format version {version!r}; this webmbs reads "
                f"{list(READABLE_VERSIONS)} (got {str(path)!r})"
            )
        yield data, header


def software_versions() -> dict[str, str]:
    """Versions of webmbs, Exudyn, numpy and Python (``"not installed"`` if missing)."""
    from importlib import metadata

    out = {}
    for name in ("webmbs", "exudyn", "numpy"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    out["python"] = platform.python_version()
    return out


def jsonable(obj: Any) -> Any:
    """A JSON-able dump of a model record: dataclasses become ``{"type": name, field:
    value, ...}``, arrays and tuples lists, numpy scalars numbers, anything else (a
    function) its ``repr``. Values keep the records' SI units."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out: dict[str, Any] = {"type": type(obj).__name__}
        for f in dataclasses.fields(obj):
            if f.repr:
                out[f.name] = jsonable(getattr(obj, f.name))
        return out
    if isinstance(obj, Mapping):
        return {str(k): jsonable(val) for k, val in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(x) for x in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if obj is None or isinstance(obj, (bool, int, str)):
        return obj
    if isinstance(obj, float):
        return obj if np.isfinite(obj) else str(obj)
    return repr(obj)


def atomic_write(path: Path, write: Any, mode: str = "wb") -> None:
    """Call ``write(file)`` on a temporary file beside ``path``, then rename it over ``path``.

    A reader never sees a half-written file: on any error the temporary file is removed and
    ``path`` is left as it was.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` for a writer that needs a file name (meshio,
    matplotlib's animation writers); on success rename it over ``path``, on any error
    remove it and leave ``path`` as it was. The temporary name keeps ``path``'s suffix."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return str(obj)
