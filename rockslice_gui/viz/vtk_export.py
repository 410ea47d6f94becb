"""Write blocks (and joints) as VTK XML files that ParaView reads: ``.vtu`` or ``.vtm``.

The binary data are LZ4-compressed (``COMPRESSION``). Files are written under a temporary name
in the target directory and moved into place with ``os.replace``, so a reader never sees a
half-written file.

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
from pathlib import Path

import numpy as np
import pyvista as pv

from ..core.files.project import Project
from ..core.geometry.polytopes import Polytopes
from ..core.slicing.result import SliceResult
from .batchmeshes import polytope_faces, polytopes_grid
from .meshes import drawn_joints, joint_polydata

__all__ = ["COMPRESSION", "write_result_vtk", "write_vtk"]

COMPRESSION = "lz4"
"""How the XML files' binary data are compressed: LZ4, which VTK (and ParaView since 5.5) reads
as it reads zlib, writes the 18,606-block project's files in a third of zlib's time for twice
the size (0.19 s against 0.58 s of CPU, 17 MB against 8 MB)."""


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
        grid.save(temporary, compression=COMPRESSION)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def _write_vtm(path: Path, multiblock: pv.MultiBlock) -> None:
    staging = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}."))
    try:
        written = staging / "new"  # the index and its data folder, as pyvista lays them out
        written.mkdir()
        multiblock.save(written / path.name, compression=COMPRESSION)
        folder = path.with_suffix("")  # pyvista's data folder: the file name without extension
        if folder.is_dir():
            os.rename(folder, staging / "old")
        os.rename(written / folder.name, folder)
        os.replace(written / path.name, path)
    finally:
        shutil.rmtree(staging)


def write_result_vtk(
    path: str | os.PathLike[str],
    project: Project,
    result: SliceResult,
    batch: tuple[np.ndarray, Polytopes],
) -> None:
    """A slicing run for ParaView (``rockslice slice --vtk`` and the window's export): the final
    blocks (``batch``: their ids and geometry, ``final_polytopes``), one cell each with ``id``,
    ``volume``, ``cluster`` (-1 for none) and ``boundary`` (0 / 1), the joints as the run used them
    (planes in persistent mode) and the blocks' joint faces, all in the project's frame (3-D: z
    down). Built from the batch in one pass (``batchmeshes``)."""
    ids, polytopes = batch
    store = result.blocks.store
    grid = polytopes_grid(
        polytopes,
        {
            "id": ids.astype(np.int64),
            "volume": np.asarray(polytopes.volume, dtype=float),
            "cluster": store.cluster[ids].astype(np.int64),
            "boundary": store.boundary[ids].astype(np.int64),
        },
    )
    names = {index: str(label) for index, label in project.set_labels.items()}
    drawn = joint_polydata(drawn_joints(result), project.domain_lower, project.domain_upper, names)
    write_vtk(Path(path), grid, drawn, polytope_faces(result, ids, polytopes, names))
