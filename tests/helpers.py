"""Shared helpers for the engine tests: orthogonal joint sets and block volumes."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from rockslice_gui.core.block import Block
from rockslice_gui.core.geometry import geometry_of
from rockslice_gui.core.joint import Joint, joint_2d, joint_3d
from rockslice_gui.core.result import SliceResult


def fingerprint(result: SliceResult) -> tuple:
    """Everything a run decided and recorded, bit for bit: blocks, step log and LP count."""
    blocks = [
        (
            b.id,
            b.parent,
            b.born,
            b.died,
            b.boundary,
            b.removed,
            b.cluster,
            b.faces.normals.tobytes(),
            b.faces.offsets.tobytes(),
            b.faces.joints.tobytes(),
            None if b.redundant is None else b.redundant.tobytes(),
            b.chebyshev_centre.tobytes() if b.chebyshev_centre is not None else None,
            b.inscribed_radius,
            b.sphere_radius,
        )
        for b in result.blocks
    ]
    return blocks, result.steps, result.lp_solves


def volume(block: Block, result: SliceResult) -> float:
    """Volume (area in 2-D) of a finished block, from its vertices."""
    return geometry_of(block, result.tolerances).volume


def total_volume(result: SliceResult) -> float:
    return sum(volume(block, result) for block in result.final_blocks())


def orthogonal_sets(dimension: int, k: int, size: float = 10.0) -> list[Joint]:
    """``dimension`` orthogonal sets of ``k`` evenly spaced persistent joints in a box of ``size``."""
    positions = size * np.arange(1, k + 1) / (k + 1)
    joints: list[Joint] = []
    if dimension == 3:
        # horizontal (normal z), dip 90 towards North (normal x), dip 90 towards East (normal y)
        for axis, (dip, dip_direction) in zip((2, 0, 1), ((0, 0), (90, 0), (90, 90)), strict=True):
            for p in positions:
                point = np.full(3, size / 2)
                point[axis] = p
                joints.append(joint_3d(dip, dip_direction, point, index=len(joints), joint_set=axis))
    else:
        for axis, angle in ((1, 0.0), (0, 90.0)):
            for p in positions:
                point = np.full(2, size / 2)
                point[axis] = p
                joints.append(joint_2d(angle, point, index=len(joints), joint_set=axis))
    return joints


DELETE = object()
"""Stands for "remove this key" in ``edited``."""


def edited(data: dict, path: tuple, value: Any) -> dict:
    """A copy of ``data`` with the value at ``path`` (keys and list positions) replaced or deleted."""
    data = copy.deepcopy(data)
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if value is DELETE:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return data
