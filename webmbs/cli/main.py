"""The ``webmbs`` command line (also ``python -m webmbs``).

    webmbs demo      [--out DIR] [--quick]
    webmbs validate  [--out DIR] [--json PATH] [--quick] [-k PATTERN ...] [--cases DIR]
    webmbs bench     [--json PATH] [--repeat N] [-k NAME ...]
    webmbs run       MODEL.py [--param NAME=VALUE ...] [--orbits N | --t-end S] [--out DIR]
                     [--every N] [--gif] [--no-exports]
    webmbs export    RESULT.npz --format pvd|glb|ply|png|gif [--out PATH] [--frame K]
                     [--every N] [--max-frames N] [--coordinates relative|inertial]
    webmbs info      RESULT.npz
    webmbs study     SPEC.toml [--out DIR] [--scheduler ADDRESS|local] [--workers N] [--quick]

``validate`` exits with status 1 if any check fails; its JSON lists one object per check
with ``name, quantity, measured, reference, rel_error, tolerance, passed``. ``bench`` JSON
lists one object per case with ``name, wall_s, sim_time_s, steps, real_time_factor,
ratio_vs_scipy_analytic``. Bad input (an unknown parameter, a value of the wrong type, an
unreadable file, a model script that fails: its own ``file:line`` and exception) and OS
errors (a read-only or full disk, an ``--out`` that is a file: the path) print one line
``webmbs: error: ...`` and exit with status 2; a run that stops early saves what it
computed and exits with status 1; Ctrl-C or SIGTERM prints one line and exits with status
130 (``webmbs run`` first saves the results so far, status ``interrupted ...``).

``webmbs run`` takes a model script that follows :mod:`webmbs.cli.modelscript` (``PARAMETERS``
and ``build(params)``). It loads the script with :func:`webmbs.cli.loading.load_script`, applies
the ``--param`` values, runs for ``--t-end`` seconds, ``--orbits`` orbit periods or the
default duration with a progress bar on stderr, and writes into ``--out``: ``NAME.npz``
(the results, with the script's parameters in ``metadata["script"]``), ``figures/`` (the
model family's figure set), ``vtk/NAME.pvd`` (ParaView), ``NAME.glb`` and ``NAME.png`` (the
last frame), and with ``--gif`` ``NAME.gif``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import signal
import sys
import threading
import time
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, TextIO

from webmbs.cli.modelscript import ModelScript, resolve_parameters
from webmbs.cli.scripting import positive_int
from webmbs.errors import InputError, SimulationError, WebmbsError

EXPORT_FORMATS = ("pvd", "glb", "ply", "png", "gif")
#: the exit status of a command stopped by Ctrl-C or SIGTERM (128 + SIGINT)
INTERRUPTED = 130


class ProgressBar:
    """A one-line progress bar on ``stream`` (stderr), redrawn at most every 0.1 s."""

    def __init__(self, label: str, stream: TextIO | None = None, width: int = 30) -> None:
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.start = time.perf_counter()
        self.last = -1.0
        self.ended = False
        self.t = 0.0  # the last time drawn or reported [s]

    def __call__(self, t: float, duration: float) -> None:
        self.t = t
        now = time.perf_counter()
        done = min(max(t / duration, 0.0), 1.0) if duration > 0 else 1.0
        if done < 1.0 and now - self.last < 0.1:
            return
        self.draw(t, duration, done, now)

    def draw(self, t: float, duration: float, done: float, now: float) -> None:
        """Redraw the line (and end it once the run is done)."""
        self.last = now
        filled = round(self.width * done)
        bar = "#" * filled + "." * (self.width - filled)
        self.stream.write(
            f"\r{self.label} [{bar}] {100 * done:5.1f} %  t = {t:.6g} / {duration:.6g} s  "
            f"{now - self.start:.1f} s wall"
        )
        if done >= 1.0:
            self.stream.write("\n")
            self.ended = True
        self.stream.flush()

    def close(self, t: float, duration: float) -> None:
        """Draw the final state at ``t`` [s] and end the line."""
        if self.ended:
            return
        done = min(max(t / duration, 0.0), 1.0) if duration > 0 else 1.0
        self.draw(t, duration, 1.0 if done > 1.0 - 1e-6 else done, time.perf_counter())
        if not self.ended:
            self.stream.write("\n")
            self.stream.flush()
            self.ended = True


# --------------------------------------------------------------------------------------
# subcommands


def _validate(args: argparse.Namespace) -> int:
    from webmbs.validate import runner

    out = Path(args.out)
    cases = Path(args.cases) if args.cases else None
    stems = [path.stem for path in runner.discover(cases or runner.default_cases_dir())]
    _check_patterns("validation case module", args.k, stems, glob=True)
    outcomes = runner.run_cases(out, cases, args.quick, args.k or ())
    report = runner.write_report(outcomes, out, args.quick)
    runner.write_json(outcomes, Path(args.json) if args.json else out / "validation.json")
    results = runner.all_results(outcomes)
    ok = runner.succeeded(outcomes)
    print(f"{sum(r.passed for r in results)}/{len(results)} checks passed; report: {report}")
    return 0 if ok else 1


def _bench(args: argparse.Namespace) -> int:
    from webmbs.bench import runner as bench

    _check_patterns("benchmark case", args.k, [c.name for c in (*bench.CASES, *bench.STUDY_CASES)])
    rows = bench.run_all(args.k or None, repeat=args.repeat)
    if args.json:
        print(f"wrote {bench.write_json(rows, Path(args.json))}")
    return 0


def _check_patterns(
    what: str, patterns: Sequence[str] | None, names: Sequence[str], glob: bool = False
) -> None:
    """Every ``-k`` pattern must match a name: as a part of it, or with ``glob`` as the
    ``fnmatch`` pattern ``*PATTERN*`` (how validate picks its modules)."""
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


def _demo(args: argparse.Namespace) -> int:
    from webmbs.cli import demo

    return demo.main(Path(args.out), quick=args.quick)


def _run(args: argparse.Namespace) -> int:
    from webmbs.results.series import make_folder

    script = ModelScript.load(args.model)
    overrides = args.param or ()
    params = resolve_parameters(script.parameters, overrides)
    out = make_folder(args.out, "'--out'")  # before the run, not after it
    sim, default_duration = script.build(params, overrides)
    duration = _duration(args, sim.orbit_period, default_duration)
    name = script.path.stem
    res = _interrupted(_simulate(sim, duration, name, args.no_progress))
    res = _with_script(res, script, params, duration, overrides)
    written = [res.save(out / f"{name}.npz")]
    if res.status.startswith("interrupted"):
        print(
            f"webmbs: interrupted at t = {res.time[-1]:.6g} of {duration:.6g} s; saved "
            f"{len(res.time)} samples to {str(written[0])!r}",
            file=sys.stderr,
        )
        return INTERRUPTED
    if not args.no_exports:
        written += _write_products(res, out, name, args.every, args.gif)
    print(
        f"{name}: {res.status}; {len(res.time)} samples to t = {res.time[-1]:.6g} s, "
        f"{res.metadata['steps']} steps of {res.metadata['solver']['method']} in "
        f"{res.metadata['wall_time_s'] or float('nan'):.2f} s"
    )
    print("wrote " + ", ".join(str(p) for p in written))
    return 0 if res.complete else 1


def _duration(args: argparse.Namespace, orbit_period: float, default: float) -> float:
    """``--t-end``, ``--orbits`` periods, or the script's default [s]."""
    if args.t_end is not None:
        duration = args.t_end
    elif args.orbits is not None:
        duration = args.orbits * orbit_period
    else:
        duration = default
    if not (math.isfinite(duration) and duration > 0):
        raise InputError(f"the run's duration must be > 0 [s] (got {duration!r})")
    return duration


