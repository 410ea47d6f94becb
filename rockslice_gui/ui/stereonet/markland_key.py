"""The key of Markland's marks, under the stereonet while the test is drawn: a sample of each
curve or cross, drawn with its pen on the net (``markland_layer.markland_pen``), beside what it
means in plain words (``MARKLAND_KEY``)."""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, QSize, Qt
from PySide6.QtGui import QFont, QFontMetricsF, QPainter, QPaintEvent
from PySide6.QtWidgets import QSizePolicy, QWidget

from .markland_layer import MARKLAND_KEY, cross_arms, markland_pen

__all__ = ["MarklandKey"]

_SAMPLE = 26.0  # px: the length of a curve's sample
_GAP = 6.0


class MarklandKey(QWidget):
    """Markland's marks and their meanings, one a row."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)

    def _font(self) -> QFont:
        font = QFont(self.font())
        font.setPointSizeF(9.5)
        return font

    def _line(self) -> float:
        return QFontMetricsF(self._font()).height() + 1.0

    def rows_height(self, rows: int) -> int:
        """The height (px) that shows ``rows`` rows of the key."""
        return round(rows * self._line()) + 4

    def sizeHint(self) -> QSize:
        metrics = QFontMetricsF(self._font())
        width = _SAMPLE + _GAP + max(metrics.horizontalAdvance(words) for _, words in MARKLAND_KEY)
        return QSize(round(width) + 8, self.rows_height(len(MARKLAND_KEY)))

    def minimumSizeHint(self) -> QSize:
        return QSize(120, self.sizeHint().height())

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.setRenderHint(QPainter.RenderHint.TextAntialiasing)
        font, line = self._font(), self._line()
        metrics = QFontMetricsF(font)
        painter.setFont(font)
        for row, (mark, words) in enumerate(MARKLAND_KEY):
            top = 2.0 + row * line
            middle = top + line / 2.0
            painter.setPen(markland_pen(mark))
            if mark in ("wedge", "line"):
                for start, end in cross_arms((4.0 + _SAMPLE / 2.0, middle), 5.0):
                    painter.drawLine(QPointF(*start), QPointF(*end))
            else:
                painter.drawLine(QPointF(4.0, middle), QPointF(4.0 + _SAMPLE, middle))
            painter.setPen(self.palette().windowText().color())
            room = self.width() - (4.0 + _SAMPLE + _GAP)
            text = QRectF(4.0 + _SAMPLE + _GAP, top, room, line)
            shown = metrics.elidedText(words, Qt.TextElideMode.ElideRight, room)
            painter.drawText(text, Qt.AlignmentFlag.AlignVCenter, shown)
        painter.end()
