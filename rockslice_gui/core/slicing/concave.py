"""Concave blocks from construction joints (Warburton 1985; section 3.4, Fig. 4 and 24c).

Two blocks are clustered when they lie on opposite sides of the same construction joint and
share a piece of it of positive area (length in 2-D). That is an Eq. 7 problem: on the joint
plane, with the faces of both blocks except the construction faces themselves, find the point
of most negative slack; ``s < 0`` means the shared face has an interior. Clusters are the
connected groups (union-find), so a concave block may span several construction joints.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry.block import Block
from ..geometry.joint import FaceKind
from ..lp.highs import LPSolver
from .steplog import ClusterStep

__all__ = ["cluster_construction_faces"]


def _find(parent: dict[int, int], item: int) -> int:
    while parent[item] != item:
        parent[item] = parent[parent[item]]
        item = parent[item]
    return item


def _construction_face(block: Block, joint: int) -> int:
    matches = np.flatnonzero((block.faces.kinds == FaceKind.CONSTRUCTION) & (block.faces.joints == joint))
    return int(matches[0])


def _share_area(a: Block, b: Block, joint: int, lp: LPSolver) -> bool:
    """Whether ``a`` and ``b`` touch across construction joint ``joint`` with positive area."""
    face_a = _construction_face(a, joint)
    face_b = _construction_face(b, joint)
    keep_a = np.arange(len(a.faces)) != face_a
    keep_b = np.arange(len(b.faces)) != face_b
    both = a.faces.subset(keep_a).concatenate(b.faces.subset(keep_b))
    normal = a.faces.normals[face_a]
    result = lp.intersection(both, normal, float(a.faces.offsets[face_a]))
    return result.optimal and result.objective < -lp.tolerances.cut


def _pairs_across(blocks: Sequence[Block], joint: int, lp: LPSolver) -> list[tuple[int, int, int]]:
    sides: dict[int, list[Block]] = {1: [], -1: []}
    reference = None
    for block in blocks:
        mask = (block.faces.kinds == FaceKind.CONSTRUCTION) & (block.faces.joints == joint)
        if not mask.any():
            continue
        normal = block.faces.normals[np.flatnonzero(mask)[0]]
        if reference is None:
            reference = normal
        sides[1 if normal @ reference > 0 else -1].append(block)
    pairs = []
    for a in sides[1]:
        for b in sides[-1]:
            gap = np.linalg.norm(a.sphere_centre - b.sphere_centre)
            if gap > a.sphere_radius + b.sphere_radius + lp.tolerances.cut:
                continue  # their bounding spheres do not even meet (Fig. 18a)
            if _share_area(a, b, joint, lp):
                pairs.append((min(a.id, b.id), max(a.id, b.id), joint))
    return pairs


def cluster_construction_faces(blocks: Sequence[Block], step: int, lp: LPSolver) -> ClusterStep:
    """Join blocks across construction faces; set ``Block.cluster`` and return the step record.

    Cluster ids number the groups of two or more blocks by their smallest block id.
    """
    solves_before = lp.solves
    joints = sorted({int(j) for b in blocks for j in b.faces.joints[b.faces.kinds == FaceKind.CONSTRUCTION]})
    pairs = [pair for joint in joints for pair in _pairs_across(blocks, joint, lp)]
    parent = {b.id: b.id for b in blocks}
    for a, b, _ in pairs:
        root_a, root_b = _find(parent, a), _find(parent, b)
        if root_a != root_b:
            parent[max(root_a, root_b)] = min(root_a, root_b)
    groups: dict[int, list[int]] = {}
    for block in blocks:
        groups.setdefault(_find(parent, block.id), []).append(block.id)
    clusters = sorted(tuple(sorted(g)) for g in groups.values() if len(g) > 1)
    by_id = {b.id: b for b in blocks}
    for number, members in enumerate(clusters):
        for member in members:
            by_id[member].cluster = number
    return ClusterStep(
        step=step, pairs=tuple(pairs), clusters=tuple(clusters), lp_solves=lp.solves - solves_before
    )
