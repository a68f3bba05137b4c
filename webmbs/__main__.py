"""``python -m webmbs``: the same as the ``webmbs`` command."""

import sys

from webmbs.cli.main import main

sys.exit(main())
