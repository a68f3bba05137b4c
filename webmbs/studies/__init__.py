"""Statistical studies: a case function run over a grid or a seeded random design on Dask.

    from webmbs.studies import Parameter, latin_hypercube, run_study, web_stability_case

    design = latin_hypercube([Parameter("web_mass", "kg", 0.05, 2.0, log=True), ...], n=40,
                             seed=2010)
    table = run_study(web_stability_case, design, "out/study", fixed={"spins": 1.0})

Modules: :mod:`~webmbs.studies.design` (parameters and designs),
:mod:`~webmbs.studies.metrics` (what a case function returns),
:mod:`~webmbs.studies.runner` (Dask, files, resume), :mod:`~webmbs.studies.table` (the
records and files), :mod:`~webmbs.studies.maps` (stability maps),
:mod:`~webmbs.studies.sensitivity` (rank correlations, stable fraction per bin),
:mod:`~webmbs.studies.spec` (TOML study specs), :mod:`~webmbs.studies.cli`
(``webmbs study SPEC``), :mod:`~webmbs.studies.cases` (the thesis's case functions).
"""

from webmbs.studies.cases import release_case, web_stability_case
from webmbs.studies.cli import run_spec
from webmbs.studies.design import Case, Design, Parameter, grid, latin_hypercube, monte_carlo
from webmbs.studies.maps import stability_map, stability_maps
from webmbs.studies.metrics import Metric, declare_metrics
from webmbs.studies.runner import run_study
from webmbs.studies.sensitivity import write_sensitivity
from webmbs.studies.spec import StudySpec, load_spec
from webmbs.studies.table import CaseRecord, StudyTable

__all__ = [
    "Case",
    "CaseRecord",
    "Design",
    "Metric",
    "Parameter",
    "StudySpec",
    "StudyTable",
    "declare_metrics",
    "grid",
    "latin_hypercube",
    "load_spec",
    "monte_carlo",
    "release_case",
    "run_spec",
    "run_study",
    "stability_map",
    "stability_maps",
    "web_stability_case",
    "write_sensitivity",
]
