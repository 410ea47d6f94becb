"""The blocks of one moment as one mesh: every face a polygon cell, tagged with its block (no Qt).

VTK is slow with many actors (DESIGN.md section 9), so a view draws all the blocks alive after a
step as one ``pyvista.PolyData``: each block's face loops (``BlockGeometry``) become polygon
cells, with cell data ``block`` (the block's id), ``face`` (the face's index in the block) and
``kind`` (the face's ``FaceKind``). Each block's arrays are built once and kept, so a new step
or an explode factor only concatenates arrays: thousands of blocks in a few milliseconds.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pyvista as pv

from ..core.geometry.joint import FaceKind
from ..core.geometry.vertices import BlockGeometry
from ..core.slicing.block_shapes import BlockShapes

__all__ = ["BlockSurfaces", "SurfaceArrays", "geometry_arrays"]


@dataclass(frozen=True)
class _Pieces:
    """One block's surface: points, the VTK polygon stream (indices local) and per-face tags."""

    points: np.ndarray
    stream: np.ndarray
    is_index: np.ndarray
    faces: np.ndarray
    kinds: np.ndarray
    sizes: np.ndarray
    centroid: np.ndarray


@dataclass(frozen=True)
class SurfaceArrays:
    """Concatenated surfaces of several blocks, ready for ``pyvista.PolyData``; ``sizes[c]`` is
    how many entries cell ``c`` takes in the ``polygons`` stream (its corner count plus one)."""

    points: np.ndarray
    polygons: np.ndarray
    block: np.ndarray
    face: np.ndarray
    kind: np.ndarray
    sizes: np.ndarray

    def only(self, keep: np.ndarray) -> SurfaceArrays:
        """The cells where ``keep`` is true (the points stay: unused ones cost nothing to draw)."""
        stream = self.polygons[np.repeat(keep, self.sizes)]
        return SurfaceArrays(
            self.points, stream, self.block[keep], self.face[keep], self.kind[keep], self.sizes[keep]
        )

    def outlines(self) -> pv.PolyData:
        """Every cell's boundary as a closed polyline: the blocks' edges, to outline them."""
        if not len(self.block):
            return pv.PolyData()
        starts = np.concatenate([[0], np.cumsum(self.sizes)[:-1]])
        counts = self.sizes - 1
        lines = []
        for start, count in zip(starts.tolist(), counts.tolist(), strict=True):
            loop = self.polygons[start + 1 : start + 1 + count]
            lines.append(np.concatenate([[count + 1], loop, loop[:1]]))
        return pv.PolyData(self.points, lines=np.concatenate(lines))

    def loops(self, cells: np.ndarray) -> list[np.ndarray]:
        """The corner points of the given cells, each an ``(n, 3)`` array in order."""
        starts = np.concatenate([[0], np.cumsum(self.sizes)[:-1]])
        return [
            self.points[self.polygons[starts[c] + 1 : starts[c] + self.sizes[c]]]
            for c in np.asarray(cells).tolist()
        ]

    def polydata(self) -> pv.PolyData:
        mesh = pv.PolyData(self.points, faces=self.polygons) if len(self.block) else pv.PolyData()
        if len(self.block):
            mesh.cell_data["block"] = self.block
            mesh.cell_data["face"] = self.face
            mesh.cell_data["kind"] = self.kind
        return mesh


def _points_3d(points: np.ndarray) -> np.ndarray:
    return np.column_stack([points, np.zeros((len(points), 3 - points.shape[1]))])


def _pieces(geometry: BlockGeometry, kinds: np.ndarray) -> _Pieces:
    """The block's faces (3-D) or its one polygon at z = 0 (2-D) as polygon cells."""
    if geometry.dimension == 2:
        loops: Sequence[tuple[int, Sequence[int]]] = [(-1, geometry.polygon)]
    else:
        loops = geometry.face_loops
    stream = np.concatenate([[len(loop), *loop] for _, loop in loops]).astype(np.int64)
    is_index = np.ones(len(stream), dtype=bool)
    position = 0
    for _, loop in loops:
        is_index[position] = False
        position += len(loop) + 1
    faces = np.array([face for face, _ in loops], dtype=np.int32)
    face_kinds = np.array([kinds[f] if f >= 0 else FaceKind.DOMAIN for f in faces], dtype=np.int8)
    sizes = np.array([len(loop) + 1 for _, loop in loops], dtype=np.int64)
    centroid = _points_3d(geometry.centroid[None, :])[0]
    return _Pieces(_points_3d(geometry.vertices), stream, is_index, faces, face_kinds, sizes, centroid)


