"""The view toolbar: colour blocks by block / cluster / volume, show joints, and in 3-D an exploded
view, the standard views (plan, sections looking North and East, isometric) and a section clip."""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QCheckBox, QComboBox, QLabel, QSlider, QToolBar, QToolButton, QWidget

from ...bundled import explain
from .view_options import CLIP_AXES, ViewOptions

__all__ = ["ViewBar"]

_SCHEME_TITLES = {
    "block": "each block",
    "cluster": "cluster",
    "volume": "volume (log)",
    "stability": "stability (key blocks red)",
}
_STANDARD_VIEWS = (("Plan", "plan"), ("Look N", "north"), ("Look E", "east"), ("3-D", "iso"))


class ViewBar(QToolBar):
    """Sets the shared ``ViewOptions``; ``standard_view`` asks the 3-D view for a camera."""

    standard_view = Signal(str)  # "plan", "north", "east", "iso"; "fit" in 2-D

    def __init__(self, options: ViewOptions, parent: QWidget | None = None) -> None:
        super().__init__("View", parent)
        self.setObjectName("view")
        self.options = options
        self.addWidget(QLabel(" Colour by "))
        self.colour_by = QComboBox()
        for scheme, title in _SCHEME_TITLES.items():
            self.colour_by.addItem(title, scheme)
        self.colour_by.setToolTip(
            "Each block its own colour, blocks of a cluster alike (Fig. 24), volume, or stability: key"
            " blocks red, potential key blocks orange, safe-removable yellow, locked grey (the last step's"
            " blocks: an earlier step's are not judged)"
        )
        self.colour_by.currentIndexChanged.connect(
            lambda _: options.set(colour_by=self.colour_by.currentData())
        )
        self.addWidget(self.colour_by)
        self.joints = QCheckBox("Joints")
        self.joints.setChecked(options.show_joints)
        self.joints.setToolTip(explain("joint"))
        self.joints.toggled.connect(lambda on: options.set(show_joints=on))
        self.addWidget(self.joints)
        self.addSeparator()
        self.three_d: list = []
        explode_label = QLabel(" Explode ")
        self.explode = QSlider(Qt.Orientation.Horizontal)
        self.explode.setRange(0, 100)
        self.explode.setMaximumWidth(120)
        self.explode.setToolTip("Move the blocks apart about their centroids, to see inside the rock mass")
        self.explode.valueChanged.connect(lambda value: options.set(explode=value / 100.0))
        self.three_d += [self.addWidget(explode_label), self.addWidget(self.explode)]
        self.views: dict[str, QToolButton] = {}
        for title, name in _STANDARD_VIEWS:
            button = QToolButton()
            button.setText(title)
            button.clicked.connect(lambda _=False, n=name: self.standard_view.emit(n))
            self.views[name] = button
            self.three_d.append(self.addWidget(button))
        self.views["plan"].setToolTip("Plan view: looking down, North up")
        self.views["north"].setToolTip("Section looking North, East to the right")
        self.views["east"].setToolTip("Section looking East, North to the left")
        self.views["iso"].setToolTip("Isometric view from above the south-west")
        clip_label = QLabel(" Clip ")
        self.clip = QComboBox()
        self.clip.addItems(list(CLIP_AXES))
        self.clip.setToolTip("Hide the blocks beyond a plane across the domain, to see a section")
        self.clip.currentTextChanged.connect(lambda axis: options.set(clip_axis=axis))
        self.clip_at = QSlider(Qt.Orientation.Horizontal)
        self.clip_at.setRange(0, 100)
        self.clip_at.setValue(50)
        self.clip_at.setMaximumWidth(120)
        self.clip_at.valueChanged.connect(lambda value: options.set(clip_at=value / 100.0))
        self.three_d += [self.addWidget(clip_label), self.addWidget(self.clip), self.addWidget(self.clip_at)]
        self.fit = QToolButton()
        self.fit.setText("Fit")
        self.fit.setToolTip("Show the whole section (or double-click the view)")
        self.fit.clicked.connect(lambda: self.standard_view.emit("fit"))
        self.two_d = [self.addWidget(self.fit)]

    def show_for(self, dimension: int) -> None:
        """Show the controls that apply to a 2-D or a 3-D project."""
        for action in self.three_d:
            action.setVisible(dimension == 3)
        for action in self.two_d:
            action.setVisible(dimension == 2)
