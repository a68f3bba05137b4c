"""``webmbs export RESULT.npz --format pvd|glb|ply|png|gif``: a results file for viewers."""

from __future__ import annotations

import argparse
from pathlib import Path

from webmbs.errors import InputError

#: the formats ``--format`` takes
EXPORT_FORMATS = ("pvd", "glb", "ply", "png", "gif")


def export_command(args: argparse.Namespace) -> int:
    """Write ``args.result`` in ``args.format``; the exit status (0)."""
    from webmbs import exports
    from webmbs.results.files import make_folder
    from webmbs.results.series import Results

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
        target = export_target(args.out, source, fmt)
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


def export_target(out: str | None, source: Path, fmt: str) -> Path:
    """The file ``--format fmt`` writes: ``--out`` (ending in ``.fmt``), else beside ``source``.

    Raises:
        InputError: If ``--out`` has another suffix or is a folder.
    """
    target = Path(out) if out else source.with_suffix(f".{fmt}")
    if target.suffix.lower() != f".{fmt}":
        raise InputError(f"'--out' must end in .{fmt} for --format {fmt} (got {str(target)!r})")
    if target.is_dir():
        raise InputError(
            f"'--out' must be a file for --format {fmt} (got {str(target)!r}, a folder)"
        )
    return target


__all__ = ["EXPORT_FORMATS", "export_command", "export_target"]