class BlockSurfaces:
    """The surfaces of a run's blocks, built per block on first use (from ``BlockShapes``)."""

    def __init__(self, shapes: BlockShapes) -> None:
        self.shapes = shapes
        self._pieces: dict[int, _Pieces | None] = {}

    def _of(self, block_id: int) -> _Pieces | None:
        if block_id not in self._pieces:
            geometry = self.shapes.geometry(block_id)
            block = self.shapes.result.blocks[block_id]
            self._pieces[block_id] = None if geometry is None else _pieces(geometry, block.faces.kinds)
        return self._pieces[block_id]

    def centroid(self, block_id: int) -> np.ndarray | None:
        pieces = self._of(block_id)
        return None if pieces is None else pieces.centroid

    def arrays(
        self,
        block_ids: Sequence[int],
        explode: float = 0.0,
        centre: np.ndarray | None = None,
        shell_only: bool = False,
        moved: Mapping[int, np.ndarray] | None = None,
    ) -> SurfaceArrays:
        """The blocks' surfaces together; ``explode`` moves each block away from ``centre`` by that
        fraction of its centroid's distance from it (an exploded view); ``moved`` shifts blocks
        by id (the step player's animation). ``shell_only`` keeps only the faces on the domain's
        boundary: all that can be seen of blocks that fill the domain."""
        found = [(block_id, pieces) for block_id in block_ids if (pieces := self._of(block_id)) is not None]
        shifts = None
        if explode and centre is not None:
            shifts = explode * (
                np.vstack([p.centroid for _, p in found]) - _points_3d(np.asarray(centre)[None, :])[0]
            )
        if moved:
            extra = np.array(
                [_points_3d(moved[b][None, :])[0] if b in moved else np.zeros(3) for b, _ in found]
            )
            shifts = extra if shifts is None else shifts + extra
        arrays = _joined([pieces for _, pieces in found], [block_id for block_id, _ in found], shifts)
        return arrays.only(arrays.kind == FaceKind.DOMAIN) if shell_only else arrays


def geometry_arrays(shapes: Sequence[tuple[BlockGeometry, np.ndarray]]) -> SurfaceArrays:
    """Surfaces of shapes that are not blocks of the run (a refused cut's would-be halves), each
    shifted by its offset; their cells carry block id -1 and face kind ``DOMAIN``."""
    pieces = []
    for geometry, _ in shapes:
        faces = 1 + max((face for face, _ in geometry.face_loops), default=0)
        pieces.append(_pieces(geometry, np.zeros(faces, dtype=np.int8)))
    shifts = np.array([_points_3d(np.asarray(offset)[None, :])[0] for _, offset in shapes]).reshape(-1, 3)
    return _joined(pieces, [-1] * len(pieces), shifts)


def _joined(found: Sequence[_Pieces], ids: Sequence[int], shifts: np.ndarray | None) -> SurfaceArrays:
    """Pieces put together in one stream, each shifted by its row of ``shifts`` (if given)."""
    if not found:
        empty = np.empty(0, dtype=np.int64)
        return SurfaceArrays(
            np.empty((0, 3)), empty, empty, empty.astype(np.int32), empty.astype(np.int8), empty
        )
    point_counts = np.array([len(p.points) for p in found])
    offsets = np.concatenate([[0], np.cumsum(point_counts)[:-1]])
    points = np.vstack([p.points for p in found])
    if shifts is not None:
        points = points + np.repeat(shifts, point_counts, axis=0)
    streams = np.concatenate([p.stream for p in found])
    lengths = np.array([len(p.stream) for p in found])
    mask = np.concatenate([p.is_index for p in found])
    polygons = streams + mask * np.repeat(offsets, lengths)
    cells = np.array([len(p.faces) for p in found])
    block = np.repeat(np.asarray(ids, dtype=np.int64), cells)
    face = np.concatenate([p.faces for p in found])
    kind = np.concatenate([p.kinds for p in found])
    sizes = np.concatenate([p.sizes for p in found])
    return SurfaceArrays(points, polygons, block, face, kind, sizes)
