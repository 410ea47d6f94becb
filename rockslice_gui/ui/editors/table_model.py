"""What the two joint tables share: a Qt table model over a list in the session's project whose
cells are edited through undoable, validated commands.

Each model gives its ``columns`` (each with a ``key``, a ``title``, a glossary ``term``, the
``editor`` kind, and the command a new value ``makes``) and reads its own cells. Here is the
editing: a new value becomes the column's command (``Session.edit``); a value the file loader
refuses changes nothing, and the loader's reason is said in the table's own words — the row
number and the column's title, "Row 2, Dip: 95 is not in [0, 90]" — not the file's
``joint_sets[1].dip``; ``refusal`` keeps it (the editor shows it beside the cell) until a value
is accepted. A model follows the project: a new row count resets it, new values repaint it —
at once, then at most once every ``REPAINT_MS`` while edits keep coming (a dragged pole edits the
project at the mouse's rate; a cell reads the project as it is whenever it is painted).
"""

from __future__ import annotations

import re
from typing import Any

from PySide6.QtCore import QAbstractTableModel, QModelIndex, QPersistentModelIndex, Qt, QTimer, Signal

from ...bundled import explain
from ...core.editing.commands import Command

__all__ = ["REPAINT_MS", "ProjectTableModel", "loader_reason"]

REPAINT_MS = 150
"""While the project changes faster than this, the tables repaint its values once per this many ms."""

_Index = QModelIndex | QPersistentModelIndex

_WHERE = re.compile(r"^(?:.*?: )?(?:joint_sets|joints)\[\d+\][^:]*: ")
"""The loader's ``file: joint_sets[1].dip: `` before its reason."""


def loader_reason(message: str) -> str:
    """The loader's message without the file and the path of the field: ``95 is not in [0, 90]``."""
    return _WHERE.sub("", message, count=1)


