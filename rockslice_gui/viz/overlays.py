"""What the step player draws over the blocks in 3-D: the step's joint and bounding spheres (no Qt).

The joint is its polygon, or its plane clipped to the domain when it acts as a persistent joint
(``core.geometry.clipping``); a bounding sphere (section 2.6, Fig. 18) is drawn as three great circles, a
light symbol that does not hide the blocks inside it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyvista as pv

from ..core.geometry.joint import Joint
from .meshes import drawn_joint, joint_polydata

__all__ = ["sphere_circles", "step_joint"]

_CIRCLE_POINTS = 48


def step_joint(joint: Joint, persistent: bool, lower: np.ndarray, upper: np.ndarray) -> pv.PolyData:
    """The joint a step introduces, as drawn: its polygon, or its whole plane in the domain."""
    return joint_polydata([drawn_joint(joint, persistent)], lower, upper)


def sphere_circles(centres: Sequence[np.ndarray], radii: Sequence[float]) -> pv.PolyData:
    """Each sphere as its three great circles in the coordinate planes, one polyline each."""
    if not len(radii):
        return pv.PolyData()
    angle = np.linspace(0.0, 2.0 * np.pi, _CIRCLE_POINTS, endpoint=False)
    ring = np.column_stack([np.cos(angle), np.sin(angle)])
    unit = []
    for first, second in ((0, 1), (1, 2), (0, 2)):
        circle = np.zeros((_CIRCLE_POINTS, 3))
        circle[:, first], circle[:, second] = ring[:, 0], ring[:, 1]
        unit.append(circle)
    unit = np.vstack(unit)  # (3 * n, 3)
    centres = np.asarray(centres, dtype=float).reshape(-1, 3)
    radii = np.asarray(radii, dtype=float)
    points = (centres[:, None, :] + radii[:, None, None] * unit[None, :, :]).reshape(-1, 3)
    loops = np.arange(len(points)).reshape(-1, _CIRCLE_POINTS)
    lines = np.column_stack([np.full(len(loops), _CIRCLE_POINTS + 1), loops, loops[:, :1]]).ravel()
    return pv.PolyData(points, lines=lines)
