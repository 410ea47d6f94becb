"""The stereonet widget: a lower-hemisphere net of a project's joints, painted with QPainter.

It draws what ``rockslice_gui.core.rockmass.stereonet`` computes and owns no project state: the window
gives it a ``StereonetContent`` (``set_content``) and the selected set (``set_selected_set``),
and hears back what the user did (``set_clicked``, ``set_dragged``, ``drag_finished``).

**3-D** (equal-area by default, equal-angle with ``set_projection``): the primitive with N/E/S/W
ticks and labels, an optional 10 deg net (``set_net_visible``), every joint's pole as a dot in
its set's colour, each set's mean pole (a larger marker, draggable), the great circle of its mean
plane and, where kappa is set, its 95 % Fisher variability cone (``fisher_cone_angle``); optional
Kamb or 1 % density contours of the poles (``set_contours``), a translucent banded raster with
contour lines, clipped to the primitive. A small cross marks the mean of a set's joints.

**2-D**: the upper half-disc is a rose of line directions (the section's +x to the right, +y
up, angle 0-180 deg counter-clockwise): each joint's direction is a dot on the rim, each set's
joints a histogram of petals (area-true, 10 deg bins), each set's angle a line from the centre
ending in a draggable handle, with the 95 % von Mises spread arc outside the rim; the sets'
names are in a legend under the diameter. Contours are not drawn in 2-D.

**Dragging** a mean pole (or 2-D handle) moves it live: the widget redraws that set's pole,
great circle and cone at once and emits ``set_dragged`` on every mouse move. The orientation the
user dragged to is shown for that set until the next ``set_content`` after the release, so a
``set_content`` arriving mid-drag (the window re-slicing) neither breaks the drag nor makes the
pole jump back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from PySide6.QtCore import QEvent, QLineF, QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QFontMetricsF,
    QImage,
    QMouseEvent,
    QPainter,
    QPainterPath,
    QPaintEvent,
    QPen,
    QPixmap,
    QPolygonF,
)
from PySide6.QtWidgets import QWidget

from rockslice_gui.core.rockmass.density import DENSITY_METHODS, DensityGrid, contour_segments, pole_density
from rockslice_gui.core.rockmass.markland import MarklandNet, line_axis
from rockslice_gui.core.rockmass.stereonet import (
    PROJECTIONS,
    StereonetContent,
    StereonetSet,
    axes_xy,
    fisher_cone_angle,
    great_circle,
    plane_at,
    pole_axes,
    pole_xy,
    rose_angle,
    rose_counts,
    rose_xy,
    small_circle,
    von_mises_half_width,
)

from .markland_layer import markland_legend, paint_markland

__all__ = ["StereonetWidget"]

HIT_TOLERANCE = 6.0  # px: how near a pole, a handle or a trace a click must be
POLE_RADIUS = 3.5  # px
MEAN_RADIUS = 7.5  # px; the selected set's is larger
ROSE_BIN = 10.0  # deg


def _petal_arcs(k: int) -> list[tuple[float, float]]:
    """The arcs (start, span in degrees) of rose bin ``k``, centred on its angle (``rose_counts``):
    bin 0 is drawn both at 0° and at 180°, the same lines, within the upper half-disc."""
    if k == 0:
        return [(0.0, ROSE_BIN / 2.0), (180.0 - ROSE_BIN / 2.0, ROSE_BIN / 2.0)]
    return [(k * ROSE_BIN - ROSE_BIN / 2.0, ROSE_BIN)]


_INK = QColor("#1a1a1a")
_NET_LINE = QColor("#cfcfcf")
_PAPER = QColor("#ffffff")
_DENSITY_RAMP = ("#ececec", "#cfcfcf", "#ababab", "#858585", "#5e5e5e")  # grey: no set colour clashes
_CONTOUR_LINE = QColor("#3a3a3a")
_NAMES = {"equal-area": "Equal-area (Schmidt)", "equal-angle": "Equal-angle (Wulff)"}


@dataclass
class _SetShape:
    """One set's marks in net coordinates: mean pole, trace (great circle / 2-D line), cone or spread."""

    index: int
    colour: QColor
    name: str
    mean: np.ndarray
    trace: list[np.ndarray]
    cone: list[np.ndarray] = field(default_factory=list)
    spread: tuple[float, float] | None = None  # 2-D: the angles (deg) of the von Mises arc
    sample_mean: np.ndarray | None = None


@dataclass
class _Drag:
    index: int
    offset: QPointF  # the press point minus the mean pole's pixel, kept while dragging
    moved: bool = False


def _polygon(points: np.ndarray) -> QPolygonF:
    return QPolygonF([QPointF(float(x), float(y)) for x, y in points])


