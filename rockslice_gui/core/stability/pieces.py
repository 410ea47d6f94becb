"""The finished blocks as the stability analysis sees them: faces, face polygons, body, weight.

A ``Piece`` is one convex block of the final rock mass: its faces (the indices are those of
``Block.faces`` and of the blocks file), the polygon of every face of positive area (the two
ends of a face's segment in 2-D), its volume and centroid, the *body* it moves with (the pieces
of one cluster, a concave block of section 3.4, share one body; a lone block is its own body,
numbered by its block id, a cluster by its smallest member's) and whether it is fixed (a
boundary block of section 3.4 never moves).

Gravity points along +z in 3-D (the paper's z is down) and along -y in 2-D (``gravity_of``).
The domain's faces are named ``top``, ``bottom`` and, in 3-D, ``north`` (+x), ``south``,
``east`` (+y) and ``west``; in 2-D ``left`` (-x) and ``right`` (+x). A domain face is free when
its name is listed in ``settings.free_faces`` (the ground surface, say); otherwise the rock is
taken to continue beyond it, and it is a contact with that rock.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..geometry.block import Faces
from ..geometry.joint import FaceKind
from ..geometry.vertices import BlockGeometry, geometry_of
from ..slicing.result import SliceResult

__all__ = [
    "DEFAULT_UNIT_WEIGHT",
    "DOMAIN_FACES",
    "Piece",
    "domain_face_normals",
    "gravity_of",
    "piece_from_geometry",
    "pieces_of",
]

DEFAULT_UNIT_WEIGHT = 26.0
"""kN/m³: a typical rock (2,650 kg/m³ x 9.81 m/s²)."""

DOMAIN_FACES = {
    3: {
        "north": (1.0, 0.0, 0.0),
        "south": (-1.0, 0.0, 0.0),
        "east": (0.0, 1.0, 0.0),
        "west": (0.0, -1.0, 0.0),
        "bottom": (0.0, 0.0, 1.0),
        "top": (0.0, 0.0, -1.0),
    },
    2: {"right": (1.0, 0.0), "left": (-1.0, 0.0), "top": (0.0, 1.0), "bottom": (0.0, -1.0)},
}
"""The outward normal of each named face of the axis-aligned domain (z down in 3-D, y up in 2-D)."""


def gravity_of(dimension: int) -> np.ndarray:
    """The unit direction of gravity: +z in 3-D (z points down), -y in 2-D (y points up)."""
    return np.array([0.0, 0.0, 1.0]) if dimension == 3 else np.array([0.0, -1.0])


def domain_face_normals(dimension: int, names: tuple[str, ...]) -> np.ndarray:
    """The outward normals of the named domain faces, ``(k, dimension)``."""
    table = DOMAIN_FACES[dimension]
    return np.array([table[name] for name in names], dtype=float).reshape(-1, dimension)


@dataclass(frozen=True, eq=False)
class Piece:
    """One final block: ``shapes[i]`` is face ``i``'s polygon (3-D, counter-clockwise seen from
    outside) or segment (2-D) for every face of positive measure; ``free`` the faces that are
    free by setting (listed domain faces)."""

    id: int
    body: int
    fixed: bool
    faces: Faces
    shapes: dict[int, np.ndarray]
    free: frozenset[int]
    volume: float
    centroid: np.ndarray

    @property
    def dimension(self) -> int:
        return self.faces.dimension


def piece_from_geometry(
    id: int,
    faces: Faces,
    geometry: BlockGeometry,
    *,
    body: int | None = None,
    fixed: bool = False,
    free_normals: np.ndarray | None = None,
) -> Piece:
    """A piece from a block's faces and geometry; its domain faces whose outward normal is one
    of ``free_normals`` are free."""
    shapes = {index: geometry.vertices[list(loop)] for index, loop in geometry.face_loops}
    free: set[int] = set()
    if free_normals is not None and len(free_normals):
        for index in np.flatnonzero(faces.kinds == FaceKind.DOMAIN):
            if np.any(free_normals @ faces.normals[index] > 1.0 - 1e-9):
                free.add(int(index))
    return Piece(
        id=id,
        body=id if body is None else body,
        fixed=fixed,
        faces=faces,
        shapes=shapes,
        free=frozenset(free),
        volume=float(geometry.volume),
        centroid=np.asarray(geometry.centroid),
    )


def pieces_of(
    result: SliceResult,
    free_normals: np.ndarray | None = None,
    geometry: Callable[[int], BlockGeometry | None] | None = None,
) -> list[Piece]:
    """The final blocks of ``result`` as pieces, clusters as bodies. ``geometry`` gives a block's
    geometry by id if it is known elsewhere (the window's ``BlockShapes``); a block it has none
    for (flat at the vertex tolerance) is left out."""
    blocks = result.final_blocks()
    first_member: dict[int, int] = {}
    for block in blocks:
        if block.cluster is not None:
            first_member.setdefault(block.cluster, block.id)
    pieces = []
    for block in blocks:
        shape = geometry_of(block, result.tolerances) if geometry is None else geometry(block.id)
        if shape is None:
            continue
        body = block.id if block.cluster is None else first_member[block.cluster]
        pieces.append(
            piece_from_geometry(
                block.id, block.faces, shape, body=body, fixed=block.boundary, free_normals=free_normals
            )
        )
    return pieces
