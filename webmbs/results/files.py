"""Results files: the ``.npz`` format, its headers, atomic writes and the folders they go in.

**File format** (``FORMAT_VERSION`` 2; version 1 files are still read): an ``.npz`` holding
``__time__`` [s], one array ``s:NAME`` per series, and ``__header__``, a JSON document with
``format`` (``"webmbs-results"``), ``version``, ``status``, ``written_by`` (the versions of
webmbs, Exudyn, numpy and Python that wrote the file, and the UTC time), ``metadata`` (the
run's: model parameters, frame, integrator settings, network topology, ... see
:class:`webmbs.Simulation`) and ``series`` (unit, description and axis names of each).
:func:`read_header` reads the header alone, :func:`summarize` the header and the arrays'
shapes; :meth:`webmbs.results.series.Results.load` gives back the series. Reading checks
every entry's ``.npy`` header against the entry's size and the JSON header against the
arrays before anything is loaded, and never unpickles: a damaged or crafted file is an
:class:`~webmbs.errors.InputError` naming it. Writing (:func:`atomic_write`,
:func:`atomic_path`) turns OS errors into an ``InputError`` naming the path, keeps the
umask, and removes the temporaries killed saves left (:func:`clean_stale_temporaries`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import platform
import re
import stat
import tempfile
import time as _clock
import zipfile
import zlib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from webmbs.catalogue.table import shown_fields
from webmbs.errors import InputError

FORMAT_VERSION = 2
#: every version :meth:`~webmbs.results.series.Results.load` reads
READABLE_VERSIONS = (1, 2)


@dataclass(frozen=True)
class FileSummary:
    """What a results file holds, read from its headers alone (``webmbs info``): the JSON
    header, every series' array shape, and the first and last sample time [s]."""

    header: dict[str, Any]
    shapes: dict[str, tuple[int, ...]]
    n_samples: int
    time_span: tuple[float, float] | None

    def lines(self) -> list[str]:
        """The lines of :meth:`describe`."""
        lines = [_samples_line(self.n_samples, self.time_span)]
        for name, info in self.header["series"].items():
            label = f"{name} [{info['unit']}]" if info["unit"] else name
            lines.append(_series_line(label, self.shapes[name], info["description"]))
        return lines

    def describe(self) -> str:
        """The same table as :meth:`Results.describe`."""
        return "\n".join(self.lines())


def read_header(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON header of a results file, without loading its arrays.

    Args:
        path: the ``.npz`` results file.

    Returns:
        ``format``, ``version``, ``written_by``, ``status``, ``metadata`` and ``series``.

    Raises:
        InputError: the file is missing, not a webmbs results file, damaged or of a newer
            format (checked as :meth:`~webmbs.results.series.Results.load` checks it).
    """
    with _open_results(path) as (_, header, _members):
        return header


def summarize(path: str | os.PathLike[str]) -> FileSummary:
    """What a results file holds, read from its headers (only the first and the last sample
    time of the arrays are read), for ``webmbs info``.

    Args:
        path: the ``.npz`` results file.

    Returns:
        The file's summary.

    Raises:
        InputError: as :func:`read_header`.
    """
    with _open_results(path) as (zf, header, members):
        try:
            span = _time_span(zf, members["__time__"])
        except _READ_ERRORS as exc:
            raise _damaged(path, exc) from None
        shapes = {name: members[f"s:{name}"].shape for name in header["series"]}
        return FileSummary(header, shapes, members["__time__"].shape[0], span)


# Reading -------------------------------------------------------------------------------
# A results file is a zip of .npy entries. Every entry's .npy header is checked against the
# entry's size before anything is loaded, so a file declaring a huge array is refused
# instead of allocated; deflate expands at most 1032 times, which bounds an entry's size by
# the file's.
_MAX_DEFLATE_RATIO = 1032
_READ_ERRORS = (
    OSError,
    EOFError,
    ValueError,
    KeyError,
    TypeError,
    zipfile.BadZipFile,
    zlib.error,
    NotImplementedError,
    RuntimeError,  # an encrypted entry
)


@dataclass(frozen=True)
class _Member:
    """One ``.npy`` entry's header: shape, dtype, and where its data starts."""

    shape: tuple[int, ...]
    dtype: np.dtype
    offset: int


def _damaged(path: str | os.PathLike[str], what: Any) -> InputError:
    return InputError(f"'path' is a damaged webmbs results file (got {str(path)!r}: {what})")


@contextlib.contextmanager
def _open_results(
    path: str | os.PathLike[str],
) -> Iterator[tuple[zipfile.ZipFile, dict[str, Any], dict[str, _Member]]]:
    """Open a results file, check every entry's header and the JSON header; errors name
    the path."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"'path' names no readable results file (got {str(path)!r})")
    try:
        zf = zipfile.ZipFile(path)
    except _READ_ERRORS as exc:
        raise InputError(
            f"'path' is not a readable .npz results file (got {str(path)!r}: {exc})"
        ) from None
    with zf:
        try:
            members = _members(zf, path.stat().st_size, path)
            header = _read_json_header(zf, members)
        except InputError:
            raise
        except _READ_ERRORS as exc:
            raise _damaged(path, exc) from None
        _check_header(path, header, members)
        yield zf, header, members


def _members(zf: zipfile.ZipFile, size: int, path: Path) -> dict[str, _Member]:
    """The header of every ``.npy`` entry, checked against the entry's size."""
    out = {}
    for info in zf.infolist():
        if not info.filename.endswith(".npy"):
            continue
        key = info.filename[: -len(".npy")]
        if info.compress_type not in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED):
            raise _damaged(path, f"entry {key!r} uses compression {info.compress_type}")
        bound = info.compress_size * (
            _MAX_DEFLATE_RATIO if info.compress_type == zipfile.ZIP_DEFLATED else 1
        )
        if info.compress_size > size or info.file_size > bound + 1024:
            raise _damaged(
                path,
                f"entry {key!r} declares {info.file_size} bytes in {info.compress_size} "
                f"compressed bytes of a {size}-byte file",
            )
        out[key] = _member(zf, info, key, path)
    return out