def _ramp(count: int) -> list[QColor]:
    """``count`` colours along the density ramp, light to dark."""
    stops = [QColor(c) for c in _DENSITY_RAMP]
    colours = []
    for k in range(count):
        t = (len(stops) - 1) * (k / (count - 1) if count > 1 else 0.0)
        low = min(int(t), len(stops) - 2)
        a, b, f = stops[low], stops[low + 1], t - low
        colours.append(
            QColor.fromRgbF(
                a.redF() + f * (b.redF() - a.redF()),
                a.greenF() + f * (b.greenF() - a.greenF()),
                a.blueF() + f * (b.blueF() - a.blueF()),
            )
        )
    return colours


def _arc_pieces(low: float, high: float) -> list[tuple[float, float]]:
    """The parts of the angle range [low, high] (deg, width <= 180) on the half circle [0, 180]."""
    pieces = []
    for shift in (-180.0, 0.0, 180.0):
        a, b = max(low + shift, 0.0), min(high + shift, 180.0)
        if b > a:
            pieces.append((a, b))
    return pieces


class StereonetWidget(QWidget):
    """A stereonet of a project's joint sets; see the module docstring for what it draws."""

    set_clicked = Signal(int)
    """A set's pole, mean pole or trace was clicked (the set's index); -1 for anything else."""
    set_dragged = Signal(int, float, float)
    """While dragging a set's mean pole: (set index, dip, dip direction); 2-D: (set index, angle, nan)."""
    drag_finished = Signal(int)
    """The mouse was released after dragging that set."""
    joint_clicked = Signal(int)
    """A joint's pole was clicked (its index in ``project.joints``)."""
    hover_changed = Signal(str)
    """The hover text changed (``hover_text``); empty when the cursor leaves the net."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setMouseTracking(True)
        self.setMinimumSize(220, 220)
        self._content = StereonetContent.empty()
        self._projection = "equal-area"
        self._net_visible = False
        self._contours = "none"
        self._selected: int | None = None
        self._hover = ""
        self._drag: _Drag | None = None
        self._dragged: tuple[int, tuple[float, ...]] | None = None  # (set, orientation) shown while dragging
        self._shapes: list[_SetShape] = []
        self._joint_xy = np.zeros((0, 2))
        self._net_lines: list[np.ndarray] = []
        self._net_picture: tuple[tuple, QPixmap] | None = None  # the 10 deg net, drawn once a size
        self._density: tuple[DensityGrid, QImage, list[np.ndarray]] | None = None
        self._polygons: dict[int, tuple[np.ndarray, tuple[float, float, float], QPolygonF]] = {}
        self._markland: list[MarklandNet] = []
        self._markland_lines: list[tuple[np.ndarray, bool]] = []
        self._layers: tuple[tuple, list[QPixmap]] | None = None  # what a drag does not move (``_paint_3d``)
        self._rebuild()

    # --- the interface the window uses ------------------------------------------------------------

    def set_content(self, content: StereonetContent) -> None:
        """Show these sets and joints. A drag in progress goes on if its set is still there."""
        self._layers = None
        dimension_kept = content.dimension == self._content.dimension
        self._content = content
        if self._drag is not None and (not dimension_kept or self._drag.index >= len(content.sets)):
            self._drag = None
        if self._drag is None:
            self._dragged = None
        self._density = None
        self._rebuild()

    def content(self) -> StereonetContent:
        return self._content

    def set_markland(self, nets: list[MarklandNet], lines: list[tuple[float, float, bool]] = ()) -> None:
        """Draw Markland's test for these slope faces and the lines of intersection ``(trend,
        plunge, passes the wedge test)`` (``markland_layer``); ``[]`` for none."""
        self._layers = None
        self._markland = list(nets)
        self._markland_lines = [
            (np.array([x, y]), sliding)
            for trend, plunge, sliding in lines
            for x, y in [axes_xy(np.array(line_axis(trend, plunge)), self._projection)]
        ]
        self.update()

    def markland(self) -> list[MarklandNet]:
        return self._markland

    def set_selected_set(self, index: int | None) -> None:
        """Emphasise this set (``None`` or -1: none). Emits nothing: this is the table's selection."""
        self._layers = None
        self._selected = None if index is None or index < 0 else index
        self.update()

    def selected_set(self) -> int | None:
        return self._selected

    def set_projection(self, projection: str) -> None:
        """``"equal-area"`` (Schmidt, the default) or ``"equal-angle"`` (Wulff)."""
        if projection not in PROJECTIONS:
            raise ValueError(f"projection must be one of {PROJECTIONS}, got {projection!r}")
        self._layers = None
        self._projection = projection
        self._density = None
        self._rebuild()

    def projection(self) -> str:
        return self._projection

    def set_net_visible(self, visible: bool) -> None:
        """Show or hide the 10 deg net (3-D) or the 10 deg rays (2-D)."""
        self._layers = None
        self._net_visible = bool(visible)
        self.update()

    def set_contours(self, method: str) -> None:
        """Pole density contours: ``"none"``, ``"kamb"`` or ``"1%"`` (3-D only)."""
        if method != "none" and method not in DENSITY_METHODS:
            raise ValueError(f"contours must be 'none' or one of {DENSITY_METHODS}, got {method!r}")
        self._layers = None
        self._contours = method
        self._density = None
        self.update()

    def hover_text(self) -> str:
        """The orientation under the cursor, e.g. ``"dip 34° / dip direction 212°"``; ``""`` off the net."""
        return self._hover

    def net_to_widget(self, x: float, y: float) -> QPointF:
        """The widget pixel of the net point ``(x East, y North)`` (2-D: the rose's x and y)."""
        cx, cy, radius = self._frame()
        return QPointF(cx + radius * x, cy - radius * y)

    def widget_to_net(self, point: QPointF) -> tuple[float, float]:
        """The net point at a widget pixel; the inverse of ``net_to_widget``."""
        cx, cy, radius = self._frame()
        return (point.x() - cx) / radius, (cy - point.y()) / radius

    def sizeHint(self) -> QSize:
        return QSize(440, 440) if self._content.dimension == 3 else QSize(480, 320)

    # --- geometry -----------------------------------------------------------------------------

    def _fonts(self) -> tuple[QFont, QFont, QFont]:
        """(the N/E/S/W labels, tick and set labels, corner texts): all >= 10 pt for a projector."""
        base = QFont(self.font())
        big, normal, small = QFont(base), QFont(base), QFont(base)
        big.setPointSizeF(14.0)
        big.setBold(True)
        normal.setPointSizeF(11.0)
        small.setPointSizeF(10.0)
        return big, normal, small

    def _frame(self) -> tuple[float, float, float]:
        """Centre pixel and radius of the primitive: as large as the margins allow, centred."""
        big, normal, _ = self._fonts()
        if self._content.dimension == 3:
            margin = 14.0 + 1.3 * QFontMetricsF(big).height()
            radius = max(10.0, (min(self.width(), self.height()) - 2.0 * margin) / 2.0)
            return self.width() / 2.0, self.height() / 2.0, radius
        metrics = QFontMetricsF(normal)
        side = 24.0 + metrics.horizontalAdvance("180°")
        top = 16.0 + 1.2 * metrics.height()
        radius = max(10.0, min((self.width() - 2.0 * side) / 2.0, self.height() - top - side))
        return self.width() / 2.0, self.height() / 2.0 + (radius + top - side) / 2.0, radius

    def _pixels(self, xy: np.ndarray) -> np.ndarray:
        cx, cy, radius = self._frame()
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        return np.column_stack([cx + radius * xy[:, 0], cy - radius * xy[:, 1]])

    def _orientation_of(self, marks: StereonetSet) -> tuple[float, ...]:
        if self._dragged is not None and self._dragged[0] == marks.index:
            return self._dragged[1]
        return marks.orientation

    def _shape(self, marks: StereonetSet) -> _SetShape:
        orientation = self._orientation_of(marks)
        colour = QColor(marks.colour)
        if self._content.dimension == 2:
            (angle,) = orientation
            spread = None
            if marks.kappa is not None:
                width = min(von_mises_half_width(marks.kappa), 90.0)
                spread = (angle - width, angle + width)
            sample = None if marks.sample_mean is None else np.array(rose_xy(marks.sample_mean[0], 1.0))
            tip = np.array(rose_xy(angle, 1.0))
            return _SetShape(
                marks.index, colour, marks.name, tip, [np.array([[0.0, 0.0], tip])], [], spread, sample
            )
        dip, dip_direction = orientation
        mean = np.array(pole_xy(dip, dip_direction, self._projection))
        cone = []
        if marks.kappa is not None and (half_angle := fisher_cone_angle(marks.kappa)) < 90.0:
            cone = small_circle(pole_axes(dip, dip_direction), half_angle, self._projection)
        sample = None
        if marks.sample_mean is not None:
            sample = np.array(pole_xy(*marks.sample_mean, self._projection))
        trace = [great_circle(dip, dip_direction, self._projection)]
        return _SetShape(marks.index, colour, marks.name, mean, trace, cone, None, sample)

    def _rebuild(self) -> None:
        """Recompute every mark in net coordinates (after new content or a new projection)."""
        self._polygons.clear()
        self._net_picture = None
        content = self._content
        self._shapes = [self._shape(marks) for marks in content.sets]
        if content.dimension == 3:
            o = content.joint_orientations
            self._joint_xy = np.column_stack(pole_xy(o[:, 0], o[:, 1], self._projection)).reshape(-1, 2)
            self._net_lines = self._net_3d()
        else:
            self._joint_xy = np.column_stack(rose_xy(content.joint_orientations[:, 0])).reshape(-1, 2)
            self._net_lines = [np.array([[0.0, 0.0], rose_xy(a)]) for a in range(10, 180, 10)]
        self.update()

    def _net_3d(self) -> list[np.ndarray]:
        """The 10 deg net: great circles of N-S striking planes and small circles about the N-S axis."""
        lines = [
            great_circle(dip, direction, self._projection)
            for dip in range(10, 90, 10)
            for direction in (90, 270)
        ]
        lines += [great_circle(90, 90, self._projection), great_circle(90, 0, self._projection)]
        for half_angle in range(10, 90, 10):
            lines += small_circle((1.0, 0.0, 0.0), half_angle, self._projection)
        return lines

    def _density_layer(self) -> tuple[DensityGrid, QImage, list[np.ndarray]] | None:
        """The density grid, its banded raster and its contour segments, computed once per content."""
        content = self._content
        if self._contours == "none" or content.dimension != 3 or content.joint_orientations.shape[0] == 0:
            return None
        if self._density is None:
            o = content.joint_orientations
            grid = pole_density(o[:, 0], o[:, 1], self._contours, self._projection)
            bands = np.searchsorted(np.asarray(grid.levels), grid.values, side="right")
            table = np.zeros((len(grid.levels) + 1, 4), dtype=np.uint8)
            for k, colour in enumerate(_ramp(len(grid.levels)), start=1):
                table[k] = (colour.red(), colour.green(), colour.blue(), 150)
            rgba = np.ascontiguousarray(table[bands][::-1])  # image rows run from the top (y = 1) down
            height, width = bands.shape
            image = QImage(rgba.data, width, height, 4 * width, QImage.Format.Format_RGBA8888).copy()
            lines = [contour_segments(grid.x, grid.y, grid.values, level) for level in grid.levels]
            self._density = (grid, image, lines)
        return self._density

    # --- hit testing ----------------------------------------------------------------------------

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

    # --- mouse ----------------------------------------------------------------------------------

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
            self.joint_clicked.emit(joint)
            self.set_clicked.emit(index)
            return
        self.set_selected_set(index)
        if kind == "mean":
            shape = next(s for s in self._shapes if s.index == index)
            self._drag = _Drag(index, position - self.net_to_widget(*shape.mean))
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
            elif hit[0] == "mean":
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
        self._dragged = (index, orientation)
        self._drag.moved = True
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
        if drag.moved:
            self.drag_finished.emit(drag.index)
        else:  # a click on the mean pole: nothing was dragged
            self._dragged = None

    def leaveEvent(self, event: QEvent) -> None:
        if self._drag is None:
            self._set_hover("")
        super().leaveEvent(event)

    # --- painting -------------------------------------------------------------------------------

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.setRenderHint(QPainter.RenderHint.TextAntialiasing)
        painter.fillRect(self.rect(), _PAPER)
        if self._content.dimension == 3:
            self._paint_3d(painter)
        else:
            self._paint_2d(painter)
        self._paint_corners(painter)
        painter.end()

    def _disc(self) -> QPainterPath:
        cx, cy, radius = self._frame()
        path = QPainterPath()
        if self._content.dimension == 3:
            path.addEllipse(QPointF(cx, cy), radius, radius)
        else:
            path.moveTo(cx + radius, cy)
            path.arcTo(QRectF(cx - radius, cy - radius, 2 * radius, 2 * radius), 0.0, 180.0)
            path.closeSubpath()
        return path

    def _polyline(self, painter: QPainter, line: np.ndarray) -> None:
        """Draw a polyline in net coordinates; its pixels are kept until the marks or the size change
        (turning hundreds of points into a QPolygonF is most of a paint's cost)."""
        frame = self._frame()
        cached = self._polygons.get(id(line))
        if cached is None or cached[0] is not line or cached[1] != frame:
            cached = (line, frame, _polygon(self._pixels(line)))
            self._polygons[id(line)] = cached
        painter.drawPolyline(cached[2])

    def _paint_3d(self, painter: QPainter) -> None:
        """Density, net, Markland; cones under the traces; the primitive; poles; mean poles. While
        the selected set's mean pole is dragged, all but that set's marks are pictures drawn once
        (``_drag_layers``): a move repaints only what it moves, in the same order."""
        dragged = self._drag.index if self._drag is not None and self._drag.index == self._selected else None
        if dragged is None:
            self._paint_under(painter)
            self._paint_cones(painter, lambda shape: True)
            self._paint_traces(painter, lambda shape: True)
            self._paint_over(painter)
            self._paint_means(painter)
            return
        below, between, above = self._drag_layers(dragged)
        painter.drawPixmap(0, 0, below)
        self._paint_cones(painter, lambda shape: shape.index == dragged)
        painter.drawPixmap(0, 0, between)
        self._paint_traces(painter, lambda shape: shape.index == dragged)
        painter.drawPixmap(0, 0, above)
        self._paint_means(painter, lambda shape: shape.index == dragged)

    def _drag_layers(self, dragged: int) -> list[QPixmap]:
        """What lies below the dragged set's cone, between its cone and its trace, and between its
        trace and its mean pole, as transparent pictures of the widget (kept for the drag)."""
        ratio = self.devicePixelRatioF()
        key = (dragged, self.width(), self.height(), ratio)
        if self._layers is not None and self._layers[0] == key:
            return self._layers[1]

        def others(shape: _SetShape) -> bool:
            return shape.index != dragged

        parts = (
            lambda p: (self._paint_under(p), self._paint_cones(p, lambda shape: shape.index < dragged)),
            lambda p: (
                self._paint_cones(p, lambda shape: shape.index > dragged),
                self._paint_traces(p, others),
            ),
            lambda p: (self._paint_over(p), self._paint_means(p, others)),
        )
        pictures = []
        for part in parts:
            picture = QPixmap(round(self.width() * ratio), round(self.height() * ratio))
            picture.setDevicePixelRatio(ratio)
            picture.fill(Qt.GlobalColor.transparent)
            painter = QPainter(picture)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing)
            painter.setRenderHint(QPainter.RenderHint.TextAntialiasing)
            part(painter)
            painter.end()
            pictures.append(picture)
        self._layers = (key, pictures)
        return pictures

    def _paint_under(self, painter: QPainter) -> None:
        density = self._density_layer()
        if density is not None:
            self._paint_density(painter, *density)
        if self._net_visible:
            painter.drawPixmap(0, 0, self._net_pixmap())
        paint_markland(painter, self._polyline, self._markland, self._markland_lines)

    def _paint_cones(self, painter: QPainter, keep) -> None:
        for shape in self._shapes:
            if keep(shape):
                painter.setPen(QPen(shape.colour, 2.0, Qt.PenStyle.DashLine))
                for line in shape.cone:
                    self._polyline(painter, line)

    def _paint_traces(self, painter: QPainter, keep) -> None:
        painter.setBrush(Qt.BrushStyle.NoBrush)
        for shape in self._by_emphasis():
            if keep(shape):
                width = 4.5 if shape.index == self._selected else 2.5
                painter.setPen(QPen(shape.colour, width, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
                for line in shape.trace:
                    self._polyline(painter, line)

    def _paint_over(self, painter: QPainter) -> None:
        self._paint_primitive(painter)  # under the poles: a horizontal joint's pole is at its centre
        self._paint_poles(painter)

    def _net_pixmap(self) -> QPixmap:
        """The 10 deg net's lines as a transparent picture of the widget's size, drawn once for a
        size and projection and then only copied: a pole drag repaints the net many times a second
        and its hundreds of polyline points are the same each time."""
        ratio = self.devicePixelRatioF()
        key = (self._frame(), self._projection, self.width(), self.height(), ratio)
        if self._net_picture is None or self._net_picture[0] != key:
            picture = QPixmap(round(self.width() * ratio), round(self.height() * ratio))
            picture.setDevicePixelRatio(ratio)
            picture.fill(Qt.GlobalColor.transparent)
            painter = QPainter(picture)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing)
            painter.setPen(QPen(_NET_LINE, 1.0))
            for line in self._net_lines:
                painter.drawPolyline(_polygon(self._pixels(line)))
            painter.end()
            self._net_picture = (key, picture)
        return self._net_picture[1]

    def _by_emphasis(self) -> list[_SetShape]:
        """The sets, the selected one last (drawn on top)."""
        return sorted(self._shapes, key=lambda shape: shape.index == self._selected)

    def _paint_density(
        self, painter: QPainter, grid: DensityGrid, image: QImage, lines: list[np.ndarray]
    ) -> None:
        cx, cy, radius = self._frame()
        half_cell = 1.0 / (grid.x.size - 1)  # image pixels are centred on the grid's nodes
        reach = radius * (1.0 + half_cell)
        painter.save()
        painter.setClipPath(self._disc())
        painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform)
        painter.drawImage(QRectF(cx - reach, cy - reach, 2 * reach, 2 * reach), image)
        for k, segments in enumerate(lines):
            if segments.shape[0] == 0:
                continue
            strong = k == len(lines) - 1
            painter.setPen(QPen(_CONTOUR_LINE, 1.8 if strong else 1.1))
            ends = self._pixels(segments.reshape(-1, 2)).reshape(-1, 4)
            painter.drawLines([QLineF(*map(float, end)) for end in ends])
        painter.restore()

    def _paint_poles(self, painter: QPainter) -> None:
        if self._joint_xy.shape[0] == 0:
            return
        pixels = self._pixels(self._joint_xy)
        colours = np.asarray(self._content.joint_colours)
        emphasised = np.zeros(colours.shape, dtype=bool)
        if self._selected is not None:
            emphasised = self._content.joint_sets == self._selected  # the selected set's poles are larger
        for colour in dict.fromkeys(self._content.joint_colours):
            for larger in (False, True):
                rows = np.flatnonzero((colours == colour) & (emphasised == larger))
                if not len(rows):
                    continue
                # a round point as wide as the pole: one call for a thousand poles, not one each
                # (each call into Qt lets a slicing thread take the interpreter lock: issue 24)
                width = 2.0 * (POLE_RADIUS + (1.0 if larger else 0.0))
                painter.setPen(QPen(QColor(colour), width, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
                painter.drawPoints(_polygon(pixels[rows]))

    def _paint_means(self, painter: QPainter, keep=lambda shape: True) -> None:
        _, normal, _ = self._fonts()
        for shape in self._by_emphasis():
            if not keep(shape):
                continue
            selected = shape.index == self._selected
            if shape.sample_mean is not None:
                sx, sy = self._pixels(shape.sample_mean)[0]
                painter.setPen(QPen(shape.colour.darker(130), 2.0))
                painter.drawLine(QPointF(sx - 6, sy), QPointF(sx + 6, sy))
                painter.drawLine(QPointF(sx, sy - 6), QPointF(sx, sy + 6))
            centre = QPointF(*self._pixels(shape.mean)[0])
            radius = MEAN_RADIUS + (2.0 if selected else 0.0)
            if selected:
                halo = QColor(shape.colour)
                halo.setAlpha(70)
                painter.setPen(Qt.PenStyle.NoPen)
                painter.setBrush(halo)
                painter.drawEllipse(centre, radius + 6.0, radius + 6.0)
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.setPen(QPen(_PAPER, 3.0))  # a white ring parts the marker from its own poles
            painter.drawEllipse(centre, radius + 2.0, radius + 2.0)
            painter.setPen(QPen(_INK, 2.5 if selected else 1.5))
            painter.setBrush(shape.colour)
            painter.drawEllipse(centre, radius, radius)
            if self._content.dimension == 3:  # 2-D names go in the legend under the rose
                place = self._name_place(centre, radius, shape.name, normal)
                self._label(painter, place, shape.name, normal, shape.colour.darker(150))

    def _paint_primitive(self, painter: QPainter) -> None:
        cx, cy, radius = self._frame()
        big, _, _ = self._fonts()
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(QPen(_INK, 2.0))
        painter.drawEllipse(QPointF(cx, cy), radius, radius)
        painter.drawLine(QPointF(cx - 6, cy), QPointF(cx + 6, cy))  # the centre
        painter.drawLine(QPointF(cx, cy - 6), QPointF(cx, cy + 6))
        for azimuth in range(0, 360, 10):
            a = math.radians(azimuth)
            length = 10.0 if azimuth % 90 == 0 else 5.0
            painter.setPen(QPen(_INK, 2.0 if azimuth % 90 == 0 else 1.2))
            inner = QPointF(cx + radius * math.sin(a), cy - radius * math.cos(a))
            outer = QPointF(cx + (radius + length) * math.sin(a), cy - (radius + length) * math.cos(a))
            painter.drawLine(inner, outer)
        gap = radius + 12.0 + 0.6 * QFontMetricsF(big).height()
        for text, (dx, dy) in (("N", (0, -1)), ("E", (1, 0)), ("S", (0, 1)), ("W", (-1, 0))):
            self._label(painter, QPointF(cx + dx * gap, cy + dy * gap), text, big, _INK)

    def _paint_2d(self, painter: QPainter) -> None:
        cx, cy, radius = self._frame()
        _, normal, _ = self._fonts()
        box = QRectF(cx - radius, cy - radius, 2 * radius, 2 * radius)
        painter.setPen(QPen(_NET_LINE, 1.0))
        if self._net_visible:
            for line in self._net_lines:
                self._polyline(painter, line)
            painter.drawArc(box.adjusted(radius / 2, radius / 2, -radius / 2, -radius / 2), 0, 180 * 16)
        self._paint_petals(painter, box)
        for shape in self._by_emphasis():
            selected = shape.index == self._selected
            if shape.spread is not None:
                painter.setPen(QPen(shape.colour, 4.0, Qt.PenStyle.SolidLine, Qt.PenCapStyle.FlatCap))
                outside = box.adjusted(-9, -9, 9, 9)
                for a, b in _arc_pieces(*shape.spread):
                    painter.drawArc(outside, round(a * 16), round((b - a) * 16))
            width = 4.5 if selected else 2.5
            painter.setPen(QPen(shape.colour, width, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
            for line in shape.trace:
                self._polyline(painter, line)
        self._paint_poles(painter)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.setPen(QPen(_INK, 2.0))
        painter.drawPath(self._disc())
        for angle in range(0, 181, 10):
            a = math.radians(angle)
            length = 10.0 if angle % 30 == 0 else 5.0
            direction = QPointF(math.cos(a), -math.sin(a))
            painter.drawLine(
                QPointF(cx, cy) + radius * direction, QPointF(cx, cy) + (radius + length) * direction
            )
            if angle % 30 == 0:
                reach = radius + 16.0 + 0.5 * QFontMetricsF(normal).horizontalAdvance("180°")
                self._label(painter, QPointF(cx, cy) + reach * direction, f"{angle}°", normal, _INK)
        self._paint_means(painter)

    def _paint_petals(self, painter: QPainter, box: QRectF) -> None:
        """Each set's (and the unassigned joints') rose: area-true petals of 10 deg bins."""
        content = self._content
        if content.joint_orientations.shape[0] == 0:
            return
        groups = {}
        for colour in dict.fromkeys(content.joint_colours):
            mask = np.asarray(content.joint_colours) == colour
            groups[colour] = rose_counts(content.joint_orientations[mask, 0], ROSE_BIN)
        peak = max(int(counts.max()) for counts in groups.values())
        cx, cy = box.center().x(), box.center().y()
        for colour, counts in groups.items():
            fill, edge = QColor(colour), QColor(colour)
            fill.setAlpha(80)
            painter.setPen(QPen(edge, 1.2))
            painter.setBrush(fill)
            for k in np.flatnonzero(counts):
                r = box.width() / 2.0 * math.sqrt(counts[k] / peak)
                for start, span in _petal_arcs(int(k)):
                    petal = QPainterPath(QPointF(cx, cy))
                    petal.arcTo(QRectF(cx - r, cy - r, 2 * r, 2 * r), start, span)
                    petal.closeSubpath()
                    painter.drawPath(petal)

    def _free_width(self, top: float, bottom: float) -> float:
        """How wide a text row between ``top`` and ``bottom`` may be at the left or right edge (the net
        is symmetric) without touching the net, its ticks or its N/E/S/W labels (3-D)."""
        cx, cy, radius = self._frame()
        big, _, _ = self._fonts()
        metrics = QFontMetricsF(big)
        reach = radius + 12.0
        gap = reach + 0.6 * metrics.height()
        half_w, half_h = metrics.horizontalAdvance("W") / 2.0 + 6.0, metrics.height() / 2.0

        def meets(low: float, high: float) -> bool:
            return top < high and bottom > low

        dy = 0.0 if top <= cy <= bottom else min(abs(top - cy), abs(bottom - cy))
        limit = cx - math.sqrt(reach**2 - dy**2) if dy < reach else cx
        for centre_y in (cy - gap, cy + gap):  # N and S
            if meets(centre_y - half_h, centre_y + half_h):
                limit = min(limit, cx - half_w)
        if meets(cy - half_h, cy + half_h):  # W or E
            limit = min(limit, cx - gap - half_w)
        return max(0.0, limit - 6.0)

    def _corner_text(self, painter: QPainter, lines: list[str], corner: str, font: QFont) -> None:
        """Lines of text in a corner ("bottom-left", "bottom-right"), each elided to the room it has."""
        metrics = QFontMetricsF(font)
        painter.setFont(font)
        painter.setPen(QColor("#505050"))
        pad, height = 6.0, metrics.height()
        for row, text in enumerate(reversed(lines)):
            bottom = self.height() - pad - row * height
            if self._content.dimension == 3:
                room = self._free_width(bottom - height, bottom)
            else:
                room = self.width() - 2.0 * pad
            shown = metrics.elidedText(text, Qt.TextElideMode.ElideRight, room)
            x = pad if corner.endswith("left") else self.width() - pad - metrics.horizontalAdvance(shown)
            painter.drawText(QPointF(x, bottom - metrics.descent()), shown)

    def _paint_hover(self, painter: QPainter, font: QFont) -> None:
        """The hover text in a box at the top left, on two lines when one does not fit beside the net."""
        metrics = QFontMetricsF(font)
        pad = 6.0
        lines = [self._hover]
        if self._content.dimension == 3:
            room = self._free_width(4.0, 4.0 + metrics.height() + pad)
            if metrics.horizontalAdvance(self._hover) + 2 * pad > room:
                lines = self._hover.split(" / ")
        width = max(metrics.horizontalAdvance(line) for line in lines) + 2 * pad
        box = QRectF(4.0, 4.0, width, len(lines) * metrics.height() + pad)
        painter.setPen(QPen(QColor("#b0b0b0"), 1.0))
        painter.setBrush(QColor(255, 255, 255, 230))
        painter.drawRoundedRect(box, 4.0, 4.0)
        painter.setPen(_INK)
        painter.setFont(font)
        painter.drawText(box, Qt.AlignmentFlag.AlignCenter, "\n".join(lines))

    def _paint_legend(self, painter: QPainter, font: QFont) -> None:
        """2-D: a row (or rows) of the sets' colours and names under the rose's diameter."""
        if not self._shapes:
            return
        cx, cy, _ = self._frame()
        metrics = QFontMetricsF(font)
        items = [(shape, metrics.horizontalAdvance(shape.name) + 18.0) for shape in self._shapes]
        rows: list[list[tuple[_SetShape, float]]] = [[]]
        for item in items:
            if rows[-1] and sum(w + 16.0 for _, w in rows[-1]) + item[1] > self.width() - 12.0:
                rows.append([])
            rows[-1].append(item)
        y = cy + 0.5 * metrics.height() + 10.0
        for row in rows:
            x = cx - (sum(w for _, w in row) + 16.0 * (len(row) - 1)) / 2.0
            for shape, width in row:
                selected = shape.index == self._selected
                painter.setPen(QPen(_INK, 2.0 if selected else 1.0))
                painter.setBrush(shape.colour)
                painter.drawEllipse(QPointF(x + 6.0, y + metrics.height() / 2.0), 5.5, 5.5)
                bold = QFont(font)
                bold.setBold(selected)
                painter.setFont(bold)
                painter.setPen(shape.colour.darker(150))
                painter.drawText(QPointF(x + 16.0, y + metrics.ascent()), shape.name)
                x += width + 16.0
            y += metrics.height() + 2.0

    def _paint_corners(self, painter: QPainter) -> None:
        _, normal, small = self._fonts()
        if self._hover:
            self._paint_hover(painter, small)
        if self._content.dimension == 2:
            self._paint_legend(painter, normal)
            self._corner_text(painter, ["Line directions: angle from +x"], "bottom-left", small)
            return
        caption = [_NAMES[self._projection], "lower hemisphere"]
        if any(shape.cone for shape in self._shapes):
            caption.append("dashed: 95 % Fisher cone")
        caption += markland_legend(self._markland)
        self._corner_text(painter, caption, "bottom-left", small)
        density = self._density_layer()
        if density is not None and density[0].levels:
            grid = density[0]
            unit = "σ" if grid.unit == "sigma" else " %"
            name = "Kamb" if grid.method == "kamb" else "1 % circle"
            legend = [f"{name}, n = {grid.count}", f"contours every {grid.levels[0]:g}{unit}"]
            self._corner_text(painter, legend, "bottom-right", small)

    def _name_place(self, centre: QPointF, radius: float, text: str, font: QFont) -> QPointF:
        """Where a set's name goes: beside its mean pole, on the first side where it fits in the widget."""
        metrics = QFontMetricsF(font)
        half_width, half_height = metrics.horizontalAdvance(text) / 2.0 + 3.0, metrics.height() / 2.0
        reach_x, reach_y = radius + 4.0 + half_width, radius + half_height - 2.0
        for sx, sy in ((1, -1), (-1, -1), (1, 1), (-1, 1)):
            place = centre + QPointF(sx * reach_x, sy * reach_y)
            box = QRectF(place.x() - half_width, place.y() - half_height, 2 * half_width, 2 * half_height)
            if QRectF(self.rect()).contains(box):
                return place
        return centre + QPointF(reach_x, -reach_y)

    @staticmethod
    def _label(painter: QPainter, at: QPointF, text: str, font: QFont, colour: QColor) -> None:
        """Text with a white halo (readable over lines and poles), centred on ``at``."""
        metrics = QFontMetricsF(font)
        origin = at + QPointF(
            -metrics.horizontalAdvance(text) / 2.0, (metrics.ascent() - metrics.descent()) / 2.0
        )
        path = QPainterPath()
        path.addText(origin, font, text)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        halo = QPen(
            QBrush(_PAPER), 4.0, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap, Qt.PenJoinStyle.RoundJoin
        )
        painter.strokePath(path, halo)
        painter.fillPath(path, colour)
