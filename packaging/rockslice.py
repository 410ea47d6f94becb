"""The bundle's ``rockslice`` executable (PyInstaller's entry script; see rockslice.spec)."""

import sys

from rockslice_gui.launch import cli

sys.exit(cli())
