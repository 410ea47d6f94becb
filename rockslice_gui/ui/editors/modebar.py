"""The slicing toolbar: Persistent | Non-persistent | Minimum size, the minimum inscribed diameter,
an optional maximum aspect ratio and the sequence (sections 2.3, 2.5, 2.6).

Each control edits the project's ``settings`` (undoable, saved with the project) and so
re-slices; each follows the project when it changes otherwise (undo, another file).
"""

from __future__ import annotations

from PySide6.QtGui import QAction, QActionGroup, QIcon
from PySide6.QtWidgets import QCheckBox, QComboBox, QLabel, QToolBar, QWidget

from ...bundled import explain, resource
from ...core.editing import edits
from ...core.editing.commands import ABSENT
from ...core.slicing.sequence import SEQUENCES
from .fields import NumberEditor

__all__ = ["MODE_TITLES", "ModeBar"]

MODE_TITLES = {"persistent": "Persistent", "non-persistent": "Non-persistent", "min-size": "Minimum size"}


class ModeBar(QToolBar):
    """See the module docstring; ``mode_actions`` maps each mode to its checkable action."""

    def __init__(self, session, parent: QWidget | None = None) -> None:
        super().__init__("Slicing", parent)
        self.setObjectName("slicing")
        self.session = session
        self.group = QActionGroup(self)
        self.group.setExclusive(True)
        self.mode_actions: dict[str, QAction] = {}
        for key, (mode, title) in enumerate(MODE_TITLES.items(), start=1):
            action = QAction(QIcon(str(resource("icons", f"mode-{mode}.svg"))), title, self)
            action.setCheckable(True)
            action.setShortcut(f"Ctrl+{key}")
            action.setToolTip(f"{explain(mode)}<br><i>Ctrl+{key}</i>")
            action.triggered.connect(lambda _=False, m=mode: self._set("mode", m))
            self.group.addAction(action)
            self.addAction(action)
            self.mode_actions[mode] = action
        self.setToolButtonStyle(self.toolButtonStyle().ToolButtonTextBesideIcon)
        self.addSeparator()
        size_label = QLabel(" Min. diameter ")
        size_label.setToolTip(explain("min_size"))
        self.addWidget(size_label)
        self.min_size = NumberEditor(0.0, 1e6, " m", 3, 0.1)
        self.min_size.setToolTip(explain("min_size"))
        self.min_size.setMaximumWidth(96)  # the toolbar fits a 1024-pixel projector (issue 24)
        self.min_size.editingFinished.connect(lambda: self._set("min_size", self.min_size.number()))
        self.addWidget(self.min_size)
        self.aspect_on = QCheckBox(" Max. aspect ")
        self.aspect_on.setToolTip(explain("max_aspect"))
        self.aspect_on.toggled.connect(self._aspect_toggled)
        self.addWidget(self.aspect_on)
        self.max_aspect = NumberEditor(1.0, 1e6, "", 2, 1.0)
        self.max_aspect.setToolTip(explain("max_aspect"))
        self.max_aspect.setMaximumWidth(80)
        self.max_aspect.editingFinished.connect(self._aspect_edited)
        self.addWidget(self.max_aspect)
        self.addSeparator()
        sequence_label = QLabel(" Sequence ")
        sequence_label.setToolTip(explain("sequence"))
        self.addWidget(sequence_label)
        self.sequence = QComboBox()
        self.sequence.addItems(list(SEQUENCES))
        self.sequence.setToolTip(explain("sequence"))
        self.sequence.activated.connect(lambda _: self._set("sequence", self.sequence.currentText()))
        self.addWidget(self.sequence)
        session.project_changed.connect(self.follow)
        session.document_replaced.connect(self.follow)
        self.follow()

    def follow(self) -> None:
        """Show the project's settings (without editing anything)."""
        settings = self.session.project.settings
        self.mode_actions[settings.mode].setChecked(True)
        self.min_size.blockSignals(True)
        self.min_size.set_number(settings.min_size)
        self.min_size.setEnabled(settings.mode == "min-size")
        self.min_size.blockSignals(False)
        self.aspect_on.blockSignals(True)
        self.aspect_on.setChecked(settings.max_aspect is not None)
        self.aspect_on.blockSignals(False)
        self.max_aspect.blockSignals(True)
        self.max_aspect.set_number(settings.max_aspect if settings.max_aspect is not None else 10.0)
        self.max_aspect.setEnabled(settings.max_aspect is not None)
        self.max_aspect.blockSignals(False)
        self.sequence.setCurrentText(self.session.project.sequence)

    def _set(self, name: str, value) -> None:
        current = self.session.document.value(("settings", name))
        if value == current:
            return
        if not self.session.edit(edits.set_setting(self.session.document, name, value)):
            self.follow()

    def _aspect_toggled(self, on: bool) -> None:
        self._set("max_aspect", self.max_aspect.number() if on else ABSENT)

    def _aspect_edited(self) -> None:
        if self.aspect_on.isChecked():
            self._set("max_aspect", self.max_aspect.number())
