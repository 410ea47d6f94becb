"""The key of Colour by stability, in plain words: a swatch of each class's colour and what it
means (``viz.colours.STABILITY_KEY``), in a white box. The 2-D view paints it on itself; the 3-D
view shows it as a picture in its render window (a Qt widget over a native render window may not
be drawn). Either way it is in the view's picture, so exported pictures and animations hold it.
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, QSizeF, Qt
from PySide6.QtGui import QColor, QFont, QFontMetricsF, QImage, QPainter, QPen

from ...viz.colours import STABILITY_COLOURS, STABILITY_KEY, STONE, UNJUDGED_KEY

__all__ = ["KEY_TITLE", "key_image", "key_rows", "key_size", "paint_key"]

KEY_TITLE = "Colour by stability"
_PAD, _SWATCH, _GAP = 6.0, 14.0, 6.0


def key_rows(judged: bool) -> list[tuple[QColor, str]]:
    """The key's rows, (colour, words): each class, and the stone of an earlier step's blocks
    unless ``judged`` (the view shows the last step, the one the analysis judges)."""
    rows = [(QColor(*map(int, STABILITY_COLOURS[name])), words) for name, words in STABILITY_KEY]
    if not judged:
        rows.append((QColor(*map(int, STONE)), UNJUDGED_KEY))
    return rows


def key_size(font: QFont, judged: bool) -> QSizeF:
    """The key's box, in the font's pixels."""
    metrics = QFontMetricsF(font)
    bold = QFont(font)
    bold.setBold(True)
    rows = key_rows(judged)
    width = max(
        QFontMetricsF(bold).horizontalAdvance(KEY_TITLE),
        max(metrics.horizontalAdvance(words) for _, words in rows) + _SWATCH + _GAP,
    )
    line = max(metrics.height(), _SWATCH) + 2.0
    return QSizeF(width + 2 * _PAD, (len(rows) + 1) * line + 2 * _PAD)


def paint_key(painter: QPainter, top_left: QPointF, font: QFont, judged: bool) -> QRectF:
    """Paint the key with its top left corner at ``top_left``; the box painted."""
    size = key_size(font, judged)
    box = QRectF(top_left, size)
    painter.save()
    painter.setPen(QPen(QColor("#9a9a9a"), 1.0))
    painter.setBrush(QColor(255, 255, 255, 235))
    painter.drawRect(box)
    metrics = QFontMetricsF(font)
    line = max(metrics.height(), _SWATCH) + 2.0
    bold = QFont(font)
    bold.setBold(True)
    painter.setFont(bold)
    painter.setPen(QColor("#222222"))
    x, y = box.left() + _PAD, box.top() + _PAD
    painter.drawText(QRectF(x, y, size.width(), line), Qt.AlignmentFlag.AlignVCenter, KEY_TITLE)
    painter.setFont(font)
    for colour, words in key_rows(judged):
        y += line
        swatch = QRectF(x, y + (line - _SWATCH) / 2.0, _SWATCH, _SWATCH)
        painter.setPen(QPen(QColor("#303030"), 1.0))
        painter.setBrush(colour)
        painter.drawRect(swatch)
        painter.setPen(QColor("#222222"))
        text = QRectF(x + _SWATCH + _GAP, y, size.width(), line)
        painter.drawText(text, Qt.AlignmentFlag.AlignVCenter, words)
    painter.restore()
    return box


def key_image(font: QFont, judged: bool) -> QImage:
    """The key alone, as an RGBA picture of its size (transparent nowhere: the box is white)."""
    size = key_size(font, judged).toSize()
    image = QImage(size.width() + 1, size.height() + 1, QImage.Format.Format_RGBA8888)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.setRenderHint(QPainter.RenderHint.TextAntialiasing)
    paint_key(painter, QPointF(0.0, 0.0), font, judged)
    painter.end()
    return image
