"""Vertices, face loops, volume and centroid computed after the slicing (paper section 2.4)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from rockslice_gui.core.geometry.block import Faces, box_faces
from rockslice_gui.core.geometry.joint import Joint
from rockslice_gui.core.geometry.vertices import (
    BlockGeometry,
    DegenerateBlockError,
    block_geometry,
    face_has_area,
    order_face_vertices,
)

TOL = 1e-9
SQRT2 = np.sqrt(2.0)


def with_plane(faces: Faces, normal: list[float], offset: float) -> Faces:
    """``faces`` plus the face ``n . x <= offset * |normal|`` with ``n = normal / |normal|``."""
    normal = np.asarray(normal, dtype=float)
    length = np.linalg.norm(normal)
    joint = Joint(normal=normal / length, offset=offset / length, centre=np.zeros(len(normal)))
    return faces.with_joint_face(joint, 1.0)


def chebyshev_centre(faces: Faces) -> np.ndarray:
    """Centre of the largest inscribed ball (Eq. 18), for seeding ``block_geometry``."""
    dim = faces.dimension
    cost = np.zeros(dim + 1)
    cost[-1] = -1.0
    a_ub = np.hstack([faces.normals, np.ones((len(faces), 1))])
    result = linprog(cost, A_ub=a_ub, b_ub=faces.offsets, bounds=[(None, None)] * dim + [(0, None)])
    assert result.status == 0
    return result.x[:dim]


def newell_normal(points: np.ndarray) -> np.ndarray:
    """Twice the vector area of a closed 3-D loop; it points by the right-hand rule."""
    return np.cross(points, np.roll(points, -1, axis=0)).sum(axis=0)


def shoelace(points: np.ndarray) -> float:
    """Signed area of a 2-D loop: positive when counter-clockwise."""
    x, y = points.T
    return 0.5 * float(x @ np.roll(y, -1) - y @ np.roll(x, -1))


def assert_loops_consistent(faces: Faces, geometry: BlockGeometry) -> None:
    """Every loop lies on its face and is oriented so that its face's normal points outward."""
    for index, loop in geometry.face_loops:
        points = geometry.vertices[list(loop)]
        normal = faces.normals[index]
        np.testing.assert_allclose(points @ normal, faces.offsets[index], atol=TOL)
        if faces.dimension == 3:
            assert len(loop) >= 3
            assert newell_normal(points) @ normal > 0.0
        else:
            assert len(loop) == 2
            edge = points[1] - points[0]
            assert np.array([edge[1], -edge[0]]) @ normal > 0.0  # edge turned clockwise = outward


def test_unit_cube() -> None:
    faces = box_faces(np.zeros(3), np.ones(3))
    geometry = block_geometry(faces, np.full(3, 0.5), TOL)
    assert geometry.volume == pytest.approx(1.0)
    np.testing.assert_allclose(geometry.centroid, [0.5, 0.5, 0.5], atol=1e-12)
    corners = {tuple(c) for c in itertools.product([0.0, 1.0], repeat=3)}
    assert {tuple(v) for v in np.round(geometry.vertices, 12)} == corners
    assert [index for index, _ in geometry.face_loops] == list(range(6))
    assert all(len(loop) == 4 for _, loop in geometry.face_loops)
    assert geometry.polygon == ()
    assert geometry.dimension == 3
    assert_loops_consistent(faces, geometry)


@pytest.mark.parametrize(
    ("lower", "upper"),
    [([0, 0, 0], [2, 3, 4]), ([-5, 1, -0.5], [-1, 1.25, 7]), ([100, 200, 300], [100.1, 200.2, 300.3])],
)
def test_boxes(lower: list[float], upper: list[float]) -> None:
    lower_a, upper_a = np.array(lower, dtype=float), np.array(upper, dtype=float)
    faces = box_faces(lower_a, upper_a)
    tol = TOL * np.linalg.norm(upper_a - lower_a)
    geometry = block_geometry(faces, (lower_a + upper_a) / 2, tol)
    assert geometry.volume == pytest.approx(np.prod(upper_a - lower_a), rel=1e-9)
    np.testing.assert_allclose(geometry.centroid, (lower_a + upper_a) / 2, rtol=1e-12, atol=1e-12)
    assert len(geometry.vertices) == 8
    assert len(geometry.face_loops) == 6
    assert_loops_consistent(faces, geometry)


