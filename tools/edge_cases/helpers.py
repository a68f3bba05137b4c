"""The names every case's code sees (in the audit's child process).

Small reference models (``dumbbell``, ``mmet``, ``web``), a run that keeps its results for
the audit (``simulate``), the command line in a subprocess (``cli``), crafted result files
(``craft``, ``huge_npz``) and the verdict helpers: ``check(ok, why)`` (a failed check is a
silently wrong result), ``warned(res)`` and ``clean(why)``.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import resource
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

import webmbs as wm
from webmbs.units import deg, km

NAN = math.nan
INF = math.inf
ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"
FIX = Path(os.environ.get("EDGE_FIXTURES", "."))
#: per-case state: "timeout", "caught" (warnings), "results", "cli", "immutable"
STATE: dict[str, Any] = {}
TMP = Path(".")  # the case's own folder, set by the child before each case

__all__ = ["FIX", "INF", "MODELS", "NAN", "ROOT", "TMP", "deg", "km", "np", "wm"]


class Wrong(Exception):  # noqa: N818 - a verdict, not an error
    """A declared check of a completed run failed: a silently wrong result."""


class Hang(Exception):  # noqa: N818 - a verdict, not an error
    """Something the case started did not return in time."""


class Clean(Exception):  # noqa: N818 - a verdict, not an error
    """The case's own checks found the behaviour the issue asks for."""


def check(ok: Any, why: str) -> None:
    """A silently wrong result unless ``ok``."""
    if not ok:
        raise Wrong(why)


def clean(why: str) -> None:
    """End the case as clean (for cases judged by their own checks)."""
    raise Clean(why)


def is_webmbs_warning(w: Any) -> bool:
    """A warning of a webmbs warning class."""
    return str(getattr(w.category, "__module__", "")).startswith("webmbs")


def warned(res: Any = None) -> bool:
    """A webmbs warning so far, or warnings in ``res.metadata["warnings"]``."""
    if res is not None and res.metadata.get("warnings"):
        return True
    return any(is_webmbs_warning(w) for w in STATE.get("caught", []))


# Models ------------------------------------------------------------------------------------
def orbit(altitude: float = 400 * km) -> wm.Orbit:
    return wm.Orbit.circular(altitude=altitude)


def tether(length=2 * km, n=2, material="dyneema", diameter=1e-3, damping=0.0) -> wm.Tether:
    mat = wm.material(material)
    return wm.Tether.from_material(
        mat, length, diameter=diameter, n_segments=n, damping_ratio=damping
    )


def dumbbell(
    *,
    length=2 * km,
    n=2,
    psi=10 * deg,
    psi_rate=0.0,
    alpha=0.0,
    prestretch=True,
    releases=(),
    reel=None,
    mass_a=500.0,
    mass_b=500.0,
    altitude=400 * km,
    diameter=1e-3,
    damping=0.0,
    material="dyneema",
) -> wm.TetherSystem:
    """A two-body tether on a circular orbit."""
    return wm.TetherSystem(
        orbit=orbit(altitude),
        tether=tether(length, n, material, diameter, damping),
        end_a=wm.PointMass(mass_a, "a"),
        end_b=wm.PointMass(mass_b, "b"),
        attitude=wm.Attitude(psi=psi, alpha=alpha, psi_rate=psi_rate, prestretch=prestretch),
        releases=tuple(releases),
        reel=reel,
    )


def mmet(drive=None, releases=(), psi_rate=0.005) -> wm.MMET:
    """The guide's MMET (docs/guide/mmet.md), 1 km Kevlar arms of two segments."""
    return wm.MMET(
        orbit=orbit(500 * km),
        facility=wm.RigidBody.disc(500.0, radius=3.0),
        tether=tether(1 * km, 2, "kevlar", 1.5e-3, 0.2),
        payload_a=wm.PointMass(100.0, "A"),
        payload_b=wm.PointMass(100.0, "B"),
        hub_radius=3.0,
        drive=drive,
        attitude=wm.Attitude(psi_rate=psi_rate),
        releases=tuple(releases),
    )


def mesh(side=10.0, divisions=4, **kw: Any) -> Any:
    from webmbs.web import square_web

    return square_web(side, divisions, material="dyneema", thread_diameter=1e-3, **kw)


def web(divisions=4, side=10.0, spin=0.5, **kw: Any) -> Any:
    """A small square web spinning about its hub (corner and hub masses)."""
    from webmbs.web import WebSystem

    kw.setdefault("corner_masses", 1.0)
    kw.setdefault("hub_mass", 5.0)
    kw.setdefault("damping_ratio", 0.05)
    return WebSystem(orbit(500 * km), mesh(side, divisions), spin_rate=spin, **kw)


def simulate(model, duration=None, *, frame="orbital", solver=None, orbits=None, **kw):
    """``Simulation(model, frame, solver).run(...)``; the audit reads the results' warnings."""
    sim = wm.Simulation(model, frame=frame, solver=solver)
    res = sim.run(duration, orbits=orbits, **kw)
    STATE["results"] = res
    return res


def partial_of(exc: Any) -> Any:
    """The partial results an error carries (None if none)."""
    return getattr(exc, "partial", None)


# Files -------------------------------------------------------------------------------------
def base_header() -> dict[str, Any]:
    from webmbs.results.files import read_header

    return read_header(FIX / "base.npz")


def base_arrays() -> dict[str, np.ndarray]:
    with np.load(FIX / "base.npz", allow_pickle=False) as data:
        return {k: data[k] for k in data.files if k != "__header__"}


def _npy(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.asanyarray(array), allow_pickle=True)
    return buf.getvalue()


