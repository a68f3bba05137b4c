"""Compare every results file under two folders exactly: the refactoring check of issue 17.

    tools/models_quick.sh OLD_TREE /tmp/old     # each models/*.py --quick of a checkout
    tools/models_quick.sh .        /tmp/new
    python tools/compare_npz.py /tmp/old /tmp/new

Every numeric array must be equal bit for bit (NaN equal to NaN); the JSON headers must be
equal once the keys that record a wall time, a date, a path or software versions are left
out. Prints one line per difference and a count; exits 1 if there is any.
"""

from __future__ import annotations

import contextlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

SKIP = ("time_utc", "written_by", "wall", "version", "created", "date", "elapsed", "path")


def clean(value: Any) -> Any:
    """``value`` without the keys that change from run to run."""
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items() if not any(s in k.lower() for s in SKIP)}
    if isinstance(value, list):
        return [clean(v) for v in value]
    return value


def differences(old: Path, new: Path) -> list[str]:
    """What differs between the results files ``old`` and ``new``."""
    a, b = np.load(old, allow_pickle=False), np.load(new, allow_pickle=False)
    if sorted(a.files) != sorted(b.files):
        return [f"{new}: members {sorted(set(a.files) ^ set(b.files))}"]
    found = []
    for key in a.files:
        x, y = a[key], b[key]
        if x.dtype.kind in "fciub":
            if x.shape != y.shape or not np.array_equal(x, y, equal_nan=True):
                found.append(f"{new}: {key} differs")
        else:
            sx, sy = str(x), str(y)
            with contextlib.suppress(json.JSONDecodeError):
                sx, sy = clean(json.loads(sx)), clean(json.loads(sy))
            if sx != sy:
                found.append(f"{new}: {key} (metadata) differs")
    return found


def main(argv: list[str]) -> int:
    old_root, new_root = Path(argv[0]), Path(argv[1])
    files = sorted(old_root.rglob("*.npz"))
    found = []
    for old in files:
        new = new_root / old.relative_to(old_root)
        found += differences(old, new) if new.exists() else [f"{new}: missing"]
    print("\n".join([*found, f"{len(files)} files compared, {len(found)} differences"]))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