def _member(zf: zipfile.ZipFile, info: zipfile.ZipInfo, key: str, path: Path) -> _Member:
    with zf.open(info) as fp:
        version = np.lib.format.read_magic(fp)
        if version == (1, 0):
            shape, _, dtype = np.lib.format.read_array_header_1_0(fp)
        elif version == (2, 0):
            shape, _, dtype = np.lib.format.read_array_header_2_0(fp)
        else:
            raise _damaged(path, f"entry {key!r} has .npy format version {version}")
        offset = fp.tell()
    if dtype.hasobject:
        raise _damaged(path, f"entry {key!r} holds Python objects; results files hold data only")
    nbytes = math.prod(shape) * dtype.itemsize
    if nbytes != info.file_size - offset:
        raise _damaged(
            path,
            f"entry {key!r} declares an array of shape {shape} ({nbytes} bytes) but holds "
            f"{info.file_size - offset} bytes",
        )
    return _Member(tuple(int(n) for n in shape), dtype, offset)


def _read_member(zf: zipfile.ZipFile, key: str) -> np.ndarray:
    with zf.open(f"{key}.npy") as fp:
        return np.lib.format.read_array(fp, allow_pickle=False)


def _read_json_header(zf: zipfile.ZipFile, members: dict[str, _Member]) -> Any:
    entry = members.get("__header__")
    if entry is None or entry.shape != () or entry.dtype.kind not in "US":
        return None
    try:
        return json.loads(str(_read_member(zf, "__header__")))
    except ValueError:
        return None


def _check_header(path: Path, header: Any, members: dict[str, _Member]) -> None:
    """The header is a webmbs header of a readable version and describes the entries."""
    if not isinstance(header, dict) or header.get("format") != "webmbs-results":
        raise InputError(f"'path' is not a webmbs results file (got {str(path)!r})")
    version = header.get("version")
    if version not in READABLE_VERSIONS:
        raise InputError(
            f"'path' has results format version {version!r}; this webmbs reads "
            f"{list(READABLE_VERSIONS)} (got {str(path)!r})"
        )
    for key, kind in (("status", str), ("metadata", dict), ("series", dict)):
        if not isinstance(header.get(key), kind):
            got = type(header[key]).__name__ if key in header else "nothing"
            raise _damaged(path, f"header[{key!r}] must be a {kind.__name__}, got {got}")
    time = members.get("__time__")
    if time is None or len(time.shape) != 1 or time.dtype.kind not in "fiu":
        raise _damaged(path, "no 1-D numeric '__time__' array")
    for name, info in header["series"].items():
        _check_series(path, name, info, members.get(f"s:{name}"), time.shape[0])
    _check_topology(path, header["metadata"])


