"""Write blocks (and joints) as VTK XML files that ParaView reads: ``.vtu`` or ``.vtm``.

Files are written under a temporary name in the target directory and moved into place with
``os.replace``, so a reader never sees a half-written file.

A ``.vtm`` is an index file plus a sibling data folder named after it (``out.vtm`` refers to
``out/out_0.vtu`` and ``out/out_1.vtp``). Both are written into a temporary directory next to
the target; then any existing data folder is moved aside, the new folder renamed into place
and the ``.vtm`` replaced. Each step is an atomic rename, but the pair is not: for a moment a
reader may see the old index with the new folder, or no folder. Stale files of an earlier,
larger write never survive, because the whole folder is replaced.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import uuid
from collections.abc import Sequence
from pathlib import Path

import pyvista as pv

from ..core.files.project import Project
from ..core.geometry.block import Block
from ..core.geometry.vertices import BlockGeometry
from ..core.slicing.result import SliceResult
from .meshes import blocks_grid, drawn_joints, faces_polydata, joint_polydata

__all__ = ["write_result_vtk", "write_vtk"]


def write_vtk(
    path: Path,
    grid_blocks: pv.UnstructuredGrid,
    joints_polydata: pv.PolyData | None = None,
    faces_polydata: pv.PolyData | None = None,
) -> None:
    """Write the blocks grid to ``path``.

    ``.vtu``: the blocks grid alone (the other layers are not written: a ``.vtu`` holds one
    unstructured grid). ``.vtm``: a multiblock with ``"blocks"`` and, when given, ``"joints"``
    and ``"faces"`` (``meshes.joint_polydata``, ``meshes.faces_polydata``). The extension is
    matched case-insensitively; any other raises ``ValueError``.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".vtu":
        _write_vtu(path, grid_blocks)
    elif suffix == ".vtm":
        layers = {"blocks": grid_blocks, "joints": joints_polydata, "faces": faces_polydata}
        _write_vtm(path, pv.MultiBlock({name: data for name, data in layers.items() if data is not None}))
    else:
        raise ValueError(f"{path}: cannot write VTK with extension {path.suffix!r}; use .vtu or .vtm")


def _write_vtu(path: Path, grid: pv.UnstructuredGrid) -> None:
    # not mkstemp: its 0600 mode would stick to the final file; VTK creates this one normally
    temporary = path.with_name(f".{path.stem}.{uuid.uuid4().hex}{path.suffix}")
    try:
        grid.save(temporary)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def _write_vtm(path: Path, multiblock: pv.MultiBlock) -> None:
    staging = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}."))
    try:
        written = staging / "new"  # the index and its data folder, as pyvista lays them out
        written.mkdir()
        multiblock.save(written / path.name)
        folder = path.with_suffix("")  # pyvista's data folder: the file name without extension
        if folder.is_dir():
            os.rename(folder, staging / "old")
        os.rename(written / folder.name, folder)
        os.replace(written / path.name, path)
    finally:
        shutil.rmtree(staging)


def _cell_data(block: Block, geometry: BlockGeometry) -> dict[str, float | int]:
    """What ParaView can colour a block by."""
    cluster = -1 if block.cluster is None else block.cluster
    return {"id": block.id, "volume": geometry.volume, "cluster": cluster, "boundary": int(block.boundary)}


def write_result_vtk(
    path: str | os.PathLike[str],
    project: Project,
    result: SliceResult,
    geometries: Sequence[tuple[Block, BlockGeometry]],
) -> None:
    """A slicing run for ParaView (``rockslice slice --vtk`` and the window's export): the final
    blocks (one cell each), the joints as the run used them (planes in persistent mode) and the
    blocks' joint faces, all in the project's frame (3-D: z down)."""
    grid = blocks_grid(
        [(geometry, _cell_data(block, geometry)) for block, geometry in geometries], project.dimension
    )
    names = {index: str(label) for index, label in project.set_labels.items()}
    drawn = joint_polydata(drawn_joints(result), project.domain_lower, project.domain_upper, names)
    write_vtk(Path(path), grid, drawn, faces_polydata(geometries, result.joints, names))
