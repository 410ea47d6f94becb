"""``python -m rockslice_gui``: the window, as ``rockslice-gui`` opens it."""

import sys

from .launch import gui

sys.exit(gui())
