"""The stall watchdog (issue 24): a pause of the GUI thread over 50 ms is reported with the
function that ran; a quiet event loop reports nothing."""

from __future__ import annotations

import io
import subprocess
import sys
import time

from PySide6.QtCore import QTimer

from rockslice_gui.app.stalls import StallWatch, wanted


def _sleeps_on_the_gui_thread() -> None:
    time.sleep(0.2)


def test_a_200_ms_sleep_is_reported_naming_the_function(qtbot):
    stream = io.StringIO()
    watch = StallWatch(stream=stream)
    qtbot.wait(100)
    QTimer.singleShot(0, _sleeps_on_the_gui_thread)
    qtbot.wait(300)
    watch.stop()
    assert len(watch.stalls) == 1
    stall = watch.stalls[0]
    assert 0.18 <= stall.seconds < 0.4
    assert stall.where == ""  # no frame of the package ran: the innermost frame of all says what did
    assert stall.inside.startswith("tests/test_stalls.py:")
    assert stall.inside.endswith(" _sleeps_on_the_gui_thread")
    line = stream.getvalue().strip()
    assert line.startswith("stall: ") and " ms in " in line and line.endswith("_sleeps_on_the_gui_thread")


def test_a_quiet_second_reports_nothing(qtbot):
    stream = io.StringIO()
    watch = StallWatch(stream=stream)
    qtbot.wait(1000)
    watch.stop()
    assert watch.stalls == [] and stream.getvalue() == ""


def test_the_flag_or_the_environment_asks_for_it(monkeypatch):
    monkeypatch.delenv("ROCKSLICE_REPORT_STALLS", raising=False)
    assert not wanted() and wanted(True)
    monkeypatch.setenv("ROCKSLICE_REPORT_STALLS", "1")
    assert wanted()
    monkeypatch.setenv("ROCKSLICE_REPORT_STALLS", "0")
    assert not wanted()


def test_help_lists_report_stalls():
    out = subprocess.run(
        [sys.executable, "-m", "rockslice_gui", "--help"], capture_output=True, text=True, check=True
    ).stdout
    assert "--report-stalls" in out and "50 ms" in out
