"""Scan-line P10, P21 and P32 intensities and percentiles on hand-countable joint patterns."""

from __future__ import annotations

import numpy as np
import pytest

from rockslice_gui.core.geometry.joint import joint_2d, joint_3d
from rockslice_gui.core.rockmass.intensity import (
    clipped_size,
    crossed_by_line,
    p10_along_line,
    p21,
    p32,
    percentiles,
)

L = 10.0
LOWER, UPPER = np.zeros(3), np.full(3, L)
OFFSETS = [1.5, 4.0, 6.5, 9.0]  # k = 4 planes per set, none on a box face


def x_set(extent: dict | None = None, at: tuple[float, float] = (5.0, 5.0)) -> list:
    """Planes normal to x (dip 90, dip direction 180 gives the normal (1, 0, 0))."""
    return [joint_3d(90.0, 180.0, [x, *at], extent) for x in OFFSETS]


def y_set() -> list:
    return [joint_3d(90.0, 270.0, [5.0, y, 5.0]) for y in OFFSETS]  # normal (0, 1, 0)


def z_set() -> list:
    return [joint_3d(0.0, 0.0, [5.0, 5.0, z]) for z in OFFSETS]  # normal (0, 0, 1)


def test_joint_sets_have_the_normals_assumed_here():
    for joints, normal in [(x_set(), [1, 0, 0]), (y_set(), [0, 1, 0]), (z_set(), [0, 0, 1])]:
        np.testing.assert_allclose(joints[0].normal, normal, atol=1e-15)


# --- P10 ---------------------------------------------------------------------------------------


def test_scan_line_along_x_crosses_only_the_x_set():
    joints = x_set() + y_set() + z_set()
    start, end = np.array([0.0, 2.0, 3.0]), np.array([L, 2.0, 3.0])
    np.testing.assert_array_equal(crossed_by_line(joints, start, end), [True] * 4 + [False] * 8)
    assert p10_along_line(joints, start, end) == pytest.approx(4 / L)


def test_diagonal_scan_line_crosses_every_set():
    joints = x_set() + y_set() + z_set()
    assert p10_along_line(joints, LOWER, UPPER) == pytest.approx(12 / (L * np.sqrt(3.0)))


def test_short_scan_line_counts_only_the_planes_between_its_ends():
    start, end = np.array([1.0, 5.0, 5.0]), np.array([5.0, 5.0, 5.0])  # x = 1.5 and 4.0 lie between
    assert p10_along_line(x_set(), start, end) == pytest.approx(2 / 4.0)
    assert p10_along_line(x_set(), end, start) == pytest.approx(2 / 4.0)


def test_scan_line_lying_in_a_joint_plane_does_not_cross_it():
    line = (np.array([4.0, 0.0, 1.0]), np.array([4.0, L, 1.0]))  # in the plane x = 4
    assert p10_along_line(x_set(), *line) == 0.0


def test_finite_joints_count_only_where_the_line_meets_their_polygon():
    squares = x_set({"shape": "square", "length": 1.0}, at=(5.0, 5.0))  # y, z in [4.5, 5.5]
    through = (np.array([0.0, 5.3, 4.8]), np.array([L, 5.3, 4.8]))
    beside = (np.array([0.0, 5.7, 4.8]), np.array([L, 5.7, 4.8]))
    assert p10_along_line(squares, *through) == pytest.approx(4 / L)
    assert p10_along_line(squares, *beside) == 0.0
    # Oblique line: y = 4 + 0.2 x meets the squares' y range [4.5, 5.5] at x = 4 and 6.5 only.
    assert p10_along_line(squares, [0.0, 4.0, 5.0], [L, 6.0, 5.0]) == pytest.approx(2 / np.hypot(L, 2.0))
    # A hexagon in the plane x = const: strike is +y, so its edges are 1 from the centre along y
    # and its corners 1 / cos 30 = 1.155 from the centre along z (down-dip).
    hexagons = x_set({"shape": "polygon", "sides": 6, "radius": 1.0}, at=(5.0, 5.0))
    assert p10_along_line(hexagons, [0.0, 5.0, 6.1], [L, 5.0, 6.1]) == pytest.approx(4 / L)
    assert p10_along_line(hexagons, [0.0, 6.05, 5.0], [L, 6.05, 5.0]) == 0.0


def test_two_dimensional_scan_line():
    horizontal = [joint_2d(0.0, [5.0, y]) for y in OFFSETS]
    segments = [joint_2d(0.0, [5.0, y], length=2.0) for y in OFFSETS]  # x in [4, 6]
    assert p10_along_line(horizontal, [3.0, 0.0], [3.0, L]) == pytest.approx(4 / L)
    assert p10_along_line(segments, [4.5, 0.0], [4.5, L]) == pytest.approx(4 / L)
    assert p10_along_line(segments, [3.0, 0.0], [3.0, L]) == 0.0


def test_p10_rejects_degenerate_lines_and_mixed_dimensions():
    with pytest.raises(ValueError, match="zero length"):
        p10_along_line(x_set(), np.ones(3), np.ones(3))
    with pytest.raises(ValueError, match="2-D"):
        p10_along_line([joint_2d(0.0, [0.0, 0.0])], LOWER, UPPER)


# --- P32 ---------------------------------------------------------------------------------------


def test_p32_of_persistent_planes_normal_to_x():
    assert p32(x_set(), LOWER, UPPER) == pytest.approx(4 * L**2 / L**3)


def test_p32_of_all_three_persistent_sets():
    assert p32(x_set() + y_set() + z_set(), LOWER, UPPER) == pytest.approx(12 * L**2 / L**3)


