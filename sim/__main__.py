"""``python -m sim``: scenes, show, topdown, bench (see sim/cli.py)."""
import sys

from sim.cli import main

sys.exit(main())
