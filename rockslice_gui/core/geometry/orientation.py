"""Joint orientation: dip and dip direction to unit normals and joint-plane frames.

3-D frame (Priest 1993, as in the paper): x North, y East, z **down**.

* Eq. 1-3: with alpha = 90 deg - dip and beta = dip direction +/- 180 deg, the unit normal is
  ``N = (cos beta cos alpha, sin beta cos alpha, sin alpha)``, which simplifies to
  ``(-sin(dip) cos(dipdir), -sin(dip) sin(dipdir), cos(dip))``. Its z component is never
  negative: the normal points to the deeper side of the plane.
* Eq. 4: a plane through ``x0`` is ``N . x = N . x0``.
* Eq. 11-13: strike = dip direction - 90 deg (right-hand rule), ``s = (cos strike, sin strike, 0)``,
  ``t = N x s`` (the dip vector, pointing down-dip) and ``Q = [s t N]``.

2-D frame: a vertical section, x to the right, y **up**. A joint is a line through a point at
``angle`` degrees counter-clockwise from +x, in [0, 180). Its trace direction is
``t = (cos angle, sin angle)`` and its normal is ``t`` turned by +90 deg,
``n = (-sin angle, cos angle)``; ``Q = [t n]`` plays the role of Eq. 13.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "angle_from_normal",
    "dip_from_normal",
    "dips_from_normals",
    "line_frame",
    "normal_from_angle",
    "normal_from_dip",
    "orthonormal_frame",
    "plane_frame",
    "strike_of",
    "unit_vector",
]


def normal_from_dip(dip: float, dip_direction: float) -> np.ndarray:
    """Unit normal of a plane of given dip and dip direction, in degrees (Eq. 1-3)."""
    alpha = np.radians(90.0 - dip)  # Eq. 1
    beta = np.radians(dip_direction + 180.0 if dip_direction < 180.0 else dip_direction - 180.0)
    return np.array([np.cos(beta) * np.cos(alpha), np.sin(beta) * np.cos(alpha), np.sin(alpha)])  # Eq. 3


def dip_from_normal(normal: np.ndarray) -> tuple[float, float]:
    """Dip and dip direction (degrees) of the plane with this normal; the inverse of Eq. 3.

    The normal may point either way; it is first turned to point down (z >= 0). The dip is
    ``atan2(horizontal, vertical)``, accurate to rounding at every dip: ``arccos`` of the
    vertical component loses half the digits near horizontal planes (a dip of 1e-6 degrees came
    back 10 % wrong, 1e-9 degrees as 0). Only an exactly vertical normal is a horizontal plane,
    with dip direction 0 by convention; the dip direction is in [0, 360), also when the
    normal is a rounding error west of north (``% 360`` alone can round that to 360).
    """
    dips, directions = dips_from_normals(np.asarray(normal, dtype=float))
    return float(dips), float(directions)


def dips_from_normals(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``dip_from_normal`` for normals of shape ``(..., 3)``, either sign: dips and dip directions."""
    u = np.asarray(normals, dtype=float)
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    u = np.where(u[..., 2:] < 0.0, -u, u)
    horizontal = np.hypot(u[..., 0], u[..., 1])
    dip = np.degrees(np.arctan2(horizontal, u[..., 2]))
    dip_direction = np.mod(np.degrees(np.arctan2(-u[..., 1], -u[..., 0])), 360.0)
    flat = horizontal == 0.0
    dip_direction = np.where(flat | (dip_direction >= 360.0), 0.0, dip_direction)
    return dip, dip_direction


def strike_of(dip_direction: float) -> float:
    """Strike in degrees by the right-hand rule: dip direction - 90, in [0, 360)."""
    return (dip_direction - 90.0) % 360.0


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.cross`` of two 3-vectors, the same products and differences without its axis handling
    (which cost 0.1 ms a call, most of generating a thousand joints on every edit)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def plane_frame(dip: float, dip_direction: float) -> np.ndarray:
    """The rotation ``Q = [N_strike N_dip N_plane]`` of Eq. 11-13, as a 3x3 matrix of columns."""
    normal = normal_from_dip(dip, dip_direction)
    strike = np.radians(strike_of(dip_direction))
    n_strike = np.array([np.cos(strike), np.sin(strike), 0.0])  # Eq. 11
    n_dip = _cross(normal, n_strike)  # Eq. 12
    n_dip /= np.linalg.norm(n_dip)
    return np.column_stack([n_strike, n_dip, normal])  # Eq. 13


def normal_from_angle(angle: float) -> np.ndarray:
    """Unit normal of a 2-D joint line at ``angle`` degrees counter-clockwise from +x."""
    a = np.radians(angle)
    return np.array([-np.sin(a), np.cos(a)])


def line_frame(angle: float) -> np.ndarray:
    """The 2-D analogue of Eq. 13: columns (trace direction, normal)."""
    a = np.radians(angle)
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def angle_from_normal(normal: np.ndarray) -> float:
    """The line angle in [0, 180) of the 2-D joint with this normal; inverse of ``normal_from_angle``."""
    n = np.asarray(normal, dtype=float)
    direction = np.array([n[1], -n[0]])
    return float(np.degrees(np.arctan2(direction[1], direction[0]))) % 180.0


def unit_vector(vector: np.ndarray, dimension: int, key: str) -> np.ndarray:
    """``vector`` scaled to unit length; ValueError if it is not a finite, non-zero ``dimension``-vector."""
    v = np.asarray(vector, dtype=float)
    length = np.linalg.norm(v) if v.shape == (dimension,) else 0.0
    if not (np.isfinite(length) and length > 0):
        raise ValueError(f"{key!r} must be a finite non-zero vector of length {dimension}, got {vector!r}")
    return v / length


def orthonormal_frame(axis: np.ndarray) -> np.ndarray:
    """A right-handed orthonormal frame, as the columns ``[e1 e2 a]``, whose third axis is ``axis``.

    ``a = axis / |axis|``; ``e1 = (h x a) / |h x a|`` where ``h`` is the coordinate axis along
    which ``a`` has its smallest component, so ``|h x a| >= sqrt(2/3)`` for every ``a``
    (vertical, horizontal or oblique); ``e2 = a x e1``.
    """
    a = unit_vector(axis, 3, "axis")
    helper = np.zeros(3)
    helper[np.argmin(np.abs(a))] = 1.0
    e1 = _cross(helper, a)
    e1 /= np.linalg.norm(e1)
    return np.column_stack([e1, _cross(a, e1), a])
