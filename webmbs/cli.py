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
unreadable file) prints ``webmbs: error: ...`` and exits with status 2; a run that stops
early saves what it computed and exits with status 1.

``webmbs run`` takes a model script that follows :mod:`webmbs.modelscript` (``PARAMETERS``
and ``build(params)``). It loads the script with :func:`webmbs.loading.load_script`, applies
the ``--param`` values, runs for ``--t-end`` seconds, ``--orbits`` orbit periods or the
default duration with a progress bar on stderr, and writes into ``--out``: ``NAME.npz``
(the results, with the script's parameters in ``metadata["script"]``), ``figures/`` (the
model family's figure set), ``vtk/NAME.pvd`` (ParaView), ``NAME.glb`` and ``NAME.png`` (the
last frame), and with ``--gif`` ``NAME.gif``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO

from webmbs.errors import InputError, SimulationError, WebmbsError
from webmbs.modelscript import ModelScript, resolve_parameters

EXPORT_FORMATS = ("pvd", "glb", "ply", "png", "gif")


class ProgressBar:
    """A one-line progress bar on ``stream`` (stderr), redrawn at most every 0.1 s."""

    def __init__(self, label: str, stream: TextIO | None = None, width: int = 30) -> None:
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.width = width
        self.start = time.perf_counter()
        self.last = -1.0
        self.ended = False

    def __call__(self, t: float, duration: float) -> None:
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
    outcomes = runner.run_cases(
        out, Path(args.cases) if args.cases else None, args.quick, args.k or ()
    )
    report = runner.write_report(outcomes, out, args.quick)
    runner.write_json(outcomes, Path(args.json) if args.json else out / "validation.json")
    results = runner.all_results(outcomes)
    ok = runner.succeeded(outcomes)
    print(f"{sum(r.passed for r in results)}/{len(results)} checks passed; report: {report}")
    return 0 if ok else 1


def _bench(args: argparse.Namespace) -> int:
    from webmbs import bench

    rows = bench.run_all(args.k or None, repeat=args.repeat)
    if args.json:
        print(f"wrote {bench.write_json(rows, Path(args.json))}")
    return 0


def _demo(args: argparse.Namespace) -> int:
    from webmbs import demo

    return demo.main(Path(args.out), quick=args.quick)


def _run(args: argparse.Namespace) -> int:
    from webmbs.results import Results

    script = ModelScript.load(args.model)
    params = resolve_parameters(script.parameters, args.param or ())
    sim, default_duration = script.build(params)
    if args.t_end is not None:
        duration = args.t_end
    elif args.orbits is not None:
        duration = args.orbits * sim.orbit_period
    else:
        duration = default_duration
    if not (math.isfinite(duration) and duration > 0):
        raise InputError(f"the run's duration must be > 0 [s] (got {duration!r})")
    name = script.path.stem
    bar = ProgressBar(name) if not args.no_progress else None
    res = sim.run(duration, raise_on_failure=False, progress=bar)
    if bar is not None:
        bar.close(float(res.time[-1]), duration)
    script_meta = {
        "path": str(script.path),
        "name": name,
        "duration_s": duration,
        "parameters": {
            key: {"value": params[key], "unit": unit, "description": desc}
            for key, (_, unit, desc) in script.parameters.items()
        },
        "overrides": list(args.param or ()),
    }
    res = Results(
        time=res.time,
        series=res.series,
        metadata={**res.metadata, "script": script_meta},
        status=res.status,
    )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    written = [res.save(out / f"{name}.npz")]
    if not args.no_exports:
        written += _write_products(res, out, name, args.every, args.gif)
    print(
        f"{name}: {res.status}; {len(res.time)} samples to t = {res.time[-1]:.6g} s, "
        f"{res.metadata['steps']} steps of {res.metadata['solver']['method']} in "
        f"{res.metadata['wall_time_s'] or float('nan'):.2f} s"
    )
    print("wrote " + ", ".join(str(p) for p in written))
    return 0 if res.complete else 1


