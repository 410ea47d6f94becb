"""The stereonet widget: clicks, drags, hover and what the picture shows (pytest-qt, no VTK)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QImage

from rockslice_gui.core.files.project import parse_project
from rockslice_gui.core.rockmass.stereonet import (
    NEUTRAL_COLOUR,
    StereonetContent,
    StereonetSet,
    great_circle,
    pole_axes,
    pole_xy,
    rose_xy,
    small_circle,
    stereonet_content,
)
from rockslice_gui.ui.stereonet.net import StereonetWidget

RED, BLUE, GREEN = "#d62728", "#1f77b4", "#2ca02c"


def content_3d() -> StereonetContent:
    """Set 0 (red, mean 60/045, a joint at 70/020), set 1 (blue, 30/200, kappa 50, joints at 30/200
    and 40/170) and a joint of no set at 80/300."""
    sets = (
        StereonetSet(0, "A", RED, (60.0, 45.0), None, 1, (70.0, 20.0)),
        StereonetSet(1, "B", BLUE, (30.0, 200.0), 50.0, 2, (35.0, 185.0)),
    )
    joints = np.array([[70.0, 20.0], [30.0, 200.0], [40.0, 170.0], [80.0, 300.0]])
    return StereonetContent(3, sets, joints, np.array([0, 1, 1, -1]), (RED, BLUE, BLUE, NEUTRAL_COLOUR))


def content_2d() -> StereonetContent:
    sets = (
        StereonetSet(0, "bedding", RED, (30.0,), 200.0, 2, (30.0,)),
        StereonetSet(1, "cross", BLUE, (150.0,), None, 1, (150.0,)),
    )
    joints = np.array([[28.0], [32.0], [150.0], [80.0]])
    return StereonetContent(2, sets, joints, np.array([0, 0, 1, -1]), (RED, RED, BLUE, NEUTRAL_COLOUR))


@pytest.fixture
def widget(qtbot):
    net = StereonetWidget()
    qtbot.addWidget(net)
    net.resize(560, 560)
    net.set_content(content_3d())
    net.show()
    qtbot.waitExposed(net)
    return net


def pixel_of_pole(net: StereonetWidget, dip: float, dip_direction: float) -> QPoint:
    return net.net_to_widget(*pole_xy(dip, dip_direction, net.projection())).toPoint()


def picture(net: StereonetWidget) -> QImage:
    return net.grab().toImage()


def near_colour(
    image: QImage, point: QPointF | QPoint, colour: str, reach: int = 1, tolerance: float = 60
) -> bool:
    """Whether some pixel within ``reach`` of ``point`` has about this colour."""
    want = QColor(colour)
    x0, y0 = round(point.x()), round(point.y())
    for dx in range(-reach, reach + 1):
        for dy in range(-reach, reach + 1):
            got = image.pixelColor(x0 + dx, y0 + dy)
            if (
                math.dist((got.red(), got.green(), got.blue()), (want.red(), want.green(), want.blue()))
                < tolerance
            ):
                return True
    return False


def colour_count(image: QImage, colour: str, tolerance: float = 60) -> int:
    """How many pixels have about this colour."""
    bits = image.convertToFormat(QImage.Format.Format_RGB32)
    data = np.frombuffer(bits.constBits(), dtype=np.uint8).reshape(bits.height(), bits.bytesPerLine())
    bgr = data[:, : 4 * bits.width()].reshape(bits.height(), bits.width(), 4)[..., :3].astype(float)
    want = QColor(colour)
    return int(
        np.count_nonzero(np.linalg.norm(bgr - (want.blue(), want.green(), want.red()), axis=-1) < tolerance)
    )


def changed(a: QImage, b: QImage) -> int:
    """How many pixels differ between two pictures of the same size."""
    return (
        sum(a.pixel(x, y) != b.pixel(x, y) for x in range(0, a.width(), 2) for y in range(0, a.height(), 2))
        * 4
    )


def trace_points(net: StereonetWidget, line: np.ndarray, keep: slice = slice(20, -20, 10)) -> list[QPointF]:
    """Pixels along a net polyline, away from its ends on the primitive."""
    return [net.net_to_widget(x, y) for x, y in line[keep]]


# --- clicks ---------------------------------------------------------------------------------------


def test_click_on_a_mean_pole_selects_its_set(qtbot, widget):
    with qtbot.waitSignal(widget.set_clicked) as blocker:
        qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=pixel_of_pole(widget, 30, 200))
    assert blocker.args == [1]
    assert widget.selected_set() == 1


def test_a_click_on_a_mean_pole_is_not_a_drag(qtbot, widget):
    with qtbot.assertNotEmitted(widget.drag_finished), qtbot.assertNotEmitted(widget.set_dragged):
        qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=pixel_of_pole(widget, 60, 45))
    assert widget.selected_set() == 0


def test_click_on_a_joint_pole_selects_its_set_and_names_the_joint(qtbot, widget):
    heard: list[tuple[str, int]] = []
    widget.joint_clicked.connect(lambda index: heard.append(("joint", index)))
    widget.set_clicked.connect(lambda index: heard.append(("set", index)))
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=pixel_of_pole(widget, 40, 170))
    assert heard == [("joint", 2), ("set", 1)]


def test_click_on_a_joint_of_no_set_and_on_empty_space_gives_minus_one(qtbot, widget):
    heard: list[int] = []
    widget.set_clicked.connect(heard.append)
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=pixel_of_pole(widget, 80, 300))
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=pixel_of_pole(widget, 5, 120))
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=QPoint(3, 3))
    assert heard == [-1, -1, -1]
    assert widget.selected_set() is None


def test_click_on_a_great_circle_selects_its_set(qtbot, widget):
    x, y = great_circle(60, 45)[60]  # a point of set A's trace far from every pole
    with qtbot.waitSignal(widget.set_clicked) as blocker:
        qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=widget.net_to_widget(x, y).toPoint())
    assert blocker.args == [0]


def test_set_selected_set_emits_nothing_and_emphasises_the_set(qtbot, widget):
    before = colour_count(picture(widget), RED)
    with qtbot.assertNotEmitted(widget.set_clicked):
        widget.set_selected_set(0)
    assert widget.selected_set() == 0
    assert colour_count(picture(widget), RED) > 1.3 * before  # a thicker trace, a larger marker
    widget.set_selected_set(-1)
    assert widget.selected_set() is None


# --- dragging -------------------------------------------------------------------------------------


def drag(qtbot, net: StereonetWidget, start: QPoint, end: QPoint, steps: int = 12, halfway=None) -> None:
    qtbot.mousePress(net, Qt.MouseButton.LeftButton, pos=start)
    for k in range(1, steps + 1):
        if halfway is not None and k == steps // 2:
            halfway()
        t = k / steps
        point = QPoint(
            round(start.x() + t * (end.x() - start.x())), round(start.y() + t * (end.y() - start.y()))
        )
        qtbot.mouseMove(net, point)
    qtbot.mouseRelease(net, Qt.MouseButton.LeftButton, pos=end)


def same_plane(dip_a: float, dir_a: float, dip_b: float, dir_b: float) -> float:
    """Angle in degrees between two planes' poles."""
    a, b = pole_axes(dip_a, dir_a), pole_axes(dip_b, dir_b)
    return math.degrees(math.atan2(float(np.linalg.norm(np.cross(a, b))), abs(float(a @ b))))


