"""pyvista meshes of blocks (one cell per block), of joints and of the blocks' joint faces.

3-D blocks become ``VTK_POLYHEDRON`` cells built from their face loops; 2-D blocks become
``VTK_POLYGON`` cells in the plane z = 0, with points ``(x, y, 0)``. Joints and faces are
polygons in 3-D and line segments in 2-D. Coordinates are the project's: in 3-D x North, y East
and z **down** (look at them with the view-up vector (0, 0, -1)).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np
import pyvista as pv

from ..core.geometry.block import Block
from ..core.geometry.clipping import joint_shape_in_box, shape_measure
from ..core.geometry.joint import FaceKind, Joint
from ..core.geometry.vertices import BlockGeometry
from ..core.slicing.result import SliceResult

__all__ = [
    "block_mesh",
    "blocks_grid",
    "drawn_joint",
    "drawn_joints",
    "faces_polydata",
    "joint_polydata",
    "joint_segments_2d",
]

#: A joint's part in the domain smaller than this (times the domain's diagonal to the power
#: dimension - 1) only touches the domain and is not drawn.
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


def _text(values: Sequence[str]) -> np.ndarray:
    """A text array VTK stores as a ``vtkStringArray``, which ParaView shows and can colour by."""
    return np.array(values, dtype=str)


def _shapes_polydata(shapes: Sequence[np.ndarray], dimension: int) -> pv.PolyData:
    """One cell per shape: a polygon (3-D corners) or a line (2-D segment ends, at z = 0)."""
    stream, first_point = [], 0
    for shape in shapes:
        stream += [len(shape), *range(first_point, first_point + len(shape))]
        first_point += len(shape)
    cells = {"faces" if dimension == 3 else "lines": np.asarray(stream)}
    return pv.PolyData(np.vstack([_points_3d(shape) for shape in shapes]), **cells)


def _set_arrays(sets: Sequence[int | None], set_names: Mapping[int, str]) -> dict[str, np.ndarray]:
    """``set`` (the set's index, -1 for none) and ``set_name`` (its name, "" for none)."""
    return {
        "set": np.asarray([-1 if s is None else s for s in sets], dtype=np.int32),
        "set_name": _text(["" if s is None else str(set_names.get(s, s)) for s in sets]),
    }


def joint_polydata(
    joints: Sequence[Joint],
    domain_lower: np.ndarray,
    domain_upper: np.ndarray,
    set_names: Mapping[int, str] | None = None,
) -> pv.PolyData:
    """Each joint as one cell, clipped to the domain box: a polygon (3-D) or a segment (2-D, at z = 0).

    A non-persistent joint is drawn as its extent (``joint.extent.corners``), a persistent one as
    its plane (line), each clipped to the domain (``clipping.joint_shape_in_box``); a joint
    whose clipped part has no area (length), because it misses the domain or only touches it,
    is not drawn. Cell data: ``joint`` (``joint.index``), ``kind`` (the ``FaceKind`` code) and
    ``kind_name`` (``joint``, ``boundary``, ``construction``), ``set`` (the set's index, -1 for
    none) and ``set_name`` (``set_names[set]``, the index itself when it has no name, "" for none).
    """
    lower = np.asarray(domain_lower, dtype=float)
    upper = np.asarray(domain_upper, dtype=float)
    touching = _BOX_TOL * float(np.linalg.norm(upper - lower)) ** (len(lower) - 1)
    drawn: list[tuple[Joint, np.ndarray]] = []
    for joint in joints:
        corners = None if joint.extent is None else joint.extent.corners
        shape = joint_shape_in_box(joint.normal, joint.offset, corners, lower, upper)
        if shape_measure(shape) > touching:
            drawn.append((joint, shape))
    if not drawn:
        return pv.PolyData()
    mesh = _shapes_polydata([shape for _, shape in drawn], len(lower))
    mesh.cell_data["joint"] = np.asarray([joint.index for joint, _ in drawn], dtype=np.int32)
    mesh.cell_data["kind"] = np.asarray([int(joint.kind) for joint, _ in drawn], dtype=np.int8)
    mesh.cell_data["kind_name"] = _text([joint.kind.label for joint, _ in drawn])
    for key, array in _set_arrays([joint.joint_set for joint, _ in drawn], set_names or {}).items():
        mesh.cell_data[key] = array
    return mesh


def faces_polydata(
    blocks: Sequence[tuple[Block, BlockGeometry]],
    joints: Sequence[Joint],
    set_names: Mapping[int, str] | None = None,
) -> pv.PolyData:
    """Every face of the blocks that a joint made, one cell each: a polygon (3-D) or an edge (2-D).

    A fracture between two blocks is there twice, once for each. The domain's own faces are left
    out. ``joints`` are those the faces name (``joint.index``), for their sets. Cell data:
    ``block`` (the block's id), ``joint``, ``kind``, ``kind_name``, ``set`` and ``set_name`` as in
    ``joint_polydata``, so that ParaView can colour the fractures by the set that made them.
    """
    by_index = {joint.index: joint for joint in joints}
    shapes, block_ids, joint_ids, kinds = [], [], [], []
    for block, geometry in blocks:
        for face, loop in geometry.face_loops:
            kind = FaceKind(int(block.faces.kinds[face]))
            if kind == FaceKind.DOMAIN:
                continue
            shapes.append(geometry.vertices[list(loop)])
            block_ids.append(block.id)
            joint_ids.append(int(block.faces.joints[face]))
            kinds.append(kind)
    if not shapes:
        return pv.PolyData()
    mesh = _shapes_polydata(shapes, blocks[0][1].dimension)
    mesh.cell_data["block"] = np.asarray(block_ids, dtype=np.int32)
    mesh.cell_data["joint"] = np.asarray(joint_ids, dtype=np.int32)
    mesh.cell_data["kind"] = np.asarray([int(kind) for kind in kinds], dtype=np.int8)
    mesh.cell_data["kind_name"] = _text([kind.label for kind in kinds])
    sets = [by_index[index].joint_set for index in joint_ids]
    for key, array in _set_arrays(sets, set_names or {}).items():
        mesh.cell_data[key] = array
    return mesh


def joint_segments_2d(
    joints: Sequence[Joint], domain_lower: np.ndarray, domain_upper: np.ndarray
) -> list[tuple[Joint, np.ndarray]]:
    """Each 2-D joint as drawn in a section: its segment, or its line when persistent, clipped to
    the domain. Returns ``(joint, ends)`` pairs, ``ends`` a ``(2, 2)`` array; a joint that misses
    the domain, or only touches it, is left out."""
    lower = np.asarray(domain_lower, dtype=float)
    upper = np.asarray(domain_upper, dtype=float)
    touching = _BOX_TOL * float(np.linalg.norm(upper - lower))
    drawn = []
    for joint in joints:
        corners = None if joint.extent is None else joint.extent.corners
        shape = joint_shape_in_box(joint.normal, joint.offset, corners, lower, upper)
        if len(shape) >= 2 and shape_measure(shape) > touching:
            drawn.append((joint, np.asarray(shape[:2], dtype=float)))
    return drawn


def drawn_joint(joint: Joint, persistent: bool) -> Joint:
    """The joint as a step draws it: its whole plane when it acts as persistent (Eq. 7)."""
    return replace(joint, extent=None) if persistent else joint


def drawn_joints(result: SliceResult) -> tuple[Joint, ...]:
    """The joints as the run used them, to draw: in persistent mode every joint is its whole plane
    (Eq. 7), whatever extent the file gives it."""
    if result.settings.uses_extents:
        return result.joints
    return tuple(replace(joint, extent=None) for joint in result.joints)
