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

For a mode with direction ``s`` the block stays on the planes parallel to it (``n_p . s = 0``);
equilibrium across ``s`` gives their normal forces, ``W (g - (g . s) s) = sum_p N_p n_p`` with
``N_p >= 0`` (non-negative least squares: the decomposition must be exact). The planes with
``N_p > 0`` are those it *slides on*; the others parallel to ``s`` carry no normal force: they
are *release* faces (release joints parallel to the dip direction, the upper bed of a slab
between two beds, the vertical joints beside a falling column). Then

    FS = (sum_p N_p tan phi_p + sum_p c_p A_p) / (W g . s)        (Goodman & Shi eq. 8.8, 8.12)

over the planes it slides on: Hoek & Bray's ``(c A + W cos psi tan phi) / (W sin psi)`` for a
planar slide (1981, ch. 7: release surfaces of negligible resistance) and their
``K tan phi / tan psi_i`` for a symmetric wedge. A falling block slides on nothing: FS = 0, as
Goodman & Shi and UnWedge give it. With ``release_cohesion`` (``settings.release_cohesion``) the
release faces' cohesion is added, ``+ sum_r c_r A_r`` in the numerator, as if the joints beside
the block were cemented: a falling column is then held by ``sum c A / W``. If two modes of one
kind are admissible (only through rounding, for a convex block), the one of least FS is taken.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ANGLE_TOLERANCE", "Mode", "Plane", "failure_mode"]

ANGLE_TOLERANCE = 1e-9
"""``|n . s|`` below this is zero: a face parallel to the direction (cosines of unit vectors).
A normal force below it (per unit weight) is zero too: the face is a release face."""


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
    ``release`` planes (parallel to the direction, no normal force) and the cohesion force they
    add (``release_force``; ``None`` when ``release_cohesion`` leaves it out, the textbook rule),
    the driving force ``W g . s`` and the factor of safety."""

    name: str
    direction: np.ndarray
    planes: tuple[int, ...]
    normal_forces: tuple[float, ...]
    release: tuple[int, ...]
    release_force: float | None
    driving: float
    factor_of_safety: float


def _mode(
    name: str,
    direction: np.ndarray,
    planes: list[Plane],
    weight: float,
    gravity: np.ndarray,
    release_cohesion: bool,
) -> Mode | None:
    """The mode along ``direction`` if it is admissible and in equilibrium across it, else None."""
    normals = np.array([plane.normal for plane in planes]).reshape(-1, gravity.shape[0])
    along = normals @ direction
    driving = float(gravity @ direction)
    if np.any(along > ANGLE_TOLERANCE) or driving <= ANGLE_TOLERANCE:
        return None
    parallel = np.flatnonzero(np.abs(along) <= ANGLE_TOLERANCE)
    across = gravity - driving * direction
    if len(parallel):
        from scipy.optimize import nnls  # SciPy's optimize: only when a mode is analysed

        forces, residual = nnls(normals[parallel].T, across)
    else:
        forces, residual = np.zeros(0), float(np.linalg.norm(across))
    if residual > 1e-7:
        return None
    pressed = forces > ANGLE_TOLERANCE
    sliding, release = parallel[pressed], parallel[~pressed]
    resisting = sum(
        weight * force * planes[p].tan_friction + planes[p].cohesion_force
        for p, force in zip(sliding, forces[pressed], strict=True)
    )
    release_force = float(sum(planes[p].cohesion_force for p in release)) if release_cohesion else None
    return Mode(
        name=name,
        direction=direction,
        planes=tuple(int(p) for p in sliding),
        normal_forces=tuple(float(weight * force) for force in forces[pressed]),
        release=tuple(int(p) for p in release),
        release_force=release_force,
        driving=weight * driving,
        factor_of_safety=float((resisting + (release_force or 0.0)) / (weight * driving)),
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


def failure_mode(
    planes: list[Plane], weight: float, gravity: np.ndarray, release_cohesion: bool = False
) -> Mode | None:
    """The mode of a removable body of weight ``weight`` with these contact planes, or ``None``
    when gravity admits none (the body is safe-removable); ``release_cohesion`` adds the release
    faces' cohesion to the resisting force (the module docstring)."""
    gravity = np.asarray(gravity, dtype=float)
    falling = _mode("falling", gravity, planes, weight, gravity, release_cohesion)
    if falling is not None:
        return falling
    for name, directions in (
        ("sliding-one-face", _one_face_directions(planes, gravity)),
        ("sliding-two-faces", _two_face_directions(planes, gravity)),
    ):
        modes = [
            mode
            for s in directions
            if (mode := _mode(name, s, planes, weight, gravity, release_cohesion)) is not None
        ]
        if name == "sliding-two-faces":
            modes = [mode for mode in modes if len(mode.planes) >= 2]
        if modes:
            return min(modes, key=lambda mode: mode.factor_of_safety)
    return None