class ProjectTableModel(QAbstractTableModel):
    """A table of ``session``'s project; see the module docstring. Subclasses give ``_columns()``
    (for the project's dimension), ``_count()`` (the rows of the project) and ``data``; one that
    loads its rows as the view scrolls gives ``_first_rows`` (how many it shows at first)."""

    refused = Signal(QModelIndex, str)  # the cell, and why its new value was refused
    accepted = Signal()  # a value was accepted: earlier refusals no longer apply

    def __init__(self, session, parent=None) -> None:  # session: app.session.Session
        super().__init__(parent)
        self.session = session
        self.columns = self._columns()
        self._total = self._count()
        self._rows = self._first_rows(self._total)  # the rows loaded (all, unless lazy)
        self.refusal = ""
        self._repaint_due = False  # values changed since the last repaint, within REPAINT_MS
        self._repainted = QTimer(self)
        self._repainted.setSingleShot(True)
        self._repainted.setInterval(REPAINT_MS)
        self._repainted.timeout.connect(self._repaint_if_due)
        session.document_replaced.connect(self._reset)
        session.project_changed.connect(self._refresh)

    def _columns(self) -> tuple:
        raise NotImplementedError

    def _count(self) -> int:
        raise NotImplementedError

    def _first_rows(self, count: int) -> int:
        return count

    # ---- reading ---------------------------------------------------------------------------
    def rowCount(self, parent: _Index = QModelIndex()) -> int:  # noqa: B008 (Qt's default argument)
        return 0 if parent.isValid() else self._rows

    def columnCount(self, parent: _Index = QModelIndex()) -> int:  # noqa: B008
        return 0 if parent.isValid() else len(self.columns)

    def flags(self, index: _Index) -> Qt.ItemFlag:
        """Enabled and selectable; editable where the column makes a command and the row may be
        edited (``_editable``)."""
        if not index.isValid():
            return Qt.ItemFlag.NoItemFlags
        flags = Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable
        if self._editable(index.row()) and self.columns[index.column()].makes is not None:
            flags |= Qt.ItemFlag.ItemIsEditable
        return flags

    def _editable(self, row: int) -> bool:
        """Whether a row's cells may be edited (every row, unless a subclass says otherwise)."""
        return True

    def column(self, key: str) -> int:
        """The column number of a field (``"dip"``, ``"placement"``, ...)."""
        return next(i for i, column in enumerate(self.columns) if column.key == key)

    def headerData(
        self, section: int, orientation: Qt.Orientation, role: int = Qt.ItemDataRole.DisplayRole
    ) -> Any:
        if orientation == Qt.Orientation.Horizontal and 0 <= section < len(self.columns):
            if role == Qt.ItemDataRole.DisplayRole:
                return self.columns[section].title
            if role == Qt.ItemDataRole.ToolTipRole:
                return explain(self.columns[section].term)
        if (
            orientation == Qt.Orientation.Vertical
            and role == Qt.ItemDataRole.DisplayRole
            and 0 <= section < self._rows
        ):
            return str(section + 1)
        return None

    def cell_words(self, index: _Index) -> str:
        """How the table names a cell: ``"Row 2, Dip"`` (rows count from 1, as the header does)."""
        return f"Row {index.row() + 1}, {self.columns[index.column()].title}"

    # ---- editing ---------------------------------------------------------------------------
    def command_for(self, index: _Index, value: Any) -> Command:
        """The command that puts ``value`` into the cell ``index`` (not run)."""
        return self.columns[index.column()].makes(self.session.document, index.row(), value)

    def setData(self, index: _Index, value: Any, role: int = Qt.ItemDataRole.EditRole) -> bool:
        """Edit the project; ``False`` if the loader refuses the value (``refused`` says why)."""
        if role != Qt.ItemDataRole.EditRole or not (self.flags(index) & Qt.ItemFlag.ItemIsEditable):
            return False
        if value == self.data(index, Qt.ItemDataRole.EditRole):
            self._accept()
            return True
        words = self.cell_words(index)
        message: list[str] = []

        def describe(loader: str) -> str:
            message.append(f"{words}: {loader_reason(loader)}")
            return message[0]

        if self.session.edit(self.command_for(index, value), describe=describe):
            self._accept()
            return True
        self.refusal = message[0] if message else f"{words}: not changed"
        self.refused.emit(QModelIndex(index), self.refusal)
        return False

    def _accept(self) -> None:
        self.refusal = ""
        self.accepted.emit()

    # ---- following the project -----------------------------------------------------------------
    def _reset(self) -> None:
        self._repainted.stop()
        self._repaint_due = False
        self.beginResetModel()
        self.columns = self._columns()
        self._total = self._count()
        self._rows = self._first_rows(self._total)
        self.endResetModel()

    def _only_the_end_changed(self) -> bool:
        """Whether a new row count only added or took rows at the end (a set's generated joints
        after the explicit ones): then the rows before keep their place and the model need not
        be reset. A subclass that can tell says so; by default every new count resets."""
        return False

    def _resize(self, count: int) -> None:
        """Rows added or taken at the end, as many as are loaded (``_first_rows``) or fewer."""
        rows = min(count, max(self._rows, self._first_rows(count)))
        if rows > self._rows:
            self.beginInsertRows(QModelIndex(), self._rows, rows - 1)
            self._rows, self._total = rows, count
            self.endInsertRows()
        elif rows < self._rows:
            self.beginRemoveRows(QModelIndex(), rows, self._rows - 1)
            self._rows, self._total = rows, count
            self.endRemoveRows()
        self._total = count

    def _refresh(self) -> None:
        count = self._count()
        if count != self._total:
            if not self._only_the_end_changed():
                self._reset()
                return
            self._resize(count)
        if self._repainted.isActive():
            self._repaint_due = True
        else:
            self._values_changed()
            self._repainted.start()

    def _repaint_if_due(self) -> None:
        if self._repaint_due:
            self._repaint_due = False
            self._values_changed()
            self._repainted.start()

    def _values_changed(self) -> None:
        """Repaint the rows loaded (a view asks only for those it shows)."""
        if self._rows:
            self.dataChanged.emit(self.index(0, 0), self.index(self._rows - 1, len(self.columns) - 1))