def test_redundant_face_has_no_loop() -> None:
    faces = with_plane(box_faces(np.zeros(3), np.ones(3)), [1, 0, 0], 2.0)
    geometry = block_geometry(faces, np.full(3, 0.5), TOL)
    assert geometry.faces_with_area == frozenset(range(6))
    assert not face_has_area(geometry, 6)
    assert face_has_area(geometry, 0)
    assert len(geometry.vertices) == 8
    assert geometry.volume == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("normal", "offset"),
    [([1, 1, 0], 2.0), ([0, -1, 1], 1.0), ([1, 1, 1], 3.0), ([-1, -1, -1], 0.0)],
    ids=["edge x=y=1", "edge y=0,z=1", "vertex (1,1,1)", "vertex origin"],
)
def test_face_touching_at_edge_or_vertex_has_no_loop(normal: list[float], offset: float) -> None:
    faces = with_plane(box_faces(np.zeros(3), np.ones(3)), normal, offset)
    geometry = block_geometry(faces, np.full(3, 0.5), TOL)
    assert not face_has_area(geometry, 6)
    assert len(geometry.face_loops) == 6
    assert len(geometry.vertices) == 8
    assert geometry.volume == pytest.approx(1.0)
    assert_loops_consistent(faces, geometry)


@pytest.mark.parametrize(
    ("sign", "point", "centroid"),
    [(1.0, [0.25, 0.25, 0.5], [1 / 3, 1 / 3, 0.5]), (-1.0, [0.75, 0.75, 0.5], [2 / 3, 2 / 3, 0.5])],
)
def test_cube_cut_by_diagonal_plane(sign: float, point: list[float], centroid: list[float]) -> None:
    """x + y = 1 halves the cube into two triangular prisms; it passes through two cube edges."""
    faces = with_plane(box_faces(np.zeros(3), np.ones(3)), [sign, sign, 0.0], sign)
    geometry = block_geometry(faces, np.array(point), TOL)
    assert geometry.volume == pytest.approx(0.5)
    np.testing.assert_allclose(geometry.centroid, centroid, atol=1e-12)
    assert len(geometry.vertices) == 6
    # the half x + y <= 1 touches x = 1 and y = 1 along an edge only; the other half x = 0, y = 0
    touching = {0, 1} if sign > 0 else {3, 4}
    assert geometry.faces_with_area == frozenset(range(7)) - touching
    loop_sizes = {index: len(loop) for index, loop in geometry.face_loops}
    assert loop_sizes[6] == 4  # the cut is a 1 x sqrt(2) rectangle
    assert loop_sizes[2] == loop_sizes[5] == 3  # top and bottom are triangles
    assert_loops_consistent(faces, geometry)


def test_regular_tetrahedron() -> None:
    corners = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    faces = box_faces(np.zeros(3), np.ones(3)).subset(np.zeros(6, dtype=bool))
    for corner in corners:
        faces = with_plane(faces, -corner, 1.0)  # the face opposite ``corner``
    geometry = block_geometry(faces, np.zeros(3), TOL)
    edge = 2.0 * SQRT2
    assert geometry.volume == pytest.approx(edge**3 / (6.0 * SQRT2))  # = 8/3
    np.testing.assert_allclose(geometry.centroid, 0.0, atol=1e-12)
    assert {tuple(v) for v in np.round(geometry.vertices, 12)} == {tuple(c) for c in corners}
    assert [len(loop) for _, loop in geometry.face_loops] == [3, 3, 3, 3]
    assert_loops_consistent(faces, geometry)


