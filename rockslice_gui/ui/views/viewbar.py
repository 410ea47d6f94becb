"""The view toolbar: colour blocks by block / cluster / volume, show joints, and in 3-D an exploded
view, the standard views (plan, sections looking North and East, isometric) and a section clip."""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QCheckBox, QComboBox, QHBoxLayout, QLabel, QSlider, QToolButton, QWidget

from ...bundled import explain
from .flow import FlowLayout
from .view_options import CLIP_AXES, ViewOptions

__all__ = ["ViewBar"]

_SCHEME_TITLES = {
    "block": "each block",
    "cluster": "cluster",
    "volume": "volume (log)",
    "stability": "stability (key blocks red)",
}
_STANDARD_VIEWS = (("Plan", "plan"), ("Look N", "north"), ("Look E", "east"), ("3-D", "iso"))


def _group(*widgets: QWidget) -> QWidget:
    """Widgets that stay together on one row of the bar (a label and its control)."""
    group = QWidget()
    row = QHBoxLayout(group)
    row.setContentsMargins(0, 0, 0, 0)
    row.setSpacing(2)
    for widget in widgets:
        row.addWidget(widget)
    return group


class ViewBar(QWidget):
    """Sets the shared ``ViewOptions``; ``standard_view`` asks the 3-D view for a camera.

    Its controls take as many rows as the width needs, so that every one of them is on screen
    on a 1024-pixel projector (issue 24: a toolbar hid Plan, Look N, Look E, 3-D and Clip behind a
    "»"). It starts from the options it is given (Compare modes opens with the window's)."""

    standard_view = Signal(str)  # "plan", "north", "east", "iso"; "fit" in 2-D

    def __init__(self, options: ViewOptions, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("view")
        self.options = options
        self.colour_by = QComboBox()
        for scheme, title in _SCHEME_TITLES.items():
            self.colour_by.addItem(title, scheme)
        self.colour_by.setCurrentIndex(self.colour_by.findData(options.colour_by))
        self.colour_by.setToolTip(
            "Each block its own colour, blocks of a cluster alike (Fig. 24), volume, or stability: key"
            " blocks red, potential key blocks orange, safe-removable yellow, locked grey (the last step's"
            " blocks: an earlier step's are not judged)"
        )
        self.colour_by.currentIndexChanged.connect(
            lambda _: options.set(colour_by=self.colour_by.currentData())
        )
        self.joints = QCheckBox("Joints")
        self.joints.setChecked(options.show_joints)
        self.joints.setToolTip(explain("joint"))
        self.joints.toggled.connect(lambda on: options.set(show_joints=on))
        self.explode = QSlider(Qt.Orientation.Horizontal)
        self.explode.setRange(0, 100)
        self.explode.setValue(round(100 * options.explode))
        self.explode.setFixedWidth(100)
        self.explode.setToolTip("Move the blocks apart about their centroids, to see inside the rock mass")
        self.explode.valueChanged.connect(lambda value: options.set(explode=value / 100.0))
        self.views: dict[str, QToolButton] = {}
        for title, name in _STANDARD_VIEWS:
            button = QToolButton()
            button.setText(title)
            button.clicked.connect(lambda _=False, n=name: self.standard_view.emit(n))
            self.views[name] = button
        self.views["plan"].setToolTip("Plan view: looking down, North up")
        self.views["north"].setToolTip("Section looking North, East to the right")
        self.views["east"].setToolTip("Section looking East, North to the left")
        self.views["iso"].setToolTip("Isometric view from above the south-west")
        self.clip = QComboBox()
        self.clip.addItems(list(CLIP_AXES))
        self.clip.setCurrentText(options.clip_axis)
        self.clip.setToolTip("Hide the blocks beyond a plane across the domain, to see a section")
        self.clip.currentTextChanged.connect(lambda axis: options.set(clip_axis=axis))
        self.clip_at = QSlider(Qt.Orientation.Horizontal)
        self.clip_at.setRange(0, 100)
        self.clip_at.setValue(round(100 * options.clip_at))
        self.clip_at.setFixedWidth(100)
        self.clip_at.valueChanged.connect(lambda value: options.set(clip_at=value / 100.0))
        self.fit = QToolButton()
        self.fit.setText("Fit")
        self.fit.setToolTip("Show the whole section (or double-click the view)")
        self.fit.clicked.connect(lambda: self.standard_view.emit("fit"))
        self.three_d = [
            _group(QLabel("Explode"), self.explode),
            _group(*self.views.values()),
            _group(QLabel("Clip"), self.clip, self.clip_at),
        ]
        self.two_d = [_group(self.fit)]
        layout = FlowLayout(self, spacing=10)
        layout.setContentsMargins(6, 3, 6, 3)
        for group in (_group(QLabel("Colour by"), self.colour_by), _group(self.joints), *self.three_d):
            layout.addWidget(group)
        layout.addWidget(self.two_d[0])

    def show_for(self, dimension: int) -> None:
        """Show the controls that apply to a 2-D or a 3-D project."""
        for group in self.three_d:
            group.setVisible(dimension == 3)
        for group in self.two_d:
            group.setVisible(dimension == 2)