def _check_series(path: Path, name: str, info: Any, entry: _Member | None, n: int) -> None:
    ok = (
        isinstance(info, dict)
        and isinstance(info.get("unit"), str)
        and isinstance(info.get("description"), str)
        and isinstance(info.get("axes"), list)
        and all(isinstance(a, str) for a in info["axes"])
    )
    if not ok:
        raise _damaged(path, f"series {name!r} must have a unit, a description and axes names")
    if entry is None:
        raise _damaged(path, f"series {name!r} has no array 's:{name}'")
    if len(entry.shape) != len(info["axes"]) or entry.shape[:1] != (n,):
        raise _damaged(
            path,
            f"series {name!r} has shape {entry.shape}, not {len(info['axes'])} axes "
            f"{info['axes']} with {n} samples first",
        )


def _check_topology(path: Path, metadata: dict[str, Any]) -> None:
    """A stored network topology must read back (the exports draw from it)."""
    if "topology" not in metadata:
        return
    from webmbs.exports.topology import Topology

    try:
        Topology.from_metadata(metadata)
    except (InputError, KeyError, TypeError, ValueError, IndexError) as exc:
        raise _damaged(path, f"metadata['topology'] does not read back ({exc!r})") from None


def _time_span(zf: zipfile.ZipFile, time: _Member) -> tuple[float, float] | None:
    """The first and the last sample time, read without loading ``__time__``."""
    n, size = time.shape[0], time.dtype.itemsize
    if n == 0:
        return None
    with zf.open("__time__.npy") as fp:
        fp.seek(time.offset)
        first = np.frombuffer(fp.read(size), dtype=time.dtype)[0]
        fp.seek(time.offset + (n - 1) * size)
        last = np.frombuffer(fp.read(size), dtype=time.dtype)[0]
    return float(first), float(last)


def _samples_line(n: int, span: tuple[float, float] | None) -> str:
    if span is None:
        return f"Results: {n} samples"
    return f"Results: {n} samples, t = {span[0]:g}..{span[1]:g} s"


def _series_line(label: str, shape: tuple[int, ...], description: str) -> str:
    return f"  {label:<28} {shape!s:<16} {description}"


def software_versions() -> dict[str, str]:
    """Versions of webmbs, Exudyn, numpy and Python, written into every results file.

    Returns:
        ``{"webmbs": ..., "exudyn": ..., "numpy": ..., "python": ...}``, ``"not installed"``
        for a missing package.
    """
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
    """A JSON-able dump of a model record, for the metadata of results files.

    Args:
        obj: a model record (dataclasses, mappings, sequences, arrays, numbers).

    Returns:
        Dataclasses as ``{"type": name, field: value, ...}``, arrays and tuples as lists,
        numpy scalars as numbers, non-finite floats as strings, anything else (a function)
        as its ``repr``. Values keep the records' SI units.
    """
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out: dict[str, Any] = {"type": type(obj).__name__}
        # as in the record's repr: a hidden field only when it is off its default
        for f in shown_fields(obj):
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


