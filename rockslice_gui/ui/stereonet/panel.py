"""The stereonet beside the views: the widget wired to the session, with its options above it.

A click on a set's pole or great circle selects that set (and the reverse: a set selected in the
table is emphasised here). Dragging a set's mean pole edits its dip and dip direction (2-D: its
angle) live: the latest position is an edit that re-slices from the first step it changes, made
as soon as no slice is under way (so positions the engine could not have shown are never parsed
and validated, which would only take the GUI thread from the slicing); the whole drag is one undo
step ("drag pole of set B"). An explicit joint's pole is dragged the same way and turns that
joint ("drag pole of joint 3"); the line under the net says what this project's net lets one
drag (``drag_hint``).
"""

from __future__ import annotations

import math

from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QFrame,
    QHBoxLayout,
    QLabel,
    QScrollArea,
    QVBoxLayout,
    QWidget,
)

from ...core.editing import edits
from ...core.geometry.joint import FaceKind
from ...core.rockmass.markland import intersections, markland_net, slope_faces, wedge_sliding
from ...core.rockmass.stereonet import stereonet_content
from .markland_key import MarklandKey
from .net import StereonetWidget

__all__ = ["StereonetPanel"]

_MOST_PLANES = 12
"""Markland's crosses: the lines of intersection of at most this many joint orientations (66 lines)."""


_NET_ALONE, _NET_BESIDE_KEY = 220, 170
"""The net's least height (px) alone and above Markland's key: the key's rows come out of the net's
room, so the window's least size stays what it was (1024 × 768 fits)."""


def drag_hint(project) -> str:
    """What can be dragged on this project's net, in words: a set's mean pole (its large marker),
    an explicit joint's pole (in 2-D its dot on the rim), both, or nothing yet."""
    pole = "pole" if project.dimension == 3 else "dot"
    sets, explicit = bool(project.joint_sets), project.explicit_count > 0
    if sets and explicit:
        return f"Drag a set's large marker to turn the set, or an explicit joint's {pole} to turn that joint."
    if sets:
        return "Drag a set's large marker to change its orientation."
    if explicit:
        return f"Drag a joint's {pole} to change its orientation."
    return "No joints yet: add a joint set or a joint."


