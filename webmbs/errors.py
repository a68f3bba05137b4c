"""Exceptions raised by webmbs.

Every error raised for bad user input is an :class:`InputError` (a ``ValueError``) whose
message names the argument, what was expected and what was received, in the style
``'length' must be > 0 [m] (got -3.0)``.
"""

from __future__ import annotations

from typing import Any


class WebmbsError(Exception):
    """Base class of every error raised by webmbs."""


class InputError(WebmbsError, ValueError):
    """An argument has the wrong type or value."""


class UnknownResultError(WebmbsError, KeyError):
    """A result name does not exist; the message lists the closest names."""

    def __str__(self) -> str:  # KeyError quotes its message; keep it readable
        return str(self.args[0]) if self.args else ""

    @classmethod
    def for_name(cls, what: str, name: str, available: list[str]) -> UnknownResultError:
        """``no {what} named 'x'; closest: [...]; available: [...]``."""
        import difflib

        close = difflib.get_close_matches(name, available, n=5, cutoff=0.4)
        hint = f"; closest: {close}" if close else ""
        return cls(f"no {what} named {name!r}{hint}; available: {available}")


class SimulationError(WebmbsError, RuntimeError):
    """A simulation stopped early.

    ``partial`` holds the results computed up to the failure (a
    :class:`webmbs.results.series.Results`, or ``None`` when nothing was computed).
    """

    def __init__(self, message: str, partial: Any = None) -> None:
        super().__init__(message)
        self.partial = partial


class DivergenceError(SimulationError):
    """The state became non-finite or left the admissible region (blow-up)."""


class WebmbsWarning(UserWarning):
    """Base class of every warning issued by webmbs."""


class AccuracyWarning(WebmbsWarning):
    """A result may be less accurate than requested (e.g. a loose step or tolerance)."""
