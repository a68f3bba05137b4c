"""Small helpers shared by the model scripts in ``models/``: the ``--quick``/``--out`` flags."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path

from webmbs.errors import InputError
from webmbs.results.files import make_folder


def script_args(
    description: str,
    argv: Sequence[str] | None = None,
    add_arguments: Callable[[argparse.ArgumentParser], None] | None = None,
) -> argparse.Namespace:
    """Parse ``--quick`` (a short run, used by the test suite) and ``--out DIR``.

    Args:
        description: the script's help text (its docstring).
        argv: the arguments (default ``sys.argv[1:]``).
        add_arguments: adds the script's own arguments to the parser, so that ``--help``
            lists them and a bad one is refused in the same one line.

    Returns:
        The parsed arguments; ``out`` is an existing, writable folder.
    """
    parser = argparse.ArgumentParser(description=description)
    if add_arguments is not None:
        add_arguments(parser)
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
