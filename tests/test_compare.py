"""View ▸ Compare modes: the project persistent, non-persistent and with a minimum size side by side
(the paper's Fig. 23), with the command line's block counts, stepping together."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from test_window import _image

from rockslice_gui.core.editing.replay import StepStory, joint_names
from rockslice_gui.core.files.project import load_project, run_project

from helpers import SAMPLES

_HEADINGS = {"persistent": "Persistent", "non-persistent": "Non-persistent", "min-size": "Minimum size"}


def _compare(qtbot, window):
    """Open the comparison from the View menu and wait until its three columns are sliced."""
    view_menu = next(a.menu() for a in window.menuBar().actions() if a.text() == "&View")
    action = next(a for a in view_menu.actions() if a.text() == "&Compare modes…")
    assert action is window.compare_action and action.shortcut().toString() == "Ctrl+Shift+M"
    action.trigger()
    comparison = window.comparison
    qtbot.waitExposed(comparison)
    qtbot.waitUntil(lambda: comparison.step_bar is not None, timeout=60000)
    qtbot.waitUntil(comparison.step_bar.isVisible)  # shown, and the columns laid out again
    qtbot.wait(10)
    return comparison


def _picture(column) -> np.ndarray:
    plotter = getattr(column.view, "plotter", None)
    if plotter is None:
        return _image(column.view)
    plotter.render()
    return np.asarray(plotter.screenshot(None, return_img=True))


def _cli_counts(path) -> dict[str, int]:
    project = load_project(path)
    return {m: len(run_project(project, {"mode": m}).final_blocks()) for m in _HEADINGS}


@pytest.mark.parametrize(
    ("sample", "min_size_title"), [("kim-2d", "Minimum size 0.4 m"), ("classroom-3d", "Minimum size")]
)
def test_the_three_modes_show_the_command_lines_block_counts(open_window, qtbot, sample, min_size_title):
    window = open_window(sample)
    comparison = _compare(qtbot, window)
    counts = _cli_counts(SAMPLES / f"{sample}.rockslice.json")
    titles = [column.title.text() for column in comparison.columns]
    headings = [_HEADINGS["persistent"], _HEADINGS["non-persistent"], min_size_title]
    assert titles == [f"{h} — {counts[m]} blocks" for h, m in zip(headings, _HEADINGS, strict=True)]
    assert [c.session.project.settings.mode for c in comparison.columns] == list(_HEADINGS)
    assert window.session.project.settings.mode == "non-persistent", "the window's project is untouched"
    persistent, non_persistent, min_size = (_picture(c) for c in comparison.columns)
    assert np.mean(np.any(persistent != non_persistent, axis=-1)) > 0.01
    if sample == "classroom-3d":  # min_size is 0: the third column is the non-persistent result
        assert "min_size is 0" in comparison.columns[2].note.text()
        assert np.array_equal(min_size, non_persistent)
    else:
        assert "inscribed diameter under 0.4 m (Eq. 18)" in comparison.columns[2].note.text()
        assert np.mean(np.any(min_size != non_persistent, axis=-1)) > 0.01
    assert comparison.windowTitle() == f"Comparing modes — {sample}.rockslice.json"


def test_one_step_bar_steps_the_three_to_the_same_joint(open_window, qtbot):
    window = open_window("kim-2d")
    comparison = _compare(qtbot, window)
    bar, leader = comparison.step_bar, comparison.leader
    assert leader.mode == "min-size" and bar.player is leader.player  # the timeline marks its refusals
    leader.player.set_animate(False)
    qtbot.mouseClick(bar.first, Qt.MouseButton.LeftButton)
    for step in (1, 2, 3, 4):
        qtbot.mouseClick(bar.forward, Qt.MouseButton.LeftButton)
        for column in comparison.columns:
            result = column.session.result
            assert column.session.step == step
            assert column.view.frame.moment.ids.tolist() == [b.id for b in result.alive_after(step)]
            story = StepStory.of(result, step)
            assert story.joint.index == StepStory.of(leader.session.result, step).joint.index
            names = joint_names(column.session.project)
            assert column.status.text().startswith(story.caption(names, column.session.project.set_labels))
    qtbot.mouseClick(bar.back, Qt.MouseButton.LeftButton)
    assert [c.session.step for c in comparison.columns] == [3, 3, 3]
    comparison.activateWindow()  # the keys of the step bar work in the comparison window too
    qtbot.waitUntil(comparison.isActiveWindow)
    comparison.columns[0].view.setFocus()
    qtbot.keyClick(comparison.columns[0].view, Qt.Key.Key_End)
    assert [c.session.step for c in comparison.columns] == [c.last_step for c in comparison.columns]


def test_the_three_animate_each_cut_together(open_window, qtbot):
    window = open_window("kim-2d")
    comparison = _compare(qtbot, window)
    leader = comparison.leader
    leader.player.set_animate(False)
    leader.player.go_to(1)
    leader.player.set_animate(True)
    assert all(c.player.animate for c in comparison.columns)
    qtbot.mouseClick(comparison.step_bar.forward, Qt.MouseButton.LeftButton)
    assert all(c.player.transition is not None for c in comparison.columns)
    qtbot.waitUntil(lambda: all(c.view.frame.offsets for c in comparison.columns), timeout=5000)
    qtbot.waitUntil(lambda: all(c.player.transition is None for c in comparison.columns), timeout=5000)
    assert [c.session.step for c in comparison.columns] == [2, 2, 2]


def test_a_run_with_fewer_steps_stays_on_its_last_step(open_window, qtbot, tmp_path):
    tree = json.loads((SAMPLES / "kim-2d.rockslice.json").read_text())
    tree["settings"]["max_blocks"] = 200  # persistent mode makes 579: it stops early
    path = tmp_path / "kim-limited.rockslice.json"
    path.write_text(json.dumps(tree))
    window = open_window(path)
    comparison = _compare(qtbot, window)
    persistent, non_persistent, _ = comparison.columns
    assert persistent.last_step < non_persistent.last_step == comparison.leader.last_step
    assert "Stopped early" in persistent.note.text()
    counts = _cli_counts(path)
    assert persistent.title.text() == f"Persistent — {counts['persistent']} blocks"
    leader = comparison.leader.player
    leader.set_animate(False)
    leader.last()
    assert persistent.session.step == persistent.last_step
    assert non_persistent.session.step == leader.last_step
    leader.go_to(persistent.last_step - 1)
    assert persistent.session.step == non_persistent.session.step == persistent.last_step - 1


def test_the_three_3d_cameras_move_together(open_window, qtbot):
    window = open_window("classroom-3d")
    comparison = _compare(qtbot, window)
    columns = comparison.columns
    before = [_picture(c) for c in columns]
    widget = columns[0].view.plotter.interactor
    centre = QPoint(widget.width() // 2, widget.height() // 2)
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=centre)
    for dx in range(10, 130, 10):  # drag the first view round
        qtbot.mouseMove(widget, centre + QPoint(dx, dx // 3))
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=centre + QPoint(120, 40))
    positions = [tuple(c.view.plotter.camera.position) for c in columns]
    assert positions[0] == positions[1] == positions[2]

    def all_three_turned() -> None:  # the link draws the other two on a later turn of the event loop
        after = [np.asarray(c.view.plotter.image) for c in columns]
        for number, (old, new) in enumerate(zip(before, after, strict=True)):
            assert np.mean(np.any(old != new, axis=-1)) > 0.05, f"view {number + 1} did not turn"
        assert np.array_equal(after[1], after[2]), "min_size is 0: the last two show the same blocks"

    qtbot.waitUntil(all_three_turned)
    qtbot.mouseClick(comparison.view_bar.views["plan"], Qt.MouseButton.LeftButton)

    def all_three_in_plan() -> None:
        plan = [c.view.plotter.camera.position for c in columns]
        assert plan[0] == plan[2] != positions[0]
        assert np.array_equal(
            np.asarray(columns[1].view.plotter.image), np.asarray(columns[2].view.plotter.image)
        )

    qtbot.waitUntil(all_three_in_plan)


def test_closing_the_comparison_stops_its_threads_and_releases_its_views(open_window, qtbot):
    from pyvista.plotting.plotter import _ALL_PLOTTERS

    window = open_window("classroom-3d")
    plotters = set(_ALL_PLOTTERS)
    first = _compare(qtbot, window)
    assert len(set(_ALL_PLOTTERS) - plotters) == 3
    second = _compare(qtbot, window)  # opening it again replaces it
    assert second is not first and window.comparison is second
    assert len(set(_ALL_PLOTTERS) - plotters) == 3
    second.close()
    assert window.comparison is None and set(_ALL_PLOTTERS) <= plotters
    _compare(qtbot, window)  # left open: closing the window closes it (the fixture checks)
