"""A lecture, scripted, with the stall watchdog on (issue 24; run by hand, never in the tests):

    xvfb-run -a -s "-screen 0 1024x768x24" .venv/bin/python benchmarks/lecture.py [--only table3]

The window is maximised on the 1024x768 screen of a projector. The lecture is the README's
"Ten minutes in class" and "Which blocks can fall" (the same steps ``tests/lecture_steps.py``
gives the tests), then on the Table 3 sample: the window's start, a dip typed into the sets
table, a pole dragged across the stereonet, undo and redo, Add joint and Remove joint, Ctrl+1
(persistent, to 100,000 blocks), Ctrl+2, Ctrl+3, Save As and reopening the saved file.

Prints every pause of the GUI thread over 50 ms (``app/stalls.py``) with the action it happened
in, then for each action its longest pause, and the widest the window was after any action
(against the screen's width), with the load average at the start and the end: the other
processes on a shared machine lengthen every pause.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import test_classroom_script
import test_stability_window
from PySide6.QtCore import QCoreApplication, QSettings, Qt, QTimer
from PySide6.QtWidgets import QApplication, QFileDialog
from pytestqt.qt_compat import qt_api
from pytestqt.qtbot import QtBot

from rockslice_gui.app.main import application, wait_for_first_paint
from rockslice_gui.app.mainwindow import MainWindow
from rockslice_gui.app.session import Session
from rockslice_gui.app.stalls import StallWatch
from rockslice_gui.bundled import bundled_folder
from rockslice_gui.core.editing.document import ProjectDocument

from helpers import drag_pole, wait_for_result
from lecture_steps import activate, edit_cell, open_window_on, press

_LONG = 180_000  # ms: Ctrl+1 slices to 100,000 blocks


def _load() -> str:
    with open("/proc/loadavg", encoding="ascii") as average:
        return average.read().split()[0]


_STABILITY = test_stability_window
_LESSONS = (  # the README's lessons, as the tests drive them (their checks run on too)
    ("Ten minutes in class", test_classroom_script.test_ten_minutes_in_class),
    ("Which blocks can fall: colour", _STABILITY.test_colour_by_stability_paints_the_key_block_red_and_the_locked_rock_grey),  # noqa: E501
    ("Which blocks can fall: pick", _STABILITY.test_the_picked_key_block_shows_its_mode_its_fs_written_out_and_an_arrow),  # noqa: E501
    ("Which blocks can fall: release", _STABILITY.test_release_slides_the_key_block_out_along_its_direction_and_back),  # noqa: E501
)


class Lecture:
    """Runs actions one by one, noting each one's stalls; the widest any window was, every 100 ms."""

    def __init__(self, qtbot: QtBot, watch: StallWatch) -> None:
        self.qtbot, self.watch = qtbot, watch
        self.rows: list[tuple[str, list[float], float, int]] = []
        self.widest = 0
        self._widest_now = 0  # during the action under way
        self._measure = QTimer()
        self._measure.timeout.connect(self._widths)
        self._measure.start(100)

    def _widths(self) -> None:
        for widget in QApplication.topLevelWidgets():
            if isinstance(widget, MainWindow) and widget.isVisible():
                self._widest_now = max(self._widest_now, widget.frameGeometry().width())
                self.widest = max(self.widest, self._widest_now)

    def __call__(self, name: str, action: Callable[[], None]) -> None:
        seen = len(self.watch.stalls)
        self._widest_now = 0
        began = time.perf_counter()
        action()
        self.qtbot.wait(150)  # a stall at the very end is reported when the beat resumes
        seconds = time.perf_counter() - began
        stalls = self.watch.stalls[seen:]
        for stall in stalls:
            print(f"  {name}: {stall}", flush=True)
        self._widths()
        self.rows.append((name, [stall.seconds for stall in stalls], seconds, self._widest_now))

    def lesson(self, name: str, test: Callable[..., None]) -> None:
        """A lesson as its test drives it, on maximised windows closed after it."""
        windows: list[MainWindow] = []

        def open_window(project, size=None, wait=True) -> MainWindow:
            windows.append(open_window_on(self.qtbot, project, None, wait))
            return windows[-1]

        try:
            self(name, lambda: test(open_window, self.qtbot))
        finally:
            for window in windows:
                window.close_discarding()


