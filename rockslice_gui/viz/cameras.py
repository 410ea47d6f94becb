"""Cameras the standard views cannot give: from inside an excavation (no Qt).

A view from outside the domain sees the rock's outer faces only. A tunnel's roof is inside the
rock: a key block in it (Goodman & Shi's roof block, the ``tunnel-roof-3d`` sample) is seen only
from the opening, so "Look N" on a project with a tunnel running North stands in its portal.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..core.geometry.block import Faces

__all__ = ["INSIDE_VIEW_ANGLE", "STANDARD_VIEW_ANGLE", "Eye", "box_extent", "tunnel_eye"]


@dataclass(frozen=True)
class Eye:
    """A camera: where it stands, the point it looks at and its vertical view angle (degrees)."""

    position: np.ndarray
    focal_point: np.ndarray
    view_angle: float


STANDARD_VIEW_ANGLE = 30.0
"""VTK's: the standard views, from outside the domain."""
INSIDE_VIEW_ANGLE = 60.0
"""From inside an opening: the floor ahead and the roof above in one picture."""


def box_extent(zone: Faces) -> tuple[np.ndarray, np.ndarray] | None:
    """The (lower, upper) corners of a zone given as a box (each face normal along an axis, six
    faces in 3-D), or ``None`` for any other convex zone."""
    normals = np.asarray(zone.normals, dtype=float)
    dimension = normals.shape[1]
    if len(zone) != 2 * dimension:
        return None
    axis = np.argmax(np.abs(normals), axis=1)
    sign = normals[np.arange(len(normals)), axis]
    if not np.allclose(np.abs(sign), 1.0) or not np.allclose(np.abs(normals).sum(axis=1), 1.0):
        return None
    lower, upper = np.full(dimension, np.nan), np.full(dimension, np.nan)
    offsets = np.asarray(zone.offsets, dtype=float)
    upper[axis[sign > 0]] = offsets[sign > 0]
    lower[axis[sign < 0]] = -offsets[sign < 0]
    if np.isnan(lower).any() or np.isnan(upper).any():
        return None
    return lower, upper


def tunnel_eye(lower: np.ndarray, upper: np.ndarray, zones: Sequence[Faces]) -> Eye | None:
    """Looking North into the first tunnel running North (x) through the 3-D domain ``lower``,
    ``upper``: a box excavation open in the domain's south face (x = lower) with rock above its
    roof (z down: the roof is the box's least z), seen so that the roof, and every block in it,
    is seen from below. ``None`` if the project has no such tunnel.

    The eye stands on the tunnel's centre line near its floor, one and a half tunnel heights
    short of the middle of its length (or just outside the portal if the tunnel is shorter), and
    looks at the middle of the roof, about 30° up: steep enough that the roof faces the light
    (the camera's) and shows its blocks' colours, shallow enough to see along the tunnel."""
    for zone in zones:
        extent = box_extent(zone)
        if extent is None:
            continue
        low, high = np.maximum(extent[0], lower), np.minimum(extent[1], upper)
        opens_south = extent[0][0] <= lower[0] and high[0] > low[0]
        if not (opens_south and lower[2] < low[2] < high[2] and low[1] < high[1]):
            continue
        height = high[2] - low[2]
        middle = np.array([(low[0] + high[0]) / 2.0, (low[1] + high[1]) / 2.0, low[2]])
        x = max(middle[0] - 1.5 * height, lower[0] - 0.25 * height)
        position = np.array([x, middle[1], high[2] - 0.05 * height])
        return Eye(position, middle, INSIDE_VIEW_ANGLE)
    return None
