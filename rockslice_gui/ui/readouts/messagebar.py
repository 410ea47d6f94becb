"""The window's status bar, whose messages (a refusal, a cancelled slice) are never cut off
mid-word: a message takes the room of the slicing counts while it shows (``SliceStatus``), and
one still too long for the room left is elided, the whole of it in the bar's tooltip (issue 24)."""

from __future__ import annotations

from PySide6.QtCore import QRect, Qt
from PySide6.QtGui import QPainter
from PySide6.QtWidgets import QStatusBar, QWidget

__all__ = ["MessageBar"]

_PAD = 6


class MessageBar(QStatusBar):
    """A ``QStatusBar`` that elides its message; ``shown`` is the text painted."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.shown = ""
        self.messageChanged.connect(self._new_message)

    def message_room(self) -> QRect:
        """Where the message goes: from the left to the first widget shown beside it."""
        right = self.width() - _PAD
        for widget in self.findChildren(QWidget, options=Qt.FindChildOption.FindDirectChildrenOnly):
            if widget.isVisible() and widget.width() > 0:
                right = min(right, widget.x() - _PAD)
        return QRect(_PAD, 0, max(0, right - _PAD), self.height())

    def _new_message(self, message: str) -> None:
        self.shown = self.fontMetrics().elidedText(
            message, Qt.TextElideMode.ElideRight, self.message_room().width()
        )
        self.setToolTip(message if self.shown != message else "")

    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._new_message(self.currentMessage())

    def paintEvent(self, event) -> None:
        message = self.currentMessage()
        if not message:
            super().paintEvent(event)
            return
        self._new_message(message)  # the widgets beside it may have moved since it was set
        painter = QPainter(self)
        painter.setPen(self.palette().windowText().color())
        painter.drawText(
            self.message_room(), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter, self.shown
        )
        painter.end()
