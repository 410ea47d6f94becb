"""Eq. 14-15: a joint's polygon edges in global coordinates."""

import numpy as np
import pytest

from rockslice_gui.core.geometry.joint import joint_2d, joint_3d


def _inside(extent, point, slack=1e-9):
    return bool(np.all(extent.edge_normals @ point <= extent.edge_offsets + slack))


@pytest.mark.parametrize(
    "extent",
    [
        {"shape": "square", "length": 4.0},
        {"shape": "rectangle", "length": 6.0, "width": 2.0},
        {"shape": "polygon", "sides": 6, "radius": 3.0},
        {"shape": "polygon", "sides": 12, "radius": 1.0},
    ],
)
@pytest.mark.parametrize(("dip", "dip_direction"), [(0, 0), (35, 120), (90, 270)])
def test_corners_lie_on_the_plane_and_on_two_edges(extent, dip, dip_direction):
    centre = np.array([3.0, -2.0, 7.0])
    joint = joint_3d(dip, dip_direction, centre, extent=extent)
    polygon = joint.extent
    assert _inside(polygon, centre, slack=-1e-6)  # the centre is strictly inside
    for corner in polygon.corners:
        assert joint.normal @ corner == pytest.approx(joint.offset)
        assert _inside(polygon, corner)
        on_edges = np.isclose(polygon.edge_normals @ corner, polygon.edge_offsets)
        assert on_edges.sum() == 2
    np.testing.assert_allclose(polygon.edge_normals @ joint.normal, 0, atol=1e-12)  # edges lie in the plane
    assert polygon.radius == pytest.approx(np.max(np.linalg.norm(polygon.corners - centre, axis=1)))


def test_rectangle_length_runs_along_strike_and_width_down_dip():
    # dip direction 90 (East): strike is North (+x), down-dip is East and down.
    joint = joint_3d(30, 90, [0, 0, 0], extent={"shape": "rectangle", "length": 10.0, "width": 2.0})
    along_strike = np.array([4.9, 0, 0])
    down_dip = np.array([0, np.cos(np.radians(30)), np.sin(np.radians(30))])
    assert _inside(joint.extent, along_strike)
    assert not _inside(joint.extent, 1.2 * down_dip)
    assert _inside(joint.extent, 0.9 * down_dip)
    assert joint.size == pytest.approx(20.0)


def test_polygon_circumscribes_its_disc():
    joint = joint_3d(0, 0, [0, 0, 0], extent={"shape": "polygon", "sides": 8, "radius": 2.0})
    for angle in np.linspace(0, 2 * np.pi, 50):
        assert _inside(joint.extent, 2.0 * np.array([np.cos(angle), np.sin(angle), 0.0]))
    assert joint.extent.size == pytest.approx(8 * 4.0 * np.tan(np.pi / 8))


def test_2d_segment_extent():
    joint = joint_2d(30, [1.0, 2.0], length=4.0)
    direction = np.array([np.cos(np.radians(30)), np.sin(np.radians(30))])
    assert _inside(joint.extent, np.array([1.0, 2.0]) + 1.99 * direction)
    assert not _inside(joint.extent, np.array([1.0, 2.0]) - 2.01 * direction)
    assert joint.extent.radius == pytest.approx(2.0)
    assert joint.size == 4.0
    assert joint_2d(30, [0, 0]).size == np.inf
