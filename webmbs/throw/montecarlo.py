"""Monte Carlo error analysis: Gaussian input errors propagated through a model.

:func:`gaussian_dispersion` draws the :class:`~webmbs.throw.error_analysis.UncertainInput`
records independently (numpy ``default_rng`` with a given seed, so runs are reproducible),
evaluates the model for every draw and summarises the dispersion of the outputs as a
:class:`DispersionResult`; for small sigmas its standard deviation tends to the linear
propagation of :func:`webmbs.throw.error_analysis.sensitivities` (its own sampling error is
about 1 / sqrt(2 n) relative). It is not :func:`webmbs.studies.monte_carlo`, which draws the
cases of a parameter study uniformly over ranges.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from webmbs import validators as check
from webmbs.errors import InputError, UnknownResultError
from webmbs.throw.error_analysis import (
    ModelFn,
    UncertainInput,
    check_outputs,
    check_uncertain_inputs,
    evaluate_model,
    resolve_output_units,
)

# ---------------------------------------------------------------------------------------------
# Monte Carlo
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SampleColumn:
    """One named column of Monte Carlo samples.

    Attributes:
        name: Input or output name.
        unit: Its unit.
        role: ``"input"`` (a drawn input) or ``"output"``.
        values: The n samples (read-only); outputs may hold ``inf`` (e.g. an escaping
            payload's apogee), which the statistics leave out (see :attr:`n_finite`).
    """

    name: str
    unit: str
    role: str
    values: np.ndarray

    def __post_init__(self) -> None:
        check.one_of("role", self.role, ("input", "output"))
        arr = np.array(self.values, dtype=float)
        if arr.ndim != 1:
            raise InputError(f"'values' must be 1-D (got shape {arr.shape})")
        arr.setflags(write=False)
        object.__setattr__(self, "values", arr)

    @property
    def label(self) -> str:
        """``name [unit]`` for plots."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    @property
    def finite(self) -> np.ndarray:
        """The finite samples."""
        return self.values[np.isfinite(self.values)]

    @property
    def n_finite(self) -> int:
        """How many samples are finite."""
        return int(np.count_nonzero(np.isfinite(self.values)))

    @property
    def mean(self) -> float:
        """Mean of the finite samples [unit]."""
        return float(np.mean(self.finite))

    @property
    def std(self) -> float:
        """Sample standard deviation (ddof = 1) of the finite samples [unit]."""
        return float(np.std(self.finite, ddof=1))

    def percentile(self, q: float) -> float:
        """The ``q``-th percentile (0..100) of the finite samples [unit] (linear method)."""
        q = check.in_range("q", q, 0.0, 100.0)
        return float(np.percentile(self.finite, q))


@dataclass(frozen=True)
class ColumnSummary:
    """Statistics of one :class:`SampleColumn` (see :meth:`DispersionResult.summary`)."""

    name: str
    unit: str
    role: str
    mean: float
    std: float
    percentiles: Mapping[float, float]
    n_finite: int
    n: int


@dataclass(frozen=True, eq=False)
class DispersionResult(Mapping[str, SampleColumn]):
    """Samples of a :func:`gaussian_dispersion` run: named input and output columns with units.

    ``result["apogee_altitude"].values`` is an output column; unknown names raise
    :class:`~webmbs.errors.UnknownResultError` listing the closest ones.

    Attributes:
        columns: Name -> :class:`SampleColumn`, inputs first (in input order), then outputs.
        parameters: The uncertain inputs that were drawn.
        outputs: Output names.
        n: Number of samples.
        seed: Seed of ``numpy.random.default_rng``.
    """

    columns: Mapping[str, SampleColumn]
    parameters: tuple[UncertainInput, ...]
    outputs: tuple[str, ...]
    n: int
    seed: int
    _names: tuple[str, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "columns", MappingProxyType(dict(self.columns)))
        object.__setattr__(self, "_names", tuple(self.columns))

    def __getitem__(self, name: str) -> SampleColumn:
        try:
            return self.columns[name]
        except KeyError:
            raise UnknownResultError.for_name("column", name, list(self.columns)) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def mean(self, name: str) -> float:
        """Mean of column ``name`` [its unit]."""
        return self[name].mean

    def std(self, name: str) -> float:
        """Sample standard deviation (ddof = 1) of column ``name`` [its unit]."""
        return self[name].std

    def percentiles(self, name: str, q: Sequence[float] = (5.0, 50.0, 95.0)) -> dict[float, float]:
        """``{q: percentile}`` of column ``name`` [its unit]."""
        column = self[name]
        return {float(qq): column.percentile(qq) for qq in q}

    def summary(self, q: Sequence[float] = (5.0, 50.0, 95.0)) -> tuple[ColumnSummary, ...]:
        """Mean, std, percentiles and finite count of every column."""
        return tuple(
            ColumnSummary(
                name=c.name,
                unit=c.unit,
                role=c.role,
                mean=c.mean,
                std=c.std,
                percentiles=MappingProxyType(self.percentiles(c.name, q)),
                n_finite=c.n_finite,
                n=self.n,
            )
            for c in self.columns.values()
        )

    def to_markdown(self, q: Sequence[float] = (5.0, 50.0, 95.0)) -> str:
        """The :meth:`summary` as a markdown table."""
        pcols = " | ".join(f"p{qq:g}" for qq in q)
        lines = [
            f"Monte Carlo: n = {self.n}, seed = {self.seed}\n",
            f"| column | role | unit | mean | std | {pcols} | finite |",
            "|---|---|---|---:|---:|" + "---:|" * len(q) + "---:|",
        ]
        for s in self.summary(q):
            pv = " | ".join(f"{v:.6g}" for v in s.percentiles.values())
            lines.append(
                f"| {s.name} | {s.role} | {s.unit} | {s.mean:.9g} | {s.std:.4g} | {pv} | "
                f"{s.n_finite}/{s.n} |"
            )
        return "\n".join(lines) + "\n"

    def plot(self, path: str | Path, bins: int = 40) -> Path:
        """Histograms of the outputs and, with two or more outputs, a scatter of the first
        two (PNG)."""
        import matplotlib.pyplot as plt

        from webmbs.viz.plotting import save_figure

        outs = [self[o] for o in self.outputs]
        panels = len(outs) + (1 if len(outs) >= 2 else 0)
        fig, axes = plt.subplots(1, panels, figsize=(4.0 * panels, 3.4), squeeze=False)
        for ax, c in zip(axes[0], outs, strict=False):
            ax.hist(c.finite, bins=bins, color="tab:blue", alpha=0.8)
            ax.axvline(c.mean, color="k", lw=1.0)
            ax.set_xlabel(c.label)
            ax.set_ylabel("samples")
            ax.set_title(f"mean {c.mean:.6g}, std {c.std:.3g}", fontsize=8)
            ax.grid(alpha=0.3)
        if len(outs) >= 2:
            ax = axes[0, -1]
            a, b = outs[0].values, outs[1].values
            ok = np.isfinite(a) & np.isfinite(b)
            ax.plot(a[ok], b[ok], ".", ms=2, alpha=0.5)
            ax.set_xlabel(outs[0].label)
            ax.set_ylabel(outs[1].label)
            ax.grid(alpha=0.3)
        fig.suptitle(f"Monte Carlo, n = {self.n}, seed = {self.seed}", fontsize=9)
        return save_figure(fig, path)


def gaussian_dispersion(
    fn: ModelFn,
    parameters: Sequence[UncertainInput],
    n: int,
    seed: int,
    outputs: Sequence[str] = ("apogee_altitude", "inclination"),
    *,
    output_units: Mapping[str, str] | None = None,
) -> DispersionResult:
    """Monte Carlo propagation of independent Gaussian input errors through ``fn``.

    Draws an (n, P) standard-normal matrix from ``numpy.random.default_rng(seed)`` (column
    k for the k-th input, so the same seed and inputs give the same samples), sets
    p_k = nominal_k + sigma_k z_k (inputs with sigma = 0 stay at nominal) and evaluates
    ``fn(**p)`` for every draw.

    Args:
        fn: ``fn(**{p.name: value})`` -> mapping output name -> float (other keys ignored).
        parameters: The uncertain inputs (unique names; at least one with sigma > 0).
        n: Number of samples, >= 2.
        seed: Seed of ``numpy.random.default_rng``, an integer >= 0.
        outputs: The output names to collect (not reusing input names).
        output_units: Output name -> unit (default: the release quantities' units, else
            ``""``).

    Returns:
        The drawn inputs and the outputs as named columns with their statistics.

    Raises:
        InputError: An invalid argument or a model output that is not a real number.
    """
    if not callable(fn):
        raise InputError(f"'fn' must be a callable fn(**parameters) -> mapping (got {fn!r})")
    params = check_uncertain_inputs(parameters)
    outs = check_outputs(outputs)
    units = resolve_output_units(outs, output_units)
    n = check.integer_at_least("n", n, 2)
    seed = check.integer_at_least("seed", seed, 0)
    if all(p.sigma == 0.0 for p in params):
        raise InputError(
            f"'parameters' must include one with sigma > 0 for a Monte Carlo run "
            f"(got sigmas {[p.sigma for p in params]})"
        )
    clash = sorted(set(outs) & {p.name for p in params})
    if clash:
        raise InputError(f"'outputs' must not reuse parameter names (got {clash})")
    rng = np.random.default_rng(seed)
    z = rng.standard_normal((n, len(params)))
    draws = np.array([p.nominal for p in params]) + z * np.array([p.sigma for p in params])
    results = np.empty((n, len(outs)))
    for i in range(n):
        values = {p.name: float(draws[i, k]) for k, p in enumerate(params)}
        out = evaluate_model(fn, values, outs, f"at sample {i}")
        results[i] = [out[o] for o in outs]
    columns: dict[str, SampleColumn] = {
        p.name: SampleColumn(p.name, p.unit, "input", draws[:, k]) for k, p in enumerate(params)
    }
    for j, o in enumerate(outs):
        columns[o] = SampleColumn(o, units[o], "output", results[:, j])
    return DispersionResult(columns=columns, parameters=params, outputs=outs, n=n, seed=seed)


__all__ = ["ColumnSummary", "DispersionResult", "SampleColumn", "gaussian_dispersion"]