def write_zip(path: Path, entries: dict[str, bytes]) -> Path:
    with zipfile.ZipFile(path, "w") as zf:
        for name, blob in entries.items():
            zf.writestr(name + ".npy", blob)
    return path


def craft(name: str, header: Any = "base", arrays: Any = None, drop=()) -> Path:
    """``TMP/name``: the base results with ``header`` (a JSON-able value, or raw text) and
    ``arrays`` (defaults: the base's) minus ``drop``."""
    arrays = dict(base_arrays() if arrays is None else arrays)
    if header == "base":
        header = base_header()
    text = header if isinstance(header, str) else json.dumps(header)
    entries = {k: _npy(v) for k, v in arrays.items() if k not in drop}
    if header is not None:
        entries["__header__"] = _npy(np.array(text))
    return write_zip(TMP / name, entries)


def huge_npz(name: str, n_bytes: int, entry: str = "s:position") -> Path:
    """The base results with ``entry`` replaced by an array *declaring* ``n_bytes`` bytes
    (a few bytes of data)."""
    entries = {k: _npy(v) for k, v in base_arrays().items()}
    entries["__header__"] = _npy(np.array(json.dumps(base_header())))
    buf = io.BytesIO()
    shape = (n_bytes // 8,)
    np.lib.format.write_array_header_1_0(
        buf, {"descr": "<f8", "fortran_order": False, "shape": shape}
    )
    entries[entry] = buf.getvalue() + b"\0" * 64
    return write_zip(TMP / name, entries)


def readonly(path: Path) -> Path:
    """A folder nobody can write into (root too: immutable)."""
    path.mkdir(parents=True, exist_ok=True)
    os.chmod(path, 0o555)
    if os.geteuid() == 0:
        subprocess.run(["chattr", "+i", str(path)], check=False, capture_output=True)
        STATE.setdefault("immutable", []).append(str(path))
    return path


def small_disk() -> None:
    """A preexec hook: files beyond 4 KiB fail to grow (EFBIG), like a full disk."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, resource.RLIM_INFINITY))


@contextlib.contextmanager
def disk_full() -> Any:
    """In this process: files beyond 4 KiB fail to grow, as on a full disk."""
    old = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))
        signal.signal(signal.SIGXFSZ, old)


def write(name: str, text: str) -> Path:
    """``TMP/name`` with ``text``."""
    path = TMP / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


# The command line --------------------------------------------------------------------------
class CliRun:
    """A finished ``webmbs`` command: ``rc``, ``out``, ``err``."""

    def __init__(self, rc: int, out: str, err: str) -> None:
        self.rc, self.out, self.err = rc, out, err


def cli(*args: Any, timeout=None, cwd=None, preexec=None, signal_after=None, sig=signal.SIGINT):
    """Run ``python -m webmbs ARGS`` (in ``TMP``); optionally send ``sig`` after
    ``signal_after`` seconds. A command that does not return in time is a hang."""
    argv = [sys.executable, "-m", "webmbs", *map(str, args)]
    limit = timeout or max(5.0, STATE.get("timeout", 60.0) - 5.0)
    proc = subprocess.Popen(
        argv,
        cwd=cwd or TMP,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        stdin=subprocess.DEVNULL,
        start_new_session=True,
        preexec_fn=preexec,
    )
    try:
        if signal_after is not None:
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(signal_after)
            if proc.poll() is None:
                proc.send_signal(sig)
        out, err = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise Hang(f"'webmbs {' '.join(map(str, args))}' did not return in {limit:.0f} s") from None
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)  # any workers it left behind
    run = CliRun(proc.returncode, out.decode("utf-8", "replace"), err.decode("utf-8", "replace"))
    STATE["cli"] = {"argv": argv[3:], "rc": run.rc, "out": run.out[-4000:], "err": run.err[-4000:]}
    return run


def wait_for(path: Path, timeout: float) -> bool:
    """Whether ``path`` exists within ``timeout`` seconds."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if path.exists():
            return True
        time.sleep(0.1)
    return False


# Checks ------------------------------------------------------------------------------------
def release_outcome(res: Any) -> tuple[float, float, float]:
    """``(time, psi, apogee radius of end B)`` of the first release of a run."""
    cuts = res.metadata.get("cut_times_s") or {}
    check(cuts, "the release never fired")
    t = min(cuts.values()) if isinstance(cuts, dict) else min(cuts)
    psi = float(np.asarray(res["psi"](t)).ravel()[0])
    r = res["position"].values[-1, -1]
    v = res["velocity"].values[-1, -1]
    el = wm.elements_from_state(r, v)
    return t, psi, el.semi_latus_rectum / (1.0 - el.eccentricity)


def angle_error(a: Any, b: Any) -> float:
    """Largest wrapped difference of two angle arrays [rad]."""
    d = np.angle(np.exp(1j * (np.asarray(a, float) - np.asarray(b, float))))
    return float(np.max(np.abs(d)))


def series(res: Any, name: str) -> Any:
    """``res[name].values``, or None if the run has no such series."""
    try:
        return res[name].values
    except KeyError:
        return None


def when_time(*args: Any) -> float:
    """The time a release condition was called at (an EventState's, or its first argument)."""
    first = args[0]
    return float(getattr(first, "time", first))


def chained(exc: BaseException, kind: type) -> None:
    """The error keeps the callback's own exception as its cause, and partial results."""
    check(isinstance(exc.__cause__, kind), f"the original {kind.__name__} is not chained: {exc}")
    check(partial_of(exc) is not None, f"no partial results kept: {exc}")
