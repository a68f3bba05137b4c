"""Audit webmbs at its edges: bad inputs and faults, and what the library does with each.

python tools/edge_audit.py [--category NAME] [--case TEXT] [--json PATH] [--timeout S]
                           [--jobs N] [--mem-limit GIB] [--list]

Runs every case of the catalogue (``tools/edge_cases/``: constructors, runtime faults,
files, CLI, studies) in a child process with a wall timeout and classifies its outcome:

- ``clean``: a webmbs error (a ``webmbs.errors.WebmbsError``), or the command line's exit 2
  with a ``webmbs: error:`` line, whose message names what the case expects;
- ``warned``: the run completed with a webmbs warning (Python warning of a webmbs class or
  ``metadata["warnings"]``) where the case accepts a warning;
- ``accepted``: a valid input legitimately built or run (where the case allows it);
- ``unnamed``: a webmbs error (or exit 2) whose message does not name the argument;
- ``traceback``: any other exception, a crash, or 'Traceback' in the command's output;
- ``wrong``: completed but a declared check failed, or accepted without a word;
- ``hang``: no answer within the timeout.

Prints the table by category and the cases that are not clean; ``--json`` writes every
case's outcome and message (atomically). Exit 0 unless the audit itself fails: it measures,
it is not a test.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import contextlib
import json
import os
import queue
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any

TOOLS = Path(__file__).resolve().parent
sys.path.insert(0, str(TOOLS))

from edge_cases import CATEGORIES, Case, catalogue  # noqa: E402
from edge_cases.classify import OUTCOMES, classify  # noqa: E402

MARK = "@@EDGE "
STARTUP_S = 30.0  # allowance for a child's imports before its first case
BATCH = 40  # at most this many cases of one family per child process


def parse(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--category", choices=CATEGORIES, action="append", help="repeatable")
    p.add_argument("--case", action="append", help="only ids containing TEXT (repeatable)")
    p.add_argument("--json", type=Path, help="write every outcome to PATH")
    p.add_argument("--timeout", type=float, help="wall timeout of every case [s]")
    p.add_argument("--jobs", type=int, default=2, help="child processes at once (default 2)")
    p.add_argument("--mem-limit", type=float, default=3.0, help="address space per child [GiB]")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    return p.parse_args(argv)


def select(cases: list[Case], args: argparse.Namespace) -> list[Case]:
    out = [c for c in cases if not args.category or c.category in args.category]
    if args.case:
        out = [c for c in out if any(t in c.id for t in args.case)]
    return out


def batches(cases: list[Case]) -> list[list[Case]]:
    """Cases grouped by family (order kept), at most BATCH a group."""
    groups: dict[str, list[Case]] = {}
    for c in cases:
        groups.setdefault(c.family, []).append(c)
    out = []
    for group in groups.values():
        out.extend(group[i : i + BATCH] for i in range(0, len(group), BATCH))
    return out


# Child processes ---------------------------------------------------------------------------
class Child:
    """One child process running a list of cases, read line by line."""

    def __init__(self, cases: list[Case], work: Path, args: argparse.Namespace) -> None:
        self.err = tempfile.TemporaryFile()  # noqa: SIM115 - closed in kill()
        limit = int(args.mem_limit * 2**30)

        def limits() -> None:
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

        path = [str(TOOLS), *filter(None, [os.environ.get("PYTHONPATH")])]
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(path)}
        env["EDGE_FIXTURES"] = str(work / "fixtures")
        env.setdefault("MPLBACKEND", "Agg")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "edge_cases.child", str(work)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.err,
            cwd=work,
            env=env,
            start_new_session=True,
            preexec_fn=limits,
        )
        payload = [
            {"id": c.id, "code": c.code, "timeout": c.wall_timeout(args.timeout)} for c in cases
        ]
        self.lines: queue.Queue[str | None] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        assert self.proc.stdin is not None
        self.proc.stdin.write(json.dumps(payload).encode())
        self.proc.stdin.close()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for raw in self.proc.stdout:
            line = raw.decode("utf-8", "replace")
            if line.startswith(MARK):
                self.lines.put(line[len(MARK) :])
        self.lines.put(None)

    def next(self, timeout: float) -> dict[str, Any] | None:
        """The next record; None if the child ended; raises queue.Empty on timeout."""
        line = self.lines.get(timeout=timeout)
        return None if line is None else json.loads(line)

    def stderr_tail(self) -> str:
        self.proc.wait(5)
        self.err.seek(0)
        return self.err.read()[-1500:].decode("utf-8", "replace")

    def kill(self) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait()
        self.err.close()


def run_batch(cases: list[Case], work: Path, args: argparse.Namespace) -> dict[str, dict]:
    """Every case's record; a case that hangs or kills its child is recorded, and the rest
    of the batch goes on in a new child."""
    records: dict[str, dict] = {}
    remaining = list(cases)
    while remaining:
        child = Child(remaining, work, args)
        done = 0
        try:
            for i, c in enumerate(remaining):
                limit = c.wall_timeout(args.timeout) + (STARTUP_S if i == 0 else 0.0)
                try:
                    record = child.next(limit)
                except queue.Empty:
                    records[c.id] = {"status": "hang", "message": f"no answer in {limit:.0f} s"}
                    done = i + 1
                    break
                if record is None:
                    rc = child.proc.wait(5)
                    tail = child.stderr_tail().strip().splitlines()[-3:]
                    msg = f"child process died (exit {rc}): {' | '.join(tail)}"
                    records[c.id] = {"status": "crash", "message": msg}
                    done = i + 1
                    break
                records[c.id] = record
                done = i + 1
        finally:
            child.kill()
        remaining = remaining[done:]
    return records


def fixtures(work: Path, args: argparse.Namespace) -> str:
    """Write the shared fixtures (a small results file, model scripts); '' or the error."""
    env = {**os.environ, "PYTHONPATH": str(TOOLS), "MPLBACKEND": "Agg"}
    proc = subprocess.run(
        [sys.executable, "-m", "edge_cases.fixtures", str(work / "fixtures")],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    return "" if proc.returncode == 0 else (proc.stderr or proc.stdout)[-2000:]


# Report ------------------------------------------------------------------------------------
def table(rows: list[dict[str, Any]]) -> str:
    """The Markdown table of outcomes by category."""
    head = ["category", "tried", *OUTCOMES]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    total: Counter[str] = Counter()
    for cat in CATEGORIES:
        n = Counter(r["outcome"] for r in rows if r["category"] == cat)
        tried = sum(n.values())
        if not tried:
            continue
        total.update(n)
        lines.append(f"| {cat} | {tried} | " + " | ".join(str(n[o]) for o in OUTCOMES) + " |")
    lines.append(
        f"| **all** | {sum(total.values())} | " + " | ".join(str(total[o]) for o in OUTCOMES) + " |"
    )
    return "\n".join(lines)


def failures(rows: list[dict[str, Any]]) -> str:
    """One line per case that is not clean, warned or accepted."""
    bad = [r for r in rows if r["outcome"] in ("unnamed", "traceback", "wrong", "hang")]
    return "\n".join(f"- {r['outcome']:9s} {r['id']}: {first_line(r['message'])}" for r in bad)


def first_line(text: str) -> str:
    lines = (text or "").strip().splitlines()
    return lines[0][:160] if lines else ""


def write_json(path: Path, data: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=1, default=str))
    os.replace(tmp, path)


def measure(cases: list[Case], args: argparse.Namespace, work: Path) -> list[dict[str, Any]]:
    """Run the cases ``args.jobs`` children at a time; one row per case, catalogue order."""
    records: dict[str, dict] = {}
    groups = batches(cases)
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = [pool.submit(run_batch, g, work, args) for g in groups]
        for k, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            got = fut.result()
            records.update(got)
            print(f"[{k}/{len(groups)}] {len(records)}/{len(cases)} cases", file=sys.stderr)
    rows = []
    for c in cases:
        outcome, message = classify(c, records[c.id])
        rows.append(
            {
                "id": c.id,
                "category": c.category,
                "outcome": outcome,
                "message": message,
                "expect": list(c.expect),
                "allow": sorted(c.allow),
                "note": c.note,
                "elapsed_s": records[c.id].get("elapsed_s"),
                "record": records[c.id],
            }
        )
    return rows


def cleanup(work: Path) -> None:
    if os.geteuid() == 0:
        subprocess.run(["chattr", "-R", "-i", str(work)], check=False, capture_output=True)
    shutil.rmtree(work, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    cases = select(catalogue(), args)
    if args.list:
        for c in cases:
            print(f"{c.id}  expect={'|'.join(c.expect)}  allow={','.join(sorted(c.allow))}")
        print(f"{len(cases)} cases")
        return 0
    work = Path(tempfile.mkdtemp(prefix="edge_audit_"))
    start = time.perf_counter()
    try:
        broken = fixtures(work, args)
        if broken:
            print(
                f"warning: fixtures failed, file and CLI cases may fail:\n{broken}", file=sys.stderr
            )
        rows = measure(cases, args, work)
    finally:
        cleanup(work)
    wall = time.perf_counter() - start
    rerun = "python tools/edge_audit.py" + "".join(f" --category {c}" for c in args.category or [])
    print(table(rows))
    print(f"\n{len(rows)} cases in {wall:.0f} s (--jobs {args.jobs}); rerun: {rerun}")
    bad = failures(rows)
    if bad:
        print("\nnot clean (rerun one: --case ID):\n" + bad)
    if args.json:
        write_json(args.json, {"wall_time_s": wall, "command": rerun, "cases": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
