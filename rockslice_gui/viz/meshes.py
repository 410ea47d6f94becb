"""pyvista meshes of blocks (one cell per block) and of joints (one polygon or segment each).

3-D blocks become ``VTK_POLYHEDRON`` cells built from their face loops; 2-D blocks become
``VTK_POLYGON`` cells in the plane z = 0, with points ``(x, y, 0)``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from itertools import product

import numpy as np
import pyvista as pv

from ..core.geometry import BlockGeometry, order_face_vertices
from ..core.joint import Joint

__all__ = ["block_mesh", "blocks_grid", "joint_polydata", "joint_segments_2d"]

#: Relative tolerance (of the domain diagonal) for merging plane / box-edge intersections.
_BOX_TOL = 1e-9


def _points_3d(points: np.ndarray) -> np.ndarray:
    """Pad 2-D points with z = 0; 3-D points pass unchanged."""
    points = np.asarray(points, dtype=float)
    return np.column_stack([points, np.zeros((len(points), 3 - points.shape[1]))])


def _cell(geometry: BlockGeometry, first_point: int) -> tuple[list[int], pv.CellType]:
    """The VTK cell stream of one block whose points start at ``first_point``.

    3-D: ``[size, n_faces, n_0, ids_0..., n_1, ids_1...]`` (a polyhedron, each face loop
    counter-clockwise seen from outside). 2-D: ``[n, ids...]`` (a counter-clockwise polygon).
    """
    if geometry.dimension == 2:
        return [len(geometry.polygon), *(first_point + i for i in geometry.polygon)], pv.CellType.POLYGON
    stream = [len(geometry.face_loops)]
    for _, loop in geometry.face_loops:
        stream += [len(loop), *(first_point + i for i in loop)]
    return [len(stream), *stream], pv.CellType.POLYHEDRON


def _cell_arrays(data: Sequence[Mapping[str, float | int]]) -> dict[str, np.ndarray]:
    """Per-cell arrays from one dict per block; every dict must have the same keys."""
    keys = list(data[0]) if data else []
    for index, values in enumerate(data):
        if set(values) != set(keys):
            raise ValueError(f"block {index} has cell data keys {sorted(values)}, expected {sorted(keys)}")
    arrays = {key: np.asarray([values[key] for values in data]) for key in keys}
    return {key: a.astype(np.int8) if a.dtype == bool else a for key, a in arrays.items()}


def blocks_grid(
    items: Sequence[tuple[BlockGeometry, Mapping[str, float | int]]], dimension: int
) -> pv.UnstructuredGrid:
    """All blocks in one grid, one cell each, with per-cell data from each block's dict.

    Typical keys are ``"id"``, ``"volume"``, ``"cluster"`` (-1 for none) and ``"boundary"``
    (0 / 1); booleans are stored as 0 / 1. Every dict must have the same keys.
    """
    cells: list[int] = []
    celltypes: list[pv.CellType] = []
    points: list[np.ndarray] = []
    first_point = 0
    for geometry, _ in items:
        if geometry.dimension != dimension:
            raise ValueError(f"a {geometry.dimension}-D block in a {dimension}-D grid")
        stream, celltype = _cell(geometry, first_point)
        cells += stream
        celltypes.append(celltype)
        points.append(_points_3d(geometry.vertices))
        first_point += len(geometry.vertices)
    if not items:
        return pv.UnstructuredGrid()
    grid = pv.UnstructuredGrid(np.asarray(cells), np.asarray(celltypes, dtype=np.uint8), np.vstack(points))
    for key, array in _cell_arrays([data for _, data in items]).items():
        grid.cell_data[key] = array
    return grid


def block_mesh(geometry: BlockGeometry, dimension: int) -> pv.UnstructuredGrid:
    """One block as a one-cell grid: a polyhedron (3-D) or a polygon at z = 0 (2-D)."""
    return blocks_grid([(geometry, {})], dimension)


def _box_edges(lower: np.ndarray, upper: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """The edges of an axis-aligned box (4 in 2-D, 12 in 3-D) as pairs of end points."""
    edges = []
    for axis in range(len(lower)):
        for corner in product(*zip(lower, upper, strict=True)):
            start = np.array(corner, dtype=float)
            if start[axis] == lower[axis]:
                end = start.copy()
                end[axis] = upper[axis]
                edges.append((start, end))
    return edges


def _plane_in_box(joint: Joint, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The persistent joint clipped to the box: polygon corners (3-D) or segment ends (2-D), ordered.

    The plane is intersected with every box edge; an edge lying in the plane gives both ends.
    Returns fewer than ``dim`` points when the plane misses the box or only touches it.
    """
    tol = _BOX_TOL * float(np.linalg.norm(upper - lower))
    found: list[np.ndarray] = []
    for start, end in _box_edges(lower, upper):
        f0, f1 = joint.normal @ start - joint.offset, joint.normal @ end - joint.offset
        if abs(f0) <= tol and abs(f1) <= tol:
            found += [start, end]
        elif min(f0, f1) <= tol and max(f0, f1) >= -tol:
            found.append(start + (end - start) * np.clip(f0 / (f0 - f1), 0.0, 1.0))
    unique: list[np.ndarray] = []
    for point in found:
        if all(np.linalg.norm(point - kept) > tol for kept in unique):
            unique.append(point)
    if len(unique) < len(lower):
        return np.empty((0, len(lower)))
    points = np.array(unique)
    return points[list(order_face_vertices(points, joint.normal))]


