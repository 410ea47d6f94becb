"""Blocks files: what ``rockslice slice --out`` writes, format ``rockslice-blocks`` version 1.

The layout is DESIGN.md section 4::

    {"format": "rockslice-blocks", "version": 1, "dimension": 3,
     "domain": {"min": [0, 0, 0], "max": [10, 10, 10]},
     "summary": {"blocks": 18, "clusters": 0, "removed": 0, "lp_solves": 212, "seconds": 0.05,
                 "warnings": 0,                       # plus "stopped": "..." if max_blocks was hit
                 "mode": "non-persistent", "min_size": 0.0},
     "blocks": [{"id": 7,
                 "faces": [{"normal": [...], "d": 5.0, "kind": "joint", "joint": 2,
                            "friction": 30.0, "cohesion": 0.0, "redundant": false}, ...],
                 "volume": 55.5, "centroid": [...], "chebyshev_centre": [...],
                 "inscribed_radius": 1.6, "bounding_radius": 4.1, "boundary": false,
                 "cluster": null}, ...]}

Faces are ``normal . x <= d`` in global coordinates; ``joint`` is the index of the joint in the
project's ``joints`` list, ``null`` for a domain face; ``redundant`` is ``null`` when redundancy
was not checked. ``volume`` is the area in 2-D. Numbers are written at full precision.
``domain`` (the project's box) and the summary's ``mode`` and ``min_size`` (the settings the
blocks were made with) were added within version 1, so that ``rockslice stats`` can tell
slivers and blocks below the minimum size; files without them still read.

``write_blocks_file`` writes it without indentation and streamed, one block a line after a first
line that holds everything but the blocks (``blocksreader`` reads it back the same way, at any
size); a path ending in ``.npz`` gets the same content as columns of a numpy archive instead
(``npz_columns``, docs/files.md).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from typing import Any

import numpy as np

from ..geometry.block import Block
from ..geometry.joint import FaceKind
from ..geometry.polytopes import Polytopes
from ..geometry.vertices import BlockGeometry
from ..slicing.block_shapes import final_polytopes
from ..slicing.result import SliceResult
from ..slicing.store import UNKNOWN
from .blocksreader import FORMAT, VERSION
from .jsonfile import atomic_path, atomic_text_file, write_json_atomic
from .project import Project

__all__ = [
    "FORMAT",
    "NPZ_SUFFIX",
    "VERSION",
    "blocks_document",
    "final_geometries",
    "npz_columns",
    "write_blocks",
    "write_blocks_file",
]

NPZ_SUFFIX = ".npz"
_COMPACT = (",", ":")


def final_geometries(
    result: SliceResult, warnings: list[str] | None = None
) -> list[tuple[Block, BlockGeometry]]:
    """Each final block with its vertices, volume and centroid (computed after slicing, in one
    compiled batch: ``polytopes``); a block whose geometry cannot be computed is left out with a
    line in ``warnings`` (``final_polytopes``)."""
    ids, batch = final_polytopes(result, warnings)
    store = result.blocks.store
    return [(store.view(block), batch.geometry(k)) for k, block in enumerate(ids)]


def _floats(values: np.ndarray | None) -> list[float] | None:
    """A vector as JSON numbers; ``+ 0.0`` writes ``-0.0`` (from a normal such as ``-sin 0``) as ``0.0``."""
    return None if values is None else [float(v) + 0.0 for v in values]


def _optional_float(value: float | None) -> float | None:
    return None if value is None else float(value)


def _faces(block: Block) -> list[dict[str, Any]]:
    faces = block.faces
    return [
        {
            "normal": _floats(faces.normals[i]),
            "d": float(faces.offsets[i]) + 0.0,
            "kind": FaceKind(int(faces.kinds[i])).label,
            "joint": None if faces.joints[i] < 0 else int(faces.joints[i]),
            "friction": float(faces.friction[i]),
            "cohesion": float(faces.cohesion[i]),
            "redundant": None if block.redundant is None else bool(block.redundant[i]),
        }
        for i in range(len(faces))
    ]


def _block(block: Block, geometry: BlockGeometry) -> dict[str, Any]:
    return {
        "id": block.id,
        "faces": _faces(block),
        "volume": float(geometry.volume),
        "centroid": _floats(geometry.centroid),
        "chebyshev_centre": _floats(block.chebyshev_centre),
        "inscribed_radius": _optional_float(block.inscribed_radius),
        "bounding_radius": _optional_float(block.sphere_radius),
        "boundary": bool(block.boundary),
        "cluster": None if block.cluster is None else int(block.cluster),
    }


def _summary(result: SliceResult, block_count: int) -> dict[str, Any]:
    summary: dict[str, Any] = {
        "blocks": block_count,
        "clusters": result.cluster_count,
        "removed": result.removed_count,
        "lp_solves": result.lp_solves,
        "seconds": result.seconds,
    }
    if result.stopped:
        summary["stopped"] = result.stopped
    summary["warnings"] = len(result.warnings)
    summary["mode"] = result.settings.mode
    # the minimum size the blocks were made with: none (0) but in min-size mode, whatever the file says
    summary["min_size"] = float(result.settings.min_size) if result.settings.mode == "min-size" else 0.0
    return summary


def _header(result: SliceResult, project: Project, block_count: int) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "version": VERSION,
        "dimension": project.dimension,
        "domain": {"min": _floats(project.domain_lower), "max": _floats(project.domain_upper)},
        "summary": _summary(result, block_count),
    }


def blocks_document(
    result: SliceResult,
    project: Project,
    geometries: list[tuple[Block, BlockGeometry]] | None = None,
) -> dict[str, Any]:
    """The blocks file of a slicing run as one document; pass ``geometries`` (``final_geometries``)
    if already made. ``write_blocks_file`` writes the same without building it."""
    if geometries is None:
        geometries = final_geometries(result)
    document = _header(result, project, len(geometries))
    document["blocks"] = [_block(block, geometry) for block, geometry in geometries]
    return document


def write_blocks(path: str | os.PathLike[str], document: dict[str, Any]) -> None:
    """Write a blocks document atomically (indented: the window's small exports)."""
    write_json_atomic(path, document)


def write_blocks_file(
    path: str | os.PathLike[str], result: SliceResult, project: Project, batch: tuple[np.ndarray, Polytopes]
) -> None:
    """Write the run's final blocks (``batch``: ``final_polytopes``) atomically: columns of a
    numpy archive if ``path`` ends in ``.npz``, else the JSON document streamed, one block a line."""
    ids, polytopes = batch
    if str(path).lower().endswith(NPZ_SUFFIX):
        with atomic_path(path, suffix=NPZ_SUFFIX) as temporary:
            np.savez(temporary, **npz_columns(result, project, ids, polytopes))
        return
    header = json.dumps(_header(result, project, len(ids)), separators=_COMPACT, ensure_ascii=False)
    with atomic_text_file(path) as stream:
        stream.write(header[:-1] + ',"blocks":[')
        for count, line in enumerate(_block_lines(result, ids, polytopes)):
            stream.write(("\n" if count == 0 else ",\n") + line)
        stream.write("\n]}\n")


def _numbers(values: np.ndarray) -> str:
    """A vector as a JSON list at full precision (``-0.0`` as ``0.0``, as ``_floats``)."""
    return "[" + ",".join(repr(v + 0.0) for v in values.tolist()) + "]"


def _optional(value: float) -> str:
    return "null" if np.isnan(value) else repr(float(value))


def _face_prefixes(result: SliceResult) -> list[str]:
    """Each face code's JSON object up to its ``redundant`` value (a face is its code's row)."""
    normals, offsets, kinds, joints, friction, cohesion = result.blocks.store.table
    prefixes = []
    for code in range(len(offsets)):
        face = {
            "normal": _floats(normals[code]),
            "d": float(offsets[code]) + 0.0,
            "kind": FaceKind(int(kinds[code])).label,
            "joint": None if joints[code] < 0 else int(joints[code]),
            "friction": float(friction[code]),
            "cohesion": float(cohesion[code]),
            "redundant": None,
        }
        prefixes.append(json.dumps(face, separators=_COMPACT).removesuffix("null}"))
    return prefixes


def _block_lines(result: SliceResult, ids: np.ndarray, polytopes: Polytopes) -> Iterator[str]:
    """Each final block as one line of JSON, the keys in ``_block``'s order."""
    store = result.blocks.store
    prefixes = _face_prefixes(result)
    radius = store.radius[ids]
    sphere = _sphere_radii(result, ids)
    for k, block in enumerate(ids.tolist()):
        start, count = int(store.face_start[block]), int(store.face_count[block])
        codes = store.codes[start : start + count].tolist()
        if store.has_redundant[block]:
            flags = [
                "true}" if r else "false}" for r in store.redundant_faces[start : start + count].tolist()
            ]
        else:
            flags = ["null}"] * count
        cluster = int(store.cluster[block])
        faces = ",".join(prefixes[c] + f for c, f in zip(codes, flags, strict=True))
        centre = _numbers(store.centre[block]) if store.status[block] != UNKNOWN else "null"
        yield (
            f'{{"id":{block},"faces":[{faces}],"volume":{float(polytopes.volume[k])!r},'
            f'"centroid":{_numbers(polytopes.centroid[k])},"chebyshev_centre":{centre},'
            f'"inscribed_radius":{_optional(radius[k])},"bounding_radius":{_optional(sphere[k])},'
            f'"boundary":{"true" if store.boundary[block] else "false"},'
            f'"cluster":{"null" if cluster < 0 else cluster}}}'
        )


def _sphere_radii(result: SliceResult, ids: np.ndarray) -> np.ndarray:
    """Each block's bounding radius (section 2.6), ``nan`` where unmeasured: ``Block.sphere_radius``'s
    arithmetic, row by row, so the digits are the same."""
    store = result.blocks.store
    spans = store.upper[ids] - store.lower[ids]
    measured = store.status[ids] != UNKNOWN
    return np.asarray(
        [
            float(np.linalg.norm(span) / 2.0) if known else np.nan
            for span, known in zip(spans, measured, strict=True)
        ],
        dtype=float,
    )


def npz_columns(
    result: SliceResult, project: Project, ids: np.ndarray, polytopes: Polytopes
) -> dict[str, Any]:
    """The blocks file as columns (docs/files.md): ``header`` (the JSON document less its blocks,
    as text), one row per block (``id``, ``volume``, ``centroid``, ``chebyshev_centre``,
    ``inscribed_radius`` and ``bounding_radius`` with ``nan`` for ``null``, ``boundary``,
    ``cluster`` with -1 for ``null``, ``face_start``, ``face_count``), one row per face (``face_code``,
    ``redundant`` 1 / 0 / -1 for ``null``) and one per face code (``normal``, ``d``, ``kind``, ``joint``
    with -1 for ``null``, ``friction``, ``cohesion``)."""
    store = result.blocks.store
    counts = store.face_count[ids].astype(np.int64)
    starts = store.face_start[ids]
    rows = np.repeat(starts - (np.cumsum(counts) - counts), counts) + np.arange(counts.sum())
    redundant = np.where(
        np.repeat(store.has_redundant[ids], counts), store.redundant_faces[rows].astype(np.int8), np.int8(-1)
    )
    normals, offsets, kinds, joints, friction, cohesion = store.table
    header = json.dumps(_header(result, project, len(ids)), separators=_COMPACT, ensure_ascii=False)
    return {
        "header": np.asarray(header),
        "id": ids.astype(np.int64),
        "volume": np.asarray(polytopes.volume, dtype=float),
        "centroid": np.asarray(polytopes.centroid, dtype=float),
        "chebyshev_centre": store.centre[ids],
        "inscribed_radius": store.radius[ids],
        "bounding_radius": _sphere_radii(result, ids),
        "boundary": store.boundary[ids],
        "cluster": store.cluster[ids].astype(np.int32),
        "face_start": (np.cumsum(counts) - counts).astype(np.int64),
        "face_count": counts.astype(np.int32),
        "face_code": store.codes[rows].astype(np.int32),
        "redundant": redundant,
        "normal": normals + 0.0,
        "d": offsets + 0.0,
        "kind": kinds,
        "joint": joints,
        "friction": friction,
        "cohesion": cohesion,
    }