def _simulate(sim: Any, duration: float, name: str, quiet: bool) -> Any:
    """Run with a progress bar; the results so far if the run stops early or is
    interrupted (the engine returns them with status ``interrupted ...``)."""
    bar = ProgressBar(name) if not quiet else None
    try:
        res = sim.run(duration, raise_on_failure=False, progress=bar)
    except SimulationError as exc:
        res = exc.partial
        if res is None:
            raise
    finally:
        if bar is not None and bar.last >= 0:  # end the bar's line if it was drawn
            bar.close(bar.t, duration)
    return res


def _interrupted(res: Any) -> Any:
    """``res``, its status ``interrupted at t = ... s (SIGNAL)`` if a signal stopped the
    run, whatever the run made of the KeyboardInterrupt."""
    signum = _received["signal"]
    if signum is None or res.complete or res.status.startswith("interrupted"):
        return res
    from webmbs.results.series import Results

    t = float(res.time[-1]) if len(res.time) else 0.0
    status = f"interrupted at t = {t:.6g} s ({signal.Signals(signum).name})"
    return Results(time=res.time, series=res.series, metadata=res.metadata, status=status)


def _with_script(
    res: Any, script: ModelScript, params: Any, duration: float, overrides: Sequence[str]
) -> Any:
    """``res`` with the script's path, duration and parameters in ``metadata["script"]``."""
    from webmbs.results.series import Results

    script_meta = {
        "path": str(script.path),
        "name": script.path.stem,
        "duration_s": duration,
        "parameters": {
            key: {"value": params[key], "unit": unit, "description": desc}
            for key, (_, unit, desc) in script.parameters.items()
        },
        "overrides": list(overrides),
    }
    return Results(
        time=res.time,
        series=res.series,
        metadata={**res.metadata, "script": script_meta},
        status=res.status,
    )