@pytest.mark.parametrize("projection", ["equal-area", "equal-angle"])
def test_dragging_a_mean_pole_changes_dip_and_dip_direction(qtbot, widget, projection):
    widget.set_projection(projection)
    moved: list[tuple[int, float, float]] = []
    finished: list[int] = []
    widget.set_dragged.connect(lambda *args: moved.append(args))
    widget.drag_finished.connect(finished.append)
    drag(qtbot, widget, pixel_of_pole(widget, 60, 45), pixel_of_pole(widget, 30, 120))
    assert len(moved) >= 10 and {m[0] for m in moved} == {0}
    _, dip, dip_direction = moved[-1]
    assert same_plane(dip, dip_direction, 30, 120) < 1.0  # within a degree, for pixel rounding
    assert dip == pytest.approx(30.0, abs=1.0)
    assert finished == [0]
    # the picture followed: the red mean pole is at its new place, the old one is gone
    image = picture(widget)
    assert near_colour(image, pixel_of_pole(widget, 30, 120), RED)
    assert not near_colour(image, pixel_of_pole(widget, 60, 45), RED, reach=0)


def test_the_net_redraws_while_dragging(qtbot, widget):
    start, end = pixel_of_pole(widget, 60, 45), pixel_of_pole(widget, 20, 300)
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    for k in range(1, 7):
        qtbot.mouseMove(widget, start + (end - start) * (k / 6))
    image = picture(widget)  # before the release
    assert near_colour(image, end, RED)
    for x, y in great_circle(20, 300)[40:-40:20]:  # the dragged set's great circle moved with it
        assert near_colour(image, widget.net_to_widget(x, y), RED)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=end)


