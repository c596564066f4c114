"""``python -m relcourse.cli``: the same as the ``relcourse`` command."""

import sys

from . import main

if __name__ == "__main__":
    sys.exit(main())
