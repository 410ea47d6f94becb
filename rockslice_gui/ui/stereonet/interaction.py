"""What the mouse does on the stereonet: hit testing (mean pole, joint pole, trace), the hover
text, clicks and the drag of a mean pole (or 2-D handle), or of an explicit joint's pole (or
2-D dot; ``set_draggable_joints``), which moves it live. Mixed into
``StereonetWidget`` (``net``), which declares the signals emitted here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QMouseEvent

from rockslice_gui.core.rockmass.stereonet import plane_at, rose_angle

from .style import HIT_TOLERANCE, MEAN_RADIUS


@dataclass
class Drag:
    index: int  # the set's, or the joint's for a joint's pole
    offset: QPointF  # the press point minus the mean pole's pixel, kept while dragging
    moved: bool = False
    joint: bool = False  # an explicit joint's pole, not a set's mean pole


class NetInteraction:
    """The mouse handling of ``StereonetWidget``."""

    def _hit(self, position: QPointF) -> tuple[str, int] | None:
        """What is under a pixel: ("mean", set), ("joint", joint) or ("trace", set), in that priority."""
        p = np.array([position.x(), position.y()])
        if self._shapes:
            means = self._pixels(np.array([shape.mean for shape in self._shapes]))
            distance = np.hypot(*(means - p).T)
            nearest = int(np.argmin(distance))
            if distance[nearest] <= MEAN_RADIUS + HIT_TOLERANCE / 2.0:
                return "mean", self._shapes[nearest].index
        if self._joint_xy.shape[0]:
            distance = np.hypot(*(self._pixels(self._joint_xy) - p).T)
            nearest = int(np.argmin(distance))
            if distance[nearest] <= HIT_TOLERANCE:
                return "joint", nearest
        best: tuple[float, int] | None = None
        for shape in self._shapes:
            for line in shape.trace:
                d = self._distance_to_polyline(p, self._pixels(line))
                if d <= HIT_TOLERANCE and (best is None or d < best[0]):
                    best = (d, shape.index)
        return None if best is None else ("trace", best[1])

    @staticmethod
    def _distance_to_polyline(p: np.ndarray, points: np.ndarray) -> float:
        a, b = points[:-1], points[1:]
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0, 1)
        return float(np.min(np.hypot(*(a + t[:, None] * ab - p).T)))

    def _real_set(self, joint: int) -> int:
        """The set index of a joint if it belongs to a set of ``content.sets``, else -1."""
        index = int(self._content.joint_sets[joint])
        return index if 0 <= index < len(self._content.sets) else -1

    def _net_text(self, x: float, y: float) -> str:
        if self._content.dimension == 2:
            return f"angle {round(float(rose_angle(x, y))) % 180}°"
        dip, dip_direction = plane_at(x, y, self._projection)
        return f"dip {round(dip)}° / dip direction {round(dip_direction) % 360}°"

    def _set_hover(self, text: str) -> None:
        if text != self._hover:
            self._hover = text
            self.hover_changed.emit(text)
            self.update()

    def _hover_at(self, position: QPointF) -> None:
        x, y = self.widget_to_net(position)
        radius = self._frame()[2]
        on_net = math.hypot(x, y) <= 1.0 + 2.0 / radius
        if self._content.dimension == 2:
            on_net = on_net and y >= -2.0 / radius
        self._set_hover(self._net_text(x, y) if on_net else "")

    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() != Qt.MouseButton.LeftButton:
            super().mousePressEvent(event)
            return
        position = event.position()
        hit = self._hit(position)
        if hit is None:
            self.set_selected_set(None)
            self.set_clicked.emit(-1)
            return
        kind, index = hit
        if kind == "joint":
            joint, index = index, self._real_set(index)
            self.set_selected_set(index)
            if joint < self._draggable_joints:
                self._drag = Drag(joint, position - self.net_to_widget(*self._joint_xy[joint]), joint=True)
                self.setCursor(Qt.CursorShape.ClosedHandCursor)
            self.joint_clicked.emit(joint)
            self.set_clicked.emit(index)
            return
        self.set_selected_set(index)
        if kind == "mean":
            shape = next(s for s in self._shapes if s.index == index)
            self._drag = Drag(index, position - self.net_to_widget(*shape.mean))
            self._dragged = (index, self._content.sets[index].orientation)
            self.setCursor(Qt.CursorShape.ClosedHandCursor)
        self.set_clicked.emit(index)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        position = event.position()
        if self._drag is None:
            self._hover_at(position)
            hit = self._hit(position)
            if hit is None:
                self.setCursor(Qt.CursorShape.ArrowCursor)
            elif hit[0] == "mean" or (hit[0] == "joint" and hit[1] < self._draggable_joints):
                self.setCursor(Qt.CursorShape.OpenHandCursor)  # it can be dragged
            else:
                self.setCursor(Qt.CursorShape.PointingHandCursor)
            return
        index = self._drag.index
        x, y = self.widget_to_net(position - self._drag.offset)
        if self._content.dimension == 2:
            orientation: tuple[float, ...] = (float(rose_angle(x, y)),)
            values = (orientation[0], math.nan)
        else:
            dip, dip_direction = plane_at(x, y, self._projection)
            orientation = values = (float(dip), float(dip_direction))
        self._drag.moved = True
        if self._drag.joint:
            self._joint_xy = self._joint_xy.copy()  # the content's own positions stay as they are
            self._joint_xy[index] = (x, y)
            self._set_hover(self._net_text(x, y))
            self.update()
            self.joint_dragged.emit(index, *values)
            return
        self._dragged = (index, orientation)
        self._shapes = [
            self._shape(marks) if marks.index == index else shape
            for marks, shape in zip(self._content.sets, self._shapes, strict=True)
        ]
        self._set_hover(self._net_text(x, y))
        self.update()
        self.set_dragged.emit(index, *values)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        if event.button() != Qt.MouseButton.LeftButton or self._drag is None:
            super().mouseReleaseEvent(event)
            return
        drag, self._drag = self._drag, None
        self.setCursor(Qt.CursorShape.OpenHandCursor)
        if drag.joint:
            if drag.moved:
                self.joint_drag_finished.emit(drag.index)
        elif drag.moved:
            self.drag_finished.emit(drag.index)
        else:  # a click on the mean pole: nothing was dragged
            self._dragged = None

    def leaveEvent(self, event: QEvent) -> None:
        if self._drag is None:
            self._set_hover("")
        super().leaveEvent(event)
