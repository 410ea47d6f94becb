"""The stereonet's ink, paper and mark sizes, shared by its layers."""

from __future__ import annotations

from PySide6.QtGui import QColor

HIT_TOLERANCE = 6.0  # px: how near a pole, a handle or a trace a click must be
POLE_RADIUS = 3.5  # px
MEAN_RADIUS = 7.5  # px; the selected set's is larger

INK = QColor("#1a1a1a")
NET_LINE = QColor("#cfcfcf")
PAPER = QColor("#ffffff")
