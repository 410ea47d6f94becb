"""The window on a 1024 x 768 projector (issue 24): nothing outgrows the screen, no control hides.

The X screen of the tests is 1920 x 1200 (pyproject.toml), so the projector is the window's
frame: the window is shown at 1024 x 768 and, with no window manager to hold it, Qt widens or
heightens it the moment its layout needs more — which is what the issue saw on a real
projector (1071, 1122, 1148 px after a pick). So the window staying exactly 1024 x 768 through
every pick, step and option, with its minimum size within that, is the honest test; every control
must lie inside that frame (or in a menu that opens) and do what it says.
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QRect, Qt, QTimer
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication, QLabel, QTabBar, QWidget

from rockslice_gui.ui.player.fitted import FittedLabel

from helpers import SAMPLES
from lecture_steps import open_cell_editor

PROJECTOR = (1024, 768)
ALL_SAMPLES = sorted(p.name.removesuffix(".rockslice.json") for p in SAMPLES.glob("*.rockslice.json"))


@pytest.fixture
def projector(open_window, qtbot):
    """``projector("kim-2d")``: the window on a sample at 1024 x 768, sliced, at its last step."""

    def make(sample: str, wait: bool = True):
        window = open_window(sample, size=PROJECTOR, wait=wait)
        if window.session.project.dimension == 3:
            qtbot.waitUntil(lambda: window.block_view is not None, timeout=20000)
        window.player.set_animate(False)
        window.player.last()
        settle()
        assert_fits(window)
        return window

    return make


def settle() -> None:
    for _ in range(3):
        QApplication.processEvents()


def assert_fits(window) -> None:
    """The window is still the projector's size, and could not be made to need more."""
    assert (window.width(), window.height()) == PROJECTOR, "the window outgrew 1024 x 768"
    hint = window.minimumSizeHint()
    assert hint.width() <= PROJECTOR[0] and hint.height() <= PROJECTOR[1]


def on_screen(window, widget: QWidget) -> bool:
    """Shown, and all of it inside the window's frame."""
    if not widget.isVisible():
        return False
    corner = widget.mapTo(window, QPoint(0, 0))
    return window.rect().contains(QRect(corner, widget.size()))


def assert_labels_fit(root: QWidget) -> None:
    """No data label is wider than the panel it is in, and a cut one has its whole text in its tooltip."""
    for label in root.findChildren(FittedLabel):
        if not label.isVisible():
            continue
        assert label.width() <= label.parentWidget().width(), label.objectName() or label.text()
        painted = QLabel.text(label)  # what it draws; text() is its whole text
        shown = label.fontMetrics().boundingRect(label.contentsRect(), 0, painted)
        room = label.contentsRect()
        assert shown.width() <= room.width() + 1, f"{label.text()!r} is drawn wider than its label"
        assert shown.height() <= room.height() + 1, f"{label.text()!r} has lines below its label"
        if label.cut:
            assert html.escape(label.text(), quote=False) in label.toolTip()
        else:
            assert painted.split() == label.text().split()


def tab_positions(window) -> dict[str, QPoint]:
    """Where the Block / LP inspector tabs are on the screen."""
    bars = [bar for bar in window.findChildren(QTabBar) if bar.isVisible()]
    return {
        bar.tabText(i): bar.mapToGlobal(bar.tabRect(i).topLeft()) for bar in bars for i in range(bar.count())
    }


