"""How long the window's cold start takes, as the user sees it (issue 16): ``rockslice-gui
--report-startup`` prints, on standard error, the seconds from the process's launch to the
window's first paint and to its first picture of the project's blocks.

The launch is the process's start time as the kernel records it (``/proc/self/stat``), so the
interpreter's own start counts; where there is no ``/proc``, the time this module was imported.
"""

from __future__ import annotations

import os
import sys
import time
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, QTimer

if TYPE_CHECKING:
    from .mainwindow import MainWindow

__all__ = ["StartupReport", "seconds_since_launch"]

_IMPORTED = time.time()


def _launched() -> float:
    """The epoch seconds the process started at (from ``/proc``; else when this module loaded)."""
    try:
        with open("/proc/self/stat", encoding="ascii") as stat:
            started_ticks = int(stat.read().rpartition(")")[2].split()[19])  # field 22: starttime
        with open("/proc/uptime", encoding="ascii") as uptime:
            since_boot = float(uptime.read().split()[0])
    except (OSError, ValueError, IndexError):
        return _IMPORTED
    return time.time() - since_boot + started_ticks / os.sysconf("SC_CLK_TCK")


_LAUNCHED = _launched()


def seconds_since_launch() -> float:
    """Wall seconds since the process was launched."""
    return time.time() - _LAUNCHED


class StartupReport(QObject):
    """Prints ``startup: first paint 1.23 s after launch`` when ``window`` first paints, and
    ``startup: first picture 2.34 s after launch`` when it first shows the blocks of a result
    (the 3-D view built and drawn, or the 2-D view drawn)."""

    def __init__(self, window: MainWindow) -> None:
        super().__init__(window)
        self.window = window
        self.pictured = False
        window.first_painted.connect(lambda: self._say("first paint"))
        window.session.outcome_changed.connect(self._maybe_pictured)
        window.block_view_ready.connect(self._maybe_pictured)

    def _maybe_pictured(self) -> None:
        window = self.window
        if self.pictured or window.session.outcome is None:
            return
        if window.session.project.dimension == 3 and window.block_view is None:
            return
        self.pictured = True
        QTimer.singleShot(0, self._pictured)  # after the slots that draw it

    def _pictured(self) -> None:
        flush = getattr(self.window.views.currentWidget(), "flush", None)
        if flush is not None:
            flush()  # a picture the view had still to draw is drawn now
        self._say("first picture")

    @staticmethod
    def _say(what: str) -> None:
        print(f"startup: {what} {seconds_since_launch():.2f} s after launch", file=sys.stderr, flush=True)
