"""The validation cases of ``webmbs validate``: one module per topic, each with a function
``run(ctx: Context) -> list[CaseResult]`` that states its source or derivation, its
tolerance and why.

The runner (:mod:`webmbs.validate.runner`) loads this folder as a package under a private
name, so the cases share their model builders with a relative import
(``from ._common import rigid_dumbbell``) and nothing edits ``sys.path``; modules whose
name starts with an underscore are helpers, not cases.
"""
