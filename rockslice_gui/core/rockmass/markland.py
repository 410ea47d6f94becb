"""Markland's test on the stereonet: which joints could slide or topple out of a slope face.

The kinematic test a class does on the net before any block is cut (Markland 1972; Hoek & Bray
1981, ch. 3; Wyllie & Mah 2004, ch. 2.6), held against the block-by-block answer of
``core.stability``. For a slope face of dip ``psi_f`` and dip direction ``alpha_f`` and a
friction angle ``phi``:

* **planar sliding** on a plane (dip ``psi``, dip direction ``alpha``): it daylights
  (``psi < psi_f``), is steeper than friction (``psi > phi``) and dips within 20° of the face
  (``|alpha - alpha_f| <= 20°``). On a pole plot: the pole lies inside the *daylight envelope*
  (the poles of the planes whose dip vector lies in the face) and outside the *friction cone*
  (poles within ``phi`` of the vertical);
* **wedge sliding** on two planes: their line of intersection (trend ``t``, plunge ``p``) plunges
  less steeply than the face in its direction (``tan p < tan psi_f cos(t - alpha_f)``) and more
  steeply than friction (``p > phi``); on the net, the line plots between the face's great circle
  and the friction circle for lines (``90 - phi`` from the centre);
* **toppling** on a plane dipping into the face (``|alpha - alpha_f - 180| <= 10°``) with
  ``(90 - psi) + phi < psi_f`` (Goodman & Bray 1976's slip condition); its pole lies below the
  *slip limit*, the great circle of the plane dipping ``psi_f - phi`` towards ``alpha_f``.

The faces are the project's inclined construction joints (3-D; dip strictly between 0 and 90°),
each taken to face the way it dips, as a slope face does; ``phi`` is the least friction of the
project's other joints, the safe side when sets differ.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..geometry.joint import FaceKind, Joint
from ..geometry.orientation import normal_from_dip
from .stereonet import axes_xy, great_circle, small_circle

__all__ = [
    "LATERAL_LIMIT",
    "TOPPLING_LIMIT",
    "MarklandNet",
    "intersections",
    "line_axis",
    "markland_net",
    "planar_sliding",
    "slope_faces",
    "toppling",
    "wedge_sliding",
]

LATERAL_LIMIT = 20.0
"""Planar sliding: the plane dips within this many degrees of the face (Hoek & Bray)."""
TOPPLING_LIMIT = 10.0
"""Toppling: the plane dips within this many degrees of the face's opposite (Goodman & Bray)."""


