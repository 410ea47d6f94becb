"""Cameras from inside an excavation (viz.cameras): which projects have a tunnel to look into."""

from __future__ import annotations

import numpy as np

from rockslice_gui.core.editing.document import ProjectDocument
from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.viz.cameras import box_extent, tunnel_eye

from helpers import SAMPLES

LOWER, UPPER = np.zeros(3), np.full(3, 20.0)


def test_the_eye_stands_in_the_tunnel_near_its_floor_and_looks_up_at_the_middle_of_its_roof():
    tunnel = box_faces(np.array([-5.0, 4.0, 10.0]), np.array([25.0, 16.0, 14.0]))
    eye = tunnel_eye(LOWER, UPPER, [tunnel])
    assert eye is not None
    assert np.allclose(eye.focal_point, [10.0, 10.0, 10.0])  # the roof's middle (z down: its least z)
    x, y, z = eye.position
    assert 0.0 <= x < 10.0 and y == 10.0 and 13.0 < z < 14.0  # in the opening, near the floor
    upward = np.degrees(np.arctan2(z - 10.0, 10.0 - x))
    assert 25.0 < upward < 40.0


def test_no_tunnel_no_eye_a_cutting_open_to_the_sky_a_cavern_a_tilted_zone():
    cutting = box_faces(np.array([-1.0, 4.0, -1.0]), np.array([21.0, 16.0, 14.0]))  # no rock above
    cavern = box_faces(np.array([5.0, 4.0, 10.0]), np.array([15.0, 16.0, 14.0]))  # not open to the south
    assert tunnel_eye(LOWER, UPPER, [cutting]) is None
    assert tunnel_eye(LOWER, UPPER, [cavern]) is None
    slope = ProjectDocument.open(SAMPLES / "wedge-slope-3d.rockslice.json").project  # a hull, not a box
    assert box_extent(slope.excavations[0]) is None
    assert tunnel_eye(slope.domain_lower, slope.domain_upper, slope.excavations) is None


def test_the_tunnel_roof_sample_has_its_tunnel():
    project = ProjectDocument.open(SAMPLES / "tunnel-roof-3d.rockslice.json").project
    lower, upper = box_extent(project.excavations[0])
    assert lower.tolist() == [0.0, 4.0, 10.0] and upper.tolist() == [20.0, 16.0, 14.0]
    assert tunnel_eye(project.domain_lower, project.domain_upper, project.excavations) is not None
