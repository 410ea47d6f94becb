"""Culling walks the lineage as a bounding-volume hierarchy and finds what a scan finds."""

import numpy as np

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import joint_3d
from rockslice_gui.core.lp import culling
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.core.slicing.subdivision import PRUNE_MARGIN


def test_the_lineage_walk_finds_the_blocks_a_scan_of_all_alive_blocks_finds():
    rng = np.random.default_rng(11)
    joints = [
        joint_3d(*rng.uniform([0, 0], [90, 360]), rng.uniform(0, 10, 3), index=i, extent=extent)
        for i, extent in enumerate([None] * 8 + [{"shape": "square", "length": 3.0}] * 60)
    ]
    result = slice_blocks(
        box_faces(np.zeros(3), np.full(3, 10.0)), joints, SliceSettings(mode="non-persistent")
    )
    store = result.blocks.store
    alive = store.alive_ids()
    assert len(alive) > 100
    tolerance = result.tolerances
    for joint in [
        *joints,
        *(joint_3d(*rng.uniform([0, 0], [90, 360]), rng.uniform(0, 10, 3)) for _ in range(50)),
    ]:
        for use_extent in (False, True) if joint.extent is not None else (False,):
            extent = joint.extent
            args = (
                joint.centre if use_extent else np.zeros(3),
                extent.radius if use_extent else 0.0,
                extent.corners.min(axis=0) if use_extent else np.zeros(3),
                extent.corners.max(axis=0) if use_extent else np.zeros(3),
            )
            found = culling.reachable(
                store.lower, store.upper, alive, joint.normal, joint.offset, tolerance.cut, use_extent, *args
            )
            scan = alive[found]
            walk = culling.reachable_in_tree(
                np.array([0]), store.died, store.first_child, store.lower, store.upper, joint.normal,
                joint.offset, tolerance.cut, PRUNE_MARGIN * tolerance.length, use_extent, *args,
            )  # fmt: skip
            assert walk.tolist() == scan.tolist()
