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
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from ..geometry.block import Block
from ..geometry.joint import FaceKind
from ..geometry.vertices import BlockGeometry, geometry_of
from ..slicing.result import SliceResult
from .jsonfile import write_json_atomic
from .project import Project

__all__ = ["FORMAT", "VERSION", "blocks_document", "final_geometries", "write_blocks"]

FORMAT = "rockslice-blocks"
VERSION = 1


def final_geometries(
    result: SliceResult, warnings: list[str] | None = None
) -> list[tuple[Block, BlockGeometry]]:
    """Each final block with its vertices, volume and centroid (computed after slicing).

    The slicer keeps only blocks with a centre strictly inside (certified exactly), so every
    block's geometry should be computable; one that is not is left out with a line in
    ``warnings``, never an exception that would stop the output."""
    geometries = []
    for block in result.final_blocks():
        try:
            geometries.append((block, geometry_of(block, result.tolerances)))
        except ValueError as error:
            if warnings is not None:
                warnings.append(f"block {block.id}: no vertices could be computed ({error}); left out")
    return geometries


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


def blocks_document(
    result: SliceResult,
    project: Project,
    geometries: list[tuple[Block, BlockGeometry]] | None = None,
) -> dict[str, Any]:
    """The blocks file of a slicing run; pass ``geometries`` (``final_geometries``) if already made."""
    if geometries is None:
        geometries = final_geometries(result)
    return {
        "format": FORMAT,
        "version": VERSION,
        "dimension": project.dimension,
        "domain": {"min": _floats(project.domain_lower), "max": _floats(project.domain_upper)},
        "summary": _summary(result, len(geometries)),
        "blocks": [_block(block, geometry) for block, geometry in geometries],
    }


def write_blocks(path: str | os.PathLike[str], document: dict[str, Any]) -> None:
    """Write a blocks document atomically."""
    write_json_atomic(path, document)
