"""The study's progress bar on stderr, drawn by tqdm: cases finished of the total, failures.

Drawn only on an interactive terminal; a log file or a pipe gets no bar (the study's
summary, printed at its end, says what ran).
"""

from __future__ import annotations

import sys
from typing import TextIO

from tqdm import tqdm


def is_interactive(stream: TextIO) -> bool:
    """Whether ``stream`` is a terminal (a bar redrawn in place makes sense there).

    Args:
        stream: the stream the bar would be drawn on.

    Returns:
        True for a terminal, False for a file, a pipe or a stream without ``isatty``.
    """
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


class ProgressBar:
    """Cases finished (ok and failed) of ``total``, as a tqdm bar with the failures shown.

    The runner knows the counts, not the increments, so :meth:`update` takes the counts.

    Args:
        total: cases in the study, >= 0.
        enabled: draw the bar at all (False: ``--no-progress``).
        stream: where to draw it (default stderr); it is drawn only if that is a terminal.
    """

    def __init__(self, total: int, *, enabled: bool = True, stream: TextIO | None = None) -> None:
        self.total = total
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled and is_interactive(self.stream)
        self._bar: tqdm | None = None
        if self.enabled:
            self._bar = tqdm(
                total=total, unit="case", desc="study", file=self.stream, dynamic_ncols=True
            )

    def update(self, done: int, failed: int) -> None:
        """Show ``done`` cases ok and ``failed`` failed (counts, not increments).

        Args:
            done: cases finished without an error.
            failed: cases that failed.
        """
        if self._bar is None:
            return
        self._bar.set_postfix_str(f"{failed} failed", refresh=False)
        self._bar.update(done + failed - self._bar.n)

    def close(self) -> None:
        """End the bar (its line stays on the terminal)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None


__all__ = ["ProgressBar", "is_interactive"]
