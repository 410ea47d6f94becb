"""The joint-sets table: a Qt model over the project's ``joint_sets``, one row per set.

The model holds no copy of the project: every cell is read from the session's document, and
every edit becomes an undoable command (``core.editing.edits``) that the document validates with
the file loader, so a value the file would refuse never enters the project (``ui.table_model``
says why, in the table's words). The row order is the genesis sequence (section 2.5).

Each column knows how to show its field, which value its editor starts from, and which command
a new value makes; ``ui.editors`` gives each kind of column an editor that fits.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from PySide6.QtCore import QModelIndex, QPersistentModelIndex, Qt
from PySide6.QtGui import QColor

from ...bundled import explain
from ...core.editing import edits
from ...core.editing.commands import ABSENT, Command
from ...core.editing.document import ProjectDocument
from ...core.rockmass.jointsets import JointSet
from .fields import kind_choice, kind_fields
from .table_model import ProjectTableModel

__all__ = ["JointSetColumn", "JointSetTableModel", "placement_text", "size_text"]

_Index = QModelIndex | QPersistentModelIndex


def _number(value: float) -> str:
    return f"{value:g}"


def placement_text(entry: dict[str, Any], dimension: int) -> str:
    """``"spacing 2 m"``, ``"exponential 2.5 m"``, ``"poisson 0.001 /m³"``, ``"poisson 16 joints"``."""
    placement = entry.get("placement", {})
    method = placement.get("method", "")
    if method == "spacing":
        return f"spacing {_number(placement['spacing'])} m"
    if method == "exponential":
        return f"exponential {_number(placement['mean_spacing'])} m"
    if "count" in placement:
        return f"poisson {_number(placement['count'])} joints"
    return f"poisson {_number(placement.get('density', 0))} /m{'³' if dimension == 3 else '²'}"


def size_text(entry: dict[str, Any]) -> str:
    """``"persistent"``, ``"fixed 5 m"``, ``"lognormal 6 ± 1.5 m"``, ``"power-law a 2.5, 1–20 m"``."""
    size = entry.get("size")
    if not size:
        return "persistent"
    kind = size["distribution"]
    if kind == "fixed":
        return f"fixed {_number(size['value'])} m"
    if kind == "lognormal":
        return f"lognormal {_number(size['mean'])} ± {_number(size['sd'])} m"
    if kind == "exponential":
        return f"exponential {_number(size['mean'])} m"
    return f"power-law a {_number(size['exponent'])}, {_number(size['min'])}–{_number(size['max'])} m"


def _shape_text(entry: dict[str, Any]) -> str:
    shape = entry.get("shape", "square")
    if shape == "rectangle":
        return f"rectangle {_number(entry['aspect'])}:1"
    if shape == "polygon":
        return f"{entry['sides']}-gon"
    return shape


@dataclass(frozen=True)
class JointSetColumn:
    """One column: its ``title``, the glossary ``term`` of its header, its ``editor`` kind, how it
    ``shows`` a set, the value its editor ``starts`` from and the command a new value ``makes``."""

    key: str
    title: str
    term: str
    editor: str
    shows: Callable[[dict[str, Any], JointSet, int], str]
    starts: Callable[[dict[str, Any], JointSet], Any]
    makes: Callable[[ProjectDocument, int, Any], Command]


def _field(key: str) -> Callable[[ProjectDocument, int, Any], Command]:
    def make(document: ProjectDocument, row: int, value: Any) -> Command:
        return edits.set_set_field(document, row, key, ABSENT if value is None else value)

    return make


def _set_kind(document: ProjectDocument, row: int, value: str) -> Command:
    return edits.set_set_fields(document, row, kind_fields(value))


def _kind_text(joint_set: JointSet) -> str:
    return kind_choice(joint_set.kind, joint_set.boundary_side)


def _set_shape(document: ProjectDocument, row: int, value: dict[str, Any]) -> Command:
    return edits.set_set_fields(
        document,
        row,
        {"shape": value["shape"], "aspect": value.get("aspect", ABSENT), "sides": value.get("sides", ABSENT)},
    )


def _degrees(key: str) -> Callable[[dict[str, Any], JointSet, int], str]:
    return lambda entry, joint_set, _: f"{joint_set.orientation[key]:g}°"


def _columns(dimension: int) -> tuple[JointSetColumn, ...]:
    orientation = (
        (
            JointSetColumn(
                "dip", "Dip", "dip", "dip", _degrees("dip"), lambda e, s: s.orientation["dip"], _field("dip")
            ),
            JointSetColumn(
                "dip_direction",
                "Dip dir.",
                "dip direction",
                "azimuth",
                _degrees("dip_direction"),
                lambda e, s: s.orientation["dip_direction"],
                _field("dip_direction"),
            ),
        )
        if dimension == 3
        else (
            JointSetColumn(
                "angle",
                "Angle",
                "angle",
                "angle",
                _degrees("angle"),
                lambda e, s: s.orientation["angle"],
                _field("angle"),
            ),
        )
    )
    shape = (
        (
            JointSetColumn(
                "shape",
                "Shape",
                "shape",
                "shape",
                lambda e, s, d: _shape_text(e),
                lambda e, s: dict(s.shape),
                _set_shape,
            ),
        )
        if dimension == 3
        else ()
    )
    return (
        JointSetColumn(
            "name",
            "Name",
            "name",
            "text",
            lambda e, s, d: s.name,
            lambda e, s: s.name,
            edits.rename_joint_set,
        ),
        JointSetColumn(
            "colour",
            "Colour",
            "colour",
            "colour",
            lambda e, s, d: s.colour,
            lambda e, s: s.colour,
            _field("colour"),
        ),
        JointSetColumn(
            "kind",
            "Kind",
            "kind",
            "kind",
            lambda e, s, d: _kind_text(s),
            lambda e, s: _kind_text(s),
            _set_kind,
        ),
        *orientation,
        JointSetColumn(
            "kappa",
            "Fisher κ",
            "kappa",
            "kappa",
            lambda e, s, d: "—" if s.kappa is None else f"{s.kappa:g}",
            lambda e, s: s.kappa,
            _field("kappa"),
        ),
        JointSetColumn(
            "placement",
            "Placement",
            "placement",
            "placement",
            lambda e, s, d: placement_text(e, d),
            lambda e, s: dict(e["placement"]),
            _field("placement"),
        ),
        JointSetColumn(
            "size",
            "Size",
            "size",
            "size",
            lambda e, s, d: size_text(e),
            lambda e, s: e.get("size"),
            _field("size"),
        ),
        *shape,
        JointSetColumn(
            "friction",
            "Friction",
            "friction",
            "friction",
            lambda e, s, d: f"{s.friction:g}°",
            lambda e, s: s.friction,
            _field("friction"),
        ),
        JointSetColumn(
            "cohesion",
            "Cohesion",
            "cohesion",
            "cohesion",
            lambda e, s, d: f"{s.cohesion:g}",
            lambda e, s: s.cohesion,
            _field("cohesion"),
        ),
    )


class JointSetTableModel(ProjectTableModel):
    """The joint sets of ``session``'s project (see the module docstring)."""

    def _columns(self) -> tuple[JointSetColumn, ...]:
        return _columns(self.session.project.dimension)

    def _count(self) -> int:
        return len(self.session.project.joint_sets)

    def _entry(self, row: int) -> tuple[dict[str, Any], JointSet]:
        return self.session.document.tree["joint_sets"][row], self.session.project.joint_sets[row]

    def data(self, index: _Index, role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if not index.isValid() or not 0 <= index.row() < self._rows:
            return None
        column = self.columns[index.column()]
        entry, joint_set = self._entry(index.row())
        if role == Qt.ItemDataRole.DisplayRole:
            return (
                ""
                if column.key == "colour"
                else column.shows(entry, joint_set, self.session.project.dimension)
            )
        if role == Qt.ItemDataRole.EditRole:
            return column.starts(entry, joint_set)
        if role == Qt.ItemDataRole.DecorationRole and column.key in ("colour", "name"):
            return QColor(joint_set.colour)
        if role == Qt.ItemDataRole.ToolTipRole:
            return explain(column.term)
        if role == Qt.ItemDataRole.TextAlignmentRole and column.editor not in (
            "text",
            "kind",
            "placement",
            "size",
            "shape",
        ):
            return int(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        return None

    def flags(self, index: _Index) -> Qt.ItemFlag:
        if not index.isValid():
            return Qt.ItemFlag.NoItemFlags
        return Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsEditable
