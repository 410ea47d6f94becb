"""Joints as the slicer sees them: a plane, an optional polygonal extent, and face properties.

A joint is the plane ``n . x = d`` (Eq. 4) with unit normal ``n``. A non-persistent joint also
carries its extent: the polygon's edges as inequalities ``a_j . x <= d_j`` in **global**
coordinates (Eq. 9-10 in the joint's local frame, moved to global coordinates by Eq. 14-15).
The same class serves 2-D (a line and a segment) and 3-D (a plane and a polygon).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from .orientation import line_frame, normal_from_angle, plane_frame

__all__ = [
    "FaceKind",
    "Joint",
    "JointExtent",
    "joint_2d",
    "joint_3d",
    "polygon_extent",
    "rectangle_extent",
    "same_joint",
    "segment_extent",
    "shared_prefix",
    "square_extent",
]


class FaceKind(IntEnum):
    """Where a block face came from (section 2.2: faces carry their joint's properties)."""

    DOMAIN = 0
    JOINT = 1
    BOUNDARY = 2
    CONSTRUCTION = 3

    @property
    def label(self) -> str:
        return self.name.lower()

    @classmethod
    def from_label(cls, label: str) -> FaceKind:
        return cls[label.upper()]


@dataclass(frozen=True, eq=False)
class JointExtent:
    """A joint's polygon (or 2-D segment) in global coordinates.

    ``edge_normals @ x <= edge_offsets`` holds inside the polygon (the ``a_bound``, ``d_bound``
    of Eq. 14-15). ``radius`` is the radius of the circle through the polygon's corners, centred
    on the joint centre: the joint's bounding sphere of Fig. 18a. ``size`` is the polygon's area
    (3-D) or the segment's length (2-D), used by the largest-first sequence (section 2.5).
    ``corners`` are the polygon's corners (or the segment's two ends), for drawing only.
    """

    edge_normals: np.ndarray
    edge_offsets: np.ndarray
    radius: float
    size: float
    corners: np.ndarray
    description: dict = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class Joint:
    """One joint: the plane ``normal . x = offset`` through ``centre``.

    ``index`` is the joint's position in the project's list of joints (the step log names joints
    by it); ``joint_set`` is the index of the joint set it belongs to, if any. ``boundary_side``
    only matters for ``kind == BOUNDARY``: ``"below"`` (the default) marks the deeper child —
    lower y in 2-D, larger z in 3-D, since z points down — as the boundary block; ``"above"`` the
    other one. A vertical boundary joint has no deeper side: ``"below"`` then names the side
    the normal points to.
    """

    normal: np.ndarray
    offset: float
    centre: np.ndarray
    kind: FaceKind = FaceKind.JOINT
    extent: JointExtent | None = None
    friction: float = 30.0
    cohesion: float = 0.0
    index: int = 0
    joint_set: int | None = None
    boundary_side: str = "below"
    orientation: dict = field(default_factory=dict)

    @property
    def dimension(self) -> int:
        return int(self.normal.shape[0])

    @property
    def size(self) -> float:
        """Area (3-D) or trace length (2-D) of the extent; infinite for a persistent joint."""
        return float("inf") if self.extent is None else self.extent.size

    def below_sign(self) -> float:
        """+1 if the side ``normal . x >= offset`` is the deeper one, else -1."""
        vertical = self.normal[-1]
        if self.dimension == 3:
            deeper = vertical  # z points down
        else:
            deeper = -vertical  # y points up
        return -1.0 if deeper < -1e-12 else 1.0


def same_joint(a: Joint, b: Joint) -> bool:
    """Whether two joints cut every block alike and leave the same step record.

    Plane, extent, kind, face properties and the index the step log names them by must all be
    equal, exactly: a joint that moved by a rounding error is a different joint.
    """
    same_fields = (a.index, a.joint_set, a.kind, a.friction, a.cohesion, a.boundary_side, a.offset) == (
        b.index,
        b.joint_set,
        b.kind,
        b.friction,
        b.cohesion,
        b.boundary_side,
        b.offset,
    )
    if not same_fields or not np.array_equal(a.normal, b.normal) or not np.array_equal(a.centre, b.centre):
        return False
    if a.extent is None or b.extent is None:
        return a.extent is b.extent
    return np.array_equal(a.extent.edge_normals, b.extent.edge_normals) and np.array_equal(
        a.extent.edge_offsets, b.extent.edge_offsets
    )


def shared_prefix(old: Sequence[Joint], new: Sequence[Joint]) -> int:
    """How many leading joints two joint sequences have in common (``same_joint``)."""
    shared = 0
    for a, b in zip(old, new, strict=False):
        if not same_joint(a, b):
            break
        shared += 1
    return shared


def _extent_from_local_edges(
    frame: np.ndarray,
    centre: np.ndarray,
    local_normals: np.ndarray,
    local_offsets: np.ndarray,
    local_corners: np.ndarray,
    size: float,
    description: dict,
) -> JointExtent:
    """Eq. 14-15: turn polygon edges given in the joint's local frame into global inequalities."""
    in_plane = frame[:, :-1]  # the local axes lying in the joint plane
    edge_normals = local_normals @ in_plane.T  # Eq. 14: a_bound = Q a_local (a_local has no normal part)
    edge_offsets = edge_normals @ centre + local_offsets  # Eq. 15
    corners = centre + local_corners @ in_plane.T
    radius = float(np.max(np.linalg.norm(local_corners, axis=1)))
    return JointExtent(edge_normals, edge_offsets, radius, size, corners, description)


def _rectangle_local(length: float, width: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    normals = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    offsets = np.array([length, width, length, width]) / 2.0
    corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float) * [length / 2, width / 2]
    return normals, offsets, corners


def rectangle_extent(frame: np.ndarray, centre: np.ndarray, length: float, width: float) -> JointExtent:
    """A rectangle of ``length`` along strike and ``width`` along dip (Fig. 14b)."""
    normals, offsets, corners = _rectangle_local(length, width)
    desc = {"shape": "rectangle", "length": length, "width": width}
    return _extent_from_local_edges(frame, centre, normals, offsets, corners, length * width, desc)


def square_extent(frame: np.ndarray, centre: np.ndarray, length: float) -> JointExtent:
    """A square of side ``length``, its sides along strike and dip."""
    normals, offsets, corners = _rectangle_local(length, length)
    desc = {"shape": "square", "length": length}
    return _extent_from_local_edges(frame, centre, normals, offsets, corners, length * length, desc)


def polygon_extent(frame: np.ndarray, centre: np.ndarray, sides: int, radius: float) -> JointExtent:
    """A regular ``sides``-gon circumscribing a disc of ``radius`` (Fig. 14a: the safe side).

    Every edge is at distance ``radius`` from the centre; the first edge's outward normal
    points along strike.
    """
    angles = 2.0 * np.pi * np.arange(sides) / sides
    normals = np.column_stack([np.cos(angles), np.sin(angles)])
    offsets = np.full(sides, float(radius))
    corner_angles = angles + np.pi / sides
    circumradius = radius / np.cos(np.pi / sides)
    corners = circumradius * np.column_stack([np.cos(corner_angles), np.sin(corner_angles)])
    area = sides * radius**2 * np.tan(np.pi / sides)
    desc = {"shape": "polygon", "sides": sides, "radius": radius}
    return _extent_from_local_edges(frame, centre, normals, offsets, corners, float(area), desc)


def segment_extent(frame: np.ndarray, centre: np.ndarray, length: float) -> JointExtent:
    """A 2-D joint's trace: a segment of ``length`` centred on the joint's point."""
    normals = np.array([[1.0], [-1.0]])
    offsets = np.full(2, length / 2.0)
    corners = np.array([[length / 2.0], [-length / 2.0]])
    return _extent_from_local_edges(
        frame, centre, normals, offsets, corners, float(length), {"length": length}
    )


def joint_3d(
    dip: float,
    dip_direction: float,
    point: np.ndarray | list[float],
    extent: dict | None = None,
    **properties,
) -> Joint:
    """A 3-D joint of given dip / dip direction (degrees) through ``point``.

    ``extent`` is ``None`` (persistent) or one of ``{"shape": "square", "length": L}``,
    ``{"shape": "rectangle", "length": L, "width": W}`` or
    ``{"shape": "polygon", "sides": N, "radius": r}``, centred on ``point``.
    """
    centre = np.asarray(point, dtype=float)
    frame = plane_frame(dip, dip_direction)
    normal = frame[:, 2]
    polygon = None
    if extent is not None:
        shape = extent["shape"]
        if shape == "square":
            polygon = square_extent(frame, centre, extent["length"])
        elif shape == "rectangle":
            polygon = rectangle_extent(frame, centre, extent["length"], extent["width"])
        elif shape == "polygon":
            polygon = polygon_extent(frame, centre, int(extent["sides"]), extent["radius"])
        else:
            raise ValueError(f"unknown joint shape {shape!r}")
    return Joint(
        normal=normal,
        offset=float(normal @ centre),  # Eq. 4
        centre=centre,
        extent=polygon,
        orientation={"dip": dip, "dip_direction": dip_direction},
        **properties,
    )


def joint_2d(
    angle: float, point: np.ndarray | list[float], length: float | None = None, **properties
) -> Joint:
    """A 2-D joint: the line through ``point`` at ``angle`` degrees from +x; a segment if ``length``."""
    centre = np.asarray(point, dtype=float)
    frame = line_frame(angle)
    normal = normal_from_angle(angle)
    extent = None if length is None else segment_extent(frame, centre, length)
    return Joint(
        normal=normal,
        offset=float(normal @ centre),
        centre=centre,
        extent=extent,
        orientation={"angle": angle},
        **properties,
    )
