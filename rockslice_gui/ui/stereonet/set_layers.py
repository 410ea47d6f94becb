"""The stereonet's set layers: every joint's pole, each set's mean pole (with the cross of its
joints' mean), the great circle of its mean plane and its 95 % Fisher cone; in 2-D the rose's
petals, lines, handles and von Mises arcs. Mixed into ``StereonetWidget`` (``net``), whose
frame and polylines they use.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPainterPath, QPen, QPolygonF

from rockslice_gui.core.rockmass.stereonet import (
    StereonetSet,
    fisher_cone_angle,
    great_circle,
    pole_axes,
    pole_xy,
    rose_counts,
    rose_xy,
    small_circle,
    von_mises_half_width,
)

from .style import INK, MEAN_RADIUS, PAPER, POLE_RADIUS

ROSE_BIN = 10.0  # deg


def _petal_arcs(k: int) -> list[tuple[float, float]]:
    """The arcs (start, span in degrees) of rose bin ``k``, centred on its angle (``rose_counts``):
    bin 0 is drawn both at 0° and at 180°, the same lines, within the upper half-disc."""
    if k == 0:
        return [(0.0, ROSE_BIN / 2.0), (180.0 - ROSE_BIN / 2.0, ROSE_BIN / 2.0)]
    return [(k * ROSE_BIN - ROSE_BIN / 2.0, ROSE_BIN)]


@dataclass
class SetShape:
    """One set's marks in net coordinates: mean pole, trace (great circle / 2-D line), cone or spread."""

    index: int
    colour: QColor
    name: str
    mean: np.ndarray
    trace: list[np.ndarray]
    cone: list[np.ndarray] = field(default_factory=list)
    spread: tuple[float, float] | None = None  # 2-D: the angles (deg) of the von Mises arc
    sample_mean: np.ndarray | None = None


def arc_pieces(low: float, high: float) -> list[tuple[float, float]]:
    """The parts of the angle range [low, high] (deg, width <= 180) on the half circle [0, 180]."""
    pieces = []
    for shift in (-180.0, 0.0, 180.0):
        a, b = max(low + shift, 0.0), min(high + shift, 180.0)
        if b > a:
            pieces.append((a, b))
    return pieces


class SetLayers:
    """The set marks of ``StereonetWidget``: computed in net coordinates, painted in pixels."""

    def _orientation_of(self, marks: StereonetSet) -> tuple[float, ...]:
        if self._dragged is not None and self._dragged[0] == marks.index:
            return self._dragged[1]
        return marks.orientation

    def _shape(self, marks: StereonetSet) -> SetShape:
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
            return SetShape(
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
        return SetShape(marks.index, colour, marks.name, mean, trace, cone, None, sample)

    def _by_emphasis(self) -> list[SetShape]:
        """The sets, the selected one last (drawn on top)."""
        return sorted(self._shapes, key=lambda shape: shape.index == self._selected)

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
                painter.drawPoints(QPolygonF([QPointF(float(x), float(y)) for x, y in pixels[rows]]))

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
            painter.setPen(QPen(PAPER, 3.0))  # a white ring parts the marker from its own poles
            painter.drawEllipse(centre, radius + 2.0, radius + 2.0)
            painter.setPen(QPen(INK, 2.5 if selected else 1.5))
            painter.setBrush(shape.colour)
            painter.drawEllipse(centre, radius, radius)
            if self._content.dimension == 3:  # 2-D names go in the legend under the rose
                place = self._name_place(centre, radius, shape.name, normal)
                self._label(painter, place, shape.name, normal, shape.colour.darker(150))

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
