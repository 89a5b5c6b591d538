"""``python -m hydraulic_loading`` is the ``hydraulic-loading`` command."""

import sys

from .cli import main

sys.exit(main())
