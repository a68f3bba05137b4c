"""``webmbs run MODEL.py``: run a model script, save its results, figures and exports.

The script follows :mod:`webmbs.cli.modelscript` (``PARAMETERS`` and ``build(params)``).
The run lasts ``--t-end`` seconds, ``--orbits`` orbit periods or the script's default, with
a progress bar on stderr, and writes into ``--out``: ``NAME.npz`` (the results, with the
script's parameters in ``metadata["script"]``), ``figures/`` (the model family's figure
set), ``vtk/NAME.pvd`` (ParaView), ``NAME.glb`` and ``NAME.png`` (the last frame), and with
``--gif`` ``NAME.gif``. A run that stops early saves what it computed (exit status 1); an
interrupted one saves the results so far, status ``interrupted ...`` (exit status 130).
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from webmbs.cli.guard import INTERRUPTED, received
from webmbs.cli.modelscript import ModelScript, resolve_parameters
from webmbs.cli.progress import RunProgress
from webmbs.errors import InputError, SimulationError


def run_command(args: argparse.Namespace) -> int:
    """Run ``args.model`` and write its products.

    Returns:
        The exit status: 0 for a complete run, 1 for one that stopped early, 130 if
        interrupted.
    """
    from webmbs.results.files import make_folder

    script = ModelScript.load(args.model)
    overrides = args.param or ()
    params = resolve_parameters(script.parameters, overrides)
    out = make_folder(args.out, "'--out'")  # before the run, not after it
    sim, default_duration = script.build(params, overrides)
    duration = run_duration(args, sim.orbit_period, default_duration)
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


def run_duration(args: argparse.Namespace, orbit_period: float, default: float) -> float:
    """The run's duration [s]: ``--t-end``, ``--orbits`` periods, or the script's default.

    Raises:
        InputError: If the duration is not a finite number > 0.
    """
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
    bar = RunProgress(name) if not quiet else None
    try:
        res = sim.run(duration, raise_on_failure=False, progress=bar)
    except SimulationError as exc:
        res = exc.partial
        if res is None:
            raise
    finally:
        if bar is not None:  # end the bar's line if it was drawn
            bar.close()
    return res


def _interrupted(res: Any) -> Any:
    """``res``, its status ``interrupted at t = ... s (SIGNAL)`` if a signal stopped the
    run, whatever the run made of the KeyboardInterrupt."""
    signum = received["signal"]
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
    """The figures, the VTK series, the glTF and PNG of the last frame (and a GIF)."""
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


__all__ = ["run_command", "run_duration"]
