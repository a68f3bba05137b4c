"""Named tables (materials, motors): case- and punctuation-insensitive lookup with aliases,
and errors that list the entries and the closest matches."""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping
from typing import TypeVar

from webmbs.errors import InputError

T = TypeVar("T")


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