@pytest.mark.parametrize(
    ("dip", "dip_direction", "point", "area"),
    [
        (90.0, 225.0, [L, 0.0, 0.0], L * L * np.sqrt(2.0)),  # x + y = L: a diagonal rectangle
        (54.735610317, 225.0, [L, 0.0, 0.0], np.sqrt(3.0) / 2.0 * L**2),  # x+y+z = L: a triangle
        (54.735610317, 225.0, [L, L / 2, 0.0], 3.0 * np.sqrt(3.0) / 4.0 * L**2),  # x+y+z = 1.5 L: hexagon
    ],
)
def test_persistent_plane_section_of_the_box(dip, dip_direction, point, area):
    joint = joint_3d(dip, dip_direction, point)
    assert clipped_size(joint, LOWER, UPPER) == pytest.approx(area, rel=1e-8)


def test_persistent_plane_missing_the_box_has_no_area():
    assert clipped_size(joint_3d(0.0, 0.0, [5.0, 5.0, L + 1.0]), LOWER, UPPER) == 0.0


def test_p32_of_a_small_square_inside_is_its_area_over_the_volume():
    square = joint_3d(40.0, 70.0, [5.0, 5.0, 5.0], {"shape": "square", "length": 2.0})
    assert p32([square], LOWER, UPPER) == pytest.approx(4.0 / L**3)
    polygon = joint_3d(40.0, 70.0, [5.0, 5.0, 5.0], {"shape": "polygon", "sides": 8, "radius": 1.0})
    assert p32([polygon], LOWER, UPPER) == pytest.approx(polygon.extent.size / L**3)


@pytest.mark.parametrize(
    ("point", "fraction"),
    [([L, 5.0, 5.0], 0.5), ([0.0, 5.0, 5.0], 0.5), ([L, L, 5.0], 0.25), ([L + 0.5, 5.0, 5.0], 0.25)],
)
def test_square_partly_outside_counts_its_inside_part(point, fraction):
    square = joint_3d(0.0, 0.0, point, {"shape": "square", "length": 2.0})  # horizontal, 2 x 2
    assert p32([square], LOWER, UPPER) == pytest.approx(fraction * 4.0 / L**3)


def test_tilted_square_cut_by_a_face():
    # Dip 45 towards the East: the down-dip direction is (0, 1, 1) / sqrt(2). A 2 x 2 square centred
    # on the top face z = 0 sticks half above the box (z < 0).
    square = joint_3d(45.0, 90.0, [5.0, 5.0, 0.0], {"shape": "square", "length": 2.0})
    assert clipped_size(square, LOWER, UPPER) == pytest.approx(2.0)


def test_area_is_accurate_in_map_coordinates():
    origin = np.array([5.5e6, 4.2e5, 300.0])  # e.g. UTM northing and easting, metres
    square = joint_3d(40.0, 70.0, origin + 5.0, {"shape": "square", "length": 2.0})
    assert clipped_size(square, origin, origin + L) == pytest.approx(4.0, rel=1e-9)
    assert clipped_size(joint_3d(0.0, 0.0, origin + 5.0), origin, origin + L) == pytest.approx(L**2, rel=1e-9)


def test_square_far_outside_has_no_area():
    square = joint_3d(0.0, 0.0, [50.0, 5.0, 5.0], {"shape": "square", "length": 2.0})
    assert p32([square], LOWER, UPPER) == 0.0


def test_p32_needs_3d_joints_and_box():
    with pytest.raises(ValueError, match="3-D"):
        p32(x_set(), np.zeros(2), np.ones(2))
    with pytest.raises(ValueError, match="3-D"):
        p32([joint_2d(0.0, [0.0, 0.0])], LOWER, UPPER)


# --- P21 ---------------------------------------------------------------------------------------

LOWER_2D, UPPER_2D = np.zeros(2), np.full(2, L)


def test_p21_of_persistent_lines():
    lines = [joint_2d(0.0, [3.0, y]) for y in OFFSETS] + [joint_2d(90.0, [x, 3.0]) for x in OFFSETS]
    assert p21(lines, LOWER_2D, UPPER_2D) == pytest.approx(8 * L / L**2)


def test_p21_of_a_diagonal_line_through_the_corners():
    assert p21([joint_2d(45.0, [0.0, 0.0])], LOWER_2D, UPPER_2D) == pytest.approx(L * np.sqrt(2.0) / L**2)


@pytest.mark.parametrize(
    ("point", "fraction"),
    [([5.0, 5.0], 1.0), ([L, 5.0], 0.5), ([-0.5, 5.0], 0.25), ([5.0, L + 1.0], 0.0), ([-5.0, 5.0], 0.0)],
)
def test_p21_of_segments_clipped_to_the_box(point, fraction):
    segment = joint_2d(0.0, point, length=2.0)
    assert p21([segment], LOWER_2D, UPPER_2D) == pytest.approx(fraction * 2.0 / L**2)


def test_p21_of_an_inclined_segment_cut_by_a_corner_face():
    segment = joint_2d(30.0, [0.0, 5.0], length=4.0)  # crosses x = 0 at its midpoint
    assert clipped_size(segment, LOWER_2D, UPPER_2D) == pytest.approx(2.0)


# --- percentiles -------------------------------------------------------------------------------


def test_percentiles_of_a_known_sample():
    result = percentiles(np.arange(101.0)[::-1])
    assert result == {5: 5.0, 25: 25.0, 50: 50.0, 75: 75.0, 95: 95.0}
    assert percentiles([1.0, 3.0], qs=(50,)) == {50: 2.0}


def test_percentiles_of_nothing_raise():
    with pytest.raises(ValueError, match="empty"):
        percentiles([])
