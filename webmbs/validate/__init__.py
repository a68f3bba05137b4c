"""Validation of webmbs against analytic references: the check record
(:class:`~webmbs.validate.case.CaseResult`), the runner of ``webmbs validate``
(:mod:`webmbs.validate.runner`) and the loading of the case modules in ``validation/``
(:func:`load_case_module`)."""

from webmbs.validate.case import CaseResult, Context
from webmbs.validate.loading import default_cases_dir, load_case_module

__all__ = ["CaseResult", "Context", "default_cases_dir", "load_case_module"]
