"""The LP layer against problems whose answers are known by hand."""

import dataclasses

import numpy as np
import pytest

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import joint_2d, joint_3d
from rockslice_gui.core.geometry.tolerance import Tolerances
from rockslice_gui.core.lp.highs import LPSolver


def _solver(lower, upper):
    return LPSolver(Tolerances.for_domain(np.asarray(lower, float), np.asarray(upper, float)))


@pytest.mark.parametrize("origin", [np.zeros(3), np.array([512_000.0, 4_180_000.0, 300.0])])
def test_eq7_slack_in_a_box_is_scale_and_position_free(origin):
    lower, upper = origin, origin + np.array([2.0, 1.0, 1.0])
    lp = _solver(lower, upper)
    faces = box_faces(lower, upper)
    x = np.array([1.0, 0, 0])
    through = lp.intersection(faces, x, origin[0] + 1.0)  # mid-plane x = 1
    assert through.optimal and through.objective == pytest.approx(-0.5)
    assert x @ through.point == pytest.approx(origin[0] + 1.0)
    on_face = lp.intersection(faces, x, origin[0] + 2.0)  # lies in the face x = 2 (Fig. 10a)
    assert abs(on_face.objective) < lp.tolerances.cut
    outside = lp.intersection(faces, x, origin[0] + 3.0)
    assert outside.objective == pytest.approx(1.0)


def test_plane_through_a_vertex_only_touches():
    lp = _solver([0, 0, 0], [1, 1, 1])
    faces = box_faces(np.zeros(3), np.ones(3))
    normal = np.ones(3) / np.sqrt(3)
    corner = lp.intersection(faces, normal, 0.0)  # x + y + z = 0 meets the cube at the origin only
    assert abs(corner.objective) < lp.tolerances.cut
    edge_normal = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)  # x + y = 0 touches the edge x = y = 0
    assert abs(lp.intersection(faces, edge_normal, 0.0).objective) < lp.tolerances.cut


def test_eq16_polygon_edges_limit_the_joint():
    lp = _solver([0, 0, 0], [10, 10, 10])
    faces = box_faces(np.zeros(3), np.full(3, 10.0))
    inside = joint_3d(0, 0, [5, 5, 5], extent={"shape": "square", "length": 2.0})
    poking_in = joint_3d(0, 0, [11, 5, 5], extent={"shape": "square", "length": 4.0})
    far = joint_3d(0, 0, [14, 5, 5], extent={"shape": "square", "length": 2.0})
    slacks = [
        lp.intersection(faces, j.normal, j.offset, j.extent.edge_normals, j.extent.edge_offsets).objective
        for j in (inside, poking_in, far)
    ]
    assert slacks[0] == pytest.approx(-1.0)  # the square's own half-width limits the slack
    assert slacks[1] == pytest.approx(-0.5)  # the square reaches 1 m into the block: half of it
    assert slacks[2] > 0


def test_measures_of_a_box():
    lower, upper = np.array([1.0, 2.0, 3.0]), np.array([5.0, 4.0, 9.0])
    measures = _solver(lower, upper).measures(box_faces(lower, upper))
    assert measures.optimal
    assert measures.inscribed_radius == pytest.approx(1.0)  # Eq. 18: half the smallest side
    np.testing.assert_allclose(measures.lower, lower)  # Eq. 17
    np.testing.assert_allclose(measures.upper, upper)
    assert measures.sphere_radius == pytest.approx(np.linalg.norm(upper - lower) / 2)
    assert measures.chebyshev_centre[1] == pytest.approx(3.0)


def test_redundant_faces():
    lp = _solver([0, 0, 0], [1, 1, 1])
    cube = box_faces(np.zeros(3), np.ones(3))
    # z <= y cuts the cube in two prisms; in the one below it, z <= 1 and y >= 0 touch only an edge.
    wedge = joint_3d(45, 90, [0.5, 0.5, 0.5])
    faces = cube.with_joint_face(wedge, 1.0)
    duplicate = faces.with_joint_face(wedge, 1.0)
    far = dataclasses.replace(wedge, offset=wedge.offset + 5.0)
    faces = duplicate.with_joint_face(far, 1.0)
    redundant = lp.redundant_faces(faces)
    # box faces +x +y +z -x -y -z, then the wedge face twice, then the far copy
    assert redundant.tolist() == [False, False, True, False, True, False, True, False, True]
    assert not lp.redundant_faces(cube).any()


