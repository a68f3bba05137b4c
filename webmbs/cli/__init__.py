"""The ``webmbs`` command line, the demo, and the model-script convention
(``--quick``/``--out`` flags, ``PARAMETERS`` tables, loading user scripts).

The command itself is :func:`webmbs.cli.main.main` (the ``webmbs`` console script); it is
not re-exported here, where the name ``main`` would shadow the submodule."""

from webmbs.cli.loading import load_script, resolve_callable
from webmbs.cli.modelscript import ModelScript, resolve_parameters
from webmbs.cli.scripting import script_args

__all__ = ["ModelScript", "load_script", "resolve_callable", "resolve_parameters", "script_args"]
