"""The full-size stability maps' verdicts against the explicit RK44 reference (issue 18).

Takes every k-th case of a finished implicit study (``webmbs study models/web_maps.toml``),
runs the same cases with ``solver="explicit"`` (RK44 at three times the threads' axial step,
the reference of the slack-web validation cases) and the same fixed arguments, through the
same Dask runner, and compares the verdicts case by case. The reference study folder keeps
a file per case, so a run that is stopped and started again resumes.

python tools/web_maps_reference.py --study out/studies/web_maps --cases 20 \\
    --out out/studies/web_maps_rk44
"""

from __future__ import annotations

import argparse
import csv
import io
import time
from pathlib import Path

import numpy as np

from webmbs.results.files import atomic_write
from webmbs.studies import run_study
from webmbs.studies.design import Case, Design
from webmbs.studies.table import CaseRecord, StudyTable


def subset(design: Design, n: int) -> Design:
    """``n`` cases of ``design`` spread evenly over its order (a Latin hypercube's cases are
    in no particular order of their values), re-indexed, ids kept."""
    picks = np.unique(np.linspace(0, len(design) - 1, n).round().astype(int))
    cases = tuple(
        Case(k, design.cases[i].case_id, design.cases[i].values) for k, i in enumerate(picks)
    )
    return Design(design.kind, design.parameters, cases, design.seed, design.points)


def compare(implicit: StudyTable, reference: StudyTable, design: Design) -> list[dict[str, object]]:
    """One row per case of the subset ``design``: its parameters, both verdicts, end times
    and largest CoM offsets (None where the reference case has not run yet)."""
    done = {rec.case_id: rec for rec in reference.records}
    rows = []
    for case in design.cases:
        imp = implicit.record(case.case_id)
        rec = done.get(case.case_id)
        if rec is None:
            rec = CaseRecord(case.case_id, case.index, case.values, "failed", error="not run")
        rows.append(
            {
                "case_id": case.case_id,
                **dict(case.values),
                "stable_implicit": imp.metrics.get("stable"),
                "stable_rk44": rec.metrics.get("stable") if rec.ok else None,
                "end_time_implicit_s": imp.metrics.get("end_time"),
                "end_time_rk44_s": rec.metrics.get("end_time") if rec.ok else None,
                "max_com_offset_implicit_m": imp.metrics.get("max_com_offset"),
                "max_com_offset_rk44_m": rec.metrics.get("max_com_offset") if rec.ok else None,
            }
        )
    return rows


def write_csv(rows: list[dict[str, object]], path: Path, provenance: str) -> None:
    """The comparison table, ``# provenance`` first, atomically."""
    buffer = io.StringIO()
    buffer.write(f"# {provenance}\n")
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    atomic_write(path, lambda fh: fh.write(buffer.getvalue()), mode="w")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", type=Path, required=True, help="the implicit study's folder")
    parser.add_argument("--cases", type=int, default=20, help="cases of the subset")
    parser.add_argument("--out", type=Path, required=True, help="the reference study's folder")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--compare-only", action="store_true", help="compare the cases --out holds, run none"
    )
    args = parser.parse_args()
    implicit = StudyTable.load(args.study)
    design = subset(implicit.design, args.cases)
    fixed = {**implicit.fixed, "solver": "explicit"}
    start = time.perf_counter()
    if args.compare_only:
        reference = StudyTable.load(args.out)
    else:
        reference = run_study(
            implicit.case_function, design, args.out, fixed=fixed, n_workers=args.workers
        )
    wall = time.perf_counter() - start
    rows = compare(implicit, reference, design)
    done = [r for r in rows if r["stable_rk44"] is not None]
    agree = sum(r["stable_rk44"] == r["stable_implicit"] for r in done)
    provenance = (
        f"verdicts of {len(done)} of {len(rows)} cases of {args.study} (implicit) against RK44 "
        f"(python tools/web_maps_reference.py --study {args.study} --cases {args.cases} --out "
        f"{args.out}); {agree} agree"
    )
    write_csv(rows, args.out / "verdicts.csv", provenance)
    print(f"{provenance}; wall {wall:.0f} s; wrote {args.out / 'verdicts.csv'}")


if __name__ == "__main__":
    main()
