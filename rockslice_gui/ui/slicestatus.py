"""The status bar's account of the slicing: blocks, joints, clusters, removed, LP solves, time,
warnings (click for the list), and while a slice runs a progress bar with Cancel.

Progress is the engine's (``core.progress``): joint k of n and the blocks so far, then the final
pass (Eq. 17, 18, 8) and the blocks' geometry for display. A run stopped by ``max_blocks`` says so.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QProgressBar,
    QPushButton,
    QStatusBar,
    QVBoxLayout,
    QWidget,
)

from ..bundled import explain
from ..core.progress import Progress

__all__ = ["SliceStatus"]

_PHASES = {
    "final": "measuring the final blocks (Eq. 17, 18, 8)",
    "geometry": "computing the blocks' vertices",
}


class SliceStatus(QWidget):
    """Lives in the status bar; see the module docstring."""

    def __init__(self, session, status_bar: QStatusBar, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.status_bar = status_bar
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        self.labels: dict[str, QLabel] = {}
        for key, term in (
            ("blocks", "block"),
            ("joints", "joint"),
            ("clusters", "cluster"),
            ("removed", "excavation"),
            ("lp", "lp solves"),
            ("time", ""),
        ):
            label = QLabel()
            label.setToolTip(explain(term))
            row.addWidget(label)
            self.labels[key] = label
        self.warnings = QPushButton()
        self.warnings.setObjectName("warnings")
        self.warnings.setFlat(True)
        self.warnings.setToolTip(explain("warnings"))
        self.warnings.clicked.connect(self.show_warnings)
        row.addWidget(self.warnings)
        self.progress = QProgressBar()
        self.progress.setMaximumWidth(260)
        self.progress.setTextVisible(True)
        self.cancel = QPushButton("Cancel")
        self.cancel.setToolTip("Stop slicing; the previous result stays on screen (Esc)")
        self.cancel.clicked.connect(session.cancel)
        row.addWidget(self.progress)
        row.addWidget(self.cancel)
        self._running(False)
        session.slicing_started.connect(lambda: self._running(True))
        session.slicing_progress.connect(self._progress)
        session.outcome_changed.connect(self._finished)
        session.slicing_cancelled.connect(self._cancelled)
        session.slicing_failed.connect(self._failed)
        self._finished()

    def _running(self, running: bool) -> None:
        self.progress.setVisible(running)
        self.cancel.setVisible(running)
        if running:
            self.progress.setRange(0, 0)  # busy until the first report
            self.progress.setFormat("slicing…")

    def _progress(self, progress: Progress) -> None:
        if progress.phase == "joints":
            self.progress.setRange(0, max(1, progress.total))
            self.progress.setValue(progress.step)
            self.progress.setFormat(f"joint {progress.step} of {progress.total}: {progress.blocks:,} blocks")
        else:
            self.progress.setRange(0, 0)
            self.progress.setFormat(
                f"{_PHASES.get(progress.phase, progress.phase)}: {progress.blocks:,} blocks"
            )

    def _finished(self) -> None:
        session = self.session
        self._running(session.busy)
        result = session.result
        project = session.project
        if result is None:
            for label in self.labels.values():
                label.setText("")
            self.labels["blocks"].setText("slicing…")
            self.warnings.setText("")
            return
        final = result.final_blocks()
        self.labels["blocks"].setText(f"{len(final):,} blocks")
        self.labels["joints"].setText(f"{len(result.joints):,} joints")
        self.labels["clusters"].setText(f"{result.cluster_count} clusters")
        self.labels["removed"].setText(f"{result.removed_count} removed")
        self.labels["lp"].setText(f"{result.lp_solves:,} LP solves")
        self.labels["time"].setText(f"{result.seconds:.2f} s")
        warnings = result.warnings
        self.warnings.setText(f"⚠ {len(warnings)} warnings" if warnings else "0 warnings")
        self.warnings.setProperty("warned", bool(warnings))
        self.warnings.style().unpolish(self.warnings)
        self.warnings.style().polish(self.warnings)
        if result.stopped:
            self.status_bar.showMessage(f"Slicing stopped: {result.stopped}")
        elif session.outcome is not None and session.outcome.run.kept:
            kept = session.outcome.run.kept
            self.status_bar.showMessage(
                f"Re-sliced from step {kept + 1} of {len(result.joints)} ({project.title})", 4000
            )

    def _cancelled(self) -> None:
        self._running(False)
        self.status_bar.showMessage(
            "Slicing cancelled: the view shows the previous result. "
            "Re-slice (F5) to slice the project as it is now, or undo (Ctrl+Z) the last change."
        )

    def _failed(self, message: str) -> None:
        self._running(False)
        self.status_bar.showMessage(f"Slicing failed: {message}")

    def show_warnings(self) -> None:
        """The step log's warnings, one per line (LPs that did not end optimal, a stop)."""
        result = self.session.result
        dialog = QDialog(self)
        dialog.setWindowTitle("Warnings")
        layout = QVBoxLayout(dialog)
        layout.addWidget(QLabel(explain("warnings")))
        items = QListWidget()
        items.addItems(list(result.warnings) if result is not None and result.warnings else ["No warnings."])
        layout.addWidget(items)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(dialog.reject)
        layout.addWidget(buttons)
        dialog.resize(640, 320)
        dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        dialog.open()
        self.warnings_dialog = dialog
