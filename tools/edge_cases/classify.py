"""The outcome of a case from its child's record (see ``tools/edge_audit.py``)."""

from __future__ import annotations

import re
from typing import Any

from edge_cases import Case

OUTCOMES = ("clean", "warned", "accepted", "unnamed", "traceback", "wrong", "hang")
ERROR_LINE = re.compile(r"^webmbs[\w -]*: error: .*$", re.MULTILINE)


def names(case: Case, text: str) -> bool:
    """Whether ``text`` names one of the case's expected words."""
    low = text.lower()
    return any(w.lower() in low for w in case.expect)


def _want(case: Case) -> str:
    return f"an error naming {' or '.join(repr(w) for w in case.expect)}"


def completed(case: Case, warning: str) -> tuple[str, str]:
    """A run or build that ended without an error, with or without a webmbs warning."""
    if warning:
        if "warning" in case.allow:
            return "warned", warning
        if "accepted" in case.allow:
            return "accepted", f"accepted with a warning: {warning}"
        return "wrong", f"completed with only a warning ({warning}); expected {_want(case)}"
    if "accepted" in case.allow:
        return "accepted", "accepted (valid input)"
    extra = " or a warning" if "warning" in case.allow else ""
    return "wrong", f"accepted without a word; expected {_want(case)}{extra}"


def _cli(case: Case, cli: dict[str, Any]) -> tuple[str, str]:
    rc, err = cli["rc"], cli["err"]
    line = ERROR_LINE.search(err)
    if rc == 2:
        if line and names(case, line.group(0)):
            return "clean", line.group(0)
        text = line.group(0) if line else (err.strip().splitlines() or ["(no message)"])[-1]
        return "unnamed", f"exit 2: {text}"
    if rc < 0:
        return "traceback", f"killed by signal {-rc}"
    if rc == 0:
        warning = next((x for x in err.splitlines() if "warning" in x.lower()), "")
        return completed(case, warning)
    last = (err.strip().splitlines() or ["(no message)"])[-1]
    return "wrong", f"exit {rc} (bad input should exit 2 with one line): {last}"


def _warning(record: dict[str, Any]) -> str:
    found = [w["message"] for w in record.get("warnings", []) if w["module"].startswith("webmbs")]
    found += record.get("meta_warnings", [])
    return found[0] if found else ""


def classify(case: Case, record: dict[str, Any]) -> tuple[str, str]:
    """``(outcome, message)`` of one case."""
    status = record["status"]
    message = record.get("message", "")
    cli = record.get("cli")
    if status == "hang":
        return "hang", message
    if status == "crash":
        return "traceback", message
    if cli and "Traceback" in cli["out"] + cli["err"]:
        tail = cli["err"].strip().splitlines()[-1:] or ["?"]
        return "traceback", f"'Traceback' in the output of webmbs: {tail[0]}"
    if status in ("wrong", "clean"):
        return status, message
    if status == "raised":
        kind = f"{record['exc_type']}: {message}"
        if not record["webmbs"]:
            return "traceback", kind
        return ("clean", kind) if names(case, message) else ("unnamed", kind)
    if cli:
        return _cli(case, cli)
    return completed(case, _warning(record))