def _write_products(res: Any, out: Path, name: str, every: int | None, gif: bool) -> list[Path]:
    from webmbs import exports
    from webmbs.errors import UnknownResultError
    from webmbs.viz.figures import write_standard_figures

    written: list[Path] = []
    try:
        figures = write_standard_figures(res, out / "figures", f"{name}:")
        written.append(figures[0].parent if figures else out / "figures")
    except (InputError, UnknownResultError) as exc:
        print(f"webmbs: warning: no figure set for this run ({exc})", file=sys.stderr)
    stride = every or max(1, math.ceil(len(res.time) / 200))
    written.append(exports.write_pvd(res, out / "vtk", name=name, every=stride))
    written.append(exports.write_geometry(res, out / f"{name}.glb"))
    written.append(exports.write_snapshot(res, out / f"{name}.png", title=name))
    if gif:
        written.append(exports.write_animation(res, out / f"{name}.gif", title=name))
    return written


def _export(args: argparse.Namespace) -> int:
    from webmbs import exports
    from webmbs.results.series import Results, make_folder

    source = Path(args.result)
    fmt = args.format
    name = source.stem
    coords = args.coordinates
    if fmt == "pvd":
        folder = Path(args.out) if args.out else source.parent / f"{name}_vtk"
        res = Results.load(source)
        make_folder(folder, "'--out'")
        path = exports.write_pvd(res, folder, name=name, coordinates=coords, every=args.every)
    else:
        target = _export_target(args.out, source, fmt)
        res = Results.load(source)
        make_folder(target.parent, "'--out'")
        if fmt in ("glb", "ply"):
            path = exports.write_geometry(res, target, args.frame, coordinates=coords)
        elif fmt == "png":
            path = exports.write_snapshot(res, target, args.frame, coordinates=coords, title=name)
        else:
            path = exports.write_animation(
                res, target, coordinates=coords, max_frames=args.max_frames, title=name
            )
    print(f"wrote {path}")
    return 0


def _export_target(out: str | None, source: Path, fmt: str) -> Path:
    """The file ``--format fmt`` writes: ``--out`` (ending in ``.fmt``), else beside
    ``source``."""
    target = Path(out) if out else source.with_suffix(f".{fmt}")
    if target.suffix.lower() != f".{fmt}":
        raise InputError(f"'--out' must end in .{fmt} for --format {fmt} (got {str(target)!r})")
    if target.is_dir():
        raise InputError(
            f"'--out' must be a file for --format {fmt} (got {str(target)!r}, a folder)"
        )
    return target


