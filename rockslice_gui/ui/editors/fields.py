"""In-place editors for the joint tables: numbers with units, choices, colours, compound fields.

Number editors step within the range the file loader allows (dip 0-90°, dip direction 0-360°),
but accept whatever number is typed: the model then passes it to the project, which refuses an
invalid one with the loader's own message (``Session.edit_refused``), so the user always learns
why, instead of a keystroke that silently does nothing.

``FieldDelegate`` creates the editor a column's ``editor`` kind names and moves values between
it and the model (``EditRole`` values in the project file's own form).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

from PySide6.QtCore import QAbstractItemModel, QEvent, QModelIndex, QObject, QPersistentModelIndex, Qt, Signal
from PySide6.QtGui import QColor, QValidator
from PySide6.QtWidgets import (
    QAbstractSpinBox,
    QColorDialog,
    QComboBox,
    QDoubleSpinBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QSpinBox,
    QStyledItemDelegate,
    QStyleOptionViewItem,
    QWidget,
)

from ...core.editing.commands import ABSENT
from ...core.geometry.joint import FaceKind
from ...core.rockmass.distributions import SIZE_DISTRIBUTIONS
from ...core.rockmass.jointsets import PALETTE
from ...core.validation.limits import MAX_POLYGON_SIDES

__all__ = [
    "KIND_CHOICES",
    "ColourEditor",
    "ExtentEditor",
    "FieldDelegate",
    "NumberEditor",
    "PlacementEditor",
    "ShapeEditor",
    "SizeEditor",
    "kind_choice",
    "kind_fields",
]

KIND_CHOICES = ("joint", "boundary (below)", "boundary (above)", "construction")
"""What a kind editor offers: the joint kinds of section 3.4, a boundary with the side it keeps."""


def kind_choice(kind: FaceKind, boundary_side: str) -> str:
    """The kind editor's text for a joint or set: ``"joint"``, ``"boundary (below)"``, ..."""
    return f"boundary ({boundary_side})" if kind == FaceKind.BOUNDARY else kind.label


def kind_fields(choice: str) -> dict[str, Any]:
    """The file fields a kind editor's text stands for (``boundary_side`` only for a boundary)."""
    kind, _, side = choice.partition(" (")
    return {"kind": kind, "boundary_side": side.rstrip(")") if kind == "boundary" else ABSENT}


_Index = QModelIndex | QPersistentModelIndex


