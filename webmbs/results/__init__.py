"""A run's results: the labelled series (:class:`Results`, :class:`Series`), their files,
and measurements on time series."""

from webmbs.results.analysis import (
    convergence_order,
    drift_per_period,
    mean_period,
    zero_crossings,
)
from webmbs.results.files import (
    FileSummary,
    atomic_write,
    make_folder,
    read_header,
    summarize,
)
from webmbs.results.series import Results, Series

__all__ = [
    "FileSummary",
    "Results",
    "Series",
    "atomic_write",
    "convergence_order",
    "drift_per_period",
    "make_folder",
    "mean_period",
    "read_header",
    "summarize",
    "zero_crossings",
]
