"""The two joint panels: the joint-sets table and the joints table, each with its buttons.

The sets' row order is the genesis sequence (section 2.5), so "Up" and "Down" change the blocks.
Selecting a row selects that set (or joint) in the session, which the stereonet and the views
follow; a set selected elsewhere (a click on its pole) selects its row here.
"""

from __future__ import annotations

from PySide6.QtCore import QItemSelectionModel
from PySide6.QtWidgets import (
    QAbstractItemView,
    QFrame,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QPushButton,
    QTableView,
    QTextBrowser,
    QVBoxLayout,
    QWidget,
)

from ...core.editing import edits
from .fields import FieldDelegate
from .joint_table import JointTableModel
from .jointset_table import JointSetTableModel
from .named_set_table import NamedSetTableModel

__all__ = ["JointSetsPanel", "JointsPanel"]

_MEASURED_ROWS = 40
"""The rows a column's width is measured from (the rows shown, then others up to this many)."""


def _table(model, dimension: int) -> QTableView:
    view = QTableView()
    view.setModel(model)
    view.setItemDelegate(FieldDelegate(dimension, view))
    view.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
    view.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
    view.setEditTriggers(
        QAbstractItemView.EditTrigger.DoubleClicked
        | QAbstractItemView.EditTrigger.EditKeyPressed
        | QAbstractItemView.EditTrigger.AnyKeyPressed
    )
    view.setAlternatingRowColors(True)
    view.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
    view.horizontalHeader().setResizeContentsPrecision(_MEASURED_ROWS)
    view.horizontalHeader().setStretchLastSection(True)
    view.verticalHeader().setDefaultSectionSize(24)
    return view


def _button(text: str, tip: str, slot) -> QPushButton:
    button = QPushButton(text)
    button.setToolTip(tip)
    button.clicked.connect(slot)
    # as wide as its text needs, not the style's 80 pixels: the window fits a 1024-pixel projector
    button.setMinimumWidth(button.fontMetrics().horizontalAdvance(text) + 24)
    return button