@pytest.mark.parametrize("sample", ALL_SAMPLES)
def test_picking_any_block_of_any_sample_never_widens_the_window_or_moves_the_tabs(projector, qtbot, sample):
    window = projector(sample, wait=sample != "table3-box")
    if sample == "table3-box":
        qtbot.waitUntil(lambda: window.session.result is not None, timeout=240000)
        window.player.last()
    session = window.session
    window.view_bar.colour_by.setCurrentIndex(window.view_bar.colour_by.findData("stability"))
    qtbot.waitUntil(lambda: session.stability_known, timeout=60000)  # the Block panel's sentences
    settle()
    tabs = tab_positions(window)
    assert {"Block", "LP inspector"} <= set(tabs)
    final = [block.id for block in session.result.final_blocks()]
    picks = final if len(final) <= 1500 else final[:: len(final) // 1500]
    longest = ""
    for number, block in enumerate(picks):
        session.select(block=block)
        if number % 25 == 0 or block == picks[-1]:
            settle()
            assert_fits(window)
            assert tab_positions(window) == tabs, f"picking block {block} moved the tabs"
            assert_labels_fit(window.block_info)
        longest = max(longest, window.block_info.values["stability"].text(), key=len)
    settle()
    assert_fits(window)
    window.inspector_dock.raise_()
    settle()
    assert tab_positions(window) == tabs
    assert on_screen(window, window.inspector.text)
    assert longest, "no block showed its stability"


@pytest.mark.parametrize("sample", ["planar-slide-2d", "kim-tunnel-2d"])
def test_blocks_picked_by_clicks_show_their_whole_stability_within_the_panel(projector, qtbot, sample):
    window = projector(sample)
    session, view = window.session, window.section_view
    window.view_bar.colour_by.setCurrentIndex(window.view_bar.colour_by.findData("stability"))
    qtbot.waitUntil(lambda: session.stability_known, timeout=60000)
    tabs = tab_positions(window)
    analysis = session.stability()
    blocks = sorted(analysis.classes(), key=lambda b: -len(analysis.body_of(b).stability_class))[:6]
    for block in blocks:
        centre = session.result.blocks[block].chebyshev_centre
        qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=view.screen_point(*centre).toPoint())
        settle()
        assert session.selection.block == block
        assert_fits(window)
        assert tab_positions(window) == tabs
        values = window.block_info.values
        for term in ("stability", "factor of safety"):
            assert on_screen(window, values[term])
        assert_labels_fit(window.block_info)


def _camera(window) -> tuple:
    camera = window.block_view.plotter.camera
    return tuple(np.round(camera.position, 6)) + tuple(np.round(camera.up, 6))


