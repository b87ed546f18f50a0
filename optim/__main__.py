"""``python -m optim``: the command line (see :mod:`optim.cli`)."""

import sys

from optim.cli import main

sys.exit(main())
