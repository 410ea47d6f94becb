"""A joint's polygon (3-D) or segment (2-D) cut down to the part inside convex half-spaces.

A joint's *shape* here is its extent's corners (``JointExtent.corners``: a convex polygon in
3-D, ordered counter-clockwise seen from the tip of the joint's normal; the two ends of a
segment in 2-D) or, for a persistent joint, a square (segment) of its plane large enough to
cover the domain (``plane_cover``). ``clip_shape`` keeps the part of a shape inside
``normals @ x <= offsets``:

* the joint area (trace length) inside the domain, for P32 and P21 (``intensity``);
* the joints drawn in the VTK output, clipped to the domain (``viz.meshes``);
* the section of a plane with the domain, on which a sized joint's centre is drawn (``jointsets``);
* a joint that ends against the joint sets formed before it, clipped to the block of those
  sets that holds its centre (``genesis``).

Numpy and ``distributions.orthonormal_frame`` only, so every module above may use it.
"""

from __future__ import annotations

import numpy as np

from .orientation import orthonormal_frame

__all__ = [
    "box_halfspaces",
    "clip_polygon",
    "clip_segment",
    "clip_shape",
    "in_plane_halfspaces",
    "joint_shape_in_box",
    "plane_cover",
    "shape_measure",
]


def box_halfspaces(lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The box ``[lower, upper]`` as ``normals @ x <= offsets``: ``x_i <= upper_i``, ``-x_i <= -lower_i``."""
    lower = np.asarray(lower, dtype=float)
    eye = np.eye(lower.size)
    return np.vstack([eye, -eye]), np.concatenate([np.asarray(upper, dtype=float), -lower])


def _drop_repeats(polygon: np.ndarray) -> np.ndarray:
    """The polygon without corners repeated one after the other (a corner of the polygon lying on a
    clipping plane is found twice, once as itself and once as the crossing of the edge ending there)."""
    if len(polygon) < 2:
        return polygon
    scale = float(np.max(np.abs(polygon))) or 1.0
    step = np.linalg.norm(polygon - polygon[np.arange(-1, len(polygon) - 1)], axis=1)  # from the one before
    return polygon[step > 1e-12 * scale]


def clip_polygon(polygon: np.ndarray, normals: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Sutherland–Hodgman: the part of the planar ``polygon`` (ordered corners) inside every half-space.

    For each half-space ``a . x <= c`` the edges ``p -> q`` are walked: an inside ``q`` is kept,
    and where an edge crosses the boundary the point ``p + (q - p) s_p / (s_p - s_q)``,
    ``s = a . x - c``, is added. The corners keep their order; an empty array if nothing is left.
    The walk is on Python floats (a polygon has a handful of corners: numpy per corner costs more
    than the arithmetic), the same IEEE operations as on the arrays.
    """
    polygon = np.asarray(polygon, dtype=float)
    for normal, offset in zip(normals, offsets, strict=True):
        if len(polygon) == 0:
            break
        side = polygon @ normal - offset
        inside = side <= 0.0
        if inside.all():
            continue
        corners, sides, inner = polygon.tolist(), side.tolist(), inside.tolist()
        kept = []
        for i in range(len(corners)):
            p, q = corners[i - 1], corners[i]
            if inner[i] != inner[i - 1]:  # then the sides differ in sign: no division by zero
                t = sides[i - 1] / (sides[i - 1] - sides[i])
                kept.append([a + (b - a) * t for a, b in zip(p, q, strict=True)])
            if inner[i]:
                kept.append(q)
        polygon = _drop_repeats(np.array(kept).reshape(-1, polygon.shape[1]))
    return polygon


def clip_segment(p: np.ndarray, q: np.ndarray, normals: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Liang–Barsky: the part of segment ``p q`` inside every half-space ``a . x <= c``, as its two ends.

    On ``x = p + t (q - p)`` a half-space reads ``s_p + t r <= 0`` with ``s_p = a . p - c`` and
    ``r = a . (q - p)``: it bounds ``t <= -s_p / r`` if ``r > 0`` and ``t >= -s_p / r`` if
    ``r < 0``; if ``r = 0`` it keeps all or nothing. Returns ``(2, dim)`` ends, or an empty
    ``(0, dim)`` array when no part of positive length is left.
    """
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    t_low, t_high = 0.0, 1.0
    direction = q - p
    for normal, offset in zip(normals, offsets, strict=True):
        side, rate = normal @ p - offset, normal @ direction
        if rate == 0.0:
            if side > 0.0:
                return np.empty((0, p.size))
        elif rate > 0.0:
            t_high = min(t_high, -side / rate)
        else:
            t_low = max(t_low, -side / rate)
    if not t_high > t_low:
        return np.empty((0, p.size))
    return np.array([p + t_low * direction, p + t_high * direction])


def clip_shape(shape: np.ndarray, normals: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """A joint's shape (3-D polygon corners or 2-D segment ends) clipped to ``normals @ x <= offsets``."""
    shape = np.asarray(shape, dtype=float)
    if shape.shape[1] == 2:
        return clip_segment(shape[0], shape[1], normals, offsets)
    return clip_polygon(shape, normals, offsets)


def shape_measure(shape: np.ndarray) -> float:
    """The area of a planar 3-D polygon, ``|sum_i (p_i - p_0) x (p_(i+1) - p_0)| / 2``, or a 2-D
    segment's length; 0 for fewer corners than that takes."""
    shape = np.asarray(shape, dtype=float)
    if shape.shape[1] == 2:
        return float(np.linalg.norm(shape[1] - shape[0])) if len(shape) == 2 else 0.0
    if len(shape) < 3:
        return 0.0
    relative = shape - shape[0]
    return 0.5 * float(np.linalg.norm(np.cross(relative, np.roll(relative, -1, axis=0)).sum(axis=0)))


def plane_cover(normal: np.ndarray, offset: float, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """A square (3-D, counter-clockwise about ``normal``) or segment (2-D) of the plane
    ``normal . x = offset`` that covers the plane's whole section of the box.

    It is centred on the foot ``f`` of the box centre ``c`` on the plane and reaches
    ``|upper - lower|`` from ``f`` along the in-plane axes; every point ``x`` of the plane in the
    box has ``|x - f| <= |x - c| <= |upper - lower| / 2``, so it is covered.
    """
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    scale = float(np.linalg.norm(normal))
    unit, plane = np.asarray(normal, dtype=float) / scale, offset / scale
    centre = (lower + upper) / 2.0
    foot = centre - (unit @ centre - plane) * unit
    reach = float(np.linalg.norm(upper - lower))
    if unit.size == 2:
        along = np.array([-unit[1], unit[0]])
        return foot + reach * np.array([-along, along])
    e1, e2 = orthonormal_frame(unit)[:, :2].T
    return foot + reach * np.array([e1 + e2, e2 - e1, -e1 - e2, e1 - e2])


def joint_shape_in_box(
    normal: np.ndarray, offset: float, corners: np.ndarray | None, lower: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """The part inside the box ``[lower, upper]`` of a joint's shape: the extent's ``corners``, or
    for a persistent joint (``corners`` is ``None``) the plane ``normal . x = offset`` itself."""
    shape = plane_cover(normal, offset, lower, upper) if corners is None else corners
    return clip_shape(shape, *box_halfspaces(lower, upper))


def in_plane_halfspaces(
    normal: np.ndarray, offset: float, normals: np.ndarray, offsets: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Half-spaces ``normals @ x <= offsets`` as unit half-planes of the plane ``normal . x = offset``.

    On the plane (``n`` its unit normal) ``a . x <= c`` reads ``a' . x <= c - (a . n) offset``
    with ``a' = a - (a . n) n``, the part of ``a`` in the plane, here scaled to unit length so
    that a polygon edge's slack in Eq. 16 is a distance in the plane. A half-space parallel to
    the plane holds on all of it (and is left out) or on none of it (kept as ``0 . x <= -1``).
    """
    unit = np.asarray(normal, dtype=float)
    along = normals @ unit
    in_plane = normals - np.outer(along, unit)
    lengths = np.linalg.norm(in_plane, axis=1)
    bounds = offsets - along * offset
    parallel = lengths < 1e-12
    safe = np.where(parallel, 1.0, lengths)
    rows = np.where(parallel[:, None], 0.0, in_plane / safe[:, None])
    limits = np.where(parallel, -1.0, bounds / safe)
    kept = ~parallel | (bounds < 0.0)
    return rows[kept], limits[kept]
