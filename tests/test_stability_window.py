"""Which blocks can fall, in the window: colour by stability, the picked block's FS written out
and its arrow, View ▸ Release key blocks, and the key blocks per mode in Compare modes — driven as
a lecturer would, checked on the model and on the picture."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPoint, Qt
from test_compare import _compare
from test_window import _image

from rockslice_gui.app.release import DURATION
from rockslice_gui.viz.colours import ARROW, STABILITY_COLOURS, hex_rgb
from rockslice_gui.viz.frame import RELEASE_DISTANCE

SLAB = (21.0, 14.0)  # inside the planar slide's slab (face, bedding, crack)
BELOW = (25.0, 5.0)  # the rock below the bedding


def _colour_by_stability(qtbot, window) -> None:
    """Choose Colour by stability; the analysis runs in the background: wait for it."""
    combo = window.view_bar.colour_by
    qtbot.mouseClick(combo, Qt.MouseButton.LeftButton)
    combo.setCurrentIndex(combo.findData("stability"))
    combo.hidePopup()
    qtbot.waitUntil(lambda: window.session.stability_known, timeout=30_000)


def _pixel(view, world) -> np.ndarray:
    view.flush()
    point = view.screen_point(*world)
    return _image(view)[int(point.y()), int(point.x())]


def _click(qtbot, view, world) -> None:
    point = view.screen_point(*world).toPoint()
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=point)


def _slab_id(window) -> int:
    view = window.section_view
    return view.block_at(view.screen_point(*SLAB))


def test_the_analysis_runs_behind_the_window_which_draws_it_when_it_arrives(open_window, qtbot):
    """Table 3's 2,498 blocks take seconds to analyse: the GUI thread never waits for them."""
    window = open_window("planar-slide-2d")
    combo = window.view_bar.colour_by
    combo.setCurrentIndex(combo.findData("stability"))
    assert not window.session.stability_known  # asked for, not computed in this thread
    assert not np.array_equal(_pixel(window.section_view, SLAB), STABILITY_COLOURS["key-block"])
    window.release.action.trigger()  # before the analysis is in: the blocks go once it is
    running = window.release.animation.State.Running
    assert window.release.released and window.release.animation.state() != running
    qtbot.waitUntil(lambda: window.session.stability_known, timeout=30_000)
    assert window.release.animation.state() == running
    window.release.action.trigger()  # back in place
    assert np.array_equal(_pixel(window.section_view, SLAB), STABILITY_COLOURS["key-block"])


def test_colour_by_stability_paints_the_key_block_red_and_the_locked_rock_grey(open_window, qtbot):
    window = open_window("planar-slide-2d")
    view = window.section_view
    _colour_by_stability(qtbot, window)
    assert window.options.colour_by == "stability"
    moment = view.moment
    slab = _slab_id(window)
    assert np.array_equal(moment.colour_of(slab), STABILITY_COLOURS["key-block"])
    assert np.array_equal(_pixel(view, SLAB), STABILITY_COLOURS["key-block"])
    assert np.array_equal(_pixel(view, BELOW), STABILITY_COLOURS["non-removable"])
    assert np.array_equal(_pixel(view, (33.0, 18.0)), STABILITY_COLOURS["safe-removable"])  # behind the crack


def test_the_picked_key_block_shows_its_mode_its_fs_written_out_and_an_arrow(open_window, qtbot):
    window = open_window("planar-slide-2d")
    view = window.section_view
    _colour_by_stability(qtbot, window)
    _click(qtbot, view, SLAB)
    assert window.session.selection.block == _slab_id(window)
    values = window.block_info.values
    assert values["stability"].text() == "key block, sliding one face"
    assert values["direction"].text() == "(-0.866, -0.500)"
    lines = values["factor of safety"].text().split("\n")
    assert lines == ["N₁ = 2,938 kN/m, φ₁ = 25°, c₁A₁ = 208 kN/m;", "W·s = 1,696 kN/m → FS = 0.93"]
    arrow = view.picked_arrow()
    assert arrow is not None and np.allclose(arrow.vector / np.linalg.norm(arrow.vector), [-0.866025, -0.5])
    # the arrow is drawn: its dark blue along the shaft, halfway, over the red slab or the void
    middle = arrow.start + 0.5 * arrow.vector
    assert np.abs(_pixel(view, middle).astype(int) - hex_rgb(ARROW).astype(int)).max() <= 40


def test_release_slides_the_key_block_out_along_its_direction_and_back(open_window, qtbot):
    window = open_window("planar-slide-2d")
    view = window.section_view
    session = window.session
    _colour_by_stability(qtbot, window)
    slab = _slab_id(window)
    view_menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&View")
    action = next(a for a in view_menu.actions() if a.text() == "Re&lease key blocks")
    assert action is window.release.action and action.shortcut().toString() == "Ctrl+Shift+L"
    action.trigger()
    assert window.release.animation.state() == window.release.animation.State.Running
    qtbot.waitUntil(lambda: window.options.release == 1.0, timeout=DURATION * 4)
    offsets = view.frame.offsets
    travel = RELEASE_DISTANCE * session.result.tolerances.length
    assert set(offsets) == {slab}  # only the key block moves
    assert np.allclose(offsets[slab], travel * np.array([-np.cos(np.radians(30)), -np.sin(np.radians(30))]))
    # where the slab met the crack is now void (white): it has slid out over the slope
    assert np.array_equal(_pixel(view, (29.0, 19.0)), [255, 255, 255])
    moved = (SLAB[0] + offsets[slab][0], SLAB[1] + offsets[slab][1])
    assert np.array_equal(_pixel(view, moved), STABILITY_COLOURS["key-block"])
    window.release.action.trigger()  # again: back in place
    assert window.options.release == 0.0 and not view.frame.offsets
    assert np.array_equal(_pixel(view, SLAB), STABILITY_COLOURS["key-block"])


