"""Sequential subdivision against cases counted by hand (section 2, section 3.4)."""

import numpy as np
import pytest

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import FaceKind, joint_2d, joint_3d
from rockslice_gui.core.lp.highs import LPSolver
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import resume_slice, slice_blocks

from helpers import orthogonal_sets, total_volume, volume


def _slice(joints, dimension=3, size=10.0, **settings):
    lower, upper = np.zeros(dimension), np.full(dimension, size)
    return slice_blocks(box_faces(lower, upper), joints, SliceSettings(**settings))


@pytest.mark.parametrize("dimension", [2, 3])
@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("bounding_spheres", [True, False])
def test_orthogonal_persistent_sets_give_k_plus_one_to_the_dimension(dimension, k, bounding_spheres):
    result = _slice(
        orthogonal_sets(dimension, k), dimension, mode="persistent", bounding_spheres=bounding_spheres
    )
    blocks = result.final_blocks()
    assert len(blocks) == (k + 1) ** dimension
    assert total_volume(result) == pytest.approx(10.0**dimension)
    for block in blocks:
        assert volume(block, result) == pytest.approx((10.0 / (k + 1)) ** dimension)
        assert block.inscribed_radius == pytest.approx(10.0 / (k + 1) / 2)


def test_joint_in_the_plane_of_a_face_or_through_a_vertex_does_not_cut():
    on_face = joint_3d(0, 0, [5, 5, 10])  # the domain's bottom face, z = 10
    through_corner = joint_3d(54.735610317, 225, [0, 0, 0])  # normal (1,1,1)/sqrt 3 through a corner
    result = _slice([on_face, through_corner], mode="persistent")
    assert len(result.final_blocks()) == 1
    assert all(not step.cuts for step in result.steps[:2])


def test_a_second_joint_on_an_existing_cut_does_not_cut_again():
    result = _slice(
        [joint_3d(0, 0, [5, 5, 4], index=0), joint_3d(0, 0, [1, 1, 4], index=1)], mode="persistent"
    )
    assert len(result.final_blocks()) == 2


def test_non_persistent_joint_only_cuts_blocks_its_polygon_reaches():
    # Two vertical persistent joints split the cube into three slabs along x; a small square
    # joint in the middle slab cuts only that slab.
    joints = [
        joint_3d(90, 0, [3, 5, 5], index=0),
        joint_3d(90, 0, [6, 5, 5], index=1),
        joint_3d(0, 0, [4.5, 5, 5], extent={"shape": "square", "length": 2.0}, index=2),
    ]
    persistent = _slice(joints, mode="persistent")
    finite = _slice(joints, mode="non-persistent")
    assert len(persistent.final_blocks()) == 6
    assert len(finite.final_blocks()) == 4
    assert total_volume(finite) == pytest.approx(1000.0)
    (cut,) = finite.steps[2].cuts
    middle = finite.blocks[cut.parent]  # the slab 3 <= x <= 6, and no other
    assert middle.faces.offsets[-2:] @ [1, 1] == pytest.approx(3.0) and middle.born == 2


def _kim_like_2d():
    """A 2-D pattern of crossing segments in a 10 x 10 section (in the spirit of Fig. 22)."""
    rng = np.random.default_rng(7)
    joints = [joint_2d(0.0, [5, 5], index=0)]
    for i in range(1, 25):
        angle = [20.0, 110.0, 160.0][i % 3] + rng.normal(0, 5)
        joints.append(joint_2d(angle % 180, rng.uniform(0.5, 9.5, 2), length=rng.uniform(3, 7), index=i))
    return joints