def test_set_content_in_the_middle_of_a_drag_keeps_the_drag(qtbot, widget):
    moved: list[tuple[int, float, float]] = []
    widget.set_dragged.connect(lambda *args: moved.append(args))
    with qtbot.waitSignal(widget.drag_finished) as finished:
        drag(
            qtbot,
            widget,
            pixel_of_pole(widget, 60, 45),
            pixel_of_pole(widget, 30, 120),
            halfway=lambda: widget.set_content(content_3d()),
        )
    assert finished.args == [0]
    assert same_plane(*moved[-1][1:], 30, 120) < 1.0
    # the content still says 60/045, but the pole stays where it was dragged until new content comes
    assert near_colour(picture(widget), pixel_of_pole(widget, 30, 120), RED)
    widget.set_content(content_3d())
    assert near_colour(picture(widget), pixel_of_pole(widget, 60, 45), RED)


def test_set_content_without_the_dragged_set_ends_the_drag_quietly(qtbot, widget):
    finished: list[int] = []
    widget.drag_finished.connect(finished.append)
    start = pixel_of_pole(widget, 30, 200)
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    qtbot.mouseMove(widget, start + QPoint(10, 10))
    widget.set_content(StereonetContent.empty())
    qtbot.mouseMove(widget, start + QPoint(20, 20))
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=start + QPoint(20, 20))
    assert finished == []