def _angle_between(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


def planar_sliding(dip: float, dip_direction: float, face: tuple[float, float], friction: float) -> bool:
    """Markland's planar test for one plane against a face ``(dip, dip direction)``."""
    return friction < dip < face[0] and _angle_between(dip_direction, face[1]) <= LATERAL_LIMIT


def wedge_sliding(trend: float, plunge: float, face: tuple[float, float], friction: float) -> bool:
    """Markland's wedge test for a line of intersection (trend, plunge in degrees) against a face."""
    apparent = np.degrees(np.arctan(np.tan(np.radians(face[0])) * np.cos(np.radians(trend - face[1]))))
    return bool(friction < plunge < apparent)


def toppling(dip: float, dip_direction: float, face: tuple[float, float], friction: float) -> bool:
    """Goodman & Bray's toppling test for one plane against a face."""
    into = _angle_between(dip_direction, face[1] + 180.0) <= TOPPLING_LIMIT
    return into and (90.0 - dip) + friction < face[0]


def slope_faces(joints: Sequence[Joint]) -> list[tuple[float, float]]:
    """The inclined construction joints' ``(dip, dip direction)``: the faces Markland's test is for."""
    faces = []
    for joint in joints:
        dip = joint.orientation.get("dip")
        if joint.kind == FaceKind.CONSTRUCTION and dip is not None and 0.0 < dip < 90.0:
            faces.append((float(dip), float(joint.orientation["dip_direction"])))
    return faces


def line_axis(trend: float, plunge: float) -> tuple[float, float, float]:
    """The unit vector of a line (degrees) in the 3-D frame (x North, y East, z down)."""
    t, p = np.radians(trend), np.radians(plunge)
    return (float(np.cos(p) * np.cos(t)), float(np.cos(p) * np.sin(t)), float(np.sin(p)))


def intersections(planes: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """The lines of intersection ``(trend, plunge)`` of every pair of distinct, non-parallel planes
    given as ``(dip, dip direction)``: the lines a wedge on those two planes would slide along."""
    normals = [normal_from_dip(dip, direction) for dip, direction in dict.fromkeys(planes)]
    lines = []
    for i in range(len(normals)):
        for j in range(i + 1, len(normals)):
            line = np.cross(normals[i], normals[j])
            length = float(np.linalg.norm(line))
            if length < 1e-9:
                continue
            line = line / length if line[2] >= 0.0 else -line / length
            trend = float(np.degrees(np.arctan2(line[1], line[0])) % 360.0)
            lines.append((trend, float(np.degrees(np.arcsin(min(line[2], 1.0))))))
    return lines


@dataclass(frozen=True, eq=False)
class MarklandNet:
    """The curves of Markland's test for one face, as net polylines (``(m, 2)``, x East, y North).

    ``face_trace``: the face's great circle; ``daylight``: the daylight envelope (poles);
    ``friction_cone``: poles within ``friction`` of the vertical; ``line_friction``: lines
    plunging ``friction`` (the wedge test's circle); ``slip_limit``: the toppling limit's great
    circle; ``lateral``: the planar test's ±20° limits, from the centre to the envelope.
    """

    face: tuple[float, float]
    friction: float
    face_trace: np.ndarray
    daylight: np.ndarray
    friction_cone: list[np.ndarray]
    line_friction: list[np.ndarray]
    slip_limit: np.ndarray | None
    lateral: list[np.ndarray]


def _daylight(face: tuple[float, float], projection: str, points: int = 181) -> np.ndarray:
    """The poles of the planes whose dip vector lies in the face: for each trend within 90° of the
    face's dip direction, the line of the face in that trend (plunge ``arctan(tan psi_f cos dt)``)
    is a dip vector, and its plane's pole is 90° from it, opposite in trend."""
    turns = np.linspace(-90.0, 90.0, points)
    trend = np.radians(face[1] + turns)
    plunge = np.arctan(np.tan(np.radians(face[0])) * np.cos(np.radians(turns)))
    pole_plunge, pole_trend = np.pi / 2 - plunge, trend + np.pi
    axes = np.column_stack(
        [
            np.cos(pole_plunge) * np.cos(pole_trend),
            np.cos(pole_plunge) * np.sin(pole_trend),
            np.sin(pole_plunge),
        ]
    )
    return np.column_stack(axes_xy(axes, projection))


def markland_net(face: tuple[float, float], friction: float, projection: str = "equal-area") -> MarklandNet:
    """The curves of Markland's test for a face ``(dip, dip direction)`` and a friction angle."""
    vertical = (0.0, 0.0, 1.0)
    daylight = _daylight(face, projection)  # one point a degree of trend, -90 to +90
    ends = (daylight[90 - int(LATERAL_LIMIT)], daylight[90 + int(LATERAL_LIMIT)])
    lateral = [np.outer([0.0, 1.0], end) for end in ends]  # radial: a trend is a straight line
    slip = face[0] - friction
    return MarklandNet(
        face=face,
        friction=friction,
        face_trace=great_circle(face[0], face[1], projection),
        daylight=daylight,
        friction_cone=small_circle(vertical, friction, projection),
        line_friction=small_circle(vertical, 90.0 - friction, projection),
        slip_limit=great_circle(slip, face[1], projection) if slip > 0.0 else None,
        lateral=lateral,
    )
