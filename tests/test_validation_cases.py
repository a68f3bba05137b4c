"""Every validation case module passes in quick mode (the full runs are `webmbs validate`),
and case modules load as a package: the checkout's and a user's own folder."""

from __future__ import annotations

import pytest

from webmbs.errors import InputError
from webmbs.validate import load_case_module
from webmbs.validate.loading import PACKAGE
from webmbs.validate.runner import default_cases_dir, discover, run_cases

MODULES = [p.stem for p in discover(default_cases_dir())]


@pytest.mark.parametrize("module", MODULES)
def test_case_module_passes_quick(module, tmp_path):
    """Each check of the module meets its stated tolerance in a shortened run."""
    outcomes = run_cases(tmp_path, quick=True, modules=[module], progress=None)
    outcome = next(o for o in outcomes if o.module == module)
    assert not outcome.error, outcome.error
    failed = [
        f"{r.name}: {r.rel_error:.3e} > {r.tolerance:.1e}" for r in outcome.results if not r.passed
    ]
    assert outcome.results and not failed, failed


def test_a_case_module_loads_as_part_of_the_private_validation_package():
    """``load_case_module`` runs a case of the checkout's ``validation/`` (its relative import
    of ``_common`` included) as ``_webmbs_validation.NAME``, afresh at every call; a name
    that is not a case module is refused by name."""
    first, second = load_case_module("libration"), load_case_module("libration")
    assert first.__name__ == f"{PACKAGE}.libration" and callable(first.run)
    assert first is not second and first.rigid_dumbbell is second.rigid_dumbbell
    with pytest.raises(InputError, match=r"'name' must be a case module .*'no_such_case'"):
        load_case_module("no_such_case")


@pytest.mark.parametrize("package", [True, False], ids=["with __init__", "plain folder"])
def test_a_users_cases_folder_runs_with_relative_imports(tmp_path, package):
    """``--cases FOLDER``: a user's own folder, with or without ``__init__.py``, runs its
    cases; they import the folder's helpers with a relative import."""
    cases = tmp_path / "my_cases"
    cases.mkdir()
    if package:
        (cases / "__init__.py").write_text('"""My cases."""\n')
    (cases / "_helpers.py").write_text("ANSWER = 42.0\n")
    (cases / "answer.py").write_text(
        "from webmbs.validate import CaseResult\n"
        "from ._helpers import ANSWER\n\n\n"
        "def run(ctx):\n"
        "    return [CaseResult('answer', 'the answer', ANSWER, 42.0, 1e-12, 'Adams', 'exact')]\n"
    )
    outcomes = run_cases(tmp_path / "out", cases, quick=True, progress=None)
    assert [o.module for o in outcomes] == ["answer"]
    assert not outcomes[0].error, outcomes[0].error
    assert outcomes[0].results[0].passed
