"""Small helpers shared by the model scripts in ``models/``: the ``--quick``/``--out`` flags."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from webmbs.errors import InputError
from webmbs.results.series import make_folder


def script_args(description: str, argv: Sequence[str] | None = None) -> argparse.Namespace:
    """Parse ``--quick`` (a short run, used by the test suite) and ``--out DIR``."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--quick", action="store_true", help="short run (used by the tests)")
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("out/models"),
        help="folder for plots and results (default %(default)s)",
    )
    args = parser.parse_args(argv)
    try:
        make_folder(args.out, "'--out'")
    except InputError as exc:  # one line, as argparse reports a bad argument
        parser.exit(2, f"{parser.prog}: error: {exc}\n")
    return args


def positive_int(text: str) -> int:
    """An argparse type: an integer >= 1 (``--workers``, ``--repeat``, ``--every``)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer (got {text!r})") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1 (got {text!r})")
    return value
