"""Stability files: what ``rockslice stability --out`` writes, format ``rockslice-stability`` v1.

The layout (docs/files.md)::

    {"format": "rockslice-stability", "version": 1, "dimension": 3,
     "unit_weight": 26.0, "release_cohesion": false, "gravity": [0, 0, 1], "free_faces": ["top"],
     "summary": {"blocks": 59, "exposed": 12, "with_free_face": 11, "removable": 4,
                 "non_removable": 55,
                 "safe_removable": 1, "potential_key_block": 1, "key_block": 2,
                 "key_block_volume": 3.2, "lp_solves": 60, "seconds": 0.2,
                 "mode": "min-size", "min_size": 0.4},
     "blocks": [{"id": 7, "cluster": null, "exposed": true, "free_faces": [3],
                 "contacts": [{"face": 0, "neighbour": 4, "area": 2.5}, ...],
                 "removable": true, "class": "key-block", "mode": "sliding-one-face",
                 "sliding_faces": [0], "release_faces": [2, 5], "direction": [...],
                 "factor_of_safety": 0.41, "volume": 1.2}, ...]}

Face indices are those of the block's ``faces`` in the blocks file (``Block.faces``). A contact's
``neighbour`` is a block id, ``null`` for the rock beyond a domain face; its ``area`` is in m²
(in 2-D a length, per metre of width). The members of a cluster share its class, mode,
direction and factor of safety; each lists its own faces and contacts. ``exposed`` is the
body's (every member of a cluster with a free face is exposed), ``free_faces`` the block's own;
the summary counts both (``exposed``, ``with_free_face``). ``sliding_faces`` are the faces the
block slides on (a normal force presses them), ``release_faces`` those parallel to its direction
that carry none, whose cohesion counts only with ``release_cohesion``. Every number is finite
(``validation.limits`` bounds the unit weight and cohesion).
"""

from __future__ import annotations

import os
from typing import Any

from ..slicing.result import SliceResult
from ..stability.analysis import StabilityResult
from .jsonfile import write_json_atomic

__all__ = ["FORMAT", "VERSION", "stability_document", "write_stability"]

FORMAT = "rockslice-stability"
VERSION = 1


def _vector(values) -> list[float] | None:
    return None if values is None else [float(v) + 0.0 for v in values]


def _blocks(analysis: StabilityResult) -> list[dict[str, Any]]:
    contacts: dict[int, list[dict[str, Any]]] = {piece.id: [] for piece in analysis.pieces}
    for contact in analysis.contacts:
        contacts[contact.piece].append(
            {"face": contact.face, "neighbour": contact.neighbour, "area": float(contact.area)}
        )
    free: dict[int, list[int]] = {piece.id: [] for piece in analysis.pieces}
    for (block, face), cover in analysis.cover.items():
        if cover.free_area > 0.0:
            free[block].append(face)
    records = []
    for piece in analysis.pieces:
        body = analysis.body_of(piece.id)
        mode = body.mode
        planes = () if mode is None else mode.planes
        release = () if mode is None else mode.release
        sliding = [face for p in planes for (block, face) in body.planes[p].faces if block == piece.id]
        released = [face for p in release for (block, face) in body.planes[p].faces if block == piece.id]
        records.append(
            {
                "id": piece.id,
                "cluster": None if len(body.members) == 1 else body.body,
                "exposed": body.exposed,
                "free_faces": sorted(free[piece.id]),
                "contacts": contacts[piece.id],
                "removable": body.removable,
                "class": body.stability_class,
                "mode": None if mode is None else mode.name,
                "sliding_faces": sorted(sliding),
                "release_faces": sorted(released),
                "direction": _vector(body.direction),
                "factor_of_safety": body.factor_of_safety,
                "volume": piece.volume,
            }
        )
    return records


def stability_document(
    analysis: StabilityResult, result: SliceResult, free_faces: tuple[str, ...]
) -> dict[str, Any]:
    """The stability file of an analysis of ``result``'s final blocks."""
    summary: dict[str, Any] = dict(analysis.summary())
    summary["mode"] = result.settings.mode
    summary["min_size"] = float(result.settings.min_size)
    return {
        "format": FORMAT,
        "version": VERSION,
        "dimension": analysis.dimension,
        "unit_weight": analysis.unit_weight,
        "release_cohesion": analysis.release_cohesion,
        "gravity": _vector(analysis.gravity),
        "free_faces": list(free_faces),
        "summary": summary,
        "blocks": _blocks(analysis),
    }


def write_stability(path: str | os.PathLike[str], document: dict[str, Any]) -> None:
    """Write a stability document atomically."""
    write_json_atomic(path, document)
