"""The classroom pass (issue 15): what the class sees is right, readable, and never traps the
lecturer. Each test drives the real window with keys and clicks and asserts the model and the
picture."""

from __future__ import annotations

from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest


def _activate(qtbot, window) -> None:
    window.activateWindow()  # shortcuts fire in the active window
    qtbot.waitUntil(window.isActiveWindow)


def test_presentation_mode_is_left_with_f11_or_esc_and_shows_how(open_window, qtbot):
    window = open_window("kim-2d")
    window.player.set_animate(False)
    window.player.go_to(10)
    for leave in (Qt.Key.Key_F11, Qt.Key.Key_Escape):
        _activate(qtbot, window)
        qtbot.keyClick(window.section_view, Qt.Key.Key_F11)
        qtbot.waitUntil(window.isFullScreen)
        assert window.presenting and not window.menuBar().isVisible()
        assert not window.presentation_hint.isVisible()
        QTest.mouseMove(window.section_view, QPoint(200, 200))
        QTest.mouseMove(window.section_view, QPoint(220, 210))
        qtbot.waitUntil(window.presentation_hint.isVisible, timeout=2000)
        assert "Esc" in window.presentation_hint.text()
        _activate(qtbot, window)
        qtbot.keyClick(window.section_view, leave)
        qtbot.waitUntil(lambda: not window.isFullScreen())
        assert not window.presenting and window.menuBar().isVisible()
        assert not window.presentation_hint.isVisible()
        assert window.session.step == 10