class StereonetPanel(QWidget):
    """``net`` (the ``StereonetWidget``) with projection, 10° net and contour options."""

    def __init__(self, session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.net = StereonetWidget()
        options = QHBoxLayout()
        self.projection = QComboBox()
        self.projection.addItem("Schmidt", "equal-area")
        self.projection.addItem("Wulff", "equal-angle")
        self.projection.setToolTip("Equal-area (Schmidt) or equal-angle (Wulff) net, lower hemisphere")
        self.projection.currentIndexChanged.connect(self._projection_changed)
        self.grid = QCheckBox("10° net")
        self.grid.toggled.connect(self.net.set_net_visible)
        self.contours = QComboBox()
        self.contours.addItem("no contours", "none")
        self.contours.addItem("Kamb", "kamb")
        self.contours.addItem("1 %", "1%")
        self.contours.setToolTip("Density contours of the poles: Kamb (in σ) or the 1 % counting circle")
        self.contours.currentIndexChanged.connect(
            lambda _: self.net.set_contours(self.contours.currentData())
        )
        self.three_d = [self.projection, self.grid, self.contours]
        for widget in self.three_d:
            options.addWidget(widget)
        options.addStretch(1)
        self.hint = QLabel()
        self.hint.setWordWrap(True)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(options)
        layout.addWidget(self.net, 3)
        self.markland_key = MarklandKey()
        self.markland_scroll = QScrollArea()  # on a small screen the net keeps its room: the key scrolls
        self.markland_scroll.setFrameShape(QFrame.Shape.NoFrame)
        self.markland_scroll.setWidget(self.markland_key)
        self.markland_scroll.setWidgetResizable(True)
        self.markland_scroll.setMinimumHeight(self.markland_key.rows_height(2))
        self.markland_scroll.setVisible(False)
        layout.addWidget(self.markland_scroll, 1)
        layout.addWidget(self.hint)
        self.net.set_clicked.connect(self._clicked)
        self.net.joint_clicked.connect(lambda joint: session.select(joint=joint))
        self.net.set_dragged.connect(self._dragged)
        self.net.drag_finished.connect(self._drag_finished)
        self.net.joint_dragged.connect(self._joint_dragged)
        self.net.joint_drag_finished.connect(self._drag_finished)
        self._dragging = False
        self._pending: tuple[str, int, dict[str, float]] | None = None  # ("set" or "joint", index, angles)
        for ended in (session.outcome_changed, session.slicing_cancelled, session.slicing_failed):
            ended.connect(self._apply_pending)
        session.project_changed.connect(self.show_project)
        session.document_replaced.connect(self.show_project)
        session.selection_changed.connect(lambda: self.net.set_selected_set(session.selection.joint_set))
        self.show_project()

    def show_project(self) -> None:
        if self._dragging:
            return  # the net shows the dragged set itself; the rest follows when the drag ends
        project = self.session.project
        for widget in self.three_d:
            widget.setVisible(project.dimension == 3)
        self.net.set_content(stereonet_content(project))
        self.net.set_draggable_joints(project.explicit_count)
        self.hint.setText(drag_hint(project))
        nets = self._markland(project)
        self.markland_scroll.setVisible(bool(nets))
        self.net.setMinimumHeight(_NET_BESIDE_KEY if nets else _NET_ALONE)  # two of the key's rows fit
        lines = self._intersections(project) if nets else []
        self.net.set_markland(
            nets,
            [(t, p, any(wedge_sliding(t, p, net.face, net.friction) for net in nets)) for t, p in lines],
        )
        self.net.set_selected_set(self.session.selection.joint_set)

    def _markland(self, project) -> list:
        """Markland's test for the project's slope faces (3-D), with its joints' least friction."""
        kinds = (FaceKind.CONSTRUCTION, FaceKind.BOUNDARY)
        friction = [joint.friction for joint in project.joints if joint.kind not in kinds]
        faces = slope_faces(project.joints) if project.dimension == 3 and friction else []
        return [markland_net(face, min(friction), self.net.projection()) for face in faces]

    @staticmethod
    def _intersections(project) -> list[tuple[float, float]]:
        """The lines of intersection of the first ``_MOST_PLANES`` distinct joint orientations (3-D)."""
        kinds = (FaceKind.CONSTRUCTION, FaceKind.BOUNDARY)
        planes = dict.fromkeys(
            (joint.orientation["dip"], joint.orientation["dip_direction"])
            for joint in project.joints
            if joint.kind not in kinds
        )
        return intersections(list(planes)[:_MOST_PLANES])

    def _projection_changed(self, _index: int) -> None:
        self.net.set_projection(self.projection.currentData())
        self.show_project()  # Markland's curves are drawn in the projection

    def _clicked(self, index: int) -> None:
        self.session.select(joint_set=index if 0 <= index < len(self.session.project.joint_sets) else None)

    def _dragged(self, index: int, first: float, second: float) -> None:
        """One mouse move of a set's drag: its new mean orientation."""
        if 0 <= index < len(self.session.project.joint_sets):
            self._drag_to("set", index, first, second)

    def _joint_dragged(self, index: int, first: float, second: float) -> None:
        """One mouse move of an explicit joint's drag: its new orientation."""
        if 0 <= index < self.session.project.explicit_count:
            self._drag_to("joint", index, first, second)

    def _drag_to(self, kind: str, index: int, first: float, second: float) -> None:
        """The drag's latest position, rounded to 0.1°: an edit as soon as no slice is under way."""
        if math.isnan(second):
            angles = {"angle": round(first, 1) % 180.0}
        else:
            angles = {"dip": min(90.0, max(0.0, round(first, 1))), "dip_direction": round(second, 1) % 360.0}
        self._dragging = True
        self._pending = (kind, index, angles)
        if not self.session.busy:
            self._apply_pending()

    def _apply_pending(self, *_ended) -> None:
        """Make the drag's latest position an edit, unless it is the project's already."""
        if self._pending is None:
            return
        kind, index, angles = self._pending
        self._pending = None
        project, document = self.session.project, self.session.document
        owner = project.joint_sets[index] if kind == "set" else project.joints[index]
        if all(owner.orientation.get(key) == value for key, value in angles.items()):
            return
        if kind == "set":
            command = edits.set_orientation(document, index, angles, merge_key=("drag", index))
        else:
            command = edits.set_joint_orientation(document, index, angles, merge_key=("drag joint", index))
        if not self.session.edit(command, supersede=False):
            self._dragging = False
            self.show_project()  # refused (the loader says why): the pole snaps back

    def _drag_finished(self, _index: int) -> None:
        self._apply_pending()
        self._dragging = False
        self.session.end_gesture()
        self.show_project()
