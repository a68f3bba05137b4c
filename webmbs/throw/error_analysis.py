"""Error analysis: how small changes of the system parameters move the release orbit.

McKenzie (2010, ch. 4) studies the error of the payload's apogee and inclination against
small changes of the system parameters (spin rate, arm length, release phase, out-of-plane
angle, ...). Two tools, for any model function ``fn(**parameters) -> {output: value}``
(e.g. ``lambda **p: release_outcome(...).quantities()``):

- :func:`sensitivities`: central finite differences d output / d parameter at the nominal
  point, the linear 1-sigma contribution |d output / d p| sigma_p of each parameter and their
  root-sum-square (the linearly propagated 1-sigma of the output for independent
  parameters), as a :class:`SensitivityTable`.
- :func:`webmbs.throw.montecarlo.gaussian_dispersion`: independent Gaussian draws of the
  parameters (numpy ``default_rng`` with a given seed, so runs are reproducible), the outputs
  evaluated for every draw, and their statistics, as a ``DispersionResult``.

Each uncertain parameter is an :class:`UncertainInput`: a keyword of the model function with
its nominal value, unit, 1-sigma and finite-difference step. (It is not the design variable
:class:`webmbs.studies.Parameter`, which spans a range to sweep.)

For small sigmas the two agree: the Monte Carlo standard deviation tends to the RSS of the
table (its own sampling error is about 1 / sqrt(2 n) relative).

Central differences: d f / d p ~ (f(p + h) - f(p - h)) / (2 h), truncation error
h^2 f''' / 6 and round-off about eps |f| / h; the default step h = 1e-6 |p| balances the two
for functions computed to near machine precision.

SI units throughout; every input and output carries its unit string.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from webmbs import validators as check
from webmbs.errors import InputError
from webmbs.throw.release import QUANTITY_UNITS

#: Relative finite-difference step used when an :class:`UncertainInput` gives none.
DEFAULT_RELATIVE_STEP = 1e-6

ModelFn = Callable[..., Mapping[str, float]]


# ---------------------------------------------------------------------------------------------
# Uncertain inputs
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class UncertainInput:
    """One uncertain input (parameter) of a model function: a nominal value and its error.

    Attributes:
        name: The keyword the model function takes (a Python identifier).
        nominal: Nominal value, in ``unit``.
        unit: SI unit string, e.g. ``"rad/s"`` (``""`` for dimensionless).
        sigma: 1-sigma [unit], >= 0 (0: held at nominal), of the Gaussian drawn by
            :func:`webmbs.throw.montecarlo.gaussian_dispersion` and of the linear
            contribution in :func:`sensitivities`.
        step: Absolute finite-difference step [unit], > 0; ``None`` for the default
            1e-6 |nominal| (or 1e-6 sigma if the nominal is 0).
    """

    name: str
    nominal: float
    unit: str = ""
    sigma: float = 0.0
    step: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise InputError(
                f"'name' must be a Python identifier (the model function's keyword) "
                f"(got {self.name!r})"
            )
        if not isinstance(self.unit, str):
            raise InputError(f"'unit' must be a string (got {type(self.unit).__name__})")
        object.__setattr__(self, "nominal", check.real("nominal", self.nominal, self.unit))
        object.__setattr__(self, "sigma", check.non_negative("sigma", self.sigma, self.unit))
        if self.step is not None:
            object.__setattr__(self, "step", check.positive("step", self.step, self.unit))
        elif self.nominal == 0.0 and self.sigma == 0.0:
            raise InputError(
                f"'step' must be given [{self.unit}] for parameter '{self.name}': its nominal "
                "and sigma are both 0, so no relative step can be formed (got None)"
            )

    @property
    def fd_step(self) -> float:
        """The finite-difference step actually used [unit]."""
        if self.step is not None:
            return self.step
        scale = abs(self.nominal) if self.nominal != 0.0 else self.sigma
        return DEFAULT_RELATIVE_STEP * scale


def check_uncertain_inputs(
    parameters: Sequence[UncertainInput] | UncertainInput,
) -> tuple[UncertainInput, ...]:
    """The inputs as a tuple (one record alone is accepted), refused if empty, if any is
    not an :class:`UncertainInput` or if two share a name."""
    if isinstance(parameters, UncertainInput):
        parameters = (parameters,)
    params = tuple(parameters)
    if not params:
        raise InputError("'parameters' must hold at least one UncertainInput (got none)")
    for p in params:
        if not isinstance(p, UncertainInput):
            raise InputError(
                f"'parameters' must hold UncertainInput records (got {type(p).__name__} {p!r})"
            )
    names = [p.name for p in params]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise InputError(f"'parameters' must have unique names (got duplicates {duplicates})")
    return params


def check_outputs(outputs: Sequence[str] | str) -> tuple[str, ...]:
    """The output names as a non-empty tuple of strings (one name alone is accepted)."""
    if isinstance(outputs, str):
        outputs = (outputs,)
    outs = tuple(outputs)
    if not outs or not all(isinstance(o, str) for o in outs):
        raise InputError(f"'outputs' must be a non-empty sequence of names (got {outputs!r})")
    return outs


def resolve_output_units(
    outputs: tuple[str, ...], output_units: Mapping[str, str] | None
) -> Mapping[str, str]:
    """Output name -> unit: ``output_units`` where given, else the release quantity's unit
    (:data:`~webmbs.throw.release.QUANTITY_UNITS`), else ``""``."""
    given = dict(output_units or {})
    units = {o: given.get(o, QUANTITY_UNITS.get(o, "")) for o in outputs}
    return MappingProxyType(units)


def evaluate_model(
    fn: ModelFn, values: Mapping[str, float], outputs: tuple[str, ...], where: str
) -> dict[str, float]:
    """``fn(**values)`` reduced to the floats of ``outputs``; ``where`` says which point was
    evaluated, for the error messages."""
    result = fn(**values)
    if not isinstance(result, Mapping):
        raise InputError(
            f"'fn' must return a mapping of output name -> value (got {type(result).__name__})"
        )
    missing = [o for o in outputs if o not in result]
    if missing:
        raise InputError(
            f"'outputs' {missing} are not among the outputs of 'fn' (got {sorted(result)})"
        )
    out: dict[str, float] = {}
    for o in outputs:
        try:
            out[o] = float(result[o])
        except (TypeError, ValueError):
            raise InputError(
                f"output '{o}' of 'fn' must be a real number (got {result[o]!r} {where})"
            ) from None
    return out


def _derivative_unit(output_unit: str, parameter_unit: str) -> str:
    num = output_unit or "1"
    if not parameter_unit:
        return num
    den = f"({parameter_unit})" if any(c in parameter_unit for c in "/* ") else parameter_unit
    return f"{num}/{den}"


# ---------------------------------------------------------------------------------------------
# Finite-difference sensitivities
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SensitivityRow:
    """d ``output`` / d ``parameter`` at the nominal point, and its 1-sigma contribution.

    Attributes:
        parameter: The input's name.
        parameter_unit: Its unit.
        output: The output's name.
        output_unit: Its unit.
        nominal: The input's nominal value [parameter_unit].
        sigma: Its 1-sigma [parameter_unit].
        step: The finite-difference step used [parameter_unit].
        derivative: (f(p + h) - f(p - h)) / (2 h) [unit].
    """

    parameter: str
    parameter_unit: str
    output: str
    output_unit: str
    nominal: float
    sigma: float
    step: float
    derivative: float

    @property
    def unit(self) -> str:
        """Unit of :attr:`derivative`, e.g. ``m/(rad/s)``."""
        return _derivative_unit(self.output_unit, self.parameter_unit)

    @property
    def contribution(self) -> float:
        """|derivative| sigma [output_unit]: the linear 1-sigma this parameter causes."""
        return abs(self.derivative) * self.sigma


@dataclass(frozen=True)
class SensitivityTable:
    """Sensitivities of every output to every input (built by :func:`sensitivities`).

    Attributes:
        parameters: The uncertain inputs, in order.
        outputs: The output names, in order.
        output_units: Output name -> unit.
        nominal_outputs: Output name -> value at the nominal inputs.
        rows: One :class:`SensitivityRow` per (input, output), input-major.
    """

    parameters: tuple[UncertainInput, ...]
    outputs: tuple[str, ...]
    output_units: Mapping[str, str]
    nominal_outputs: Mapping[str, float]
    rows: tuple[SensitivityRow, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "output_units", MappingProxyType(dict(self.output_units)))
        object.__setattr__(self, "nominal_outputs", MappingProxyType(dict(self.nominal_outputs)))

    def row(self, parameter: str, output: str) -> SensitivityRow:
        """The row of ``parameter`` and ``output`` (unknown names list the available ones)."""
        check.one_of("parameter", parameter, [p.name for p in self.parameters])
        check.one_of("output", output, self.outputs)
        return next(r for r in self.rows if r.parameter == parameter and r.output == output)

    def derivative(self, parameter: str, output: str) -> float:
        """d output / d parameter [output unit / parameter unit]."""
        return self.row(parameter, output).derivative

    def rss(self, output: str) -> float:
        """sqrt(sum_p (d output / d p sigma_p)^2) [output unit]: the linearly propagated
        1-sigma of ``output`` for independent parameters."""
        check.one_of("output", output, self.outputs)
        return math.sqrt(sum(r.contribution**2 for r in self.rows if r.output == output))

    @property
    def linear_std(self) -> Mapping[str, float]:
        """Output name -> :meth:`rss`."""
        return MappingProxyType({o: self.rss(o) for o in self.outputs})

    def to_markdown(self) -> str:
        """One table per output: parameter, nominal, 1-sigma, derivative, contribution, and
        the RSS total."""
        blocks = []
        for o in self.outputs:
            ou = self.output_units[o]
            head = (
                f"**{o}** (nominal {self.nominal_outputs[o]:.9g} {ou})\n\n"
                f"| parameter | nominal | 1-sigma | d {o} / d p | unit | "
                f"1-sigma contribution [{ou or '1'}] |\n"
                "|---|---:|---:|---:|---|---:|"
            )
            lines = [head]
            for r in (r for r in self.rows if r.output == o):
                pu = f" {r.parameter_unit}" if r.parameter_unit else ""
                lines.append(
                    f"| {r.parameter} | {r.nominal:.6g}{pu} | {r.sigma:.3g}{pu} | "
                    f"{r.derivative:.6g} | {r.unit} | {r.contribution:.4g} |"
                )
            lines.append(f"| **RSS total** | | | | | **{self.rss(o):.4g}** |")
            blocks.append("\n".join(lines))
        return "\n\n".join(blocks) + "\n"

    def plot(self, path: str | Path) -> Path:
        """Horizontal bar chart of the 1-sigma contributions, one panel per output (PNG)."""
        import matplotlib.pyplot as plt

        from webmbs.viz.plotting import save_figure

        names = [p.name for p in self.parameters]
        fig, axes = plt.subplots(
            1,
            len(self.outputs),
            figsize=(4.2 * len(self.outputs), 0.5 * len(names) + 1.6),
            squeeze=False,
        )
        for ax, o in zip(axes[0], self.outputs, strict=True):
            rows = [self.row(n, o) for n in names]
            contrib = [r.contribution for r in rows]
            colours = ["tab:blue" if r.derivative >= 0 else "tab:red" for r in rows]
            ax.barh(names, contrib, color=colours)
            ax.set_xlabel(f"1-sigma contribution [{self.output_units[o] or '1'}]")
            ax.set_title(f"{o}: RSS {self.rss(o):.3g}", fontsize=9)
            ax.grid(alpha=0.3, axis="x")
            ax.invert_yaxis()
        fig.suptitle("Sensitivities (blue: d/dp > 0, red: d/dp < 0)", fontsize=9)
        return save_figure(fig, path)


def sensitivities(
    fn: ModelFn,
    parameters: Sequence[UncertainInput],
    outputs: Sequence[str] = ("apogee_altitude", "inclination"),
    *,
    output_units: Mapping[str, str] | None = None,
) -> SensitivityTable:
    """Central finite-difference sensitivities of ``outputs`` of ``fn`` at the nominal point.

    For each input p (the others at nominal), d f / d p = (f(p + h) - f(p - h)) / (2 h)
    with h = ``p.fd_step``; 2 P + 1 evaluations.

    Args:
        fn: ``fn(**{p.name: value})`` -> mapping output name -> float (other keys ignored).
        parameters: The uncertain inputs (unique names).
        outputs: The output names to differentiate.
        output_units: Output name -> unit (default: :data:`webmbs.throw.release.QUANTITY_UNITS`
            for the release quantities, else ``""``).

    Returns:
        The derivatives, 1-sigma contributions and their RSS per output.

    Raises:
        InputError: An invalid argument, or a non-finite output (e.g. the apogee of an
            escaping payload).
    """
    if not callable(fn):
        raise InputError(f"'fn' must be a callable fn(**parameters) -> mapping (got {fn!r})")
    params = check_uncertain_inputs(parameters)
    outs = check_outputs(outputs)
    units = resolve_output_units(outs, output_units)
    nominal_values = {p.name: p.nominal for p in params}
    f0 = evaluate_model(fn, nominal_values, outs, "at the nominal parameters")
    rows: list[SensitivityRow] = []
    for p in params:
        rows.extend(_rows_of(fn, p, nominal_values, f0, outs, units))
    return SensitivityTable(
        parameters=params,
        outputs=outs,
        output_units=units,
        nominal_outputs=f0,
        rows=tuple(rows),
    )


def _rows_of(
    fn: ModelFn,
    p: UncertainInput,
    nominal_values: Mapping[str, float],
    f0: Mapping[str, float],
    outs: tuple[str, ...],
    units: Mapping[str, str],
) -> list[SensitivityRow]:
    """The rows of input ``p``: ``fn`` at p +- h (the others at nominal) against ``f0``,
    the outputs at the nominal point."""
    h = p.fd_step
    sides = []
    for sign in (1.0, -1.0):
        values = dict(nominal_values)
        values[p.name] = p.nominal + sign * h
        sides.append(evaluate_model(fn, values, outs, f"at {p.name} = {values[p.name]!r}"))
    rows = []
    for o in outs:
        values_o = (f0[o], sides[0][o], sides[1][o])
        if not all(math.isfinite(x) for x in values_o):
            raise InputError(
                f"output '{o}' must be finite for finite differences in '{p.name}' "
                f"(got {values_o[1]!r}, {values_o[0]!r}, {values_o[2]!r} at "
                f"{p.name} = nominal +h, 0, -h); e.g. an escaping payload has an infinite "
                "apogee"
            )
        rows.append(
            SensitivityRow(
                parameter=p.name,
                parameter_unit=p.unit,
                output=o,
                output_unit=units[o],
                nominal=p.nominal,
                sigma=p.sigma,
                step=h,
                derivative=(sides[0][o] - sides[1][o]) / (2.0 * h),
            )
        )
    return rows


__all__ = [
    "DEFAULT_RELATIVE_STEP",
    "ModelFn",
    "SensitivityRow",
    "SensitivityTable",
    "UncertainInput",
    "check_outputs",
    "check_uncertain_inputs",
    "evaluate_model",
    "resolve_output_units",
    "sensitivities",
]
