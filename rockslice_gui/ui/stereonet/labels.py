"""The stereonet's texts: labels with a white halo, set names beside their mean poles, the corner
captions (projection, Markland, contours), the hover box and the 2-D legend, each kept clear of
the net. Mixed into ``StereonetWidget`` (``net``).
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPainterPath, QPen

from .markland_layer import markland_legend
from .set_layers import SetShape
from .style import INK, PAPER

_NAMES = {"equal-area": "Equal-area (Schmidt)", "equal-angle": "Equal-angle (Wulff)"}


class NetLabels:
    """The texts of ``StereonetWidget``."""

    def _free_width(self, top: float, bottom: float) -> float:
        """How wide a text row between ``top`` and ``bottom`` may be at the left or right edge (the net
        is symmetric) without touching the net, its ticks or its N/E/S/W labels (3-D)."""
        cx, cy, radius = self._frame()
        big, _, _ = self._fonts()
        metrics = QFontMetricsF(big)
        reach = radius + 12.0
        gap = reach + 0.6 * metrics.height()
        half_w, half_h = metrics.horizontalAdvance("W") / 2.0 + 6.0, metrics.height() / 2.0

        def meets(low: float, high: float) -> bool:
            return top < high and bottom > low

        dy = 0.0 if top <= cy <= bottom else min(abs(top - cy), abs(bottom - cy))
        limit = cx - math.sqrt(reach**2 - dy**2) if dy < reach else cx
        for centre_y in (cy - gap, cy + gap):  # N and S
            if meets(centre_y - half_h, centre_y + half_h):
                limit = min(limit, cx - half_w)
        if meets(cy - half_h, cy + half_h):  # W or E
            limit = min(limit, cx - gap - half_w)
        return max(0.0, limit - 6.0)

    def _corner_text(self, painter: QPainter, lines: list[str], corner: str, font: QFont) -> None:
        """Lines of text in a corner ("bottom-left", "bottom-right"), each elided to the room it has
        beside the net; ``corner_rows`` keeps what was drawn, and the whole text of a corner any
        row of which was cut is the net's tooltip (a small net on a projector leaves little room)."""
        metrics = QFontMetricsF(font)
        painter.setFont(font)
        painter.setPen(QColor("#505050"))
        pad, height = 6.0, metrics.height()
        drawn: list[str] = []
        for row, text in enumerate(reversed(lines)):
            bottom = self.height() - pad - row * height
            if self._content.dimension == 3:
                room = self._free_width(bottom - height, bottom)
            else:
                room = self.width() - 2.0 * pad
            shown = metrics.elidedText(text, Qt.TextElideMode.ElideRight, room)
            x = pad if corner.endswith("left") else self.width() - pad - metrics.horizontalAdvance(shown)
            painter.drawText(QPointF(x, bottom - metrics.descent()), shown)
            drawn.append(shown)
        self.corner_rows[corner] = drawn[::-1]
        self._cut_corners[corner] = "\n".join(lines) if drawn[::-1] != lines else ""
        self.setToolTip("\n".join(text for text in self._cut_corners.values() if text))

    def _paint_hover(self, painter: QPainter, font: QFont) -> None:
        """The hover text in a box at the top left, on two lines when one does not fit beside the net."""
        metrics = QFontMetricsF(font)
        pad = 6.0
        lines = [self._hover]
        if self._content.dimension == 3:
            room = self._free_width(4.0, 4.0 + metrics.height() + pad)
            if metrics.horizontalAdvance(self._hover) + 2 * pad > room:
                lines = self._hover.split(" / ")
        width = max(metrics.horizontalAdvance(line) for line in lines) + 2 * pad
        box = QRectF(4.0, 4.0, width, len(lines) * metrics.height() + pad)
        painter.setPen(QPen(QColor("#b0b0b0"), 1.0))
        painter.setBrush(QColor(255, 255, 255, 230))
        painter.drawRoundedRect(box, 4.0, 4.0)
        painter.setPen(INK)
        painter.setFont(font)
        painter.drawText(box, Qt.AlignmentFlag.AlignCenter, "\n".join(lines))

    def _paint_legend(self, painter: QPainter, font: QFont) -> None:
        """2-D: a row (or rows) of the sets' colours and names under the rose's diameter."""
        if not self._shapes:
            return
        cx, cy, _ = self._frame()
        metrics = QFontMetricsF(font)
        items = [(shape, metrics.horizontalAdvance(shape.name) + 18.0) for shape in self._shapes]
        rows: list[list[tuple[SetShape, float]]] = [[]]
        for item in items:
            if rows[-1] and sum(w + 16.0 for _, w in rows[-1]) + item[1] > self.width() - 12.0:
                rows.append([])
            rows[-1].append(item)
        y = cy + 0.5 * metrics.height() + 10.0
        for row in rows:
            x = cx - (sum(w for _, w in row) + 16.0 * (len(row) - 1)) / 2.0
            for shape, width in row:
                selected = shape.index == self._selected
                painter.setPen(QPen(INK, 2.0 if selected else 1.0))
                painter.setBrush(shape.colour)
                painter.drawEllipse(QPointF(x + 6.0, y + metrics.height() / 2.0), 5.5, 5.5)
                bold = QFont(font)
                bold.setBold(selected)
                painter.setFont(bold)
                painter.setPen(shape.colour.darker(150))
                painter.drawText(QPointF(x + 16.0, y + metrics.ascent()), shape.name)
                x += width + 16.0
            y += metrics.height() + 2.0

    def _paint_corners(self, painter: QPainter) -> None:
        _, normal, small = self._fonts()
        if self._hover:
            self._paint_hover(painter, small)
        if self._content.dimension == 2:
            self._paint_legend(painter, normal)
            self._corner_text(painter, ["Line directions: angle from +x"], "bottom-left", small)
            return
        caption = [_NAMES[self._projection], "lower hemisphere"]
        if any(shape.cone for shape in self._shapes):
            caption.append("dashed: 95 % Fisher cone")
        caption += markland_legend(self._markland)
        self._corner_text(painter, caption, "bottom-left", small)
        density = self._density_layer()
        if density is not None and density[0].levels:
            grid = density[0]
            unit = "σ" if grid.unit == "sigma" else " %"
            name = "Kamb" if grid.method == "kamb" else "1 % circle"
            legend = [f"{name}, n = {grid.count}", f"contours every {grid.levels[0]:g}{unit}"]
            self._corner_text(painter, legend, "bottom-right", small)

    def _name_place(self, centre: QPointF, radius: float, text: str, font: QFont) -> QPointF:
        """Where a set's name goes: beside its mean pole, on the first side where it fits in the widget."""
        metrics = QFontMetricsF(font)
        half_width, half_height = metrics.horizontalAdvance(text) / 2.0 + 3.0, metrics.height() / 2.0
        reach_x, reach_y = radius + 4.0 + half_width, radius + half_height - 2.0
        for sx, sy in ((1, -1), (-1, -1), (1, 1), (-1, 1)):
            place = centre + QPointF(sx * reach_x, sy * reach_y)
            box = QRectF(place.x() - half_width, place.y() - half_height, 2 * half_width, 2 * half_height)
            if QRectF(self.rect()).contains(box):
                return place
        return centre + QPointF(reach_x, -reach_y)

    @staticmethod
    def _label(painter: QPainter, at: QPointF, text: str, font: QFont, colour: QColor) -> None:
        """Text with a white halo (readable over lines and poles), centred on ``at``."""
        metrics = QFontMetricsF(font)
        origin = at + QPointF(
            -metrics.horizontalAdvance(text) / 2.0, (metrics.ascent() - metrics.descent()) / 2.0
        )
        path = QPainterPath()
        path.addText(origin, font, text)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        halo = QPen(
            QBrush(PAPER), 4.0, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap, Qt.PenJoinStyle.RoundJoin
        )
        painter.strokePath(path, halo)
        painter.fillPath(path, colour)
