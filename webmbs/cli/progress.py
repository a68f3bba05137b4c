"""The progress bar of ``webmbs run``: a tqdm bar on stderr fed by the run's callback."""

from __future__ import annotations

import sys
from typing import TextIO

from tqdm import tqdm

#: one line: the run's name, the bar, the share done, the simulated and the wall time
BAR_FORMAT = "{desc} |{bar:30}| {percentage:5.1f} %  t = {n:.6g} / {total:.6g} s  {elapsed} wall"


class RunProgress:
    """A ``progress(t, duration)`` callback of :meth:`webmbs.Simulation.run` that draws a bar.

    The bar appears at the first call and is redrawn at most every 0.1 s.

    Args:
        label: The name shown before the bar (the model script's name).
        stream: Where the bar is drawn (default: ``sys.stderr`` at the first call).
    """

    def __init__(self, label: str, stream: TextIO | None = None) -> None:
        self.label = label
        self.stream = stream
        self.bar: tqdm | None = None
        self.t = 0.0  # the last simulated time reported [s]

    def __call__(self, t: float, duration: float) -> None:
        """Report the simulated time ``t`` [s] of a run of ``duration`` [s]."""
        self.t = t
        if self.bar is None:
            self.bar = tqdm(
                total=duration,
                desc=self.label,
                file=self.stream if self.stream is not None else sys.stderr,
                bar_format=BAR_FORMAT,
                mininterval=0.1,
            )
        self.bar.update(min(max(t, 0.0), duration) - self.bar.n)

    @property
    def drawn(self) -> bool:
        """Whether the bar has been drawn (a run refused at its start draws none)."""
        return self.bar is not None

    def close(self) -> None:
        """Draw the last time reported and end the bar's line (if it was drawn)."""
        if self.bar is None:
            return
        total = self.bar.total
        self.bar.n = total if self.t > total * (1.0 - 1e-6) else min(max(self.t, 0.0), total)
        self.bar.close()


__all__ = ["BAR_FORMAT", "RunProgress"]
