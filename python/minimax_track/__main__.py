"""``python -m minimax_track``: the ``minimax-track`` command (see :mod:`minimax_track.cli`)."""

import sys

from .cli import main

sys.exit(main())
