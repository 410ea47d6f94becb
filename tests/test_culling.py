"""Culling walks the lineage as a bounding-volume hierarchy and finds what a scan finds, and
both find what Fig. 18's tests, written out here, say may reach the joint."""

import numpy as np

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import joint_2d, joint_3d
from rockslice_gui.core.lp import culling
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.core.slicing.steplog import JointStep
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


def fig18_reaches(lower, upper, joint, use_extent: bool, slack: float) -> np.ndarray:
    """Fig. 18, for boxes ``lower..upper`` (rows): the plane within the bounding sphere's radius
    of its centre and between the box's extreme corners (18b); for a joint's polygon also its
    sphere overlapping the block's and its box overlapping the block's (18a)."""
    centre, half = (lower + upper) / 2.0, np.linalg.norm(upper - lower, axis=1) / 2.0
    n, d = joint.normal, joint.offset
    lowest = np.minimum(lower * n, upper * n).sum(axis=1)
    highest = np.maximum(lower * n, upper * n).sum(axis=1)
    reach = (np.abs(centre @ n - d) <= half + slack) & (lowest <= d + slack) & (highest >= d - slack)
    if use_extent:
        extent = joint.extent
        apart = np.linalg.norm(centre - joint.centre, axis=1)
        reach &= apart <= half + extent.radius + slack
        corners_low, corners_high = extent.corners.min(axis=0), extent.corners.max(axis=0)
        reach &= np.all((lower <= corners_high + slack) & (upper >= corners_low - slack), axis=1)
    return reach


def test_each_steps_culled_blocks_are_those_fig_18_rules_out():
    rng = np.random.default_rng(5)
    joints = [
        joint_3d(*rng.uniform([0, 0], [90, 360]), rng.uniform(0, 10, 3), index=i, extent=extent)
        for i, extent in enumerate([None] * 4 + [{"shape": "square", "length": 2.5}] * 80)
    ]
    result = slice_blocks(
        box_faces(np.zeros(3), np.full(3, 10.0)), joints, SliceSettings(mode="non-persistent")
    )
    store, slack = result.blocks.store, result.tolerances.cut
    culled_by_the_joints_sphere = 0
    for step in (s for s in result.steps if isinstance(s, JointStep)):
        joint = joints[step.joint]
        alive = store.alive_after(step.step - 1)
        reach = fig18_reaches(store.lower[alive], store.upper[alive], joint, joint.extent is not None, slack)
        assert (step.candidates, step.culled) == (len(alive), int((~reach).sum()))
        assert sorted(step.solves.blocks.tolist()) == alive[reach].tolist()
        if joint.extent is not None:
            plane_only = fig18_reaches(store.lower[alive], store.upper[alive], joint, False, slack)
            culled_by_the_joints_sphere += int((plane_only & ~reach).sum())
    assert culled_by_the_joints_sphere > 100  # the polygon's own volumes (Fig. 18a) do cull


def test_a_joint_just_inside_a_cut_blocks_box_is_still_tested_against_its_children():
    # The square [0, 10]^2 cut at x = 5: the walk opens the dead parent only if its box passes
    # with the margin to spare; a joint 1e-7 of the diagonal inside the parent's edge x = 10
    # reaches only the right child (a sliver's worth) and must be found.
    result = slice_blocks(box_faces(np.zeros(2), np.full(2, 10.0)), [joint_2d(90, [5, 5], index=0)],
                          SliceSettings(mode="persistent"))  # fmt: skip
    store, tolerance = result.blocks.store, result.tolerances
    inside = 10.0 - 1e-7 * tolerance.length
    joint = joint_2d(90, [inside, 5], index=1)
    zeros = np.zeros(2)
    walk = culling.reachable_in_tree(
        np.array([0]), store.died, store.first_child, store.lower, store.upper, joint.normal, joint.offset,
        tolerance.cut, PRUNE_MARGIN * tolerance.length, False, zeros, 0.0, zeros, zeros,
    )  # fmt: skip
    right = [b for b in store.alive_ids() if store.lower[b, 0] > 4]
    assert walk.tolist() == right
    assert fig18_reaches(store.lower[right], store.upper[right], joint, False, tolerance.cut).all()
