"""A one-line progress bar on stderr: ``[####----] 12/40 done, 1 failed, 27 remaining``.

On a terminal the line is redrawn in place; otherwise (a log file, a pipe) a line is
printed whenever the count changes.
"""

from __future__ import annotations

import sys
from typing import TextIO


class ProgressBar:
    """Cases done, failed and remaining, for ``total`` cases."""

    def __init__(
        self, total: int, *, enabled: bool = True, stream: TextIO | None = None, width: int = 24
    ) -> None:
        self.total = total
        self.enabled = enabled
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last = ""

    def line(self, done: int, failed: int) -> str:
        """The bar's text for ``done`` ok and ``failed`` cases."""
        remaining = self.total - done - failed
        filled = round(self.width * (done + failed) / self.total) if self.total else self.width
        bar = "#" * filled + "-" * (self.width - filled)
        return f"[{bar}] {done}/{self.total} done, {failed} failed, {remaining} remaining"

    def update(self, done: int, failed: int) -> None:
        """Redraw (or print) the bar."""
        if not self.enabled:
            return
        text = self.line(done, failed)
        if text == self._last:
            return
        self._last = text
        if self._tty:
            self.stream.write("\r" + text)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        """End the line on a terminal."""
        if self.enabled and self._tty and self._last:
            self.stream.write("\n")
            self.stream.flush()


__all__ = ["ProgressBar"]
