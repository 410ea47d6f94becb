"""The 2-D view: a section's blocks after the session's step, painted with QPainter.

x to the right, y up (DESIGN.md section 3). Blocks are drawn in world coordinates through one
transform with cosmetic pens, so lines stay one crisp pixel wide at any zoom. The wheel zooms
about the cursor, dragging pans, a click picks a block, double-click fits the domain again.
Construction faces are red dots (Fig. 24), boundary blocks grey, joints in their set's colour.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QPainter, QPen, QPolygonF, QTransform
from PySide6.QtWidgets import QWidget

from ..core.joint import FaceKind
from ..viz.colours import hex_rgb, viridis
from ..viz.meshes import drawn_joints, joint_segments_2d
from ..viz.scene import Moment
from .view_options import ViewOptions

__all__ = ["SectionView"]

_MARGIN = 36
_SELECTED = QColor("#e6007e")
_CONSTRUCTION = QColor("#d62728")


def _qcolour(rgb: np.ndarray) -> QColor:
    return QColor(int(rgb[0]), int(rgb[1]), int(rgb[2]))


class SectionView(QWidget):
    """The session's blocks at its current step, in a 2-D section."""

    rendered = Signal()

    def __init__(self, session, options: ViewOptions, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.options = options
        self.moment: Moment | None = None
        self._zoom = 1.0
        self._pan = QPointF(0.0, 0.0)
        self._press: QPointF | None = None
        self._dragged = False
        self._polygons: dict[int, QPolygonF] = {}
        self.setMinimumSize(320, 240)
        self.setMouseTracking(True)
        self.setAutoFillBackground(True)
        self.setBackgroundRole(self.backgroundRole())
        session.outcome_changed.connect(self._new_outcome)
        session.step_changed.connect(lambda _: self.refresh())
        session.selection_changed.connect(self.update)
        session.document_replaced.connect(self.fit)
        options.changed.connect(self.refresh)

    # ---- state -----------------------------------------------------------------------------
    def _new_outcome(self) -> None:
        self._polygons = {}
        self.refresh()

    def refresh(self) -> None:
        session = self.session
        if session.result is None or session.shapes is None or session.result.dimension != 2:
            self.moment = None
        else:
            self.moment = Moment.of(session.result, session.shapes, session.step, self.options.colour_by)
        self.update()

    def fit(self) -> None:
        """Show the whole domain."""
        self._zoom = 1.0
        self._pan = QPointF(0.0, 0.0)
        self.update()

    def _polygon(self, block_id: int) -> QPolygonF:
        if block_id not in self._polygons:
            geometry = self.session.shapes.geometry(block_id)
            corners = geometry.vertices[list(geometry.polygon)]
            self._polygons[block_id] = QPolygonF([QPointF(float(x), float(y)) for x, y in corners])
        return self._polygons[block_id]

    # ---- world and screen ------------------------------------------------------------------------
    def world_to_screen(self) -> QTransform:
        """The transform from section coordinates (y up) to widget pixels."""
        project = self.session.project
        lower, upper = project.domain_lower, project.domain_upper
        width, height = float(upper[0] - lower[0]), float(upper[1] - lower[1])
        available_w = max(1.0, self.width() - 2 * _MARGIN)
        available_h = max(1.0, self.height() - 2 * _MARGIN)
        scale = min(available_w / width, available_h / height) * self._zoom
        centre_x, centre_y = (lower[0] + upper[0]) / 2.0, (lower[1] + upper[1]) / 2.0
        transform = QTransform()
        transform.translate(self.width() / 2.0 + self._pan.x(), self.height() / 2.0 + self._pan.y())
        transform.scale(scale, -scale)
        transform.translate(-centre_x, -centre_y)
        return transform

    def screen_point(self, x: float, y: float) -> QPointF:
        """Where the section point (x, y) is drawn, in widget pixels."""
        return self.world_to_screen().map(QPointF(x, y))

    def block_at(self, point: QPointF) -> int | None:
        """The block drawn at a widget pixel, or ``None``."""
        if self.moment is None:
            return None
        inverse, invertible = self.world_to_screen().inverted()
        if not invertible:
            return None
        world = inverse.map(QPointF(point))
        for block_id in self.moment.ids[::-1]:
            if self._polygon(int(block_id)).containsPoint(world, Qt.FillRule.OddEvenFill):
                return int(block_id)
        return None

    # ---- painting ----------------------------------------------------------------------------
    def paintEvent(self, event) -> None:
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.fillRect(self.rect(), QColor("white"))
        session = self.session
        transform = self.world_to_screen()
        painter.setTransform(transform)
        self._paint_blocks(painter)
        self._paint_construction(painter)
        self._paint_joints(painter)
        self._paint_domain(painter)
        self._paint_selection(painter)
        painter.resetTransform()
        self._paint_scale(painter, transform)
        if self.options.colour_by == "volume" and self.moment is not None and len(self.moment.ids):
            self._paint_legend(painter)
        if session.result is None:
            painter.setPen(QColor("#555555"))
            painter.drawText(self.rect(), Qt.AlignmentFlag.AlignCenter, "Slicing…")
        painter.end()
        self.rendered.emit()

    def _pen(self, colour: QColor, width: float, style: Qt.PenStyle = Qt.PenStyle.SolidLine) -> QPen:
        pen = QPen(colour, width, style)
        pen.setCosmetic(True)
        pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        return pen

    def _paint_blocks(self, painter: QPainter) -> None:
        if self.moment is None:
            return
        painter.setPen(self._pen(QColor("#2b2b2b"), 1.0))
        for block_id, colour in zip(self.moment.ids, self.moment.colours, strict=True):
            painter.setBrush(QBrush(_qcolour(colour)))
            painter.drawPolygon(self._polygon(int(block_id)))

    def _paint_construction(self, painter: QPainter) -> None:
        """Construction faces (section 3.4) dotted red, as in the paper's Fig. 24."""
        if self.moment is None:
            return
        painter.setPen(self._pen(_CONSTRUCTION, 2.5, Qt.PenStyle.DotLine))
        shapes, blocks = self.session.shapes, self.session.result.blocks
        for block_id in self.moment.ids:
            kinds = blocks[int(block_id)].faces.kinds
            if not (kinds == FaceKind.CONSTRUCTION).any():
                continue
            geometry = shapes.geometry(int(block_id))
            for face, loop in geometry.face_loops:
                if kinds[face] == FaceKind.CONSTRUCTION:
                    a, b = geometry.vertices[list(loop)]
                    painter.drawLine(QPointF(*a), QPointF(*b))

    def _paint_joints(self, painter: QPainter) -> None:
        result = self.session.result
        if not self.options.show_joints or result is None:
            return
        project = self.session.project
        for joint, (a, b) in joint_segments_2d(
            drawn_joints(result), project.domain_lower, project.domain_upper
        ):
            colour = QColor("#5a5a5a")
            if joint.joint_set is not None and joint.joint_set < len(project.joint_sets):
                colour = _qcolour(hex_rgb(project.joint_sets[joint.joint_set].colour))
            painter.setPen(self._pen(colour, 1.5))
            painter.drawLine(QPointF(*a), QPointF(*b))

    def _paint_domain(self, painter: QPainter) -> None:
        project = self.session.project
        lower, upper = project.domain_lower, project.domain_upper
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(self._pen(QColor("#555555"), 2.0))
        painter.drawRect(QRectF(QPointF(lower[0], lower[1]), QPointF(upper[0], upper[1])))

    def _paint_selection(self, painter: QPainter) -> None:
        block = self.session.selection.block
        if block is None or self.moment is None or block not in set(self.moment.ids.tolist()):
            return
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(self._pen(_SELECTED, 4.0))
        painter.drawPolygon(self._polygon(block))

    def _paint_scale(self, painter: QPainter, transform: QTransform) -> None:
        """A scale bar of a round length, bottom left, and the axes' directions."""
        pixels_per_metre = abs(transform.m11())
        if pixels_per_metre <= 0:
            return
        target = 120.0 / pixels_per_metre
        magnitude = 10 ** np.floor(np.log10(target))
        length = next(m * magnitude for m in (5, 2, 1) if m * magnitude <= target)
        bar = length * pixels_per_metre
        y = self.height() - 14
        painter.setPen(QPen(QColor("#222222"), 2))
        painter.drawLine(QPointF(12, y), QPointF(12 + bar, y))
        painter.drawLine(QPointF(12, y - 4), QPointF(12, y + 2))
        painter.drawLine(QPointF(12 + bar, y - 4), QPointF(12 + bar, y + 2))
        font = QFont(self.font())
        font.setPointSizeF(max(9.0, font.pointSizeF()))
        painter.setFont(font)
        painter.drawText(QPointF(18 + bar, y + 4), f"{length:g} m")
        painter.drawText(QPointF(12, 20), "y ↑   x →")

    def _paint_legend(self, painter: QPainter) -> None:
        """The volume scale: viridis over log10 area, 2nd to 98th percentile (``viz.colours``)."""
        low, high = self.moment.log_range
        top, height, left, width = 40, min(220, self.height() - 100), self.width() - 70, 16
        for row in range(int(height)):
            rgb = viridis(np.array([1.0 - row / max(1.0, height - 1)]))[0]
            painter.setPen(_qcolour(rgb))
            painter.drawLine(left, top + row, left + width, top + row)
        painter.setPen(QColor("#222222"))
        painter.drawRect(left, top, width, int(height))
        painter.drawText(QPointF(left - 30, top - 8), "log10 area (m²)")
        painter.drawText(QPointF(left + width + 4, top + 10), f"{high:.1f}")
        painter.drawText(QPointF(left + width + 4, top + height), f"{low:.1f}")

    # ---- mouse ---------------------------------------------------------------------------------
    def wheelEvent(self, event) -> None:
        factor = 1.0015 ** event.angleDelta().y()
        anchor = event.position() - QPointF(self.width() / 2.0, self.height() / 2.0)
        self._pan = anchor - (anchor - self._pan) * factor
        self._zoom *= factor
        self.update()

    def mousePressEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._press = event.position()
            self._dragged = False

    def mouseMoveEvent(self, event) -> None:
        if self._press is not None:
            moved = event.position() - self._press
            if self._dragged or moved.manhattanLength() > 3:
                self._dragged = True
                self._pan += moved
                self._press = event.position()
                self.update()

    def mouseReleaseEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton and self._press is not None:
            if not self._dragged:
                self.session.select(block=self.block_at(event.position()))
            self._press = None

    def mouseDoubleClickEvent(self, event) -> None:
        self.fit()
