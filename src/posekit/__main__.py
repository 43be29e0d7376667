"""``python -m posekit``: the ``posekit`` command (see :mod:`posekit.cli`)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
