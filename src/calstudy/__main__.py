"""``python -m calstudy``."""

import sys

from .cli import main

sys.exit(main())
