"""The model-script convention of ``webmbs run``: ``PARAMETERS`` and ``build(params)``.

A model script (``models/NAME.py`` or any path) defines

- ``PARAMETERS``: a dict ``{name: (default, unit, description)}`` of the model's knobs, in
  SI units (``"m"``, ``"kg"``, ``"rad"``, ``"-"`` ...); a default is a bool, int, float or
  str, and ``--param name=value`` is parsed to its type;
- ``build(params) -> (simulation, duration)``: ``params`` is a read-only mapping of every
  parameter's value; it returns a :class:`webmbs.Simulation` and the default run
  duration [s];

and keeps its own ``if __name__ == "__main__":`` block (``resolve_parameters(PARAMETERS)``
gives the defaults there). An unknown parameter name raises
:class:`~webmbs.errors.InputError` listing the closest names; a value of the wrong type
names the parameter and the expected type; a parameter set twice is refused. A script
that fails to import, or whose ``build`` raises, gives an ``InputError`` with the script's
own ``file:line``, the exception (chained) and the ``--param`` values given.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import traceback
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import MappingProxyType, ModuleType
from typing import Any

from webmbs.errors import InputError

_SCALAR_TYPES = (bool, int, float, str)


def check_parameters(spec: Any, where: str = "PARAMETERS") -> dict[str, tuple[Any, str, str]]:
    """Validate a ``PARAMETERS`` dict ``{name: (default, unit, description)}``."""
    if not isinstance(spec, Mapping) or not spec:
        raise InputError(
            f"{where!r} must be a non-empty dict {{name: (default, unit, description)}} "
            f"(got {type(spec).__name__})"
        )
    out = {}
    for name, entry in spec.items():
        if not (isinstance(entry, tuple) and len(entry) == 3):
            raise InputError(
                f"{where}[{name!r}] must be a tuple (default, unit, description) (got {entry!r})"
            )
        default, unit, description = entry
        if not isinstance(default, _SCALAR_TYPES):
            raise InputError(
                f"{where}[{name!r}]: the default must be a bool, int, float or str "
                f"(got {type(default).__name__})"
            )
        if not isinstance(unit, str) or not isinstance(description, str):
            raise InputError(f"{where}[{name!r}]: unit and description must be strings")
        out[str(name)] = (default, unit, description)
    return out


def parse_value(name: str, text: str, default: Any, unit: str = "") -> Any:
    """Parse ``text`` to the type of ``default``; errors name the parameter and the type."""
    unit_text = f" [{unit}]" if unit and unit != "-" else ""
    if isinstance(default, bool):
        lowered = text.strip().lower()
        if lowered in ("true", "yes", "on", "1"):
            return True
        if lowered in ("false", "no", "off", "0"):
            return False
        raise InputError(f"parameter {name!r} must be true or false (got {text!r})")
    if isinstance(default, int):
        try:
            return int(text)
        except ValueError:
            raise InputError(f"parameter {name!r} must be an integer (got {text!r})") from None
    if isinstance(default, float):
        try:
            value = float(text)
        except ValueError:
            raise InputError(
                f"parameter {name!r} must be a number{unit_text} (got {text!r})"
            ) from None
        if not math.isfinite(value):
            raise InputError(f"parameter {name!r} must be finite{unit_text} (got {text!r})")
        return value
    return text


def resolve_parameters(spec: Any, assignments: Sequence[str] = ()) -> Mapping[str, Any]:
    """The parameter values: the defaults of ``spec`` with ``name=value`` assignments
    applied, as a read-only mapping. An unknown name raises
    :class:`~webmbs.errors.InputError` naming the closest parameters."""
    checked = check_parameters(spec)
    values = {name: entry[0] for name, entry in checked.items()}
    given: dict[str, str] = {}
    for item in assignments:
        if not isinstance(item, str) or "=" not in item:
            raise InputError(f"'--param' must look like name=value (got {item!r})")
        name, text = (part.strip() for part in item.split("=", 1))
        if name not in checked:
            close = difflib.get_close_matches(name, list(checked), n=3, cutoff=0.5)
            hint = f"; closest: {close}" if close else ""
            raise InputError(
                f"unknown parameter {name!r}{hint}; the model's parameters: {sorted(checked)}"
            )
        if name in given:
            raise InputError(f"'--param' sets {name!r} once (got {given[name]!r} and {item!r})")
        given[name] = item
        default, unit, _ = checked[name]
        values[name] = parse_value(name, text, default, unit)
    return MappingProxyType(values)


@dataclasses.dataclass(frozen=True)
class ModelScript:
    """A loaded model script: its module, checked ``PARAMETERS`` and ``build``."""

    path: Path
    module: ModuleType
    parameters: Mapping[str, tuple[Any, str, str]]

    @classmethod
    def load(cls, path: str | Path) -> ModelScript:
        """Import ``path`` (:func:`webmbs.cli.loading.load_script`) and check the convention."""
        from webmbs.cli.loading import load_script

        path = Path(path)
        try:
            module = load_script(path)
        except Exception as exc:
            error = script_error(path, exc, "failed to import")
            if error is None:  # load_script's own refusal (no such file, not .py)
                raise
            raise error from exc
        if not hasattr(module, "PARAMETERS") or not callable(getattr(module, "build", None)):
            raise InputError(
                f"'{path}' does not follow the model-script convention: it must define "
                "PARAMETERS = {name: (default, unit, description)} and "
                "build(params) -> (Simulation, duration [s]) (see webmbs.cli.modelscript)"
            )
        spec = check_parameters(module.PARAMETERS, f"{path.name}: PARAMETERS")
        return cls(path=path, module=module, parameters=MappingProxyType(spec))

    def build(self, params: Mapping[str, Any], overrides: Sequence[str] = ()) -> tuple[Any, float]:
        """Call the script's ``build`` and check what it returns. An exception in ``build``
        raises :class:`~webmbs.errors.InputError` with the script's line, the exception and
        the ``overrides`` given (``--param name=value``), the original chained."""
        from webmbs.simulation import Simulation

        try:
            out = self.module.build(params)
        except Exception as exc:
            given = f" with --param {' '.join(overrides)}" if overrides else ""
            error = script_error(self.path, exc, f"failed in build{given}")
            raise (error or InputError(f"{self.path}: build{given}: {exc}")) from exc
        if not (isinstance(out, tuple) and len(out) == 2 and isinstance(out[0], Simulation)):
            raise InputError(
                f"'{self.path.name}': build(params) must return (Simulation, duration [s]) "
                f"(got {type(out).__name__})"
            )
        sim, duration = out
        if not isinstance(duration, (int, float)) or not duration > 0:
            raise InputError(
                f"'{self.path.name}': build's default duration must be > 0 [s] (got {duration!r})"
            )
        return sim, float(duration)


def script_error(path: Path, exc: BaseException, what: str) -> InputError | None:
    """``'PATH' failed ... (PATH:LINE): Type: message``: the exception at the script's own
    deepest line (or a syntax error's line); None if the traceback never reached it."""
    target = os.path.realpath(path)
    if isinstance(exc, SyntaxError) and exc.filename and os.path.realpath(exc.filename) == target:
        line = exc.lineno
    else:
        frames = traceback.extract_tb(exc.__traceback__)
        lines = [f.lineno for f in frames if os.path.realpath(f.filename) == target]
        if not lines:
            return None
        line = lines[-1]
    text = " ".join(str(exc).split()) or "(no message)"
    return InputError(
        f"model script {str(path)!r} {what} ({path}:{line}): {type(exc).__name__}: {text}"
    )
