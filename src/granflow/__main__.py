"""``python -m granflow``: the command line (see :mod:`granflow.cli`)."""

import sys

from .cli import main

sys.exit(main())
