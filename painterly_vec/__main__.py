"""``python -m painterly_vec`` runs the painterly-vec command."""

import sys

from .cli import main

sys.exit(main())
