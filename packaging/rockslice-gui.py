"""The bundle's ``rockslice-gui`` executable (PyInstaller's entry script; see rockslice.spec)."""

import sys

from rockslice_gui.launch import gui

sys.exit(gui())
