"""``python -m rockslice_gui``: the window, as ``rockslice-gui`` opens it."""

import sys

from .app.main import main

sys.exit(main())