def _write_products(res: Any, out: Path, name: str, every: int | None, gif: bool) -> list[Path]:
    from webmbs import exports
    from webmbs.errors import UnknownResultError
    from webmbs.figures import write_standard_figures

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
    from webmbs.results import Results

    source = Path(args.result)
    res = Results.load(source)
    fmt = args.format
    name = source.stem
    coords = args.coordinates
    if fmt == "pvd":
        folder = Path(args.out) if args.out else source.parent / f"{name}_vtk"
        path = exports.write_pvd(res, folder, name=name, coordinates=coords, every=args.every)
    elif fmt in ("glb", "ply"):
        target = Path(args.out) if args.out else source.with_suffix(f".{fmt}")
        if target.suffix.lower() != f".{fmt}":
            raise InputError(f"'--out' must end in .{fmt} for --format {fmt} (got {str(target)!r})")
        path = exports.write_geometry(res, target, args.frame, coordinates=coords)
    elif fmt == "png":
        target = Path(args.out) if args.out else source.with_suffix(".png")
        path = exports.write_snapshot(res, target, args.frame, coordinates=coords, title=name)
    else:
        target = Path(args.out) if args.out else source.with_suffix(".gif")
        path = exports.write_animation(
            res, target, coordinates=coords, max_frames=args.max_frames, title=name
        )
    print(f"wrote {path}")
    return 0


def describe_file(path: str | Path) -> str:
    """What ``webmbs info`` prints: the header of a results file and its series table."""
    from webmbs.results import Results, read_header

    header = read_header(path)
    res = Results.load(path)
    meta = header.get("metadata", {})
    lines = [
        f"{path}: webmbs results, format version {header['version']}, status: {header['status']}"
    ]
    written = header.get("written_by")
    if written:
        lines.append("written by: " + ", ".join(f"{k} {v}" for k, v in written.items()))
    if "versions" in meta:
        lines.append("run with:   " + ", ".join(f"{k} {v}" for k, v in meta["versions"].items()))
    for key in ("model", "frame", "units", "steps", "wall_time_s", "orbit_period_s"):
        if key in meta:
            lines.append(f"{key}: {meta[key]}")
    if "solver" in meta:
        lines.append("integrator: " + json.dumps(meta["solver"]))
    script = meta.get("script")
    if script:
        lines.append(f"script: {script['path']} (duration {script['duration_s']:.6g} s)")
        for key, entry in script["parameters"].items():
            lines.append(f"  {key} = {entry['value']!r} [{entry['unit']}]  {entry['description']}")
    if "parameters" in meta:
        lines.append("model parameters: " + json.dumps(meta["parameters"])[:2000])
    if meta.get("cut_times_s"):
        lines.append(f"cuts: {meta['cut_times_s']}")
    lines.append(res.describe())
    return "\n".join(lines)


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


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer (got {text!r})") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1 (got {text!r})")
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
    p.add_argument("--repeat", type=int, default=3, help="best of N runs (default %(default)s)")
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
    p.add_argument("--every", type=_positive_int, help="VTK frame stride (default: <= 200 frames)")
    p.add_argument("--gif", action="store_true", help="also write an animation (GIF)")
    p.add_argument("--no-exports", action="store_true", help="results file only")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=_run)

    p = sub.add_parser("export", help="export a results file for visual inspection")
    p.add_argument("result", help="a results file (.npz) written by webmbs")
    p.add_argument("--format", required=True, choices=EXPORT_FORMATS)
    p.add_argument("--out", help="output path (pvd: a folder); default beside RESULT")
    p.add_argument("--frame", type=int, default=-1, help="sample index for glb/ply/png (-1: last)")
    p.add_argument("--every", type=_positive_int, default=1, help="pvd sample stride")
    p.add_argument("--max-frames", type=_positive_int, default=60, help="gif frames")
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
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except SimulationError:
        raise
    except WebmbsError as exc:
        print(f"webmbs: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
