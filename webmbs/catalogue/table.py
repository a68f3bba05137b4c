"""Named tables (materials, motors): case- and punctuation-insensitive lookup with aliases,
errors that list the entries and the closest matches, and how far a record can be trusted."""

from __future__ import annotations

import dataclasses
import difflib
import re
from collections.abc import Mapping
from typing import Any, TypeVar

from webmbs import validators as check
from webmbs.errors import InputError

T = TypeVar("T")

#: How far the numbers of a catalogue record can be trusted: ``"cited"`` (as given in the
#: source it names), ``"unverified"`` (recalled from that source, not rechecked against it)
#: or ``"illustrative"`` (round figures typical of a class, not from one source).
CONFIDENCE_LEVELS: tuple[str, ...] = ("cited", "unverified", "illustrative")


def check_confidence(confidence: object) -> str:
    """``confidence``, refused unless one of :data:`CONFIDENCE_LEVELS`."""
    return check.one_of("confidence", confidence, CONFIDENCE_LEVELS)


def shown_fields(record: Any) -> list[dataclasses.Field[Any]]:
    """The fields of the dataclass ``record`` a view shows: those with ``repr=True``, and a
    ``repr=False`` field with a default only when its value differs from that default."""
    return [
        f
        for f in dataclasses.fields(record)
        if f.repr or (f.default is not dataclasses.MISSING and getattr(record, f.name) != f.default)
    ]


def record_repr(record: Any) -> str:
    """The dataclass repr of ``record`` over :func:`shown_fields` (so a ``"cited"`` record
    reads as one without a ``confidence`` field)."""
    parts = [f"{f.name}={getattr(record, f.name)!r}" for f in shown_fields(record)]
    return f"{type(record).__qualname__}({', '.join(parts)})"


def normalise(name: str) -> str:
    """Lower case without spaces, hyphens, underscores or other punctuation."""
    return re.sub(r"[^0-9a-z]", "", name.lower())


def lookup(name: object, table: Mapping[str, T], aliases: Mapping[str, str], kind: str) -> T:
    """The entry of ``table`` called ``name`` (a canonical name or an alias).

    ``aliases`` maps normalised alias names to canonical names; ``kind`` names the table in
    messages ("material", "motor").
    """
    if not isinstance(name, str):
        raise InputError(
            f"'name' must be a {kind} name string (got {type(name).__name__} {name!r})"
        )
    index = {**{normalise(key): key for key in table}, **aliases}
    key = normalise(name)
    if key in index:
        return table[index[key]]
    close = difflib.get_close_matches(key, list(index), n=3, cutoff=0.5)
    suggestions = list(dict.fromkeys(index[c] for c in close))
    hint = f"; did you mean {suggestions}?" if suggestions else ""
    raise InputError(
        f"'name' must be one of the {kind}s {list(table)} or the aliases {sorted(aliases)} "
        f"(got {name!r}){hint}"
    )