def test_min_size_never_leaves_small_children_and_modes_are_ordered():
    joints = _kim_like_2d()
    counts = {}
    for mode in ("persistent", "non-persistent", "min-size"):
        result = _slice(joints, 2, mode=mode, min_size=0.8)
        counts[mode] = len(result.final_blocks())
        assert total_volume(result) == pytest.approx(100.0)
        if mode == "min-size":
            born_by_cuts = [b for b in result.final_blocks() if b.born > 0]
            assert born_by_cuts
            assert all(2 * b.inscribed_radius >= 0.8 - 1e-9 for b in born_by_cuts)
            refusals = [r for step in result.steps if step.kind == "joint" for r in step.refusals]
            assert any(r.reason == "min-size" for r in refusals)
    assert counts["min-size"] < counts["non-persistent"] < counts["persistent"]


def test_max_aspect_refuses_slivers():
    sliver = joint_3d(0, 0, [5, 5, 9.9])  # leaves a 0.1 m slab below a 9.9 m one
    free = _slice([sliver], mode="persistent")
    capped = _slice([sliver], mode="persistent", max_aspect=20.0)
    assert len(free.final_blocks()) == 2
    assert len(capped.final_blocks()) == 1
    assert capped.steps[0].refusals[0].reason == "aspect"


def test_boundary_blocks_are_never_cut_again():
    slide = joint_3d(20, 90, [5, 5, 6], kind=FaceKind.BOUNDARY, index=0)
    cross = [joint_3d(90, 0, [x, 5, 5], index=i + 1) for i, x in enumerate((2.5, 5.0, 7.5))]
    result = _slice([slide, *cross], mode="persistent")
    boundary = [b for b in result.final_blocks() if b.boundary]
    assert len(boundary) == 1
    (ground,) = boundary
    assert ground.born == 1 and ground.died is None
    assert ground.chebyshev_centre @ slide.normal > slide.offset  # the deeper side (z down)
    assert len(result.final_blocks()) == 1 + 4
    reasons = {r.reason for step in result.steps[1:4] for r in step.refusals}
    assert reasons == {"boundary-block"}


def test_boundary_side_above_marks_the_upper_child():
    slide = joint_3d(0, 0, [5, 5, 5], kind=FaceKind.BOUNDARY, boundary_side="above", index=0)
    result = _slice([slide], mode="persistent")
    (upper,) = [b for b in result.final_blocks() if b.boundary]
    assert upper.chebyshev_centre[2] < 5  # z down: above is smaller z


def test_construction_joints_cluster_the_blocks_they_split():
    # A vertical construction joint through the cube, then a horizontal joint: the four blocks
    # form two clusters (upper pair and lower pair), each a block split only by the fiction.
    joints = [
        joint_3d(90, 90, [5, 5, 5], index=0, kind=FaceKind.CONSTRUCTION),
        joint_3d(0, 0, [5, 5, 3], index=1),
    ]
    result = _slice(joints, mode="persistent")
    blocks = result.final_blocks()
    assert len(blocks) == 4
    assert result.cluster_count == 2
    by_cluster = {}
    for block in blocks:
        by_cluster.setdefault(block.cluster, []).append(block)
    for members in by_cluster.values():
        heights = {round(float(b.chebyshev_centre[2]) > 3) for b in members}
        assert len(members) == 2 and len(heights) == 1  # both of a pair are on one side of z = 3


def test_blocks_touching_a_construction_joint_at_an_edge_only_are_not_clustered():
    # Diagonal construction joints meeting at the centre: opposite quadrants meet at an edge only.
    joints = [
        joint_2d(0.0, [5, 5], index=0, kind=FaceKind.CONSTRUCTION),
        joint_2d(90.0, [5, 5], index=1, kind=FaceKind.CONSTRUCTION),
    ]
    result = _slice(joints, 2, mode="persistent")
    assert result.cluster_count == 1  # all four quadrants join through shared edges
    (step,) = [s for s in result.steps if s.kind == "cluster"]
    assert len(step.pairs) == 4  # 4 neighbour pairs; the 2 diagonal pairs touch at a point only
    pairs = {(a, b) for a, b, _ in step.pairs}
    centres = {b.id: b.chebyshev_centre for b in result.final_blocks()}
    for a, b in pairs:
        assert np.sum(np.abs(centres[a] - centres[b]) > 1) == 1  # neighbours differ in one axis


