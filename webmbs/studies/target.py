"""The case function of a study, as something Dask workers can unpickle.

A module-level function of an importable module pickles by reference and needs nothing
here. A function in a script file (``"models/web_cases.py:web_case"``) does not: the
script is imported under a private module name (:func:`webmbs.cli.loading.load_script`) that
a worker process cannot import. :class:`CaseFunction` carries the target string instead
and resolves it, once per process, where it is called.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from webmbs.cli.loading import resolve_callable
from webmbs.errors import InputError
from webmbs.studies.metrics import Metric, declared_metrics

_SCRIPT_PREFIX = "_webmbs_script_"
_resolved: dict[str, Callable[..., Any]] = {}  # per process: target -> function


def _resolve(target: str) -> Callable[..., Any]:
    fn = _resolved.get(target)
    if fn is None:
        fn = _resolved[target] = resolve_callable(target)
    return fn


@dataclass(frozen=True)
class CaseFunction:
    """A case function named by ``"file.py:name"`` (an absolute path: workers may run in
    another folder) or ``"package.module:name"``; calling it calls the function."""

    target: str

    def __post_init__(self) -> None:
        if not isinstance(self.target, str) or self.target.count(":") != 1:
            raise InputError(
                "'case' must look like 'file.py:function' or 'package.module:function' "
                f"(got {self.target!r})"
            )
        where, name = self.target.split(":")
        if where.endswith(".py"):
            object.__setattr__(self, "target", f"{Path(where).resolve()}:{name}")

    @property
    def function(self) -> Callable[..., Any]:
        """The function itself (imported on first use in this process)."""
        return _resolve(self.target)

    def __call__(self, **kwargs: Any) -> Any:
        return self.function(**kwargs)


def as_case_function(fn: Any) -> Callable[..., Any]:
    """``fn`` ready to send to workers: a target string becomes a :class:`CaseFunction`;
    a function from a script loaded by name is refused with a hint."""
    if isinstance(fn, str):
        return CaseFunction(fn)
    if not callable(fn):
        raise InputError(
            f"'case_function' must be a function or a 'file.py:function' string "
            f"(got {type(fn).__name__} {fn!r})"
        )
    module = getattr(fn, "__module__", "") or ""
    if module.startswith(_SCRIPT_PREFIX):
        raise InputError(
            f"'case_function' {getattr(fn, '__name__', fn)!r} comes from a script loaded by "
            "webmbs.cli.loading, which worker processes cannot import: pass the target string "
            "'path/to/file.py:function' instead"
        )
    return fn


def underlying(fn: Callable[..., Any]) -> Callable[..., Any]:
    """The function a :class:`CaseFunction` names, or ``fn`` itself."""
    return fn.function if isinstance(fn, CaseFunction) else fn


def case_name(fn: Callable[..., Any]) -> str:
    """``module:qualname`` (or the target string) for the study record."""
    if isinstance(fn, CaseFunction):
        return fn.target
    return f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', repr(fn))}"


def case_metrics(fn: Callable[..., Any]) -> dict[str, Metric]:
    """The metrics the case function declares (see :mod:`webmbs.studies.metrics`)."""
    return declared_metrics(underlying(fn))


def signature(fn: Callable[..., Any]) -> inspect.Signature:
    """The case function's call signature."""
    try:
        return inspect.signature(underlying(fn))
    except (TypeError, ValueError) as exc:
        raise InputError(f"cannot read the signature of the case function: {exc}") from exc


__all__ = ["CaseFunction", "as_case_function", "case_metrics", "case_name", "signature"]
