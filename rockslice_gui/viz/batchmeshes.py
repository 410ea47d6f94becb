"""The meshes of ``meshes`` built in one pass over a batch of block geometry (``Polytopes``).

``meshes.blocks_grid`` and ``meshes.faces_polydata`` walk one ``BlockGeometry`` at a time in
Python; for a run's final blocks, whose geometry comes as flat arrays from one compiled call
(``core.geometry.polytopes``), the same cell streams are index arithmetic on those arrays. The
results are the same meshes: the same points in the same order, the same cells, the same data.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pyvista as pv

from ..core.geometry.joint import FaceKind
from ..core.geometry.polytopes import Polytopes
from ..core.slicing.result import SliceResult

__all__ = ["polytope_faces", "polytopes_grid"]


def _exclusive(counts: np.ndarray) -> np.ndarray:
    """Where each of consecutive runs of ``counts`` starts."""
    return (np.cumsum(counts) - counts).astype(np.int64)


def _points_3d(points: np.ndarray) -> np.ndarray:
    return np.column_stack([points, np.zeros((len(points), 3 - points.shape[1]))])


def _loop_vertices(batch: Polytopes) -> tuple[np.ndarray, np.ndarray]:
    """Every loop's vertex indices into ``batch.vertices`` (concatenated, loop after loop), and
    the block each loop belongs to."""
    loop_block = np.repeat(np.arange(len(batch)), batch.loop_count)
    lens = batch.loop_len.astype(np.int64)
    entries = np.repeat(batch.loop_lo, lens) + np.arange(lens.sum()) - np.repeat(_exclusive(lens), lens)
    return batch.loop_vertices[entries] + np.repeat(batch.vertex_start[loop_block], lens), loop_block


def polytopes_grid(batch: Polytopes, cell_data: Mapping[str, np.ndarray]) -> pv.UnstructuredGrid:
    """``meshes.blocks_grid`` of the batch: one cell a block, a ``VTK_POLYHEDRON`` of its face
    loops (3-D) or a ``VTK_POLYGON`` at z = 0 (2-D), with ``cell_data`` (one value a block)."""
    if len(batch) == 0:
        return pv.UnstructuredGrid()
    if batch.dimension == 2:
        counts = batch.vertex_count.astype(np.int64)
        sizes = counts + 1
        stream = np.empty(int(sizes.sum()), dtype=np.int64)
        heads = _exclusive(sizes)
        stream[heads] = counts
        body = np.ones(len(stream), dtype=bool)
        body[heads] = False
        stream[body] = batch.polygon + np.repeat(batch.vertex_start, counts)
        celltype = pv.CellType.POLYGON
    else:
        ids, loop_block = _loop_vertices(batch)
        lens = batch.loop_len.astype(np.int64)
        sizes = 2 + np.bincount(loop_block, weights=1 + lens, minlength=len(batch)).astype(np.int64)
        heads = _exclusive(sizes)
        stream = np.empty(int(sizes.sum()), dtype=np.int64)
        stream[heads] = sizes - 1
        stream[heads + 1] = batch.loop_count
        before = _exclusive(1 + lens)
        loop_heads = heads[loop_block] + 2 + before - before[batch.loop_start[loop_block]]
        stream[loop_heads] = lens
        within = np.arange(lens.sum()) - np.repeat(_exclusive(lens), lens)
        stream[np.repeat(loop_heads + 1, lens) + within] = ids
        celltype = pv.CellType.POLYHEDRON
    celltypes = np.full(len(batch), celltype, dtype=np.uint8)
    grid = pv.UnstructuredGrid(stream, celltypes, _points_3d(np.asarray(batch.vertices)))
    for key, values in cell_data.items():
        grid.cell_data[key] = values
    return grid


def polytope_faces(
    result: SliceResult, ids: np.ndarray, batch: Polytopes, set_names: Mapping[int, str] | None = None
) -> pv.PolyData:
    """``meshes.faces_polydata`` of the batch (``ids`` the blocks of ``result`` it holds): every
    face loop a joint made, one cell each, with the same points, cells and cell data."""
    store = result.blocks.store
    _, _, kinds, joints, _, _ = store.table
    loop_block = np.repeat(np.arange(len(batch)), batch.loop_count)
    codes = store.codes[store.face_start[ids][loop_block] + batch.loop_face]
    keep = kinds[codes] != int(FaceKind.DOMAIN)
    if not keep.any():
        return pv.PolyData()
    vertex_ids, _ = _loop_vertices(batch)
    lens = batch.loop_len.astype(np.int64)
    vertex_ids = vertex_ids[np.repeat(keep, lens)]
    lens = lens[keep]
    stream = np.empty(len(lens) + int(lens.sum()), dtype=np.int64)
    heads = _exclusive(lens + 1)
    stream[heads] = lens
    body = np.ones(len(stream), dtype=bool)
    body[heads] = False
    stream[body] = np.arange(int(lens.sum()))
    cells = {"faces" if batch.dimension == 3 else "lines": stream}
    mesh = pv.PolyData(_points_3d(np.asarray(batch.vertices)[vertex_ids]), **cells)
    kept = codes[keep]
    joint_ids = joints[kept].astype(np.int32)
    face_kinds = kinds[kept].astype(np.int8)
    mesh.cell_data["block"] = ids[loop_block[keep]].astype(np.int32)
    mesh.cell_data["joint"] = joint_ids
    mesh.cell_data["kind"] = face_kinds
    # the labels of the few kinds and joints present, then spread to the faces by index
    labels = {int(kind): kind.label for kind in FaceKind}
    kinds_present, kind_of_face = np.unique(face_kinds, return_inverse=True)
    kind_names = np.array([labels[k] for k in kinds_present.tolist()], dtype=str)
    mesh.cell_data["kind_name"] = kind_names[kind_of_face]
    by_index = {joint.index: joint.joint_set for joint in result.joints}
    joints_present, joint_of_face = np.unique(joint_ids, return_inverse=True)
    sets = [by_index[index] for index in joints_present.tolist()]
    names = set_names or {}
    mesh.cell_data["set"] = np.asarray([-1 if s is None else s for s in sets], dtype=np.int32)[joint_of_face]
    labels_of_sets = ["" if s is None else str(names.get(s, s)) for s in sets]
    mesh.cell_data["set_name"] = np.array(labels_of_sets, dtype=str)[joint_of_face]
    return mesh