def test_measures_settle_faces_without_changing_eq8s_answer():
    lp = _solver([0, 0, 0], [1, 1, 1])
    cube = box_faces(np.zeros(3), np.ones(3))
    before = lp.solves
    assert not lp.redundant_faces(cube, lp.measures(cube)).any()
    # the ray from the cube's centre along each face normal meets that face first: no Eq. 8 LP
    assert lp.solves - before == 7  # the measures' own LPs only

    wedge = joint_3d(45, 90, [0.5, 0.5, 0.5])
    far = dataclasses.replace(wedge, offset=wedge.offset + 5.0)
    faces = cube.with_joint_face(wedge, 1.0).with_joint_face(far, 1.0)
    before = lp.solves
    plain = lp.redundant_faces(faces)
    plain_lps = lp.solves - before
    measures = lp.measures(faces)
    before = lp.solves
    settled = lp.redundant_faces(faces, measures)
    assert settled.tolist() == plain.tolist() == [False, False, True, False, True, False, False, True]
    assert lp.solves - before < plain_lps


def test_eq8_after_an_unbounded_lp_still_answers():
    # A 2-D block from a hypothesis run: with x >= 0 left out the region is unbounded, and HiGHS,
    # warm-started from there, ended "unknown" on this and the next two faces, which were then
    # kept on the safe side although y >= 0 and the first joint's face lie outside the block.
    faces = box_faces(np.zeros(2), np.full(2, 10.0))
    for angle, point in ((29, [1, 1]), (0, [1, 2]), (52, [1, 2]), (97, [1, 1]), (110, [1, 1])):
        faces = faces.with_joint_face(joint_2d(angle, point), -1.0)
    redundant = _solver([0, 0], [10, 10]).redundant_faces(faces)
    # only x >= 0, y >= 2 and the 110-degree joint's face bound it: a triangle by (0, 2)
    assert redundant.tolist() == [True, True, False, True, True, False, True, True, False]


def test_lp_solves_are_counted():
    lp = _solver([0, 0, 0], [1, 1, 1])
    lp.measures(box_faces(np.zeros(3), np.ones(3)))
    assert lp.solves == 7  # Eq. 18 once, Eq. 17 six times


def test_the_intersection_lp_written_out_is_the_lp_the_solver_gets():
    """One source of truth for the LP inspector: the rows of ``joint_lp`` are what HiGHS solves."""
    from rockslice_gui.core.slicing.settings import SliceSettings
    from rockslice_gui.core.slicing.subdivision import joint_lp

    lower, upper = np.array([100.0, 0, 0]), np.array([110.0, 10, 10])
    lp = _solver(lower, upper)
    faces = box_faces(lower, upper)
    joint = joint_3d(40, 120, [105, 5, 5], extent={"shape": "polygon", "sides": 6, "radius": 2.0})
    model = joint_lp(faces, joint, SliceSettings(mode="non-persistent"))
    assert model.equation == "Eq. 16" and model.edges == 6
    assert model.sources == (*(("face", k) for k in range(6)), *(("edge", j) for j in range(6)))
    assert joint_lp(faces, joint, SliceSettings(mode="persistent")).equation == "Eq. 7"
    result = lp.solve_intersection(model)
    passed = lp._highs.getLp()
    rows, cols = passed.num_row_, passed.num_col_
    dense = np.zeros((rows, cols))
    matrix = passed.a_matrix_
    for col in range(cols):
        for at in range(matrix.start_[col], matrix.start_[col + 1]):
            dense[matrix.index_[at], col] = matrix.value_[at]
    expected = np.zeros((len(model.offsets) + 1, 4))
    expected[:-1, :3], expected[:-1, 3], expected[-1, :3] = model.normals, -1.0, model.plane_normal
    assert np.allclose(dense, expected)
    scale, origin = lp.tolerances.length, np.asarray(lp.tolerances.origin)
    assert np.allclose(np.asarray(passed.row_upper_[:-1]) * scale, model.offsets - model.normals @ origin)
    assert passed.row_lower_[-1] * scale == pytest.approx(model.plane_offset - model.plane_normal @ origin)
    witness = result.point
    assert np.all(model.normals @ witness - result.objective <= model.offsets + 1e-9)
    assert model.plane_normal @ witness == pytest.approx(model.plane_offset)
