"""`python -m aags ARGS...`: the aags command line (aags/_cli.py)."""
import sys

from ._cli import main

sys.exit(main())