def describe_file(path: str | Path) -> str:
    """What ``webmbs info`` prints: the header of a results file and its series table,
    read without loading the arrays; control characters from the file are escaped."""
    from webmbs.results.series import summarize

    summary = summarize(path)
    header = summary.header
    meta = header["metadata"]
    lines = [
        f"{path}: webmbs results, format version {header['version']}, status: {header['status']}"
    ]
    lines += _pairs("written by: ", header.get("written_by"))
    lines += _pairs("run with:   ", meta.get("versions"))
    for key in ("model", "frame", "units", "steps", "wall_time_s", "orbit_period_s"):
        if key in meta:
            lines.append(f"{key}: {meta[key]}")
    if "solver" in meta:
        lines.append("integrator: " + json.dumps(meta["solver"]))
    lines += _script_lines(meta.get("script"))
    if "parameters" in meta:
        lines.append("model parameters: " + json.dumps(meta["parameters"])[:2000])
    if meta.get("cut_times_s"):
        lines.append(f"cuts: {meta['cut_times_s']}")
    lines += _trust_lines(meta)
    lines += summary.lines()
    return "\n".join(printable(line) for line in lines)


def _trust_lines(meta: dict) -> list[str]:
    """The run's accuracy warnings and its conservation drift, for ``webmbs info``."""
    lines = [f"warning: {w}" for w in meta.get("warnings") or [] if isinstance(w, str)]
    drift = meta.get("conservation")
    numbers = isinstance(drift, dict) and all(
        isinstance(drift.get(k), (int, float)) for k in ("per_orbit", "bound")
    )
    if numbers and "quantity" in drift:
        lines.append(
            f"conservation: {drift['quantity']} drifts {drift['per_orbit']:.3g} of its scale "
            f"per orbit (bound {drift['bound']:.3g})"
        )
    return lines


