"""``python -m bimnav.cli``."""

import sys

from . import main

sys.exit(main())
