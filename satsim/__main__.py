"""Entry point for ``python -m satsim``."""

import sys

from satsim.cli import main

sys.exit(main())
