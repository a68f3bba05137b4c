"""Copy a finished stability-map study into the documentation (issue 18).

Writes ``docs/data/web_maps.csv`` (the study table, units in the headers, with a
provenance comment first: the command, the spec, webmbs's version and commit, the wall
time), the sensitivity tables (``docs/data/web_maps_sensitivity.csv``, Spearman
correlations; ``web_maps_stable_fraction.csv``, stable fraction per parameter bin) and
``docs/maps/*.png`` (the four pair maps), which ``docs/maps.md`` shows.

python tools/publish_web_maps.py out/studies/web_maps --wall 612 [--reference DIR]
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
from pathlib import Path

import webmbs
from webmbs.results.files import atomic_write

ROOT = Path(__file__).resolve().parents[1]


def commit() -> str:
    """The checkout's commit (``unknown`` outside git)."""
    try:
        out = subprocess.run(
            ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        )
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return out.stdout.strip()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", type=Path, help="the study folder (webmbs study ... --out)")
    parser.add_argument("--wall", type=float, required=True, help="the study's wall time [s]")
    parser.add_argument("--reference", type=Path, default=None, help="RK44 subset folder")
    args = parser.parse_args()
    table = (args.study / "study.csv").read_text()
    provenance = (
        f"# webmbs study models/web_maps.toml --out {args.study} (webmbs {webmbs.__version__}, "
        f"commit {commit()}): {table.count(chr(10)) - 1} cases, wall time {args.wall:.0f} s "
        "on 2 Dask workers; SI units in the headers\n"
    )
    atomic_write(ROOT / "docs/data/web_maps.csv", lambda f: f.write(provenance + table), mode="w")
    maps = ROOT / "docs/maps"
    maps.mkdir(exist_ok=True)
    for png in sorted(args.study.glob("map_*.png")):
        shutil.copyfile(png, maps / png.name)
    for name in ("sensitivity", "stable_fraction"):
        shutil.copyfile(args.study / f"{name}.csv", ROOT / f"docs/data/web_maps_{name}.csv")
    if args.reference is not None:
        shutil.copyfile(args.reference / "verdicts.csv", ROOT / "docs/data/web_maps_rk44.csv")
    print(f"wrote docs/data/web_maps.csv, docs/maps/*.png ({provenance.strip()})")


if __name__ == "__main__":
    main()