def test_every_3d_view_control_is_on_screen_at_1024_and_works(projector, qtbot):
    window = projector("tunnel-roof-3d")
    bar, options = window.view_bar, window.options
    controls = [bar.colour_by, bar.joints, bar.explode, *bar.views.values(), bar.clip, bar.clip_at]
    for control in controls:
        assert on_screen(window, control), f"{control} is not on the 1024-pixel screen"
    qtbot.mouseClick(bar.joints, Qt.MouseButton.LeftButton)
    assert options.show_joints
    bar.colour_by.setFocus()
    qtbot.keyClick(bar.colour_by, Qt.Key.Key_Down)
    assert options.colour_by == "cluster"
    for slider, option in ((bar.explode, "explode"), (bar.clip_at, "clip_at")):
        before = getattr(options, option)
        qtbot.mouseClick(
            slider, Qt.MouseButton.LeftButton, pos=QPoint(slider.width() - 3, slider.height() // 2)
        )
        assert getattr(options, option) > before, option
    bar.clip.setFocus()
    qtbot.keyClick(bar.clip, Qt.Key.Key_Down)
    assert options.clip_axis == "north"
    seen = set()
    for name in ("plan", "north", "east", "iso"):
        qtbot.mouseClick(bar.views[name], Qt.MouseButton.LeftButton)
        seen.add(_camera(window))
        assert_fits(window)
    assert len(seen) == 4, "each standard view puts the camera somewhere else"
    window.block_view.view_north()
    assert _camera(window) in seen  # the tunnel lesson's Look N is the button's camera


def test_the_2d_fit_button_is_on_screen_at_1024_and_fits_the_section(projector, qtbot):
    window = projector("kim-2d")
    view, fit = window.section_view, window.view_bar.fit
    assert on_screen(window, fit) and on_screen(window, window.view_bar.colour_by)
    whole = view.screen_point(0.0, 0.0)
    middle = QPoint(view.width() // 3, view.height() // 3)
    wheel = QWheelEvent(
        middle,
        view.mapToGlobal(middle),
        QPoint(),
        QPoint(0, 360),
        Qt.MouseButton.NoButton,
        Qt.KeyboardModifier.NoModifier,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(view, wheel)  # zoomed in about the cursor
    assert view.screen_point(0.0, 0.0) != whole
    qtbot.mouseClick(fit, Qt.MouseButton.LeftButton)
    assert view.screen_point(0.0, 0.0) == whole


def test_the_slicing_toolbar_shows_max_aspect_and_sequence_at_1024(projector, qtbot):
    window = projector("classroom-2d")
    bar, session = window.mode_bar, window.session
    for control in (bar.min_size, bar.aspect_on, bar.max_aspect, bar.sequence):
        assert on_screen(window, control), control
    for action in bar.mode_actions.values():
        assert on_screen(window, bar.widgetForAction(action))
    qtbot.mouseClick(bar.aspect_on, Qt.MouseButton.LeftButton)
    assert session.project.settings.max_aspect == 10.0
    for control in (
        window.file_bar.widgetForAction(window.files.open),
        window.file_bar.widgetForAction(window.undo_action),
    ):
        assert on_screen(window, control)


def test_the_step_bar_buttons_stay_put_whatever_the_step_says(projector, qtbot):
    window = projector("kim-2d")
    bar = window.step_bar
    buttons = (bar.first, bar.back, bar.play, bar.forward, bar.last, bar.jumps)

    def places() -> list[QPoint]:
        return [button.mapToGlobal(QPoint(0, 0)) for button in buttons]

    qtbot.mouseClick(bar.first, Qt.MouseButton.LeftButton)
    settle()
    start = places()
    captions, cut = set(), 0
    for _ in range(window.session.result.last_step):
        qtbot.mouseClick(bar.forward, Qt.MouseButton.LeftButton)
        settle()
        assert places() == start, f"the buttons moved at step {window.session.step}"
        captions.add(bar.caption.text())
        cut += bar.caption.cut or bar.explanation.cut
        assert_labels_fit(bar)
        assert_fits(window)
    assert len(captions) > 10
    window.player.jump("refusal")  # non-persistent Kim refuses none: a note says so
    settle()
    assert bar.note.isVisible() and bar.note.text() == "No step refuses a cut."
    assert places() == start
    assert_labels_fit(bar)


def test_compare_modes_fits_a_projector_and_starts_with_the_windows_colours(projector, qtbot):
    window = projector("kim-tunnel-2d")
    window.view_bar.colour_by.setCurrentIndex(window.view_bar.colour_by.findData("stability"))
    window.compare_action.trigger()
    comparison = window.comparison
    qtbot.waitUntil(lambda: comparison.step_bar is not None, timeout=120000)
    free = comparison.screen().availableGeometry()
    assert comparison.width() <= free.width() and comparison.height() <= free.height()
    assert comparison.options.colour_by == "stability"
    assert comparison.view_bar.colour_by.currentData() == "stability"
    comparison.resize(*PROJECTOR)  # the three side by side, as in Fig. 23
    qtbot.waitUntil(lambda: all(c.session.stability_known for c in comparison.columns), timeout=60000)
    settle()
    assert (comparison.width(), comparison.height()) == PROJECTOR
    hint = comparison.minimumSizeHint()
    assert hint.width() <= PROJECTOR[0] and hint.height() <= PROJECTOR[1]
    assert not comparison.tabs.isVisible()
    for column in comparison.columns:
        for part in (column.title, column.key_blocks, column.view, column.status):
            assert on_screen(comparison, part), part
        assert not column.title.cut, column.title.text()  # the block count is read whole
        assert_labels_fit(column)
    assert on_screen(comparison, comparison.step_bar.forward)
    comparison.resize(800, 600)  # narrower: one column at a time, under tabs
    settle()
    assert comparison.tabs.isVisible() and comparison.width() == 800
    for index, column in enumerate(comparison.columns):
        tab = comparison.tabs.tabRect(index).center()
        qtbot.mouseClick(comparison.tabs, Qt.MouseButton.LeftButton, pos=tab)
        settle()
        assert [c.isVisible() for c in comparison.columns] == [c is column for c in comparison.columns]
        assert on_screen(comparison, column.view) and on_screen(comparison, column.status)
        assert comparison.tabs.tabText(index) == column.title.text()
        assert_labels_fit(column)
    qtbot.mouseClick(comparison.step_bar.back, Qt.MouseButton.LeftButton)
    assert [c.session.step for c in comparison.columns] == [c.last_step - 1 for c in comparison.columns]


def test_a_refusal_in_the_status_bar_is_read_whole_at_1024(projector, qtbot):
    window = projector("hudson-limestone-3d")
    status, table = window.statusBar(), window.sets_panel.table
    editor, _ = open_cell_editor(qtbot, table, 1, window.sets_panel.model.column("dip"))
    editor.selectAll()
    qtbot.keyClicks(editor, "95")
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    settle()
    message = "Not changed: Row 2, Dip: 95 is not in [0, 90]"
    assert status.currentMessage() == message and status.shown == message
    assert not window.status.labels["blocks"].isVisible()  # the counts gave it their room
    qtbot.keyClick(editor, Qt.Key.Key_Escape)
    window.session.slicing_cancelled.emit()  # as the runner does when Esc stops a slice
    settle()
    whole = status.currentMessage()
    assert whole.startswith("Slicing cancelled")
    assert status.shown == whole or (status.shown.endswith("…") and status.toolTip() == whole)
    status.clearMessage()
    settle()
    assert window.status.labels["blocks"].isVisible()


def test_the_animation_progress_dialog_is_wide_enough_for_its_title_and_text(projector, qtbot, tmp_path):
    from rockslice_gui.app.exports import Animation

    window = projector("classroom-2d")
    exports = window.view_exports
    seen: list[tuple[int, int, int]] = []

    def look() -> None:
        progress = exports.progress
        if progress is not None and progress.isVisible() and not seen:
            label = progress.findChild(QLabel)
            title = progress.fontMetrics().horizontalAdvance(progress.windowTitle())
            seen.append(
                (progress.width(), title, label.width() - label.fontMetrics().horizontalAdvance(label.text()))
            )

    timer = QTimer()
    timer.timeout.connect(look)
    timer.start(5)
    try:
        assert exports.write_animation(Path(tmp_path / "steps.gif"), Animation(0, 2, 2, 10, 640, 400))
    finally:
        timer.stop()
    assert seen
    width, title, spare = seen[0]
    assert width >= title + 150 and spare >= 0


def test_the_stereonet_s_caption_cut_beside_a_small_net_is_whole_in_its_tooltip(projector, qtbot):
    window = projector("hudson-limestone-3d")
    net = window.stereonet.net
    net.grab()  # painted: the captions placed
    rows = net.corner_rows["bottom-left"]
    whole = ["Equal-area (Schmidt)", "lower hemisphere", "dashed: 95 % Fisher cone"]
    assert len(rows) == len(whole)
    assert all(row == line or line.startswith(row.rstrip("…")) for row, line in zip(rows, whole, strict=True))
    if rows != whole:  # at 1024 the net leaves its corner too little room for every word
        assert net.toolTip().splitlines() == whole
    window.resize(1600, 1000)
    window.stereonet_dock.setMinimumWidth(520)
    settle()
    net.grab()
    assert net.corner_rows["bottom-left"] == whole and net.toolTip() == ""  # room: whole, no tooltip
