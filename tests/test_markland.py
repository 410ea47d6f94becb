"""Markland's test on the stereonet (Hoek & Bray ch. 3; Goodman & Bray), held against the
block-by-block answer of core.stability: the net says the wedge sample's two joints can slide as a
wedge and neither alone as a plane, and so do the blocks."""

from __future__ import annotations

import numpy as np
import pytest
from test_window import _image

from rockslice_gui.core.files.project import load_project, run_project
from rockslice_gui.core.rockmass.markland import (
    intersections,
    line_axis,
    markland_net,
    planar_sliding,
    slope_faces,
    toppling,
    wedge_sliding,
)
from rockslice_gui.core.rockmass.stereonet import axes_xy, pole_xy
from rockslice_gui.core.stability.analysis import analyse_result
from rockslice_gui.ui.stereonet.markland_layer import MARKLAND_COLOURS, MARKLAND_KEY, markland_pen

from helpers import SAMPLES

FACE = (70.0, 180.0)


@pytest.mark.parametrize(
    ("plane", "expected"),
    [
        ((45, 180), True),  # daylights, steeper than friction, straight out of the face
        ((45, 195), True),  # 15 degrees off: within the lateral limits
        ((45, 205), False),  # 25 degrees off: outside them
        ((75, 180), False),  # steeper than the face: does not daylight
        ((25, 180), False),  # flatter than friction
    ],
)
def test_planar_test_needs_daylight_friction_and_the_lateral_limits(plane, expected):
    assert planar_sliding(*plane, FACE, 30.0) is expected


def test_wedge_test_compares_the_plunge_with_friction_and_the_face_in_its_trend():
    assert wedge_sliding(180.0, 45.0, FACE, 30.0)
    assert not wedge_sliding(180.0, 25.0, FACE, 30.0)  # flatter than friction
    assert not wedge_sliding(180.0, 72.0, FACE, 30.0)  # steeper than the face
    # 60 degrees off the face's dip direction the face's apparent dip is atan(tan 70 cos 60) = 53.9
    assert wedge_sliding(240.0, 50.0, FACE, 30.0) and not wedge_sliding(240.0, 55.0, FACE, 30.0)


def test_toppling_test_is_goodman_and_brays_slip_condition():
    assert toppling(80.0, 0.0, FACE, 30.0)  # (90 - 80) + 30 < 70, dipping into the face
    assert not toppling(50.0, 0.0, FACE, 30.0)  # (90 - 50) + 30 = 70: no
    assert not toppling(80.0, 30.0, FACE, 30.0)  # not into the face (30 degrees off)


def test_the_daylight_envelope_holds_the_poles_of_planes_dipping_in_the_face():
    net = markland_net(FACE, 30.0)
    # straight out of the face the envelope's point is the pole of the face itself
    assert net.daylight[90] == pytest.approx(pole_xy(*FACE))
    assert net.daylight[0] == pytest.approx([0, 0], abs=1e-12) and net.daylight[-1] == pytest.approx(
        [0, 0], abs=1e-12
    )


def test_the_net_and_the_blocks_agree_on_the_wedge_sample():
    project = load_project(SAMPLES / "wedge-slope-3d.rockslice.json")
    (face,) = slope_faces(project.joints)
    assert face == FACE
    planes = [(j.orientation["dip"], j.orientation["dip_direction"]) for j in project.joints[:2]]
    assert not any(planar_sliding(*plane, face, 30.0) for plane in planes)  # 30 degrees off the face each
    ((trend, plunge),) = intersections(planes)
    assert wedge_sliding(trend, plunge, face, 30.0)
    analysis = analyse_result(run_project(project), project.free_faces, project.unit_weight)
    (key,) = [b for b in analysis.bodies.values() if b.stability_class == "key-block"]
    assert key.mode.name == "sliding-two-faces"
    assert key.direction == pytest.approx(line_axis(trend, plunge), abs=1e-9)  # the same line


def test_the_stereonet_draws_markland_and_the_wedge_line_red(open_window, qtbot):
    window = open_window("wedge-slope-3d")
    net = window.stereonet.net
    (markland,) = net.markland()
    assert (markland.face, markland.friction) == (FACE, 30.0)
    lines = net._markland_lines
    assert len(lines) == 1 and lines[0][1]  # one line of intersection, and it passes the wedge test
    image = _image(net)
    trend, plunge = intersections([(50, 150), (50, 210)])[0]
    x, y = axes_xy(np.array(line_axis(trend, plunge)))
    point = net.net_to_widget(float(x), float(y))
    red = np.array(MARKLAND_COLOURS["wedge"].getRgb()[:3])
    patch = image[int(point.y()) - 4 : int(point.y()) + 5, int(point.x()) - 4 : int(point.x()) + 5]
    assert np.any(np.all(np.abs(patch.astype(int) - red) <= 30, axis=2))
    # the daylight envelope is drawn in its brown (30 degrees of trend off its apex, the face's pole,
    # where the construction joint's own pole is drawn)
    apex = net.net_to_widget(*markland.daylight[60])
    brown = np.array(MARKLAND_COLOURS["daylight"].getRgb()[:3])
    patch = image[int(apex.y()) - 3 : int(apex.y()) + 4, int(apex.x()) - 3 : int(apex.x()) + 4]
    assert np.any(np.all(np.abs(patch.astype(int) - brown) <= 30, axis=2))


def test_a_key_under_the_net_explains_markland_s_marks_while_they_are_drawn(open_window, qtbot):
    window = open_window("wedge-slope-3d", size=(1024, 768))
    panel = window.stereonet
    assert window.height() == 768  # the key takes the net's room, not the window's
    assert panel.markland_scroll.isVisible()
    words = dict(MARKLAND_KEY)
    assert set(words) == {"face", "daylight", "lateral", "friction", "line_friction", "slip", "wedge", "line"}
    assert "may slide" in words["daylight"] and "held" in words["friction"] and "topple" in words["slip"]
    key = panel.markland_key
    key.resize(key.sizeHint())
    image = _image(key)
    line = key.rows_height(1) - 4
    for row, (mark, _) in enumerate(MARKLAND_KEY):  # each row's sample is drawn in its mark's colour
        colour = np.array(markland_pen(mark).color().getRgb()[:3])
        sample = image[2 + row * line : 2 + (row + 1) * line, :34]
        assert np.any(np.all(np.abs(sample.astype(int) - colour) <= 40, axis=2)), mark
    window.files.open_path(SAMPLES / "classroom-3d.rockslice.json")  # no slope face: no test, no key
    qtbot.waitUntil(lambda: not panel.net.markland())
    assert not panel.markland_scroll.isVisible()