def atomic_write(path: str | os.PathLike[str], write: Any, mode: str = "wb") -> None:
    """Call ``write(file)`` on a temporary file beside ``path``, then rename it over ``path``.

    A reader never sees a half-written file: on any error the temporary file is removed and
    ``path`` is left as it was. The file gets the mode of the file it replaces, or ``0o666``
    less the umask if it is new (as ``open`` gives); see :func:`clean_stale_temporaries`
    for what a killed save leaves.

    Args:
        path: the file to write.
        write: called with the open temporary file.
        mode: the ``open`` mode (``"wb"`` or ``"w"``).

    Raises:
        InputError: an OS error (a read-only folder, a full disk), naming ``path``, the
            ``OSError`` chained. Whatever ``write`` raises otherwise passes through.
    """
    with atomic_path(path, suffix=".tmp") as tmp, open(tmp, mode) as fh:
        write(fh)
        fh.flush()
        os.fsync(fh.fileno())


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str | None = None) -> Iterator[Path]:
    """A temporary path beside ``path`` for a writer that needs a file name (meshio,
    matplotlib's animation writers): renamed over ``path`` on success, removed on any
    error (``path`` left as it was). File modes as :func:`atomic_write`.

    Args:
        path: the file to write.
        suffix: the temporary name's ending (default: ``path``'s suffix, which some
            writers read to choose the format).

    Yields:
        The temporary path.

    Raises:
        InputError: an OS error, naming ``path`` (as :func:`atomic_write`).
    """
    path = Path(path)
    ext = path.suffix if suffix is None else suffix
    base = path.name if suffix is not None else path.stem
    clean_stale_temporaries(path.parent, once=True)
    with _os_errors(path):
        fd, tmp = tempfile.mkstemp(
            dir=path.parent, prefix=f".{base}.{_TEMP_TAG}-{os.getpid()}-", suffix=ext
        )
        os.close(fd)
    try:
        with _os_errors(path):  # also what the caller's writer raises
            yield Path(tmp)
            os.chmod(tmp, _mode_for(path))
            os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def make_folder(path: str | os.PathLike[str], what: str = "'folder'") -> Path:
    """Create the folder ``path`` (and its parents) and check that a file can be written there.

    Args:
        path: the folder.
        what: how error messages name it (the caller's argument).

    Returns:
        ``path``.

    Raises:
        InputError: naming ``what`` and the path, if it is a file, a parent is a file, or
            the folder is read-only or full.
    """
    path = Path(path)
    blocker = next((p for p in (path, *path.parents) if p.exists()), None)
    if blocker is not None and not blocker.is_dir():
        where = "is" if blocker == path else f"is inside {str(blocker)!r}, which is"
        raise InputError(f"{what} must be a folder (got {str(path)!r}, which {where} a file)")
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=path, prefix=f".probe.{_TEMP_TAG}-{os.getpid()}-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(
            f"{what} must be a folder webmbs can write to (got {str(path)!r}: {_reason(exc)})"
        ) from exc
    return path


# Temporary files of atomic writes are named ``.NAME.webmbs-PID-XXXXXXXX.SUFFIX`` (PID: the
# writing process). One left by a killed save is stale once its process is gone (on this
# machine) *and* it is older than STALE_AFTER_S: the age also protects a save in progress
# from another machine sharing the folder. Legacy names ``.NAME.npz.XXXXXXXX.tmp`` are
# stale after STALE_AFTER_S alone (docs/design/results.md).
_TEMP_TAG = "webmbs"
STALE_AFTER_S = 3600.0
_TEMP_NAME = re.compile(r"\..*\.webmbs-(?P<pid>\d+)-[a-z0-9_]{8}(\.[^./]*)?")
_LEGACY_TEMP_NAME = re.compile(r"\..+\.npz\.[a-z0-9_]{8}\.tmp")
_cleaned: set[str] = set()


def clean_stale_temporaries(folder: str | os.PathLike[str], once: bool = False) -> list[Path]:
    """Remove the stale temporary files of killed saves in ``folder`` (see above).

    Never raises: a file that cannot be removed is left.

    Args:
        folder: the folder to clean.
        once: clean only the first time this process saves into ``folder``.

    Returns:
        The files removed.
    """
    key = os.path.abspath(folder)
    if once and key in _cleaned:
        return []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return []
    _cleaned.add(key)
    removed = []
    for entry in entries:
        if entry.name.startswith(".") and _is_stale(entry):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def _is_stale(entry: os.DirEntry[str]) -> bool:
    match = _TEMP_NAME.fullmatch(entry.name)
    if match is None and _LEGACY_TEMP_NAME.fullmatch(entry.name) is None:
        return False
    try:
        info = entry.stat(follow_symlinks=False)
    except OSError:
        return False
    if not stat.S_ISREG(info.st_mode) or _clock.time() - info.st_mtime < STALE_AFTER_S:
        return False
    return match is None or not _pid_alive(int(match["pid"]))


def _pid_alive(pid: int) -> bool:
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True  # it exists (another user's), or cannot be asked: keep the file
    return True


def _mode_for(path: Path) -> int:
    """The mode of the file ``path`` replaces, else ``0o666`` less the umask."""
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        return 0o666 & ~_umask()


def _umask() -> int:
    """The process's umask, read without changing it where Linux says it."""
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    mask = os.umask(0o022)  # elsewhere: set and restore (not thread-safe; brief)
    os.umask(mask)
    return mask


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc) or type(exc).__name__


@contextlib.contextmanager
def _os_errors(path: str | os.PathLike[str]) -> Iterator[None]:
    """Turn an ``OSError`` into an :class:`InputError` naming ``path``."""
    try:
        yield
    except OSError as exc:
        raise InputError(f"cannot write {str(path)!r}: {_reason(exc)}") from exc


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return str(obj)