def test_cube_with_a_corner_cut_off() -> None:
    """x + y + z <= 2.5 removes a corner tetrahedron of legs 1/2, volume 1/48, centroid 7/8 each axis.

    The block's centroid differs from the mean of its 10 vertices, so this checks the simplex sum.
    """
    faces = with_plane(box_faces(np.zeros(3), np.ones(3)), [1, 1, 1], 2.5)
    geometry = block_geometry(faces, np.full(3, 0.4), TOL)
    volume = 1.0 - 1.0 / 48.0
    assert geometry.volume == pytest.approx(volume)
    np.testing.assert_allclose(geometry.centroid, (0.5 - 0.875 / 48.0) / volume, atol=1e-12)
    assert len(geometry.vertices) == 10
    assert len(geometry.face_loops) == 7
    assert_loops_consistent(faces, geometry)


def test_nearly_degenerate_corner_cut_is_merged() -> None:
    """A plane missing the corner (1,1,1) by 1e-11: Qhull returns 3 vertices 2e-11 apart there."""
    faces = with_plane(box_faces(np.zeros(3), np.ones(3)), [1, 1, 1], 3.0 - 1e-11 * np.sqrt(3.0))
    geometry = block_geometry(faces, np.full(3, 0.5), TOL)
    assert len(geometry.vertices) == 8
    assert not face_has_area(geometry, 6)
    assert geometry.volume == pytest.approx(1.0)
    assert_loops_consistent(faces, geometry)
    finer = block_geometry(faces, np.full(3, 0.5), 1e-13)  # keeps the three vertices apart ...
    assert len(finer.vertices) == 10
    assert not face_has_area(finer, 6)  # ... but their triangle's area, 3e-22, is below tol * scale


def test_geometry_is_read_only() -> None:
    geometry = block_geometry(box_faces(np.zeros(3), np.ones(3)), np.full(3, 0.5), TOL)
    with pytest.raises(ValueError, match="read-only"):
        geometry.vertices[0, 0] = 5.0


def test_square_2d() -> None:
    faces = box_faces(np.zeros(2), np.array([2.0, 1.0]))
    geometry = block_geometry(faces, np.array([1.0, 0.5]), TOL)
    assert geometry.volume == pytest.approx(2.0)
    np.testing.assert_allclose(geometry.centroid, [1.0, 0.5], atol=1e-12)
    assert len(geometry.vertices) == 4
    assert sorted(geometry.polygon) == [0, 1, 2, 3]
    assert shoelace(geometry.vertices[list(geometry.polygon)]) == pytest.approx(2.0)
    assert len(geometry.face_loops) == 4
    assert geometry.dimension == 2
    assert_loops_consistent(faces, geometry)


def test_triangle_2d() -> None:
    """The triangle (0,0), (2,0), (0,1): x >= 0, y >= 0, x / 2 + y <= 1."""
    faces = box_faces(np.zeros(2), np.ones(2)).subset(np.array([2, 3]))
    faces = with_plane(faces, [0.5, 1.0], 1.0)
    geometry = block_geometry(faces, np.array([0.5, 0.25]), TOL)
    assert geometry.volume == pytest.approx(1.0)
    np.testing.assert_allclose(geometry.centroid, [2 / 3, 1 / 3], atol=1e-12)
    assert len(geometry.polygon) == 3
    assert shoelace(geometry.vertices[list(geometry.polygon)]) == pytest.approx(1.0)
    assert_loops_consistent(faces, geometry)


def test_square_with_a_corner_cut_off_2d() -> None:
    """x + y <= 1.5 removes a triangle of legs 1/2 (area 1/8, centroid 5/6 on each axis)."""
    faces = with_plane(box_faces(np.zeros(2), np.ones(2)), [1, 1], 1.5)
    geometry = block_geometry(faces, np.array([0.4, 0.4]), TOL)
    area = 1.0 - 1.0 / 8.0
    assert geometry.volume == pytest.approx(area)
    np.testing.assert_allclose(geometry.centroid, (0.5 - (5.0 / 6.0) / 8.0) / area, atol=1e-12)
    assert len(geometry.polygon) == 5
    assert shoelace(geometry.vertices[list(geometry.polygon)]) == pytest.approx(area)
    assert_loops_consistent(faces, geometry)


