"""Eq. 1-4 and 11-13 against values worked by hand."""

import numpy as np
import pytest

from rockslice_gui.core.geometry.orientation import (
    angle_from_normal,
    dip_from_normal,
    normal_from_angle,
    normal_from_dip,
    plane_frame,
    strike_of,
)


@pytest.mark.parametrize(
    ("dip", "dip_direction", "expected"),
    [
        (0, 0, (0, 0, 1)),  # horizontal: the normal points straight down (z is down)
        (0, 123, (0, 0, 1)),
        (90, 90, (0, -1, 0)),  # vertical, dipping East: the normal is horizontal, towards West
        (90, 0, (-1, 0, 0)),  # vertical, dipping North: normal towards South
        (45, 180, (np.sqrt(0.5), 0, np.sqrt(0.5))),
        (30, 270, (0, 0.5, np.sqrt(3) / 2)),
    ],
)
def test_normal_from_dip_matches_hand_values(dip, dip_direction, expected):
    np.testing.assert_allclose(normal_from_dip(dip, dip_direction), expected, atol=1e-12)


@pytest.mark.parametrize("dip_direction", [0, 45, 90, 179.5, 180, 270, 359])
def test_dip_vector_points_down_the_dip_direction(dip_direction):
    q = plane_frame(35, dip_direction)
    strike, dip_vector, _ = q.T
    np.testing.assert_allclose(q.T @ q, np.eye(3), atol=1e-12)  # Q is a rotation
    assert np.linalg.det(q) == pytest.approx(1.0)
    assert dip_vector[2] > 0  # down-dip goes down (z down)
    azimuth = np.degrees(np.arctan2(dip_vector[1], dip_vector[0]))
    assert (azimuth - dip_direction + 180) % 360 - 180 == pytest.approx(0, abs=1e-9)
    assert strike[2] == 0
    assert np.degrees(np.arctan2(strike[1], strike[0])) % 360 == pytest.approx(strike_of(dip_direction))


def test_strike_is_dip_direction_minus_90():
    assert strike_of(90) == 0
    assert strike_of(0) == 270
    assert strike_of(300) == 210


@pytest.mark.parametrize(("dip", "dip_direction"), [(10, 20), (89, 300), (45, 180), (60, 0.5)])
def test_dip_from_normal_inverts_eq3(dip, dip_direction):
    back = dip_from_normal(normal_from_dip(dip, dip_direction))
    assert back == pytest.approx((dip, dip_direction))
    assert dip_from_normal(-normal_from_dip(dip, dip_direction)) == pytest.approx((dip, dip_direction))


@pytest.mark.parametrize(
    ("angle", "normal"), [(0, (0, 1)), (90, (-1, 0)), (45, (-np.sqrt(0.5), np.sqrt(0.5)))]
)
def test_2d_normals(angle, normal):
    np.testing.assert_allclose(normal_from_angle(angle), normal, atol=1e-12)
    assert angle_from_normal(normal_from_angle(angle)) == pytest.approx(angle)
