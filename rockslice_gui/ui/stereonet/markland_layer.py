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

__all__ = [
    "MARKLAND_COLOURS",
    "MARKLAND_KEY",
    "cross_arms",
    "markland_legend",
    "markland_pen",
    "paint_markland",
]

MARKLAND_COLOURS = {
    "face": QColor("#111111"),
    "daylight": QColor("#a0522d"),
    "friction": QColor("#1f77b4"),
    "slip": QColor("#7b3294"),
    "wedge": QColor("#d62728"),
    "line": QColor("#808080"),
}


def markland_pen(mark: str) -> QPen:
    """The pen of one of Markland's marks: ``face``, ``daylight``, ``lateral``, ``friction``
    (the cone of the poles), ``line_friction`` (the circle of the lines), ``slip``, ``wedge`` or
    ``line`` (the crosses)."""
    colour, width, style = _PENS[mark]
    return QPen(MARKLAND_COLOURS[colour], width, style)


_PENS = {
    "face": ("face", 2.0, Qt.PenStyle.SolidLine),
    "daylight": ("daylight", 2.0, Qt.PenStyle.SolidLine),
    "lateral": ("daylight", 1.0, Qt.PenStyle.SolidLine),
    "friction": ("friction", 1.5, Qt.PenStyle.DashLine),
    "line_friction": ("friction", 1.5, Qt.PenStyle.DotLine),
    "slip": ("slip", 1.5, Qt.PenStyle.DashDotLine),
    "wedge": ("wedge", 2.5, Qt.PenStyle.SolidLine),
    "line": ("line", 2.5, Qt.PenStyle.SolidLine),
}

MARKLAND_KEY = (
    ("face", "the slope face"),
    ("daylight", "daylight envelope: a pole inside may slide"),
    ("lateral", "±20° of the face's dip direction"),
    ("friction", "friction cone: a pole inside is held"),
    ("line_friction", "friction circle of wedges' lines"),
    ("slip", "toppling: a pole beyond may topple"),
    ("wedge", "a wedge can slide on this line"),
    ("line", "a line no wedge slides on"),
)
"""The key's words for each mark (the module docstring says the test in full): a plane slides
if its pole is inside the daylight envelope, between the ±20° lines and outside the friction
cone; a wedge slides on a red cross (its line of intersection between the face's great circle
and the friction circle, on the face's side); a plane dipping into the face topples if its pole
is beyond the slip limit."""


def paint_markland(
    painter: QPainter,
    polyline: Callable[[QPainter, np.ndarray], None],
    nets: Sequence[MarklandNet],
    lines: Sequence[tuple[np.ndarray, bool]] = (),
) -> None:
    """Draw each net's curves with ``polyline`` (the widget's: net coordinates to pixels), and the
    lines of intersection ``(net xy, passes the wedge test)`` as crosses: red if a wedge on them
    could slide out of a face, grey if not."""
    for xy, sliding in lines:
        painter.setPen(markland_pen("wedge" if sliding else "line"))
        for start, end in cross_arms(xy, 0.03):
            polyline(painter, np.array([start, end]))
    for net in nets:
        painter.setPen(markland_pen("face"))
        polyline(painter, net.face_trace)
        painter.setPen(markland_pen("daylight"))
        polyline(painter, net.daylight)
        painter.setPen(markland_pen("lateral"))
        for line in net.lateral:
            polyline(painter, line)
        painter.setPen(markland_pen("friction"))
        for line in net.friction_cone:
            polyline(painter, line)
        painter.setPen(markland_pen("line_friction"))
        for line in net.line_friction:
            polyline(painter, line)
        if net.slip_limit is not None:
            painter.setPen(markland_pen("slip"))
            polyline(painter, net.slip_limit)


def cross_arms(centre: Sequence[float], size: float) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The two arms of a cross (×) at ``centre``, each reaching ``size`` along both axes."""
    x, y = float(centre[0]), float(centre[1])
    return [((x - dx, y - dy), (x + dx, y + dy)) for dx, dy in ((size, size), (size, -size))]


def markland_legend(nets: Sequence[MarklandNet]) -> list[str]:
    """The corner caption: each face and the friction angle its test uses."""
    return [f"Markland: face {net.face[0]:g}/{net.face[1]:03g}, φ {net.friction:g}°" for net in nets]
