"""The classroom pass (issue 15): what the class sees is right, readable, and never traps the
lecturer. Each test drives the real window with keys and clicks and asserts the model and the
picture."""

from __future__ import annotations

import imageio.v3 as imageio
import numpy as np
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest

from rockslice_gui.app.exports import Animation
from rockslice_gui.ui.exporter import view_frame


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


def _difference(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.mean(np.abs(a.astype(float) - b.astype(float))))


def test_every_frame_of_a_3d_animation_is_its_own_step(open_window, qtbot, tmp_path):
    window = open_window("classroom-3d")
    player, view = window.player, window.block_view
    player.set_animate(False)
    size = (480, 360)
    pictures = {}
    for step in (8, 0, 1, 2, 3):  # each step's picture as the window draws it when shown
        player.go_to(step)
        view.flush()
        pictures[step] = view_frame(view, size)
    player.go_to(8)
    path = tmp_path / "steps.gif"
    animation = Animation(0, 3, per_step=1, fps=4, width=size[0], height=size[1])
    window.view_exports.captions.setChecked(False)
    assert window.view_exports.write_animation(path, animation)
    frames = imageio.imread(path, index=None)
    assert len(frames) == 4
    for step, frame in enumerate(frames):
        own = _difference(frame, pictures[step])
        others = [_difference(frame, pictures[k]) for k in pictures if k != step]
        assert own < 2.0 and own < min(others), f"frame {step} is not step {step}'s picture"
    assert window.session.step == 8
