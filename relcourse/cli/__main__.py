"""``python -m relcourse.cli``: the same as the ``relcourse`` command."""

import sys

from . import main

sys.exit(main())
