"""The 3-D view in VTK's native render window (``ui/views/native_plotter.py``): a click picks, the
standard views turn the camera as their buttons say, the widgets over it are seen on the screen,
and it renders only when its scene changes, never for another widget's repaint."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest

from rockslice_gui.core.editing import edits
from rockslice_gui.ui.readouts.slicestatus import SlicingBanner
from rockslice_gui.ui.views.exporter import image_array, window_picture


def _drawn(qtbot, view) -> None:
    qtbot.waitUntil(lambda: not view._beat.isActive())
    view.flush()


def _on_screen(window) -> np.ndarray:
    """What the X server shows of the window (native windows included), an (h, w, 3) array."""
    return image_array(window.screen().grabWindow(window.winId()).toImage())


def test_a_click_on_a_block_in_the_3d_view_picks_it_for_the_block_panel(open_window, qtbot):
    window = open_window("classroom-3d")
    view = window.block_view
    qtbot.mouseClick(window.view_bar.views["plan"], Qt.MouseButton.LeftButton)
    _drawn(qtbot, view)
    widget = view.plotter.interactor
    at = QPoint(widget.width() // 2 + 40, widget.height() // 2 - 30)
    under = view.block_at(at)
    assert under is not None
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=at)
    assert window.session.selection.block == under
    qtbot.waitUntil(lambda: window.block_info.values["block"].text() == str(under))
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=QPoint(4, 4))  # the white around the rock
    assert window.session.selection.block is None


def _on_screen_at(view, point) -> np.ndarray:
    """Where a point of the domain is drawn: (x to the right, y up) in the view's pixels."""
    renderer = view.plotter.renderer
    renderer.SetWorldPoint(*point, 1.0)
    renderer.WorldToDisplay()
    return np.array(renderer.GetDisplayPoint()[:2])


@pytest.mark.parametrize("name", ["plan", "north", "east", "iso"])
def test_the_standard_view_buttons_turn_the_camera_as_their_tooltips_say(open_window, qtbot, name):
    window = open_window("hudson-limestone-3d")
    view, button = window.block_view, window.view_bar.views[name]
    view.plotter.camera.azimuth = 137.0  # somewhere else first
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    _drawn(qtbot, view)
    project = window.session.project
    low, high = np.array(project.domain_lower), np.array(project.domain_upper)
    centre = (low + high) / 2

    def at(axis: int, end: np.ndarray) -> np.ndarray:
        point = centre.copy()
        point[axis] = end[axis]
        return _on_screen_at(view, point)

    north, south, east, west = at(0, high), at(0, low), at(1, high), at(1, low)
    surface, depth = at(2, low), at(2, high)
    looking = np.array(view.plotter.camera.direction)
    tip = button.toolTip()
    if name == "plan":
        assert tip == "Plan view: looking down, North up"
        assert looking == pytest.approx([0, 0, 1], abs=1e-6)  # z points down
        assert north[1] > south[1] and abs(north[0] - south[0]) < 1
        assert east[0] > west[0]
    elif name == "north":
        assert tip == "Section looking North, East to the right"
        assert looking == pytest.approx([1, 0, 0], abs=1e-6)
        assert east[0] > west[0] and surface[1] > depth[1]
    elif name == "east":
        assert tip == "Section looking East, North to the left"
        assert looking == pytest.approx([0, 1, 0], abs=1e-6)
        assert north[0] < south[0] and surface[1] > depth[1]
    else:
        assert tip == "Isometric view from above the south-west"
        eye = np.array(view.plotter.camera.position)
        assert eye[0] < low[0] and eye[1] < low[1] and eye[2] < low[2]  # south, west, above
        assert surface[1] > depth[1]


def test_the_slicing_banner_and_the_presentation_hint_are_seen_over_the_3d_view(
    open_window, qtbot, monkeypatch
):
    monkeypatch.setattr(SlicingBanner, "_DELAY_MS", 0)
    window = open_window("table3-box", size=(1280, 800))
    session, view, banner = window.session, window.block_view, window.banner
    _drawn(qtbot, view)
    window.set_presentation(True)
    session.edit(edits.set_setting(session.document, "mode", "persistent"))  # minutes: 100,000 blocks
    qtbot.waitUntil(lambda: banner.isVisible() and "joint" in banner.text(), timeout=20000)
    QTest.mouseMove(view.plotter.interactor, QPoint(200, 300))
    hint = window.presentation_hint
    qtbot.waitUntil(hint.isVisible)
    qtbot.wait(100)  # both painted
    assert banner.geometry().intersects(view.geometry())
    shown = view.plotter.interactor.geometry().translated(view.mapTo(window, QPoint()))
    assert hint.geometry().intersects(shown)
    for picture in (_on_screen(window), image_array(window_picture(window))):
        inside = banner.mapTo(window, QPoint(4, banner.height() // 2))
        assert tuple(picture[inside.y(), inside.x()]) == (40, 40, 40)  # the banner, not the rock
        corner = hint.mapTo(window, QPoint(3, 3))
        assert tuple(picture[corner.y(), corner.x()]) == (30, 30, 30)
        below = view.mapTo(window, QPoint(6, view.height() - 6))
        assert tuple(picture[below.y(), below.x()]) == (255, 255, 255)  # the 3-D view's background
    session.cancel()
    qtbot.waitUntil(lambda: not session.busy, timeout=20000)
    window.set_presentation(False)


def test_the_3d_scene_is_rendered_when_it_changes_not_when_another_widget_repaints(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    view = window.block_view
    _drawn(qtbot, view)
    qtbot.wait(400)  # the smoothed picture at rest drawn too
    renders = []
    view.plotter.ren_win.AddObserver("StartEvent", lambda *_: renders.append(1))
    for widget in (window.stereonet.net, window.sets_panel, window.block_info, window.view_bar):
        widget.repaint()
    window.update()
    qtbot.wait(200)
    assert renders == []
    window.session.select(block=window.session.result.final_blocks()[0].id)  # the scene changes
    qtbot.waitUntil(lambda: len(renders) >= 1)
