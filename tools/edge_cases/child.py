"""The audit's child process: run cases read from stdin as JSON, one record per line.

``python -m edge_cases.child WORKDIR < cases.json`` (with ``tools/`` on ``sys.path``). Each
record is printed as ``@@EDGE {json}`` as soon as its case ends, so the parent can tell
which case hangs.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
import warnings
from pathlib import Path
from typing import Any

MARK = "@@EDGE "


def describe(exc: BaseException) -> dict[str, Any]:
    """An exception as the audit records it."""
    import webmbs

    tail = traceback.format_exception(type(exc), exc, exc.__traceback__)[-3:]
    cause = exc.__cause__
    return {
        "exc_type": type(exc).__name__,
        "exc_module": type(exc).__module__,
        "webmbs": isinstance(exc, webmbs.WebmbsError),
        "message": str(exc)[:3000],
        "cause": None if cause is None else f"{type(cause).__name__}: {cause}"[:500],
        "tail": "".join(tail)[-1500:],
    }


def _warnings(caught: list) -> list[dict[str, str]]:
    return [
        {
            "category": w.category.__name__,
            "module": str(getattr(w.category, "__module__", "")),
            "message": str(w.message)[:500],
        }
        for w in caught[:30]
    ]


def _results(h: Any) -> dict[str, Any]:
    res = h.STATE.get("results")
    if res is None:
        return {}
    found = res.metadata.get("warnings") or []
    return {"run_status": str(res.status), "meta_warnings": [str(w)[:500] for w in found][:10]}


def _execute(h: Any, case: dict[str, Any], record: dict[str, Any]) -> None:
    namespace = {k: v for k, v in vars(h).items() if not k.startswith("__")}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        h.STATE["caught"] = caught
        try:
            exec(compile(case["code"], case["id"], "exec"), namespace)
        except h.Wrong as exc:
            record.update(status="wrong", message=str(exc)[:3000])
        except h.Clean as exc:
            record.update(status="clean", message=str(exc)[:3000])
        except h.Hang as exc:
            record.update(status="hang", message=str(exc)[:3000])
        except BaseException as exc:  # the audit records every exception, KeyboardInterrupt too
            record.update(status="raised", **describe(exc))
        record["warnings"] = _warnings(caught)


def run_one(h: Any, case: dict[str, Any], work: Path) -> dict[str, Any]:
    """Run one case in its own folder; its record."""
    tmp = Path(tempfile.mkdtemp(prefix="case_", dir=work))
    h.TMP = tmp
    h.STATE.clear()
    h.STATE["timeout"] = case["timeout"]
    record: dict[str, Any] = {"id": case["id"], "status": "ok"}
    start = time.perf_counter()
    os.chdir(tmp)
    try:
        _execute(h, case, record)
        record.update(_results(h))
        if h.STATE.get("cli"):
            record["cli"] = h.STATE["cli"]
    finally:
        os.chdir(work)
        if h.STATE.get("immutable"):
            subprocess.run(["chattr", "-R", "-i", str(tmp)], check=False, capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)
    record["elapsed_s"] = round(time.perf_counter() - start, 3)
    return record


def main() -> None:
    work = Path(sys.argv[1])
    cases = json.load(sys.stdin)
    from edge_cases import helpers

    for case in cases:
        record = run_one(helpers, case, work)
        sys.stdout.write(MARK + json.dumps(record, default=str) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
