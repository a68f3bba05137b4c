"""Checks shared by the runner and the spec reader: names the case function accepts."""

from __future__ import annotations

import difflib
import inspect
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from webmbs.errors import InputError
from webmbs.studies.target import signature


def closest(name: str, valid: Iterable[str]) -> list[str]:
    """Up to three of ``valid`` closest to ``name`` (difflib)."""
    return difflib.get_close_matches(name, list(valid), n=3, cutoff=0.5)


def unknown_name(what: str, name: str, valid: Iterable[str]) -> InputError:
    """``unknown {what} 'x'; closest: ['y']; valid: [...]``."""
    valid = sorted(valid)
    near = closest(name, valid)
    hint = f"; closest: {near}" if near else ""
    return InputError(f"unknown {what} {name!r}{hint}; valid: {valid}")


def accepts_seed(fn: Callable[..., Any]) -> bool:
    """True if the case function has an explicit ``seed`` argument."""
    p = signature(fn).parameters.get("seed")
    return p is not None and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)


def check_arguments(
    fn: Callable[..., Any], parameters: Iterable[str], fixed: Mapping[str, Any]
) -> None:
    """Every parameter and fixed argument must be a keyword of ``fn`` (unless it takes
    ``**kwargs``), none may be given twice, none may be ``seed`` when ``fn`` takes one
    (the runner passes it), and every required argument must be given."""
    params = signature(fn).parameters
    keywords = {n for n, p in params.items() if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}
    open_kwargs = any(p.kind == p.VAR_KEYWORD for p in params.values())
    names = list(parameters)
    both = sorted(set(names) & set(fixed))
    if both:
        raise InputError(f"{both} given both as study parameters and as fixed arguments")
    for what, group in (("parameter", names), ("fixed argument", list(fixed))):
        for name in group:
            if name == "seed" and accepts_seed(fn):
                raise InputError(
                    f"'seed' cannot be a {what}: the runner passes each case its own seed "
                    "derived from the design's seed"
                )
            if name not in keywords and not open_kwargs:
                raise unknown_name(f"{what} of the case function", name, keywords - {"seed"})
    given = set(names) | set(fixed) | {"seed"}
    missing = [n for n in keywords - given if params[n].default is inspect.Parameter.empty]
    if missing:
        raise InputError(
            f"the case function needs {sorted(missing)}: give them as parameters or fixed arguments"
        )


__all__ = ["accepts_seed", "check_arguments", "closest", "unknown_name"]