def test_2d_redundant_and_vertex_touching_lines_have_no_loop() -> None:
    faces = with_plane(box_faces(np.zeros(2), np.ones(2)), [1, 0], 3.0)  # redundant
    faces = with_plane(faces, [1, 1], 2.0)  # touches the corner (1, 1) only
    geometry = block_geometry(faces, np.array([0.5, 0.5]), TOL)
    assert geometry.faces_with_area == frozenset(range(4))
    assert len(geometry.vertices) == 4
    assert geometry.volume == pytest.approx(1.0)


def test_order_face_vertices_is_counter_clockwise_about_the_normal() -> None:
    square = np.array([[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]], dtype=float)
    up = square[list(order_face_vertices(square, np.array([0.0, 0.0, 1.0])))]
    down = square[list(order_face_vertices(square, np.array([0.0, 0.0, -1.0])))]
    assert newell_normal(up)[2] > 0 > newell_normal(down)[2]
    segment = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]])  # an edge with outward normal -y
    assert order_face_vertices(segment, np.array([0.0, -1.0])) == (0, 2)


@pytest.mark.parametrize("point", [[1.0, 0.5, 0.5], [0.5, 0.5, 2.0]], ids=["on a face", "outside"])
def test_point_not_strictly_inside_raises(point: list[float]) -> None:
    with pytest.raises(ValueError, match="not strictly inside"):
        block_geometry(box_faces(np.zeros(3), np.ones(3)), np.array(point), TOL)


def test_unbounded_block_raises() -> None:
    faces = box_faces(np.zeros(3), np.ones(3)).subset(np.array([0, 1, 2, 3]))  # no lower y and z
    with pytest.raises(ValueError, match="unbounded"):
        block_geometry(faces, np.full(3, 0.5), TOL)


def test_block_thinner_than_tolerance_is_degenerate() -> None:
    faces = box_faces(np.zeros(3), np.array([1.0, 1.0, 1e-10]))
    with pytest.raises(DegenerateBlockError, match="span no volume"):
        block_geometry(faces, np.array([0.5, 0.5, 0.5e-10]), TOL)


@st.composite
def cut_boxes(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A box, and a plane (normal, point) through a point well inside it."""
    dim = draw(st.sampled_from([2, 3]))
    coordinate = st.floats(-10.0, 10.0)
    lower = np.array(draw(st.lists(coordinate, min_size=dim, max_size=dim)))
    size = np.array(draw(st.lists(st.floats(0.2, 5.0), min_size=dim, max_size=dim)))
    fraction = np.array(draw(st.lists(st.floats(0.1, 0.9), min_size=dim, max_size=dim)))
    normal = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=dim, max_size=dim)))
    assume(np.linalg.norm(normal) > 0.1)
    return lower, lower + size, normal / np.linalg.norm(normal), lower + fraction * size


@settings(max_examples=60, deadline=None)
@given(cut_boxes())
def test_halves_of_a_cut_box_recompose_the_box(case: tuple[np.ndarray, ...]) -> None:
    lower, upper, normal, point = case
    box = box_faces(lower, upper)
    tol = TOL * float(np.linalg.norm(upper - lower))
    halves = []
    for sign in (1.0, -1.0):
        faces = with_plane(box, sign * normal, sign * normal @ point)
        geometry = block_geometry(faces, chebyshev_centre(faces), tol)
        assert face_has_area(geometry, len(box))  # the cut goes through the interior
        assert_loops_consistent(faces, geometry)
        halves.append(geometry)
    box_volume = float(np.prod(upper - lower))
    total = sum(h.volume for h in halves)
    assert total == pytest.approx(box_volume, rel=1e-9)
    combined = sum(h.volume * h.centroid for h in halves) / total
    np.testing.assert_allclose(combined, (lower + upper) / 2, atol=1e-9 * float(np.abs(upper).max() + 1))
