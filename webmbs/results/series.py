"""Named, labelled time series: the result of every simulation and analytic reference.

A :class:`Results` maps a name (``"psi"``, ``"tension"``) to a :class:`Series` that carries
its unit, a description and the names of its array axes, so no column is known only by
its position. Unknown names raise :class:`~webmbs.errors.UnknownResultError` listing the
closest names. Results are saved to ``.npz`` atomically, with units and model metadata
stored beside the arrays (the format: :mod:`webmbs.results.files`), and convert to an
:class:`xarray.Dataset` (:meth:`Results.to_xarray`) for netCDF and HDF5.
"""

from __future__ import annotations

import datetime
import json
import math
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from webmbs.errors import InputError, UnknownResultError
from webmbs.results.files import (
    _READ_ERRORS,
    FORMAT_VERSION,
    _damaged,
    _json_default,
    _Member,
    _open_results,
    _read_member,
    _samples_line,
    _series_line,
    atomic_write,
    make_folder,
    software_versions,
)

if TYPE_CHECKING:
    import xarray

__all__ = ["Results", "Series"]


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
        """Build from arrays.

        Args:
            time: sample times [s], shape (nt,).
            entries: ``{name: (values, unit, description, axes)}``, time along the first axis.
            metadata: about the run (JSON-able).
            status: ``"complete"`` or why the run stopped early.

        Returns:
            The results.

        Raises:
            InputError: a series' axes do not name its every axis, or its first axis is
                not the time's.
        """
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
        span = (float(self.time[0]), float(self.time[-1])) if len(self.time) else None
        lines = [_samples_line(len(self.time), span)]
        for s in self.series.values():
            lines.append(_series_line(s.label, s.values.shape, s.description))
        return "\n".join(lines)

    def to_xarray(self) -> xarray.Dataset:
        """The run as an :class:`xarray.Dataset`, to save as netCDF or HDF5 and to slice,
        plot and merge with xarray.

        Every series is a data variable over the dimensions its axes name (``time``,
        ``node``, ``segment``, ``body``, ``motor``, ``xyz``, ...) with ``units`` and
        ``description`` attributes. Coordinates: ``time`` [s], the labels ``x``, ``y``, ``z``
        of ``xyz``, every other dimension's indices, and ``node_name`` and ``body_name``
        beside ``node`` and ``body`` when the metadata names them. The metadata become the
        dataset's attributes; since netCDF attributes must be strings, numbers or 1-D
        arrays, strings and numbers stay as they are and everything else (``None``,
        booleans, lists, nested records, integers beyond 32 bits) is JSON-encoded text,
        the attribute ``webmbs_json_attributes`` listing which (see
        :func:`webmbs.results.dataset.metadata_from_attributes`); ``webmbs_status`` holds
        :attr:`status`. Save with ``ds.to_netcdf(path)`` (netCDF3 through scipy) or
        ``ds.to_netcdf(path, engine="h5netcdf")`` (HDF5); :meth:`save` (``.npz``) stays
        the native format.

        Returns:
            The dataset.

        Raises:
            InputError: two series give one dimension different sizes, a series names
                one dimension twice, or a series is named like a dimension.
        """
        from webmbs.results.dataset import to_dataset

        return to_dataset(self)

    # Persistence ------------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write to ``path`` atomically, in the format of :mod:`webmbs.results.files`.

        Args:
            path: the file, ending in ``.npz``; its folder is created.

        Returns:
            ``path``.

        Raises:
            InputError: ``path`` does not end in ``.npz``, its folder cannot be written, or
                an OS error while writing (naming the path).
        """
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
        make_folder(path.parent, "the folder of 'path'")
        atomic_write(path, lambda fh: np.savez_compressed(fh, **arrays))
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Results:
        """Read a file written by :meth:`save` (format version 1 or 2).

        Nothing in the file is run (``allow_pickle=False``).

        Args:
            path: the ``.npz`` results file.

        Returns:
            The results, with the file's metadata and status.

        Raises:
            InputError: naming the path, if the file is missing, is not a webmbs results
                file, is damaged (a header that does not describe its arrays, an array
                larger than its entry holds), needs more memory than is available, or was
                written by a newer format.
        """
        with _open_results(path) as (zf, header, members):
            _check_memory(path, members)
            try:
                time = _read_member(zf, "__time__")
                entries = {
                    name: (
                        _read_member(zf, f"s:{name}"),
                        info["unit"],
                        info["description"],
                        tuple(info["axes"]),
                    )
                    for name, info in header["series"].items()
                }
            except _READ_ERRORS as exc:
                raise _damaged(path, exc) from None
        return cls.from_arrays(time, entries, header["metadata"], header["status"])


def _available_memory() -> float:
    """Memory the process can still take [bytes]."""
    try:
        import psutil  # a dependency of dask.distributed

        return float(psutil.virtual_memory().available)
    except ImportError:  # pragma: no cover - psutil comes with webmbs's dependencies
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))


def _check_memory(path: str | os.PathLike[str], members: dict[str, _Member]) -> None:
    need = sum(math.prod(m.shape) * m.dtype.itemsize for m in members.values())
    have = _available_memory()
    if need > have:
        raise InputError(
            f"'path' holds arrays of {need / 1e9:.3g} GB, but only {have / 1e9:.3g} GB of "
            f"memory is available (got {str(path)!r})"
        )
