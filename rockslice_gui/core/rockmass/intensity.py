"""Joint intensity measures (Dershowitz & Herda 1992) and summary percentiles, on plain joints.

* ``P10``: joints crossed by a scan line per unit length of the line.
* ``P21`` (2-D): trace length inside the domain box per unit area.
* ``P32`` (3-D): joint area inside the domain box per unit volume.

A joint whose ``extent`` is ``None`` is persistent (an infinite plane or line); otherwise its
extent is the polygon (segment in 2-D) ``edge_normals @ x <= edge_offsets`` in the plane, whose
ordered corners are ``extent.corners``. The caller decides which extents count (the project's
``mode``) by passing the joints as the slicer would see them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry.clipping import joint_shape_in_box, shape_measure
from ..geometry.joint import Joint
from .distributions import as_box

__all__ = ["clipped_size", "crossed_by_line", "p10_along_line", "p21", "p32", "percentiles"]

_TOLERANCE = 1e-9
"""Relative slack (times the extent's radius, at least 1) in the in-polygon test of a crossing."""


def _line(line_start: np.ndarray, line_end: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The scan line's ends as float arrays of the same dimension, 2 or 3."""
    a = np.asarray(line_start, dtype=float)
    b = np.asarray(line_end, dtype=float)
    if a.shape != b.shape or a.shape not in ((2,), (3,)):
        raise ValueError(f"scan line ends need 2 or 3 coordinates each, got {line_start!r}, {line_end!r}")
    return a, b


def _check_dimension(joint: Joint, dimension: int) -> None:
    """ValueError unless the joint has ``dimension`` coordinates."""
    if joint.dimension != dimension:
        raise ValueError(f"joint {joint.index} is {joint.dimension}-D, expected {dimension}-D")


def _crosses(joint: Joint, a: np.ndarray, b: np.ndarray) -> bool:
    """Whether the segment ``a b`` meets the joint (a line lying in the plane does not count)."""
    side_a = joint.normal @ a - joint.offset
    side_b = joint.normal @ b - joint.offset
    if side_a == side_b or min(side_a, side_b) > 0.0 or max(side_a, side_b) < 0.0:
        return False
    extent = joint.extent
    if extent is None:
        return True
    point = a + (b - a) * (side_a / (side_a - side_b))
    slack = _TOLERANCE * max(1.0, extent.radius)
    return bool(np.all(extent.edge_normals @ point <= extent.edge_offsets + slack))


def crossed_by_line(joints: Sequence[Joint], line_start: np.ndarray, line_end: np.ndarray) -> np.ndarray:
    """A boolean mask: which joints the scan line from ``line_start`` to ``line_end`` crosses.

    The line meets the plane ``n . x = d`` if ``n . a - d`` and ``n . b - d`` do not have the same
    strict sign; the crossing point ``a + t (b - a)``, ``t = s_a / (s_a - s_b)``, must also lie in
    the joint's extent, if it has one. A line lying in a joint's plane does not cross it.
    """
    a, b = _line(line_start, line_end)
    for joint in joints:
        _check_dimension(joint, a.size)
    return np.array([_crosses(joint, a, b) for joint in joints], dtype=bool)


def p10_along_line(joints: Sequence[Joint], line_start: np.ndarray, line_end: np.ndarray) -> float:
    """``P10``: the number of joints the scan line crosses divided by its length (2-D or 3-D)."""
    a, b = _line(line_start, line_end)
    length = float(np.linalg.norm(b - a))
    if not length > 0.0:
        raise ValueError("the scan line has zero length")
    return int(np.count_nonzero(crossed_by_line(joints, a, b))) / length


def clipped_size(joint: Joint, lower: np.ndarray, upper: np.ndarray) -> float:
    """The joint's area (3-D) or trace length (2-D) inside the box ``[lower, upper]``.

    The joint's polygon (its extent's corners, or for a persistent joint a square of its plane
    large enough to cover the box) is clipped against the box's half-spaces with
    Sutherland–Hodgman (3-D) or Liang–Barsky (2-D) and measured (``clipping``).
    """
    lo, hi = as_box(lower, upper)
    _check_dimension(joint, lo.size)
    corners = None if joint.extent is None else joint.extent.corners
    return shape_measure(joint_shape_in_box(joint.normal, joint.offset, corners, lo, hi))


def _intensity(joints: Sequence[Joint], lower: np.ndarray, upper: np.ndarray, dimension: int) -> float:
    """Total clipped size of the joints divided by the box's measure (area or volume)."""
    lo, hi = as_box(lower, upper)
    if lo.size != dimension:
        raise ValueError(f"the box is {lo.size}-D, expected {dimension}-D")
    return sum(clipped_size(joint, lo, hi) for joint in joints) / float(np.prod(hi - lo))


def p32(joints: Sequence[Joint], lower: np.ndarray, upper: np.ndarray) -> float:
    """``P32``: the total area of the 3-D joints inside the box divided by the box's volume."""
    return _intensity(joints, lower, upper, 3)


def p21(joints: Sequence[Joint], lower: np.ndarray, upper: np.ndarray) -> float:
    """``P21``: the total trace length of the 2-D joints inside the box divided by the box's area."""
    return _intensity(joints, lower, upper, 2)


def percentiles(
    values: Sequence[float] | np.ndarray, qs: Sequence[float] = (5, 25, 50, 75, 95)
) -> dict[float, float]:
    """``{q: the q-th percentile of values}`` for each ``q`` in ``qs`` (linear interpolation)."""
    v = np.asarray(values, dtype=float).ravel()
    if v.size == 0:
        raise ValueError("percentiles of an empty set of values")
    return {q: float(x) for q, x in zip(qs, np.percentile(v, qs), strict=True)}