class NumberEditor(QDoubleSpinBox):
    """A spin box whose arrows (and wheel) stay in ``[low, high]`` but which takes any number typed.

    ``number()`` is the number shown (``None`` for the special "none" value of an optional field,
    shown at the bottom of the box when ``none_text`` is given). The box itself accepts any
    number, so a value out of range reaches the project, which refuses it with its reason.
    """

    _HUGE = 1e15

    def __init__(
        self,
        low: float,
        high: float,
        suffix: str = "",
        decimals: int = 3,
        step: float = 1.0,
        wrapping: bool = False,
        none_text: str = "",
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(parent)
        self._none_text = none_text
        self._low, self._high, self._wraps = low, high, wrapping
        self.setRange(-self._HUGE, self._HUGE)
        self.setDecimals(decimals)
        self.setSingleStep(step)
        self.setKeyboardTracking(False)
        if suffix:
            self.setSuffix(suffix)
        if none_text:
            self.setSpecialValueText(none_text)

    def stepBy(self, steps: int) -> None:
        """Arrows and wheel: step within ``[low, high]`` (round the circle for an azimuth)."""
        start = self._low if self.value() <= -self._HUGE else self.value()
        value = start + steps * self.singleStep()
        if self._wraps:
            value = self._low + (value - self._low) % (self._high - self._low)
        else:
            value = min(max(value, self._low), self._high)
        self.setValue(value)
        self.selectAll()

    def stepEnabled(self) -> QAbstractSpinBox.StepEnabledFlag:
        enabled = QAbstractSpinBox.StepEnabledFlag
        return enabled.StepUpEnabled | enabled.StepDownEnabled

    def validate(self, text: str, position: int) -> tuple[QValidator.State, str, int]:
        core = self._core(text)
        if self._none_text and core == self._none_text:
            return QValidator.State.Acceptable, text, position
        try:
            float(core)
        except ValueError:
            return QValidator.State.Intermediate, text, position
        return QValidator.State.Acceptable, text, position

    def _core(self, text: str) -> str:
        return text.removeprefix(self.prefix()).removesuffix(self.suffix()).strip()

    def textFromValue(self, value: float) -> str:
        return f"{value:.{self.decimals()}f}".rstrip("0").rstrip(".") if math.isfinite(value) else str(value)

    def set_number(self, value: float | None) -> None:
        self.setValue(self.minimum() if value is None else float(value))

    def number(self) -> float | str | None:
        """The number typed; what was typed, as text, if it is not a number (the project then
        refuses it with its reason, instead of the old value coming back without a word)."""
        core = self._core(self.text())
        if self._none_text and core == self._none_text:
            return None
        try:
            value = float(core)
        except ValueError:
            return core
        return int(value) if value.is_integer() and abs(value) < 2**53 else value


class _Compound(QWidget):
    """A row of editors in one table cell."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setAutoFillBackground(True)
        self.row = QHBoxLayout(self)
        self.row.setContentsMargins(0, 0, 0, 0)
        self.row.setSpacing(2)


class PlacementEditor(_Compound):
    """``{"method": "spacing", "spacing": S}`` and the other placements of a set (section 3)."""

    _CHOICES = (
        ("spacing", "spacing", "spacing", " m"),
        ("exponential", "exponential", "mean_spacing", " m"),
        ("poisson density", "poisson", "density", ""),
        ("poisson count", "poisson", "count", " joints"),
    )

    def __init__(self, dimension: int, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.method = QComboBox(self)
        self.method.addItems([choice[0] for choice in self._CHOICES])
        self.amount = NumberEditor(0.0, 1e9, decimals=6, step=0.5, parent=self)
        self.row.addWidget(self.method)
        self.row.addWidget(self.amount, 1)
        self._origin: Any = None
        self._density_unit = " /m³" if dimension == 3 else " /m²"
        self.method.currentIndexChanged.connect(self._show_unit)
        self._show_unit()

    def _show_unit(self) -> None:
        _, _, key, unit = self._CHOICES[self.method.currentIndex()]
        self.amount.setSuffix(self._density_unit if key == "density" else unit)
        self.amount.setDecimals(0 if key == "count" else 6)

    def set_value(self, placement: dict[str, Any]) -> None:
        key = next(k for k in ("spacing", "mean_spacing", "density", "count") if k in placement)
        self.method.setCurrentIndex(next(i for i, c in enumerate(self._CHOICES) if c[2] == key))
        self.amount.set_number(placement[key])
        self._origin = placement.get("origin")

    def value(self) -> dict[str, Any]:
        _, method, key, _ = self._CHOICES[self.method.currentIndex()]
        placement: dict[str, Any] = {"method": method, key: self.amount.number()}
        if method == "spacing" and self._origin is not None:
            placement["origin"] = self._origin
        return placement


class SizeEditor(_Compound):
    """A set's size: persistent (``None``) or a distribution and its parameters."""

    _PARAMETERS: ClassVar[dict[str, tuple[str, ...]]] = {
        "persistent": (),
        **{name: keys for name, (_, keys) in SIZE_DISTRIBUTIONS.items()},
    }

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.distribution = QComboBox(self)
        self.distribution.addItems(list(self._PARAMETERS))
        self.row.addWidget(self.distribution)
        self.numbers = [NumberEditor(0.0, 1e9, decimals=4, step=0.5, parent=self) for _ in range(3)]
        for editor in self.numbers:
            self.row.addWidget(editor, 1)
        self.distribution.currentIndexChanged.connect(self._show_parameters)
        self._show_parameters()

    def _show_parameters(self) -> None:
        keys = self._PARAMETERS[self.distribution.currentText()]
        for position, editor in enumerate(self.numbers):
            editor.setVisible(position < len(keys))
            if position < len(keys):
                editor.setPrefix(f"{keys[position]} ")
                editor.setSuffix("" if keys[position] == "exponent" else " m")

    def set_value(self, size: dict[str, Any] | None) -> None:
        name = "persistent" if not size else size["distribution"]
        self.distribution.setCurrentText(name)
        defaults = {"value": 5, "mean": 5, "sd": 1, "exponent": 2.5, "min": 1, "max": 20}
        for editor, key in zip(self.numbers, self._PARAMETERS[name], strict=False):
            editor.set_number((size or {}).get(key, defaults[key]))

    def value(self) -> dict[str, Any] | None:
        name = self.distribution.currentText()
        if name == "persistent":
            return None
        keys = self._PARAMETERS[name]
        return {
            "distribution": name,
            **{key: editor.number() for key, editor in zip(keys, self.numbers, strict=False)},
        }


class ShapeEditor(_Compound):
    """A 3-D set's polygon: square, rectangle (aspect = width / length) or regular N-gon (Fig. 14)."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.shape = QComboBox(self)
        self.shape.addItems(["square", "rectangle", "polygon"])
        self.aspect = NumberEditor(0.0, 1e3, decimals=3, step=0.1, parent=self)
        self.aspect.setPrefix("aspect ")
        self.sides = QSpinBox(self)
        self.sides.setRange(3, MAX_POLYGON_SIDES)
        self.sides.setSuffix(" sides")
        for widget in (self.shape, self.aspect, self.sides):
            self.row.addWidget(widget)
        self.shape.currentIndexChanged.connect(self._show)
        self._show()

    def _show(self) -> None:
        self.aspect.setVisible(self.shape.currentText() == "rectangle")
        self.sides.setVisible(self.shape.currentText() == "polygon")

    def set_value(self, shape: dict[str, Any]) -> None:
        self.shape.setCurrentText(shape.get("shape", "square"))
        self.aspect.set_number(shape.get("aspect", 0.5))
        self.sides.setValue(int(shape.get("sides", 8)))

    def value(self) -> dict[str, Any]:
        shape = self.shape.currentText()
        if shape == "rectangle":
            return {"shape": shape, "aspect": self.aspect.number()}
        if shape == "polygon":
            return {"shape": shape, "sides": self.sides.value()}
        return {"shape": shape}


class ExtentEditor(_Compound):
    """An explicit joint's extent: persistent (``None``), or its polygon (3-D) / trace length (2-D)."""

    def __init__(self, dimension: int, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.dimension = dimension
        self.shape = QComboBox(self)
        self.shape.addItems(
            ["persistent", "square", "rectangle", "polygon"] if dimension == 3 else ["persistent", "segment"]
        )
        self.first = NumberEditor(0.0, 1e9, suffix=" m", decimals=4, step=0.5, parent=self)
        self.second = NumberEditor(0.0, 1e9, suffix=" m", decimals=4, step=0.5, parent=self)
        self.sides = QSpinBox(self)
        self.sides.setRange(3, MAX_POLYGON_SIDES)
        self.sides.setSuffix(" sides")
        for widget in (self.shape, self.first, self.second, self.sides):
            self.row.addWidget(widget)
        self.shape.currentIndexChanged.connect(self._show)
        self._show()

    def _show(self) -> None:
        shape = self.shape.currentText()
        self.first.setVisible(shape != "persistent")
        self.first.setPrefix("radius " if shape == "polygon" else "length ")
        self.second.setVisible(shape == "rectangle")
        self.second.setPrefix("width ")
        self.sides.setVisible(shape == "polygon")

    def set_value(self, extent: dict[str, Any] | None) -> None:
        if extent is None:
            self.shape.setCurrentText("persistent")
            self.first.set_number(5)
        elif self.dimension == 2:
            self.shape.setCurrentText("segment")
            self.first.set_number(extent["length"])
        else:
            self.shape.setCurrentText(extent["shape"])
            self.first.set_number(extent.get("radius", extent.get("length", 5)))
            self.second.set_number(extent.get("width", extent.get("length", 5)))
            self.sides.setValue(int(extent.get("sides", 8)))

    def value(self) -> dict[str, Any] | None:
        shape = self.shape.currentText()
        if shape == "persistent":
            return None
        if shape == "segment":
            return {"length": self.first.number()}
        if shape == "square":
            return {"shape": shape, "length": self.first.number()}
        if shape == "rectangle":
            return {"shape": shape, "length": self.first.number(), "width": self.second.number()}
        return {"shape": shape, "sides": self.sides.value(), "radius": self.first.number()}


class ColourEditor(QWidget):
    """The palette's colours as swatches, and "More…" for any colour; a click picks and commits."""

    picked = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setAutoFillBackground(True)
        self.setWindowFlag(Qt.WindowType.Popup)
        grid = QGridLayout(self)
        grid.setContentsMargins(4, 4, 4, 4)
        grid.setSpacing(3)
        self.swatches: list[QPushButton] = []
        for position, colour in enumerate(PALETTE):
            swatch = QPushButton(self)
            swatch.setFixedSize(22, 22)
            swatch.setToolTip(colour)
            swatch.setStyleSheet(f"background: {colour}; border: 1px solid #555;")
            swatch.clicked.connect(lambda _=False, c=colour: self._pick(c))
            grid.addWidget(swatch, position // 5, position % 5)
            self.swatches.append(swatch)
        more = QPushButton("More…", self)
        more.clicked.connect(self._more)
        grid.addWidget(more, 2, 0, 1, 5)
        self._colour = PALETTE[0]

    def set_value(self, colour: str) -> None:
        self._colour = colour

    def value(self) -> str:
        return self._colour

    def _pick(self, colour: str) -> None:
        self._colour = colour
        self.picked.emit()

    def _more(self) -> None:
        chosen = QColorDialog.getColor(QColor(self._colour), self, "Colour of the joint set")
        if chosen.isValid():
            self._pick(chosen.name())


class FieldDelegate(QStyledItemDelegate):
    """Creates the editor a column asks for (``model.columns[i].editor``) and moves values through it.

    Enter (or Tab) commits the value; a value the project refuses keeps the editor open with the
    reason beside the cell (``message``, the model's ``refusal``), so it can be corrected at once.
    """

    def __init__(self, dimension: int, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.dimension = dimension
        self._cells: dict[QWidget, QPersistentModelIndex] = {}
        self.message = QLabel(parent.viewport() if hasattr(parent, "viewport") else parent)
        self.message.setObjectName("refusal")
        self.message.setWordWrap(True)
        self.message.setStyleSheet(
            "QLabel#refusal { background: #fff0f0; color: #a50f15; border: 1px solid #cb181d;"
            " padding: 3px 6px; }"
        )
        self.message.hide()

    def eventFilter(self, editor: QObject, event: QEvent) -> bool:
        """Enter, Return, Tab: commit; keep the editor open if the value is refused."""
        keys = (Qt.Key.Key_Return, Qt.Key.Key_Enter, Qt.Key.Key_Tab, Qt.Key.Key_Backtab)
        if event.type() == QEvent.Type.KeyPress and event.key() in keys and editor in self._cells:
            index = self._cells[editor]
            model = index.model()
            if index.isValid() and not model.setData(index, self._value(editor), Qt.ItemDataRole.EditRole):
                self._say(editor, index, getattr(model, "refusal", ""))
                return True
            self.message.hide()
            hint = {
                Qt.Key.Key_Tab: QStyledItemDelegate.EndEditHint.EditNextItem,
                Qt.Key.Key_Backtab: QStyledItemDelegate.EndEditHint.EditPreviousItem,
            }.get(event.key(), QStyledItemDelegate.EndEditHint.NoHint)
            self.closeEditor.emit(editor, hint)
            return True
        return super().eventFilter(editor, event)

    def _say(self, editor: QWidget, index: _Index, text: str) -> None:
        """The refusal beside the cell: right of the editor, or under it if there is no room."""
        self.message.setText(text or "Not changed")
        area = self.message.parentWidget()
        self.message.setMaximumWidth(max(160, area.width() // 2))
        self.message.adjustSize()
        place = editor.geometry()
        x, y = place.right() + 4, place.top()
        if x + self.message.width() > area.width():
            x, y = max(0, min(place.left(), area.width() - self.message.width())), place.bottom() + 2
        self.message.move(x, y)
        self.message.raise_()
        self.message.show()

    def destroyEditor(self, editor: QWidget, index: _Index) -> None:
        self._cells.pop(editor, None)
        self.message.hide()
        super().destroyEditor(editor, index)

    def createEditor(self, parent: QWidget, option: QStyleOptionViewItem, index: _Index) -> QWidget:
        kind = index.model().columns[index.column()].editor
        editors = {
            "dip": lambda: NumberEditor(0, 90, " °", 2, 1.0, parent=parent),
            "azimuth": lambda: NumberEditor(0, 360, " °", 2, 5.0, wrapping=True, parent=parent),
            "angle": lambda: NumberEditor(0, 180, " °", 2, 5.0, wrapping=True, parent=parent),
            "friction": lambda: NumberEditor(0, 90, " °", 2, 1.0, parent=parent),
            "cohesion": lambda: NumberEditor(0, 1e9, "", 4, 1.0, parent=parent),
            "coordinate": lambda: NumberEditor(-1e9, 1e9, " m", 4, 0.5, parent=parent),
            "kappa": lambda: NumberEditor(0, 1e6, "", 3, 10.0, none_text="none", parent=parent),
            "placement": lambda: PlacementEditor(self.dimension, parent),
            "size": lambda: SizeEditor(parent),
            "shape": lambda: ShapeEditor(parent),
            "extent": lambda: ExtentEditor(self.dimension, parent),
            "kind": lambda: self._choices(parent, list(KIND_CHOICES)),
            "colour": lambda: self._colour_editor(parent),
        }
        editor = editors[kind]() if kind in editors else QLineEdit(parent)
        self._cells[editor] = QPersistentModelIndex(index)
        return editor

    def _choices(self, parent: QWidget, items: list[str]) -> QComboBox:
        box = QComboBox(parent)
        box.addItems(items)
        box.activated.connect(lambda _: self.commitData.emit(box))
        return box

    def _colour_editor(self, parent: QWidget) -> ColourEditor:
        editor = ColourEditor(parent)
        editor.picked.connect(lambda: (self.commitData.emit(editor), self.closeEditor.emit(editor)))
        return editor

    def setEditorData(self, editor: QWidget, index: _Index) -> None:
        value = index.model().data(index, Qt.ItemDataRole.EditRole)
        if isinstance(editor, NumberEditor):
            editor.set_number(value)
        elif isinstance(editor, QComboBox):
            editor.setCurrentText(str(value))
        elif isinstance(editor, QLineEdit):
            editor.setText(str(value))
        else:
            editor.set_value(value)

    @staticmethod
    def _value(editor: QWidget) -> Any:
        if isinstance(editor, NumberEditor):
            return editor.number()
        if isinstance(editor, QComboBox):
            return editor.currentText()
        if isinstance(editor, QLineEdit):
            return editor.text()
        return editor.value()

    def setModelData(self, editor: QWidget, model: QAbstractItemModel, index: _Index) -> None:
        model.setData(index, self._value(editor), Qt.ItemDataRole.EditRole)

    def updateEditorGeometry(self, editor: QWidget, option: QStyleOptionViewItem, index: _Index) -> None:
        rect = option.rect
        if isinstance(editor, ColourEditor):
            editor.move(editor.parentWidget().mapToGlobal(rect.bottomLeft()))
            return
        if isinstance(editor, _Compound):
            rect = rect.adjusted(0, 0, max(0, editor.sizeHint().width() - rect.width()), 0)
        editor.setGeometry(rect)
