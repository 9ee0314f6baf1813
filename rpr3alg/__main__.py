"""``python -m rpr3alg <stage> ...``: see :mod:`rpr3alg.workflow.cli`."""
import sys

from .workflow.cli import main

if __name__ == "__main__":
    sys.exit(main())