def test_compare_modes_gives_each_modes_key_blocks_of_kims_tunnel(open_window, qtbot):
    window = open_window("kim-tunnel-2d")
    comparison = _compare(qtbot, window)
    labels = {column.mode: column.key_blocks for column in comparison.columns}
    qtbot.waitUntil(lambda: all("analysing" not in label.text() for label in labels.values()), timeout=60000)
    assert labels["persistent"].text().startswith("5 key blocks (FS < 1), 0.612 m²")
    assert labels["non-persistent"].text().startswith("3 key blocks (FS < 1), 0.316 m²")
    assert labels["min-size"].text().startswith("2 key blocks (FS < 1), 0.282 m²")


def _display_point(view, world) -> QPoint:
    """Where the 3-D view draws the world point, in the render widget's pixels."""
    renderer = view.plotter.renderer
    renderer.SetWorldPoint(*world, 1.0)
    renderer.WorldToDisplay()
    x, y, _ = renderer.GetDisplayPoint()
    widget = view.plotter.interactor
    ratio = widget.devicePixelRatioF()
    return QPoint(round(x / ratio), round(widget.height() - y / ratio))


def _reddish(image: np.ndarray) -> np.ndarray:
    """Pixels of the key blocks' red as lit in 3-D: its hue, darker or lighter."""
    r, g, b = (image[..., k].astype(int) for k in range(3))
    return (r > 90) & (r > 3 * g) & (r > 3 * b)


def test_the_tunnel_lessons_look_n_shows_the_roofs_key_block_from_the_opening(open_window, qtbot):
    """README's tunnel lesson: Look N, pick the red block in the roof. The standard section looks
    along the roof's plane from outside the rock and hides the tetrahedron; into a tunnel, Look N
    stands in the opening and looks up at the roof."""
    window = open_window("tunnel-roof-3d")
    session, view = window.session, window.block_view
    window.player.set_animate(False)
    _colour_by_stability(qtbot, window)
    key = next(b for b, body in session.stability().bodies.items() if body.stability_class == "key-block")
    roof = (10.0, 10.0, 10.0)  # the middle of the tetrahedron's base, in the roof (the sample's description)
    qtbot.mouseClick(window.view_bar.views["north"], Qt.MouseButton.LeftButton)
    view.flush()
    view.plotter.render()
    image = np.asarray(view.plotter.screenshot(None, return_img=True))
    assert _reddish(image).mean() > 0.1  # the red block fills a good part of the picture
    point = _display_point(view, roof)
    assert view.plotter.interactor.rect().contains(point)
    qtbot.mouseClick(view.plotter.interactor, Qt.MouseButton.LeftButton, pos=point)
    assert session.selection.block is not None
    assert session.stability().body_of(session.selection.block) is session.stability().bodies[key]
    assert window.block_info.values["stability"].text() == "key block, falling"
    qtbot.mouseClick(window.view_bar.views["plan"], Qt.MouseButton.LeftButton)  # the other views: outside
    assert view.plotter.camera.view_angle == 30.0


def test_the_block_panel_says_in_plain_words_how_to_see_a_blocks_stability(open_window, qtbot):
    window = open_window("planar-slide-2d")
    view, values = window.section_view, window.block_info.values
    window.player.set_animate(False)
    _click(qtbot, view, SLAB)
    assert values["stability"].text() == "Colour by ▸ stability shows it"
    window.player.go_to(1)  # an earlier step: its blocks are not the ones the analysis judges
    _click(qtbot, view, (5.0, 5.0))
    assert window.session.selection.block is not None
    assert values["stability"].text() == "judged at the last step only"


def _column_project(tmp_path, release_cohesion):
    """A 2-D column (x 2-4, y 2-4) over an opening, between two vertical joints of cohesion 5 kPa."""
    import json

    document = {
        "format": "rockslice-project",
        "version": 1,
        "dimension": 2,
        "domain": {"min": [0, 0], "max": [6, 6]},
        "settings": {"mode": "persistent", "release_cohesion": release_cohesion},
        "joints": [{"angle": 90, "point": [x, 3], "cohesion": 5} for x in (2, 4)]
        + [{"angle": 0, "point": [3, y]} for y in (2, 4)],
        "excavations": [{"min": [0, 0], "max": [6, 2]}],
    }
    path = tmp_path / f"column-{release_cohesion}.rockslice.json"
    path.write_text(json.dumps(document), encoding="utf-8")
    return path


def test_the_fs_line_writes_out_the_release_faces_and_the_setting_that_counts_them(
    open_window, qtbot, tmp_path
):
    """The column falls between its two joints: FS 0 by the textbook rule, the line saying they
    give no resistance; with settings.release_cohesion their ΣcA = 2 x 5 kPa x 2 m holds it."""
    for release, lines in (
        (
            False,
            [
                "no face holds it;",
                "2 release faces: no resistance;",
                "W·s = 104 kN/m → FS = 0.00",
            ],
        ),
        (
            True,
            [
                "no face holds it;",
                "2 release faces: ΣcA = 20 kN/m;",
                "W·s = 104 kN/m → FS = 0.19",
            ],
        ),
    ):
        window = open_window(_column_project(tmp_path, release))
        _colour_by_stability(qtbot, window)
        _click(qtbot, window.section_view, (3.0, 3.0))
        values = window.block_info.values
        assert values["stability"].text() == "key block, falling"
        assert values["factor of safety"].text().split("\n") == lines
        corner = (2.3, 3.7)  # clear of the arrow, drawn from the centre
        assert np.array_equal(_pixel(window.section_view, corner), STABILITY_COLOURS["key-block"])