def test_excavation_removes_exactly_the_blocks_whose_centre_is_in_the_zone():
    joints = orthogonal_sets(2, 3)
    zone = box_faces(np.array([0.0, 5.0]), np.array([5.0, 10.0]))  # the upper-left quarter
    lower, upper = np.zeros(2), np.full(2, 10.0)
    result = slice_blocks(
        box_faces(lower, upper), joints, SliceSettings(mode="persistent"), excavations=[zone]
    )
    removed = result.removed_blocks()
    assert len(removed) == 4 and result.removed_count == 4
    for block in removed:
        assert block.chebyshev_centre[0] < 5 and block.chebyshev_centre[1] > 5
    assert len(result.final_blocks()) == 12
    assert all(not b.removed for b in result.final_blocks())


def test_step_log_replays_any_prefix():
    joints = _kim_like_2d()
    full = _slice(joints, 2, mode="non-persistent")
    for k in (0, 1, 5, 13, len(joints)):
        partial = _slice(joints, 2, mode="non-persistent", redundancy="off") if k == len(joints) else None
        stopped = slice_blocks(
            box_faces(np.zeros(2), np.full(2, 10.0)),
            joints,
            SliceSettings(mode="non-persistent"),
            stop_after=k,
        )
        alive_full = [(b.id, b.faces.offsets.tolist()) for b in full.alive_after(k)]
        alive_stopped = [(b.id, b.faces.offsets.tolist()) for b in stopped.alive_after(k)]
        assert alive_full == alive_stopped
        if partial is not None:
            assert [b.id for b in partial.final_blocks()] == [b.id for b in full.final_blocks()]


def test_resume_from_step_k_equals_a_fresh_run():
    joints = _kim_like_2d()
    base = _slice(joints, 2, mode="non-persistent")
    moved = list(joints)
    moved[10] = joint_2d(75.0, [4.0, 6.0], length=5.0, index=10)
    fresh = _slice(moved, 2, mode="non-persistent")
    resumed = resume_slice(base, 10, moved)
    assert [(b.id, b.parent, b.born, b.faces.offsets.tolist()) for b in resumed.final_blocks()] == [
        (b.id, b.parent, b.born, b.faces.offsets.tolist()) for b in fresh.final_blocks()
    ]
    assert resumed.lp_solves == fresh.lp_solves  # the kept steps' LPs count as the fresh run's
    assert [s.lp_solves for s in resumed.steps] == [s.lp_solves for s in fresh.steps]
    assert len(base.final_blocks()) == len(_slice(joints, 2, mode="non-persistent").final_blocks())


def test_redundancy_each_step_drops_faces_and_keeps_the_same_blocks():
    joints = _kim_like_2d()
    at_end = _slice(joints, 2, mode="non-persistent", redundancy="end")
    each = _slice(joints, 2, mode="non-persistent", redundancy="each-step")
    assert len(at_end.final_blocks()) == len(each.final_blocks())
    for a, b in zip(at_end.final_blocks(), each.final_blocks(), strict=True):
        assert volume(a, at_end) == pytest.approx(volume(b, each))
        assert len(b.faces) == int((~a.redundant).sum())


def test_max_blocks_stops_with_a_message():
    result = _slice(orthogonal_sets(3, 3), mode="persistent", max_blocks=10)
    assert len(result.final_blocks()) == 10
    assert "settings.max_blocks" in result.stopped
    assert result.joint_steps < 9
    assert total_volume(result) == pytest.approx(1000.0)


def test_no_two_final_blocks_overlap():
    result = _slice(_kim_like_2d(), 2, mode="non-persistent")
    lp = LPSolver(result.tolerances)
    blocks = result.final_blocks()
    for i, a in enumerate(blocks):
        for b in blocks[i + 1 :]:
            common = lp.chebyshev(a.faces.concatenate(b.faces))
            assert not common.optimal or common.objective <= result.tolerances.cut
