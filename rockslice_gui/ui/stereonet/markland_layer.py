"""Markland's test drawn on the stereonet (``core.rockmass.markland``): the curves and their legend.

For each slope face of the project: its great circle (black), the daylight envelope of planar
sliding and its ±20° lateral limits (brown), the friction cone of the poles (blue, dashed), the
friction circle of the lines of intersection for wedges (blue, dotted) and the slip limit of
toppling (purple, dash-dot). A pole inside the envelope, outside the cone and between the
limits is a plane that can slide; a line of intersection between the face's great circle and
the dotted circle, on the face's side, a wedge that can; a pole beyond the slip limit, on the
face's side, a plane dipping into the face that can topple. The lines of intersection of the
project's joint orientations are crosses, red where the wedge test passes for some face.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QPainter, QPen

from ...core.rockmass.markland import MarklandNet

__all__ = ["MARKLAND_COLOURS", "markland_legend", "paint_markland"]

MARKLAND_COLOURS = {
    "face": QColor("#111111"),
    "daylight": QColor("#a0522d"),
    "friction": QColor("#1f77b4"),
    "slip": QColor("#7b3294"),
    "wedge": QColor("#d62728"),
    "line": QColor("#808080"),
}


def paint_markland(
    painter: QPainter,
    polyline: Callable[[QPainter, np.ndarray], None],
    nets: Sequence[MarklandNet],
    lines: Sequence[tuple[np.ndarray, bool]] = (),
) -> None:
    """Draw each net's curves with ``polyline`` (the widget's: net coordinates to pixels), and the
    lines of intersection ``(net xy, passes the wedge test)`` as crosses: red if a wedge on them
    could slide out of a face, grey if not."""
    size = 0.03
    for xy, sliding in lines:
        painter.setPen(QPen(MARKLAND_COLOURS["wedge" if sliding else "line"], 2.5))
        for dx, dy in ((size, size), (size, -size)):
            polyline(painter, np.array([[xy[0] - dx, xy[1] - dy], [xy[0] + dx, xy[1] + dy]]))
    for net in nets:
        painter.setPen(QPen(MARKLAND_COLOURS["face"], 2.0))
        polyline(painter, net.face_trace)
        painter.setPen(QPen(MARKLAND_COLOURS["daylight"], 2.0))
        polyline(painter, net.daylight)
        painter.setPen(QPen(MARKLAND_COLOURS["daylight"], 1.0))
        for line in net.lateral:
            polyline(painter, line)
        painter.setPen(QPen(MARKLAND_COLOURS["friction"], 1.5, Qt.PenStyle.DashLine))
        for line in net.friction_cone:
            polyline(painter, line)
        painter.setPen(QPen(MARKLAND_COLOURS["friction"], 1.5, Qt.PenStyle.DotLine))
        for line in net.line_friction:
            polyline(painter, line)
        if net.slip_limit is not None:
            painter.setPen(QPen(MARKLAND_COLOURS["slip"], 1.5, Qt.PenStyle.DashDotLine))
            polyline(painter, net.slip_limit)


def markland_legend(nets: Sequence[MarklandNet]) -> list[str]:
    """The corner caption: each face and the friction angle its test uses."""
    return [f"Markland: face {net.face[0]:g}/{net.face[1]:03g}, φ {net.friction:g}°" for net in nets]