def test_dragging_past_the_primitive_clamps_to_a_vertical_plane(qtbot, widget):
    moved: list[tuple[int, float, float]] = []
    widget.set_dragged.connect(lambda *args: moved.append(args))
    drag(qtbot, widget, pixel_of_pole(widget, 60, 45), QPoint(widget.width() - 2, widget.height() // 2))
    _, dip, dip_direction = moved[-1]
    assert dip == pytest.approx(90.0) and 0.0 <= dip_direction < 360.0


# --- hover ----------------------------------------------------------------------------------------


def test_hover_shows_the_plane_under_the_cursor(qtbot, widget):
    corner = QPointF(20, 12)
    assert widget.hover_text() == ""
    blank = picture(widget)
    with qtbot.waitSignal(widget.hover_changed) as heard:
        qtbot.mouseMove(widget, pixel_of_pole(widget, 34, 212))
    assert widget.hover_text() == "dip 34° / dip direction 212°" == heard.args[0]
    shown = picture(widget)
    assert near_colour(shown, corner, "#1a1a1a", reach=10, tolerance=120)  # the corner label is drawn
    assert not near_colour(blank, corner, "#1a1a1a", reach=10, tolerance=120)
    qtbot.mouseMove(widget, QPoint(2, widget.height() - 2))  # off the net
    qtbot.waitUntil(lambda: widget.hover_text() == "")


def test_hover_on_the_equal_angle_net(qtbot, widget):
    widget.set_projection("equal-angle")
    qtbot.mouseMove(widget, pixel_of_pole(widget, 70, 5))
    qtbot.waitUntil(lambda: widget.hover_text() == "dip 70° / dip direction 5°")


# --- the picture ---------------------------------------------------------------------------------


def test_poles_and_great_circles_are_drawn_in_their_set_colour(widget):
    image = picture(widget)
    assert near_colour(image, pixel_of_pole(widget, 60, 45), RED)
    assert near_colour(image, pixel_of_pole(widget, 30, 200), BLUE)
    assert near_colour(image, pixel_of_pole(widget, 40, 170), BLUE)
    assert near_colour(image, pixel_of_pole(widget, 80, 300), NEUTRAL_COLOUR)
    for colour, (dip, dip_direction) in ((RED, (60, 45)), (BLUE, (30, 200))):
        points = trace_points(widget, great_circle(dip, dip_direction))
        hits = [near_colour(image, point, colour) for point in points]
        assert np.mean(hits) >= 0.9


def test_the_fisher_cone_is_drawn_split_where_it_crosses_the_primitive(qtbot, widget):
    sets = (StereonetSet(0, "steep", GREEN, (88.0, 90.0), 40.0, 0, None),)
    widget.set_content(StereonetContent(3, sets, np.zeros((0, 2)), np.zeros(0, dtype=int), ()))
    image = picture(widget)
    pieces = small_circle(pole_axes(88, 90), 22.0, "equal-area")  # kappa 40: a 95 % cone of ~22 deg
    assert len(pieces) == 2
    for piece in pieces:  # one arc at West, one at East
        assert near_colour(image, widget.net_to_widget(*piece[len(piece) // 2]), GREEN, reach=3)
    ends = [piece[k] for piece in pieces for k in (0, -1)]
    for a in ends[:2]:  # and no chord across the net between them (away from the N-S great circle)
        for b in ends[2:]:
            quarter = widget.net_to_widget(*(0.75 * a + 0.25 * b))
            assert not near_colour(image, quarter, GREEN, reach=3)


def test_equal_area_and_equal_angle_pictures_differ_where_they_should(widget):
    area_pole = pixel_of_pole(widget, 60, 45)
    equal_area = picture(widget)
    widget.set_projection("equal-angle")
    angle_pole = pixel_of_pole(widget, 60, 45)
    equal_angle = picture(widget)
    assert (area_pole - angle_pole).manhattanLength() > 20  # r = 0.707 against r = 0.577
    assert near_colour(equal_area, area_pole, RED) and not near_colour(equal_angle, area_pole, RED)
    assert near_colour(equal_angle, angle_pole, RED) and not near_colour(equal_area, angle_pole, RED)
    # a horizontal or vertical plane's pole is at the same place on both nets
    assert pixel_of_pole(widget, 0, 0) == widget.net_to_widget(0, 0).toPoint()


def test_the_net_and_density_contours_add_to_the_picture(qtbot, widget):
    project = parse_project(
        {
            "format": "rockslice-project",
            "version": 1,
            "dimension": 3,
            "domain": {"min": [0, 0, 0], "max": [10, 10, 10]},
            "joint_sets": [
                {
                    "name": "A",
                    "colour": RED,
                    "dip": 40,
                    "dip_direction": 100,
                    "kappa": 30,
                    "placement": {"method": "poisson", "count": 150},
                },
            ],
        },
        "test",
    )
    widget.set_content(stereonet_content(project))
    plain = picture(widget)
    widget.set_net_visible(True)
    with_net = picture(widget)
    widget.set_net_visible(False)
    widget.set_contours("kamb")
    kamb = picture(widget)
    widget.set_contours("1%")
    one_percent = picture(widget)
    assert changed(plain, with_net) > 3000
    assert changed(plain, kamb) > 3000 and changed(plain, one_percent) > 500
    assert changed(kamb, one_percent) > 500
    # the density is greatest at the set's mean pole, so the darkest band is drawn there
    assert QColor(kamb.pixel(pixel_of_pole(widget, 45, 95))).lightness() < 200
    with pytest.raises(ValueError, match="contours"):
        widget.set_contours("schmidt")


def test_the_net_is_drawn_once_and_follows_a_resize_and_the_projection(qtbot, widget):
    """The 10 deg net is a picture kept between paints (a drag repaints many times a second): the
    same net is copied, and a new size or projection draws it anew where it now lies."""
    widget.set_net_visible(True)
    first = picture(widget)
    kept = widget._net_pixmap().cacheKey()
    assert picture(widget) == first and widget._net_pixmap().cacheKey() == kept
    # the vertical N-S great circle passes through the centre: a net line there, at any size
    for width, height in ((700, 420), (420, 640)):
        widget.resize(width, height)
        image = picture(widget)
        centre = widget.net_to_widget(0.0, -0.5).toPoint()  # on the vertical N-S plane's trace
        assert (
            QColor(image.pixel(centre)).lightness() < QColor(image.pixel(centre + QPoint(4, 0))).lightness()
        )
    assert widget._net_pixmap().cacheKey() != kept
    resized = widget._net_pixmap().cacheKey()
    widget.set_projection("equal-angle")
    assert widget._net_pixmap().cacheKey() != resized


def test_an_empty_content_draws_a_clean_net(qtbot):
    net = StereonetWidget()
    qtbot.addWidget(net)
    net.resize(300, 300)
    image = picture(net)
    east = net.net_to_widget(1.0, 0.0)
    assert near_colour(image, east, "#1a1a1a", reach=1, tolerance=100)  # the primitive
    assert near_colour(image, net.net_to_widget(0.5, 0.5), "#ffffff", reach=0, tolerance=1)
    for colour in (RED, BLUE):
        assert colour_count(image, colour) == 0
    net.set_contours("kamb")
    net.set_content(StereonetContent.empty(2))
    assert picture(net).width() == 300


def test_the_net_stays_a_centred_circle_when_resized(qtbot, widget):
    for width, height in ((700, 300), (300, 700)):
        widget.resize(width, height)
        centre, east, north = (widget.net_to_widget(*p) for p in ((0, 0), (1, 0), (0, 1)))
        assert (centre.x(), centre.y()) == pytest.approx((width / 2, height / 2))
        radius = east.x() - centre.x()
        assert centre.y() - north.y() == pytest.approx(radius)
        assert 0.6 * min(width, height) / 2 < radius < min(width, height) / 2
        assert widget.widget_to_net(east) == pytest.approx((1.0, 0.0))


def test_unknown_projection_is_refused(widget):
    with pytest.raises(ValueError, match="projection"):
        widget.set_projection("polar")


# --- 2-D rose -------------------------------------------------------------------------------------


@pytest.fixture
def rose(qtbot):
    net = StereonetWidget()
    qtbot.addWidget(net)
    net.resize(480, 320)
    net.set_content(content_2d())
    net.show()
    qtbot.waitExposed(net)
    return net


def rose_pixel(net: StereonetWidget, angle: float, radius: float = 1.0) -> QPoint:
    return net.net_to_widget(*rose_xy(angle, radius)).toPoint()


def test_the_rose_is_a_half_circle_that_fits(rose):
    left, right, top = (rose.net_to_widget(*p) for p in ((-1, 0), (1, 0), (0, 1)))
    assert left.x() > 0 and right.x() < rose.width() and top.y() > 0
    assert right.y() < rose.height()
    image = picture(rose)
    assert near_colour(image, rose_pixel(rose, 30), RED)  # the set's handle on the rim
    assert near_colour(image, rose_pixel(rose, 150, 0.5), BLUE)  # the set's line from the centre
    assert near_colour(image, rose_pixel(rose, 80), NEUTRAL_COLOUR)  # a joint of no set


def test_click_on_a_rose_handle_selects_the_set(qtbot, rose):
    with qtbot.waitSignal(rose.set_clicked) as blocker:
        qtbot.mouseClick(rose, Qt.MouseButton.LeftButton, pos=rose_pixel(rose, 150))
    assert blocker.args == [1]
    with qtbot.waitSignal(rose.set_clicked) as blocker:
        qtbot.mouseClick(rose, Qt.MouseButton.LeftButton, pos=rose_pixel(rose, 30, 0.5))  # its line
    assert blocker.args == [0]


def test_dragging_a_rose_handle_changes_the_angle(qtbot, rose):
    moved: list[tuple[int, float, float]] = []
    rose.set_dragged.connect(lambda *args: moved.append(args))
    with qtbot.waitSignal(rose.drag_finished) as finished:
        drag(qtbot, rose, rose_pixel(rose, 30), rose_pixel(rose, 120))
    assert finished.args == [0]
    index, angle, nothing = moved[-1]
    assert index == 0 and angle == pytest.approx(120.0, abs=1.0) and math.isnan(nothing)
    assert near_colour(picture(rose), rose_pixel(rose, 120), RED)


def test_hover_on_the_rose_gives_the_angle(qtbot, rose):
    # under X the motion reaches the widget through the event queue: wait for it
    qtbot.mouseMove(rose, rose_pixel(rose, 45, 0.7))
    qtbot.waitUntil(lambda: rose.hover_text() == "angle 45°")
    qtbot.mouseMove(rose, rose_pixel(rose, 100, 0.4))
    qtbot.waitUntil(lambda: rose.hover_text() == "angle 100°")