def printable(text: str) -> str:
    """``text`` with every control or other unprintable character escaped as in ``repr``
    (``\\x1b``, ``\\n``): text from a file cannot move the cursor or fake a line."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


def _pairs(prefix: str, entries: Any) -> list[str]:
    if not isinstance(entries, dict) or not entries:
        return []
    return [prefix + ", ".join(f"{k} {v}" for k, v in entries.items())]


def _script_lines(script: Any) -> list[str]:
    """The ``script:`` block of ``webmbs info`` (tolerant of a hand-edited header)."""
    if not isinstance(script, dict) or not script:
        return []
    duration = script.get("duration_s")
    shown = f"{duration:.6g}" if isinstance(duration, (int, float)) else repr(duration)
    lines = [f"script: {script.get('path')} (duration {shown} s)"]
    parameters = script.get("parameters")
    for key, entry in (parameters if isinstance(parameters, dict) else {}).items():
        entry = entry if isinstance(entry, dict) else {}
        lines.append(
            f"  {key} = {entry.get('value')!r} [{entry.get('unit')}]  {entry.get('description')}"
        )
    return lines


def _info(args: argparse.Namespace) -> int:
    print(describe_file(args.result))
    return 0


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number (got {text!r})") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be > 0 (got {text!r})")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(prog="webmbs", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("validate", help="run the validation cases, write report and JSON")
    p.add_argument("--out", default="out/validation", help="report folder (default %(default)s)")
    p.add_argument("--json", help="path of the JSON list of checks")
    p.add_argument("--quick", action="store_true", help="shortened runs")
    p.add_argument("-k", action="append", help="run only case modules matching this")
    p.add_argument("--cases", help="folder of case modules (default: the checkout's validation/)")
    p.set_defaults(func=_validate)

    p = sub.add_parser("bench", help="run the benchmarks")
    p.add_argument("--json", help="path of the JSON list of cases")
    p.add_argument(
        "--repeat", type=positive_int, default=3, help="best of N runs (default %(default)s)"
    )
    p.add_argument("-k", action="append", help="run only cases whose name contains this")
    p.set_defaults(func=_bench)

    p = sub.add_parser("demo", help="dumbbell demo: simulate, validate, plot, export")
    p.add_argument("--out", default="out/demo", help="output folder (default %(default)s)")
    p.add_argument("--quick", action="store_true", help="shortened run")
    p.set_defaults(func=_demo)

    p = sub.add_parser("run", help="run a model script; write results, figures and exports")
    p.add_argument("model", help="model script (models/NAME.py or any path)")
    p.add_argument(
        "--param", action="append", metavar="NAME=VALUE", help="set a parameter (repeatable)"
    )
    length = p.add_mutually_exclusive_group()
    length.add_argument("--orbits", type=_positive_float, help="run for N orbit periods")
    length.add_argument("--t-end", type=_positive_float, metavar="S", help="run for S seconds")
    p.add_argument("--out", default="out/run", help="output folder (default %(default)s)")
    p.add_argument("--every", type=positive_int, help="VTK frame stride (default: <= 200 frames)")
    p.add_argument("--gif", action="store_true", help="also write an animation (GIF)")
    p.add_argument("--no-exports", action="store_true", help="results file only")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=_run)

    p = sub.add_parser("export", help="export a results file for visual inspection")
    p.add_argument("result", help="a results file (.npz) written by webmbs")
    p.add_argument("--format", required=True, choices=EXPORT_FORMATS)
    p.add_argument("--out", help="output path (pvd: a folder); default beside RESULT")
    p.add_argument("--frame", type=int, default=-1, help="sample index for glb/ply/png (-1: last)")
    p.add_argument("--every", type=positive_int, default=1, help="pvd sample stride")
    p.add_argument("--max-frames", type=positive_int, default=60, help="gif frames")
    p.add_argument("--coordinates", choices=("relative", "inertial"), default="relative")
    p.set_defaults(func=_export)

    p = sub.add_parser("info", help="print a results file's metadata and series")
    p.add_argument("result", help="a results file (.npz) written by webmbs")
    p.set_defaults(func=_info)

    from webmbs.studies import cli as studies_cli

    p = sub.add_parser("study", help="run a study spec on Dask; write table, maps, sensitivity")
    studies_cli.add_arguments(p)
    p.set_defaults(func=studies_cli.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; the exit status. Bad input and OS errors print one line
    ``webmbs: error: ...`` (status 2); Ctrl-C or SIGTERM prints one line (status 130)."""
    args = build_parser().parse_args(argv)
    with _sigterm_interrupts(), _one_line_warnings():
        try:
            return int(args.func(args))
        except KeyboardInterrupt:
            print(f"webmbs: interrupted ({args.command}); nothing more was saved", file=sys.stderr)
            return INTERRUPTED
        except SimulationError:
            raise
        except WebmbsError as exc:
            print(f"webmbs: error: {printable(exc)}", file=sys.stderr)
            return 2
        except OSError as exc:  # a writer that does not name its path (they mostly do)
            where = f"{str(exc.filename)!r}: " if exc.filename else ""
            print(
                f"webmbs: error: {printable(where + (exc.strerror or str(exc)))}", file=sys.stderr
            )
            return 2


@contextlib.contextmanager
def _one_line_warnings() -> Iterator[None]:
    """Warnings shown while a command runs take one line: ``webmbs: warning: Class:
    message`` for webmbs's own, ``warning: file:line: Class: message`` for others."""
    previous = warnings.formatwarning

    def one_line(message: Any, category: type, filename: str, lineno: int, line: Any = None) -> str:
        text = f"{category.__name__}: {message}"
        if category.__module__.split(".")[0] == "webmbs":
            return f"webmbs: warning: {printable(text)}\n"
        return f"warning: {filename}:{lineno}: {printable(text)}\n"

    warnings.formatwarning = one_line
    try:
        yield
    finally:
        warnings.formatwarning = previous


#: the signal (SIGINT, SIGTERM) that interrupted the running command, or None
_received: dict[str, int | None] = {"signal": None}


@contextlib.contextmanager
def _sigterm_interrupts() -> Iterator[None]:
    """While a command runs, SIGTERM raises KeyboardInterrupt as Ctrl-C does, and either
    is remembered in ``_received`` (a KeyboardInterrupt raised inside Exudyn's C++ can come
    back as another exception). Main thread only: signal handlers cannot be set elsewhere."""
    _received["signal"] = None
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum: int, frame: Any) -> None:
        _received["signal"] = signum
        raise KeyboardInterrupt(signal.Signals(signum).name)

    previous = {sig: signal.signal(sig, interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)


if __name__ == "__main__":
    sys.exit(main())