class JointSetsPanel(QWidget):
    """The joint-sets table with Add, Duplicate, Remove, Up, Down."""

    def __init__(self, session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.model = JointSetTableModel(session, self)
        self.table = _table(self.model, session.project.dimension)
        self.description = QTextBrowser()
        self.description.setObjectName("description")
        self.description.setMaximumHeight(118)
        self.description.setFrameShape(QFrame.Shape.NoFrame)
        self.description.setToolTip("What this project shows (its title and description)")
        buttons = QHBoxLayout()
        self.add = _button("Add", "Add a joint set (last in the genesis order)", self._add)
        self.duplicate = _button("Copy", "Duplicate the selected set, right after it", self._duplicate)
        self.remove = _button("Remove", "Remove the selected set", self._remove)
        self.up = _button(
            "▲", "Move up: the set is introduced earlier (section 2.5: the order matters)", self._up
        )
        self.down = _button("▼", "Move down: the set is introduced later", self._down)
        for button in (self.add, self.duplicate, self.remove, self.up, self.down):
            buttons.addWidget(button)
        buttons.addStretch(1)
        self.named_model = NamedSetTableModel(session, self)
        self.named_table = _table(self.named_model, session.project.dimension)
        self.named_title = QLabel(
            "Sets of explicit joints (the Joints table's Set): a new dip turns all their joints"
        )
        self.named_title.setWordWrap(True)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.description)
        layout.addWidget(self.table, 1)
        layout.addWidget(self.named_title)
        layout.addWidget(self.named_table, 1)
        layout.addLayout(buttons)
        self.named_model.modelReset.connect(self._show_tables)
        self.model.modelReset.connect(self._show_tables)
        self.table.selectionModel().currentRowChanged.connect(self._row_changed)
        self.model.modelReset.connect(self._after_reset)
        session.selection_changed.connect(self._follow_selection)
        session.document_replaced.connect(self._new_document)
        session.project_changed.connect(self._update_buttons)
        self._new_document()

    def _show_tables(self) -> None:
        """The sets of explicit joints when the project has any; the generated sets' table when
        it has generated sets, or nothing else to show (Add makes the first)."""
        named = self.named_model.rowCount() > 0
        self.named_title.setVisible(named)
        self.named_table.setVisible(named)
        self.table.setVisible(self.model.rowCount() > 0 or not named)

    def _new_document(self) -> None:
        project = self.session.project
        self.table.setItemDelegate(FieldDelegate(project.dimension, self.table))
        self.named_table.setItemDelegate(FieldDelegate(project.dimension, self.named_table))
        self._show_tables()
        title = project.title or self.session.document.source
        self.description.setText(
            f"<b>{title}</b><br>{project.description}" if project.description else f"<b>{title}</b>"
        )
        self._update_buttons()

    def selected_row(self) -> int | None:
        return self.session.selection.joint_set

    def _row_changed(self, current, _previous) -> None:
        self.session.select(joint_set=current.row() if current.isValid() else None)
        self._update_buttons()

    def _after_reset(self) -> None:
        self.table.selectionModel().currentRowChanged.connect(self._row_changed)
        self._follow_selection()

    def _follow_selection(self) -> None:
        row = self.session.selection.joint_set
        selection = self.table.selectionModel()
        current = selection.currentIndex()
        if row is None:
            if current.isValid():
                selection.clearCurrentIndex()
                selection.clearSelection()
        elif not current.isValid() or current.row() != row:
            index = self.model.index(row, max(0, current.column()))
            flags = QItemSelectionModel.SelectionFlag.ClearAndSelect | QItemSelectionModel.SelectionFlag.Rows
            selection.setCurrentIndex(index, flags)
            self.table.scrollTo(index)
        self._update_buttons()

    def _update_buttons(self) -> None:
        row, count = self.session.selection.joint_set, len(self.session.project.joint_sets)
        chosen = row is not None and row < count
        self.duplicate.setEnabled(chosen)
        self.remove.setEnabled(chosen)
        self.up.setEnabled(chosen and row > 0)
        self.down.setEnabled(chosen and row < count - 1)

    def _add(self) -> None:
        if self.session.edit(edits.add_joint_set(self.session.document)):
            self.session.select(joint_set=len(self.session.project.joint_sets) - 1)

    def _duplicate(self) -> None:
        row = self.selected_row()
        if row is not None and self.session.edit(edits.duplicate_joint_set(self.session.document, row)):
            self.session.select(joint_set=row + 1)

    def _remove(self) -> None:
        row = self.selected_row()
        if row is not None:
            self.session.edit(edits.remove_joint_set(self.session.document, row))

    def _move(self, offset: int) -> None:
        row = self.selected_row()
        if row is not None and self.session.edit(edits.move_joint_set(self.session.document, row, offset)):
            self.session.select(joint_set=row + offset)

    def _up(self) -> None:
        self._move(-1)

    def _down(self) -> None:
        self._move(+1)


class JointsPanel(QWidget):
    """Every joint: explicit ones editable (Add, Remove), generated ones read-only."""

    def __init__(self, session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.model = JointTableModel(session, self)
        self.table = _table(self.model, session.project.dimension)
        self.count = QLabel()
        self.count.setWordWrap(True)  # two lines in a narrow dock, never clipped
        buttons = QHBoxLayout()
        self.add = _button("Add joint", "Add an explicit joint through the domain's centre", self._add)
        self.remove = _button("Remove joint", "Remove the selected explicit joint", self._remove)
        buttons.addWidget(self.add)
        buttons.addWidget(self.remove)
        buttons.addStretch(1)
        buttons.addWidget(self.count)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.table, 1)
        layout.addLayout(buttons)
        self.table.selectionModel().currentRowChanged.connect(self._row_changed)
        self.model.modelReset.connect(
            lambda: self.table.selectionModel().currentRowChanged.connect(self._row_changed)
        )
        session.document_replaced.connect(self._new_document)
        session.project_changed.connect(self._update)
        self._new_document()

    def _new_document(self) -> None:
        self.table.setItemDelegate(FieldDelegate(self.session.project.dimension, self.table))
        self._update()

    def _update(self) -> None:
        project = self.session.project
        self.count.setText(f"{project.explicit_count} explicit, {len(project.generated_joints)} generated")
        row = self.session.selection.joint
        self.remove.setEnabled(row is not None and row < project.explicit_count)

    def _row_changed(self, current, _previous) -> None:
        self.session.select(joint=current.row() if current.isValid() else None)
        self._update()

    def _add(self) -> None:
        if self.session.edit(edits.add_joint(self.session.document)):
            self.session.select(joint=self.session.project.explicit_count - 1)

    def _remove(self) -> None:
        row = self.session.selection.joint
        if row is not None and row < self.session.project.explicit_count:
            self.session.edit(edits.remove_joint(self.session.document, row))