def joint_polydata(
    joints: Sequence[Joint], domain_lower: np.ndarray, domain_upper: np.ndarray
) -> pv.PolyData:
    """Each joint as one cell: a polygon (3-D) or a line segment (2-D, at z = 0).

    A non-persistent joint is drawn as its extent (``joint.extent.corners``); a persistent one as
    its plane (line) clipped to the domain box. A persistent joint that misses the domain, or only
    touches it, is not drawn. Cell data: ``"joint"`` (``joint.index``) and ``"kind"`` (the
    ``FaceKind`` code).
    """
    lower = np.asarray(domain_lower, dtype=float)
    upper = np.asarray(domain_upper, dtype=float)
    shapes, indices, kinds = [], [], []
    for joint in joints:
        corners = _plane_in_box(joint, lower, upper) if joint.extent is None else joint.extent.corners
        if len(corners) >= len(lower):
            shapes.append(_points_3d(corners))
            indices.append(joint.index)
            kinds.append(int(joint.kind))
    if not shapes:
        return pv.PolyData()
    stream, first_point = [], 0
    for shape in shapes:
        stream += [len(shape), *range(first_point, first_point + len(shape))]
        first_point += len(shape)
    cells = {"faces" if len(lower) == 3 else "lines": np.asarray(stream)}
    mesh = pv.PolyData(np.vstack(shapes), **cells)
    mesh.cell_data["joint"] = np.asarray(indices, dtype=np.int32)
    mesh.cell_data["kind"] = np.asarray(kinds, dtype=np.int8)
    return mesh


def joint_segments_2d(
    joints: Sequence[Joint], domain_lower: np.ndarray, domain_upper: np.ndarray
) -> list[tuple[Joint, np.ndarray]]:
    """Each 2-D joint as drawn: its segment, or its line clipped to the domain when persistent.

    Returns ``(joint, ends)`` pairs, ``ends`` a ``(2, 2)`` array; a line missing the domain is left out.
    """
    lower = np.asarray(domain_lower, dtype=float)
    upper = np.asarray(domain_upper, dtype=float)
    drawn = []
    for joint in joints:
        ends = _plane_in_box(joint, lower, upper) if joint.extent is None else joint.extent.corners
        if len(ends) >= 2:
            drawn.append((joint, np.asarray(ends[:2], dtype=float)))
    return drawn