def _table3(lecture: Lecture, qtbot: QtBot, window: MainWindow, folder: Path) -> None:
    session = window.session
    sets = window.sets_panel

    def done(timeout: int = 60000) -> None:
        wait_for_result(qtbot, window, timeout)

    def dip() -> None:
        edit_cell(qtbot, sets.table, 0, sets.model.column("dip"), "12")
        done()

    def drag() -> None:
        drag_pole(qtbot, window.stereonet.net, (80, 112), (62, 140), moves=40, pause=15)
        done()

    def key(key, modifier=Qt.KeyboardModifier.ControlModifier, timeout: int = 60000) -> Callable[[], None]:
        def run() -> None:
            press(qtbot, window, key, modifier, widget=window.views.currentWidget())
            done(timeout)

        return run

    def add() -> None:
        qtbot.mouseClick(window.joints_panel.add, Qt.MouseButton.LeftButton)
        done()

    def remove() -> None:
        session.select(joint=session.project.explicit_count - 1)
        qtbot.mouseClick(window.joints_panel.remove, Qt.MouseButton.LeftButton)
        done()

    saved = folder / "table3-lecture.rockslice.json"

    def save_as() -> None:
        QFileDialog.getSaveFileName = lambda *a, **k: (str(saved), "")
        window.files.save_as.trigger()

    def reopen() -> None:
        window.files.open_path(saved, confirmed=True)
        done()

    lecture("dip edit", dip)
    lecture("pole drag", drag)
    lecture("undo", key(Qt.Key.Key_Z))
    shift = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier
    lecture("redo", key(Qt.Key.Key_Z, shift))
    lecture("Add joint", add)
    lecture("Remove joint", remove)
    lecture("Ctrl+1 (100,000 blocks)", key(Qt.Key.Key_1, timeout=_LONG))
    lecture("Ctrl+2", key(Qt.Key.Key_2))
    lecture("Ctrl+3", key(Qt.Key.Key_3))
    lecture("Save As", save_as)
    lecture("reopen", reopen)
    assert session.document.path == saved and len(session.result.final_blocks()) > 0


def _start(lecture: Lecture, qtbot: QtBot, sample: str) -> MainWindow:
    """The window on ``sample``, maximised, up to its first picture of the blocks."""
    document = ProjectDocument.open(bundled_folder("samples") / f"{sample}.rockslice.json", read_only=True)
    window = MainWindow(Session(document))

    def start() -> None:
        window.setGeometry(window.screen().availableGeometry())  # Xvfb has no window manager to maximise it
        window.showMaximized()
        wait_for_first_paint(window)
        window.session.reslice()
        wait_for_result(qtbot, window)
        if window.session.project.dimension == 3:
            qtbot.waitUntil(lambda: window.block_view is not None, timeout=30000)
        activate(qtbot, window)

    lecture(f"start on {sample}", start)
    return window


def _report(lecture: Lecture, screen_width: int, load: str) -> None:
    print(f"\n{'action':<32} {'pauses > 50 ms':>14} {'longest ms':>11} {'action s':>9} {'widest px':>9}")
    for name, pauses, seconds, widest in lecture.rows:
        longest = f"{max(pauses) * 1000:.0f}" if pauses else "–"
        print(f"{name:<32} {len(pauses):>14} {longest:>11} {seconds:>9.2f} {widest:>9}")
    every = [p for _, pauses, _, _ in lecture.rows for p in pauses]
    longest = max(every, default=0.0)
    print(
        f"\n{len(every)} pauses over 50 ms, {sum(p > 0.25 for p in every)} over 250 ms; "
        f"longest {longest * 1000:.0f} ms; widest window {lecture.widest} px on a {screen_width} px "
        f"screen; load average {load} at the start, {_load()} at the end"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=("table3",), help="only the Table 3 part")
    args = parser.parse_args()
    load = _load()
    private = tempfile.mkdtemp(prefix="rockslice-lecture-")  # the window's settings and logs, not the user's
    os.environ["ROCKSLICE_DATA_DIR"] = private
    QCoreApplication.setOrganizationName("rockslice-lecture")
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, private)
    app = application()
    screen = app.primaryScreen().geometry()
    print(f"screen {screen.width()}x{screen.height()}, load average {load}")
    qt_api.set_qt_api("pyside6")  # what pytest-qt does before its first test
    qtbot = QtBot(None)
    watch = StallWatch(app, stream=None)
    lecture = Lecture(qtbot, watch)
    if args.only != "table3":
        for name, test in _LESSONS:
            lecture.lesson(name, test)
    with tempfile.TemporaryDirectory() as folder:
        window = _start(lecture, qtbot, "table3-box")
        _table3(lecture, qtbot, window, Path(folder))
        window.close_discarding()
    watch.stop()
    _report(lecture, screen.width(), load)


if __name__ == "__main__":
    main()
