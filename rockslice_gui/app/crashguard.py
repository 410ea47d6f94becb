"""A window that never dies of a bug: every uncaught exception is logged, shown, and survived.

``install(parent)`` replaces ``sys.excepthook`` (PySide6 hands an exception raised in a slot or a
virtual override to it, and goes on) and ``threading.excepthook``, and installs a Qt message
handler, so that nothing aborts the process and nothing is lost: each problem is appended to
``rockslice.log`` in the user's data folder (``userdirs.data_folder``) with its traceback, and an
exception is shown in a dialog with its message and a "Copy details" button. The lecture goes on.
"""

from __future__ import annotations

import datetime
import sys
import threading
import traceback
from types import TracebackType

from PySide6.QtCore import QMessageLogContext, QtMsgType, qInstallMessageHandler
from PySide6.QtWidgets import QApplication, QMessageBox, QWidget

from ..userdirs import data_folder

__all__ = ["CrashGuard", "install"]

LOG_NAME = "rockslice.log"
_QUIET_QT = ("QStandardPaths:", "propagateSizeHints")  # harmless Qt chatter, not worth a log line


class CrashGuard:
    """Catches what nothing else caught; see the module docstring. ``shown`` counts the dialogs."""

    def __init__(self, parent: QWidget | None = None) -> None:
        self.parent = parent
        self.log = data_folder() / LOG_NAME
        self.shown = 0
        self.last_details = ""
        self._previous = (sys.excepthook, threading.excepthook)
        self._dialog: QMessageBox | None = None

    def install(self) -> CrashGuard:
        sys.excepthook = self.handle
        threading.excepthook = self._thread_exception
        qInstallMessageHandler(self._qt_message)
        return self

    def uninstall(self) -> None:
        sys.excepthook, threading.excepthook = self._previous
        qInstallMessageHandler(None)

    # ---- what it catches -------------------------------------------------------------------------
    def handle(self, kind: type[BaseException], error: BaseException, trace: TracebackType | None) -> None:
        """An uncaught exception: log it, show it, carry on (a KeyboardInterrupt still quits)."""
        if issubclass(kind, KeyboardInterrupt):
            self._previous[0](kind, error, trace)
            return
        details = "".join(traceback.format_exception(kind, error, trace))
        self._write(f"uncaught {kind.__name__}: {error}", details)
        self._show(f"{kind.__name__}: {error}", details)

    def _thread_exception(self, arguments: threading.ExceptHookArgs) -> None:
        details = "".join(
            traceback.format_exception(arguments.exc_type, arguments.exc_value, arguments.exc_traceback)
        )
        name = arguments.thread.name if arguments.thread is not None else "?"
        self._write(f"uncaught in thread {name}: {arguments.exc_value}", details)

    def _qt_message(self, kind: QtMsgType, context: QMessageLogContext, message: str) -> None:
        if kind == QtMsgType.QtDebugMsg or message.startswith(_QUIET_QT):
            return
        level = {QtMsgType.QtWarningMsg: "Qt warning", QtMsgType.QtCriticalMsg: "Qt critical"}.get(kind, "Qt")
        self._write(f"{level}: {message}", "")

    # ---- what it does ----------------------------------------------------------------------------
    def _write(self, headline: str, details: str) -> None:
        stamp = datetime.datetime.now().isoformat(timespec="seconds")
        try:
            with self.log.open("a", encoding="utf-8") as handle:
                handle.write(f"{stamp} {headline}\n{details}")
        except OSError:
            pass  # a full disk must not turn a shown error into a crash
        print(f"rockslice: {headline}", file=sys.stderr)

    def _show(self, message: str, details: str) -> None:
        self.shown += 1
        self.last_details = details
        if QApplication.instance() is None:
            return
        dialog = QMessageBox(self.parent)
        dialog.setIcon(QMessageBox.Icon.Warning)
        dialog.setWindowTitle("Something went wrong")
        dialog.setText(
            f"{message}\n\nThe window goes on; your project is as it was. The details are in {self.log}."
        )
        dialog.setDetailedText(details)
        copy = dialog.addButton("Copy details", QMessageBox.ButtonRole.ActionRole)
        copy.clicked.connect(lambda: QApplication.clipboard().setText(details))
        dialog.addButton(QMessageBox.StandardButton.Close)
        dialog.setModal(False)
        dialog.open()
        self._dialog = dialog

    @property
    def dialog(self) -> QMessageBox | None:
        """The last dialog shown (for tests)."""
        return self._dialog


def install(parent: QWidget | None = None) -> CrashGuard:
    """Guard the running application (``main`` does this for the window)."""
    return CrashGuard(parent).install()
