"""Properties that hold for any joint configuration: conservation of volume, no overlap, and
every block a proper solid (hypothesis draws the configurations)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import joint_2d, joint_3d
from rockslice_gui.core.geometry.vertices import geometry_of
from rockslice_gui.core.lp.highs import LPSolver
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks

from helpers import overlapping_pairs, total_volume

SIZE = 10.0
coordinate = st.floats(0.5, SIZE - 0.5)


@st.composite
def joints_3d(draw):
    count = draw(st.integers(1, 7))
    joints = []
    for index in range(count):
        dip = draw(st.floats(0, 90))
        dip_direction = draw(st.floats(0, 359.9))
        point = [draw(coordinate) for _ in range(3)]
        square = st.builds(lambda length: {"shape": "square", "length": length}, st.floats(2, 12))
        extent = draw(st.one_of(st.none(), square))
        joints.append(joint_3d(dip, dip_direction, point, extent=extent, index=index))
    return joints


@st.composite
def joints_2d(draw):
    count = draw(st.integers(1, 12))
    return [
        joint_2d(
            draw(st.floats(0, 179.9)),
            [draw(coordinate), draw(coordinate)],
            length=draw(st.one_of(st.none(), st.floats(1, 12))),
            index=index,
        )
        for index in range(count)
    ]


def _planes_covered(faces, these, those):
    """Whether every face in ``these`` lies in the plane of some face in ``those``."""
    planes = np.column_stack([faces.normals, faces.offsets])
    return all(np.any(np.all(np.abs(planes[those] - planes[i]) < 1e-9, axis=1)) for i in these)


def _check(result, dimension):
    blocks = result.final_blocks()
    assert total_volume(result) == pytest.approx(SIZE**dimension, rel=1e-9)
    assert all(block.inscribed_radius > result.tolerances.cut for block in blocks)
    lp = LPSolver(result.tolerances)
    for block in blocks:
        # the slicer's Eq. 8 settles faces by the block's measures; an LP for every face agrees
        assert block.redundant.tolist() == lp.redundant_faces(block.faces).tolist()
        # Eq. 8 keeps every face that has area on the block's vertices, and only faces that touch
        # them: a face whose area is below the display geometry's tolerance may still count.
        geometry = geometry_of(block, result.tolerances)
        kept = np.flatnonzero(~block.redundant)
        assert _planes_covered(block.faces, sorted(geometry.faces_with_area), kept)
        touching = np.abs(geometry.vertices @ block.faces.normals[kept].T - block.faces.offsets[kept])
        assert np.all(touching.min(axis=0) <= result.tolerances.vertex)
    # no point is inside both blocks by more than the cut tolerance
    assert overlapping_pairs(result, blocks) == []


fast = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@fast
@given(joints=joints_3d(), mode=st.sampled_from(["persistent", "non-persistent"]))
def test_3d_volume_is_conserved_and_blocks_do_not_overlap(joints, mode):
    result = slice_blocks(box_faces(np.zeros(3), np.full(3, SIZE)), joints, SliceSettings(mode=mode))
    _check(result, 3)


@fast
@given(joints=joints_2d(), mode=st.sampled_from(["persistent", "non-persistent"]))
def test_2d_volume_is_conserved_and_blocks_do_not_overlap(joints, mode):
    result = slice_blocks(box_faces(np.zeros(2), np.full(2, SIZE)), joints, SliceSettings(mode=mode))
    _check(result, 2)


@fast
@given(joints=joints_2d())
def test_bounding_spheres_change_nothing_but_the_work(joints):
    def run(bounding_spheres):
        return slice_blocks(
            box_faces(np.zeros(2), np.full(2, SIZE)),
            joints,
            SliceSettings(mode="non-persistent", bounding_spheres=bounding_spheres),
        )

    with_spheres, without = run(True), run(False)
    assert [b.faces.offsets.tolist() for b in with_spheres.final_blocks()] == [
        b.faces.offsets.tolist() for b in without.final_blocks()
    ]
