"""The "Esc: leave" hint of presentation mode: shown for a moment whenever the mouse moves.

Presentation mode hides the menu bar, so a lecturer who forgot the key needs to be told how out
(F11 or Esc). While ``active``, any mouse move over the application shows this small label in
the bottom right corner of the view (``over``) for ``SHOWN_MS`` — not at the top, where the
view writes a refused cut's reason; it never takes a click or the focus.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, Qt, QTimer
from PySide6.QtWidgets import QApplication, QLabel, QWidget

__all__ = ["SHOWN_MS", "PresentationHint"]

SHOWN_MS = 2500
"""How long the hint stays after the mouse last moved."""


class PresentationHint(QLabel):
    """A label over ``window``'s widget ``over`` that appears on mouse moves while ``set_active(True)``."""

    def __init__(self, window: QWidget, over: QWidget) -> None:
        super().__init__("Esc or F11: leave presentation mode", window)
        self.over = over
        self.setObjectName("presentation-hint")
        self.setStyleSheet(
            # Opaque, as the slicing banner: over the 3-D view's native window it is native too.
            "QLabel#presentation-hint { background: rgb(30, 30, 30); color: white;"
            " padding: 6px 12px; font-size: 14pt; }"
        )
        self.setProperty("over_views", True)  # exporter.window_picture paints it
        self.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents)
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.hide()
        self.active = False
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(SHOWN_MS)
        self._timer.timeout.connect(self.hide)

    def set_active(self, on: bool) -> None:
        if on == self.active:
            return
        self.active = on
        application = QApplication.instance()
        if on:
            application.installEventFilter(self)
        else:
            application.removeEventFilter(self)
            self._timer.stop()
            self.hide()

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if event.type() == QEvent.Type.MouseMove:
            self._show_now()
        return False

    def _show_now(self) -> None:
        self.adjustSize()
        corner = self.over.mapTo(self.parentWidget(), self.over.rect().bottomRight())
        self.move(corner.x() - self.width() - 16, corner.y() - self.height() - 16)
        self.raise_()
        self.show()
        self._timer.start()
