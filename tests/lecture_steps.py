"""What a lecturer does in the window, as a user does it (menus, keys, clicks, cell edits):
shared by the tests that check the README's lessons (tests/test_classroom*.py, test_window.py)
and by ``benchmarks/lecture.py``, which times the same lessons."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractSpinBox

from helpers import SAMPLES, wait_for_result


def open_window_on(qtbot, project: str | Path, size: tuple[int, int] | None = (1400, 900), wait: bool = True):
    """A shown window on ``project`` (a sample's name, or a path), sliced once ``wait`` says so,
    its 3-D view built; ``size`` ``None``: maximised on its screen (a projector's, say)."""
    from rockslice_gui.app.mainwindow import MainWindow
    from rockslice_gui.app.session import Session
    from rockslice_gui.core.editing.document import ProjectDocument

    path = Path(project)
    if not path.exists():
        path = SAMPLES / f"{project}.rockslice.json"
    window = MainWindow(Session(ProjectDocument.open(path)))
    if size is None:
        window.setGeometry(window.screen().availableGeometry())  # Xvfb has no window manager to do it
        window.showMaximized()
    else:
        window.resize(*size)
        window.show()
    qtbot.waitExposed(window)
    window.session.reslice()
    if wait:
        wait_for_result(qtbot, window)
        if window.session.project.dimension == 3:  # built once a worker has imported VTK
            qtbot.waitUntil(lambda: window.block_view is not None, timeout=30000)
    return window


def activate(qtbot, window) -> None:
    window.activateWindow()  # shortcuts fire in the active window
    qtbot.waitUntil(window.isActiveWindow)


def menu_action(window, *path: str):
    """The action at a menu path of the menu bar, by the texts shown (without the & marks)."""
    actions = window.menuBar().actions()
    for name in path:
        action = next(a for a in actions if a.text().replace("&", "") == name)
        actions = action.menu().actions() if action.menu() is not None else []
    return action


def open_sample(qtbot, window, title: str) -> None:
    """File ▸ Samples ▸ the sample whose title starts with ``title``; wait for its slicing."""
    samples = menu_action(window, "File", "Samples").menu()
    next(a for a in samples.actions() if a.text().startswith(title)).trigger()
    wait_for_result(qtbot, window)


def click_section(qtbot, window, x: float, y: float) -> None:
    """Click the 2-D view at the point (x, y) of the section."""
    view = window.section_view
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=view.screen_point(x, y).toPoint())


def press(qtbot, window, key, modifier=Qt.KeyboardModifier.NoModifier, widget=None) -> None:
    """A key pressed in the window's view (the 2-D view unless ``widget`` says another)."""
    activate(qtbot, window)
    widget = widget or window.section_view
    widget.setFocus()
    qtbot.keyClick(widget, key, modifier)


def click_mode(qtbot, window, mode: str) -> None:
    """A click on the slicing toolbar's mode button (``persistent``, ``non-persistent``, ``min-size``)."""
    bar = window.mode_bar
    qtbot.mouseClick(bar.widgetForAction(bar.mode_actions[mode]), Qt.MouseButton.LeftButton)


def open_cell_editor(qtbot, table, row: int, column: int):
    """Click, then double-click a cell, as a user does; its (one, visible) editor and the cell's rect."""
    index = table.model().index(row, column)
    table.scrollTo(index)
    rect = table.visualRect(index)
    qtbot.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    qtbot.mouseDClick(table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    editors = [w for w in table.viewport().findChildren(QAbstractSpinBox) if w.isVisible()]
    assert len(editors) == 1, "double-clicking the cell opened no editor"
    return editors[0], rect


def edit_cell(qtbot, table, row: int, column: int, text: str) -> None:
    """Double-click a cell, type into its editor and press Enter, as a user does."""
    editor, _ = open_cell_editor(qtbot, table, row, column)
    editor.selectAll()
    qtbot.keyClicks(editor, text)
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: not editor.isVisible())  # Qt commits and closes the editor queued
