"""The failure mode under gravity and its factor of safety (limit equilibrium of a rigid block).

A removable body's contacts are grouped into *planes* (one outward normal ``n_p``; a face that
touches several neighbours, or coplanar faces of a cluster, are one plane, with the areas, the
cohesion forces ``c A`` and — area-weighted — ``tan phi`` of its parts). The modes are those of
Goodman & Shi (1985, ch. 8), tried in their order with ``g`` gravity's unit direction:

* **falling** (lifting): ``s = g`` is admissible, ``n_p . g <= 0`` for every plane;
* **sliding on one face** ``p``: gravity presses on it, ``n_p . g > 0``, and its projection on the
  face, ``s = g - (g . n_p) n_p`` (normalised), is admissible against every other plane — the
  planar slide of Hoek & Bray (1981, ch. 7) and Wyllie & Mah (2004, ch. 6);
* **sliding on two faces** ``p, q`` (3-D only): along their line, ``s = +-(n_p x n_q)`` with
  ``g . s > 0``, admissible against every other plane, with both normal forces compressive — the
  wedge of Londe (1965) and Hoek & Bray (ch. 8).

For a mode with direction ``s`` the block slides on the planes it stays on (``n_p . s = 0``);
equilibrium across ``s`` gives their normal forces, ``W (g - (g . s) s) = sum_p N_p n_p`` with
``N_p >= 0`` (non-negative least squares: the decomposition must be exact), and

    FS = (sum_p N_p tan phi_p + sum_p c_p A_p) / (W g . s)        (Goodman & Shi eq. 8.8, 8.12)

which is Hoek & Bray's ``(c A + W cos psi tan phi) / (W sin psi)`` for a planar slide and their
``K tan phi / tan psi_i`` for a symmetric wedge. A falling block slides on no plane but those
parallel to gravity, which carry no normal force: its FS is their cohesion over ``W``, 0 when
there is none. If two modes of one kind are admissible (only through rounding, for a convex
block), the one of least FS is taken.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ANGLE_TOLERANCE", "Mode", "Plane", "failure_mode"]

ANGLE_TOLERANCE = 1e-9
"""``|n . s|`` below this is zero: a face parallel to the direction (cosines of unit vectors)."""


@dataclass(frozen=True)
class Plane:
    """A body's contacts on one plane: outward ``normal``, total ``area``, ``cohesion_force``
    (``sum c A``, kN with c in kPa), ``tan_friction`` (area-weighted over its parts) and the
    (piece, face) pairs it is made of."""

    normal: np.ndarray
    area: float
    cohesion_force: float
    tan_friction: float
    faces: tuple[tuple[int, int], ...]


@dataclass(frozen=True)
class Mode:
    """A kinematically admissible mode: its ``name``, unit ``direction``, the ``planes`` it slides
    on (indices into the planes given) with their ``normal_forces`` (kN; kN/m in 2-D), the
    driving force ``W g . s`` and the factor of safety."""

    name: str
    direction: np.ndarray
    planes: tuple[int, ...]
    normal_forces: tuple[float, ...]
    driving: float
    factor_of_safety: float


def _mode(
    name: str, direction: np.ndarray, planes: list[Plane], weight: float, gravity: np.ndarray
) -> Mode | None:
    """The mode along ``direction`` if it is admissible and in equilibrium across it, else None."""
    normals = np.array([plane.normal for plane in planes]).reshape(-1, gravity.shape[0])
    along = normals @ direction
    driving = float(gravity @ direction)
    if np.any(along > ANGLE_TOLERANCE) or driving <= ANGLE_TOLERANCE:
        return None
    sliding = np.flatnonzero(np.abs(along) <= ANGLE_TOLERANCE)
    across = gravity - driving * direction
    if len(sliding):
        from scipy.optimize import nnls  # SciPy's optimize: only when a mode is analysed

        forces, residual = nnls(normals[sliding].T, across)
    else:
        forces, residual = np.zeros(0), float(np.linalg.norm(across))
    if residual > 1e-7:
        return None
    resisting = sum(
        weight * force * planes[p].tan_friction + planes[p].cohesion_force
        for p, force in zip(sliding, forces, strict=True)
    )
    return Mode(
        name=name,
        direction=direction,
        planes=tuple(int(p) for p in sliding),
        normal_forces=tuple(float(weight * force) for force in forces),
        driving=weight * driving,
        factor_of_safety=float(resisting / (weight * driving)),
    )


def _one_face_directions(planes: list[Plane], gravity: np.ndarray) -> list[np.ndarray]:
    directions = []
    for plane in planes:
        pressing = float(plane.normal @ gravity)
        projection = gravity - pressing * plane.normal
        length = float(np.linalg.norm(projection))
        if pressing > ANGLE_TOLERANCE and length > ANGLE_TOLERANCE:
            directions.append(projection / length)
    return directions


def _two_face_directions(planes: list[Plane], gravity: np.ndarray) -> list[np.ndarray]:
    if gravity.shape[0] != 3:
        return []  # in 2-D two faces of different planes meet in a point: no common translation
    directions = []
    for i in range(len(planes)):
        for j in range(i + 1, len(planes)):
            line = np.cross(planes[i].normal, planes[j].normal)
            length = float(np.linalg.norm(line))
            if length <= ANGLE_TOLERANCE:
                continue
            line = line / length
            directions.append(line if line @ gravity > 0 else -line)
    return directions


def failure_mode(planes: list[Plane], weight: float, gravity: np.ndarray) -> Mode | None:
    """The mode of a removable body of weight ``weight`` with these contact planes, or ``None``
    when gravity admits none (the body is safe-removable)."""
    gravity = np.asarray(gravity, dtype=float)
    falling = _mode("falling", gravity, planes, weight, gravity)
    if falling is not None:
        return falling
    for name, directions in (
        ("sliding-one-face", _one_face_directions(planes, gravity)),
        ("sliding-two-faces", _two_face_directions(planes, gravity)),
    ):
        modes = [mode for s in directions if (mode := _mode(name, s, planes, weight, gravity)) is not None]
        if name == "sliding-two-faces":
            modes = [mode for mode in modes if len(mode.planes) >= 2 and min(mode.normal_forces) > 0.0]
        if modes:
            return min(modes, key=lambda mode: mode.factor_of_safety)
    return None
