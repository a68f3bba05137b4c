"""The ``webmbs`` command line (also ``python -m webmbs``).

    webmbs demo      [--out DIR] [--quick]
    webmbs validate  [--out DIR] [--json PATH] [--quick] [-k PATTERN ...] [--cases DIR]
    webmbs bench     [--json PATH] [--repeat N] [-k NAME ...]
    webmbs run       MODEL.py [--param NAME=VALUE ...] [--orbits N | --t-end S] [--out DIR]
                     [--every N] [--gif] [--no-exports]
    webmbs export    RESULT.npz --format pvd|glb|ply|png|gif [--out PATH] [--frame K]
                     [--every N] [--max-frames N] [--coordinates relative|inertial]
    webmbs info      RESULT.npz [--full]
    webmbs study     SPEC.toml [--out DIR] [--scheduler ADDRESS|local] [--workers N] [--quick]

Each command lives in a module of its own: :mod:`~webmbs.cli.suites` (validate, bench),
:mod:`~webmbs.cli.run`, :mod:`~webmbs.cli.export`, :mod:`~webmbs.cli.info`,
:mod:`~webmbs.cli.demo` and :mod:`webmbs.studies.cli`; :mod:`~webmbs.cli.parser` binds them
to their arguments. Bad input (an unknown parameter, a value of the wrong type, an
unreadable file, a model script that fails: its own ``file:line`` and exception) and OS
errors (a read-only or full disk, an ``--out`` that is a file: the path) print one line
``webmbs: error: ...`` and exit with status 2; a run that stops early saves what it
computed and exits with status 1; Ctrl-C or SIGTERM prints one line and exits with status
130 (``webmbs run`` first saves the results so far, status ``interrupted ...``).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from webmbs.cli.guard import (
    INTERRUPTED,
    one_line_warnings,
    printable,
    sigterm_interrupts,
)
from webmbs.cli.parser import build_parser
from webmbs.errors import SimulationError, WebmbsError


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command.

    Args:
        argv: The arguments (default: ``sys.argv[1:]``).

    Returns:
        The exit status. Bad input and OS errors print one line ``webmbs: error: ...``
        (status 2); Ctrl-C or SIGTERM prints one line (status 130).
    """
    args = build_parser(__doc__.split("\n\n")[0]).parse_args(argv)
    with sigterm_interrupts(), one_line_warnings():
        try:
            return int(args.func(args))
        except KeyboardInterrupt:
            print(f"webmbs: interrupted ({args.command}); nothing more was saved", file=sys.stderr)
            return INTERRUPTED
        except SimulationError:
            raise
        except WebmbsError as exc:
            print(f"webmbs: error: {printable(exc)}", file=sys.stderr)
            return 2
        except OSError as exc:  # a writer that does not name its path (they mostly do)
            where = f"{str(exc.filename)!r}: " if exc.filename else ""
            print(
                f"webmbs: error: {printable(where + (exc.strerror or str(exc)))}", file=sys.stderr
            )
            return 2


__all__ = ["main"]

if __name__ == "__main__":
    sys.exit(main())
