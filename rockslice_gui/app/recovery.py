"""Unsaved changes survive a crash: a recovery copy written when the user pauses, offered back.

``Autosave`` watches one session: a few seconds after the last edit (``IDLE_MS``), if the project
has unsaved changes, it writes the document to a recovery file in the data folder
(``userdirs.data_folder``), atomically; saving, opening another project or closing the window
normally deletes it. A window that dies (a crash, a kill, a power cut) leaves it behind, and the
next start finds it (``leftovers``: recovery files of processes no longer running) and offers to
restore it.

A recovery file is ``{"format": "rockslice-recovery", "version": 1, "path": ..., "source": ...,
"written": "2026-12-15T20:31:05", "tree": {the project document}}``.
"""

from __future__ import annotations

import datetime
import os
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, QTimer
from PySide6.QtWidgets import QMessageBox

from ..core.files.jsonfile import read_json, write_json_atomic
from ..core.validation.errors import InputError
from ..userdirs import data_folder

__all__ = ["IDLE_MS", "Autosave", "Leftover", "leftovers", "offer_leftovers"]

IDLE_MS = 3000
"""How long after the last edit the recovery copy is written."""

FORMAT = "rockslice-recovery"
_PREFIX = "recovery-"


def _alive(pid: int) -> bool:
    """Whether a process with this id still runs (then its recovery file is its own business)."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@dataclass(frozen=True)
class Leftover:
    """A recovery file a window that did not close cleanly left behind."""

    file: Path
    path: str | None
    source: str
    written: str
    tree: dict[str, Any]

    def discard(self) -> None:
        self.file.unlink(missing_ok=True)


def leftovers(folder: Path | None = None) -> list[Leftover]:
    """The recovery files of windows no longer running, newest first (unreadable ones dropped)."""
    folder = data_folder() if folder is None else folder
    found = []
    for file in folder.glob(f"{_PREFIX}*.json"):
        try:
            pid = int(file.stem.removeprefix(_PREFIX).split("-")[0])
        except ValueError:
            continue
        if _alive(pid):
            continue
        try:
            data = read_json(file, what="a recovery file")  # the loader's checks: it cannot hurt either
            if (
                not isinstance(data, dict)
                or data.get("format") != FORMAT
                or not isinstance(data.get("tree"), dict)
            ):
                raise ValueError("not a recovery file")
            found.append(
                Leftover(
                    file,
                    data.get("path"),
                    str(data.get("source", "")),
                    str(data.get("written", "")),
                    data["tree"],
                )
            )
        except (InputError, OSError, ValueError):
            file.unlink(missing_ok=True)  # half a file from a crash mid-write cannot be restored
    return sorted(found, key=lambda leftover: leftover.written, reverse=True)


class Autosave(QObject):
    """Keeps the recovery copy of ``session``'s unsaved changes (see the module docstring)."""

    def __init__(self, session, folder: Path | None = None, idle_ms: int = IDLE_MS) -> None:
        super().__init__(session)
        self.session = session
        folder = data_folder() if folder is None else folder
        self.file = folder / f"{_PREFIX}{os.getpid()}-{uuid.uuid4().hex[:8]}.json"
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(idle_ms)
        self._timer.timeout.connect(self.write)
        session.project_changed.connect(self._timer.start)
        session.modified_changed.connect(lambda modified: None if modified else self.discard())
        session.document_replaced.connect(self._replaced)

    def write(self) -> None:
        """Write the recovery copy now (if there is anything unsaved)."""
        document = self.session.document
        if not document.modified:
            self.discard()
            return
        record = {
            "format": FORMAT,
            "version": 1,
            "path": None if document.path is None else str(document.path),
            "source": document.source,
            "written": datetime.datetime.now().isoformat(timespec="seconds"),
            "tree": document.tree,
        }
        try:
            write_json_atomic(self.file, record)
        except (OSError, ValueError):
            pass  # no room for a recovery copy must not disturb the lecture; the log says nothing new

    def discard(self) -> None:
        """Delete the recovery copy (the changes were saved, or deliberately dropped)."""
        self._timer.stop()
        self.file.unlink(missing_ok=True)

    def _replaced(self) -> None:
        if not self.session.document.modified:
            self.discard()


def offer_leftovers(window, folder: Path | None = None) -> bool:
    """At start: offer to restore the unsaved changes a window that died left behind (the newest
    one; older ones are offered the next time). True if a project was restored."""
    from ..core.editing.document import ProjectDocument

    found = leftovers(folder)
    if not found:
        return False
    leftover = found[0]
    answer = QMessageBox.question(
        window,
        "Restore unsaved changes?",
        f"The window closed unexpectedly on {leftover.written.replace('T', ' at ')} with unsaved changes "
        f"to {leftover.source}. Restore them?",
        QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
        QMessageBox.StandardButton.Yes,
    )
    if answer != QMessageBox.StandardButton.Yes:
        leftover.discard()
        return False
    try:
        document = ProjectDocument.restored(leftover.tree, leftover.path)
    except InputError as error:
        QMessageBox.warning(window, "Cannot restore", str(error))
        leftover.discard()
        return False
    window.session.replace_document(document)
    leftover.discard()
    window.autosave.write()  # the restored changes are unsaved again: keep them safe at once
    return True
