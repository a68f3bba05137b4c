"""How a command ends: one-line errors and warnings, Ctrl-C and SIGTERM.

Text that came from a file or a model script is escaped (:func:`printable`) before it is
printed, so it cannot move the cursor or fake a line of the output.
"""

from __future__ import annotations

import contextlib
import signal
import threading
import warnings
from collections.abc import Iterator
from typing import Any

#: the exit status of a command stopped by Ctrl-C or SIGTERM (128 + SIGINT)
INTERRUPTED = 130

#: the signal (SIGINT, SIGTERM) that interrupted the running command, or None
received: dict[str, int | None] = {"signal": None}


def printable(text: str) -> str:
    """Escape every control or other unprintable character of ``text`` as ``repr`` does.

    Args:
        text: Any text (converted with ``str``).

    Returns:
        The text with ``\\x1b``, ``\\n`` and the like written out, so that text from a file
        cannot move the cursor or fake a line.
    """
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


@contextlib.contextmanager
def one_line_warnings() -> Iterator[None]:
    """Show the warnings raised while a command runs on one line each.

    webmbs's own read ``webmbs: warning: Class: message``, others
    ``warning: file:line: Class: message``.
    """
    previous = warnings.formatwarning

    def one_line(message: Any, category: type, filename: str, lineno: int, line: Any = None) -> str:
        text = f"{category.__name__}: {message}"
        if category.__module__.split(".")[0] == "webmbs":
            return f"webmbs: warning: {printable(text)}\n"
        return f"warning: {filename}:{lineno}: {printable(text)}\n"

    warnings.formatwarning = one_line
    try:
        yield
    finally:
        warnings.formatwarning = previous


@contextlib.contextmanager
def sigterm_interrupts() -> Iterator[None]:
    """While a command runs, make SIGTERM raise KeyboardInterrupt as Ctrl-C does.

    Either signal is remembered in :data:`received`: a KeyboardInterrupt raised inside
    Exudyn's C++ can come back as another exception. Main thread only: signal handlers
    cannot be set elsewhere.
    """
    received["signal"] = None
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum: int, frame: Any) -> None:
        received["signal"] = signum
        raise KeyboardInterrupt(signal.Signals(signum).name)

    previous = {sig: signal.signal(sig, interrupt) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)


__all__ = ["INTERRUPTED", "one_line_warnings", "printable", "received", "sigterm_interrupts"]
