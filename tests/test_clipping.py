"""Clipping a joint's polygon or segment to half-spaces (P32, drawing, centres, genesis)."""

from __future__ import annotations

import numpy as np
import pytest

from rockslice_gui.core.geometry.clipping import (
    box_halfspaces,
    clip_polygon,
    clip_segment,
    joint_shape_in_box,
    plane_cover,
    shape_measure,
)

UNIT = (np.zeros(3), np.ones(3))


def test_a_square_clipped_by_a_half_plane_keeps_its_order_and_the_area_inside():
    square = np.array([[1, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]], dtype=float)
    half = clip_polygon(square, np.array([[1.0, 0.0, 0.0]]), np.array([0.5]))  # x <= 0.5
    assert shape_measure(half) == pytest.approx(3.0)
    np.testing.assert_allclose(half, [[0.5, 1, 0], [-1, 1, 0], [-1, -1, 0], [0.5, -1, 0]])


def test_a_plane_through_three_corners_of_the_cube_is_a_triangle_without_repeated_corners():
    normal = np.ones(3) / np.sqrt(3.0)
    triangle = joint_shape_in_box(normal, 1.0 / np.sqrt(3.0), None, *UNIT)
    assert len(triangle) == 3
    assert shape_measure(triangle) == pytest.approx(np.sqrt(3.0) / 2.0)
    np.testing.assert_allclose(np.sort(triangle, axis=0), np.sort(np.eye(3), axis=0), atol=1e-12)


def test_nothing_is_left_of_a_shape_outside_the_half_spaces():
    square = plane_cover(np.array([0.0, 0.0, 1.0]), 2.0, *UNIT)  # z = 2, under the unit cube
    assert clip_polygon(square, *box_halfspaces(*UNIT)).shape == (0, 3)
    assert clip_segment(np.zeros(2), np.ones(2), np.array([[0.0, 1.0]]), np.array([-1.0])).shape == (0, 2)


def test_a_segment_is_cut_to_the_part_inside_as_its_two_ends():
    ends = clip_segment(np.array([-1.0, 0.5]), np.array([3.0, 0.5]), *box_halfspaces(np.zeros(2), np.ones(2)))
    np.testing.assert_allclose(ends, [[0.0, 0.5], [1.0, 0.5]])


@pytest.mark.parametrize("normal", [[0.0, 0.0, 1.0], [1.0, 2.0, -0.5], [0.3, -0.1, 0.0]])
def test_the_plane_cover_reaches_past_the_box_all_round(normal):
    normal = np.array(normal) / np.linalg.norm(normal)
    lower, upper = np.zeros(3), np.array([4.0, 1.0, 2.0])
    offset = normal @ (lower + upper) / 2.0
    cover = plane_cover(normal, offset, lower, upper)
    np.testing.assert_allclose(cover @ normal, offset)
    section = clip_polygon(cover, *box_halfspaces(lower, upper))
    # every corner of the section lies on the box's surface: the cover ended outside the box
    on_surface = np.isclose(section, lower, atol=1e-12) | np.isclose(section, upper, atol=1e-12)
    assert len(section) >= 3 and on_surface.any(axis=1).all()


def test_the_section_of_a_horizontal_plane_is_the_box_floor():
    section = joint_shape_in_box(np.array([0.0, 0.0, 1.0]), 1.0, None, np.zeros(3), np.array([4.0, 1.0, 2.0]))
    assert shape_measure(section) == pytest.approx(4.0)
