"""The README's "Ten minutes in class", step by step exactly as written, and its "Compare modes"
paragraph: the menu paths, the keys and the clicks on the blocks it names, and after each what
the README promises the class sees. If the README changes, this changes with it; if the program
changes, this catches it."""

from __future__ import annotations

import re

import numpy as np
from PySide6.QtCore import Qt

from rockslice_gui.core.editing.replay import StepStory
from rockslice_gui.core.files.project import load_project, run_project

from helpers import SAMPLES, wait_for_result
from lecture_steps import activate as _activate
from lecture_steps import click_mode
from lecture_steps import click_section as _click
from lecture_steps import menu_action as _menu_action
from lecture_steps import open_sample as _sample
from lecture_steps import press as _key


def _inspector(window) -> str:
    window.inspector_dock.raise_()  # "open the LP inspector": its tab beside Block
    return window.inspector.text.toPlainText()


def _blocks(window) -> str:
    return window.status.labels["blocks"].text()


def test_ten_minutes_in_class(open_window, qtbot):
    window = open_window("classroom-3d")  # the window as it opens, on the default sample
    window.player.set_animate(False)
    session, bar, view = window.session, window.step_bar, window.section_view

    # 1. A block is its faces. File ▸ Samples ▸ Classroom section (2-D). Home, Right.
    _sample(qtbot, window, "Classroom section (2-D)")
    _key(qtbot, window, Qt.Key.Key_Home)
    assert session.step == 0 and bar.caption.text() == "Step 0 / 7 — the domain: one block, 4 faces"
    _key(qtbot, window, Qt.Key.Key_Right)
    assert session.step == 1 and "joint J1" in bar.caption.text() and "cut 1" in bar.caption.text()
    assert "(Eq. 7" in bar.explanation.text()
    _click(qtbot, window, 5.0, 1.0)  # the lower block
    text = _inspector(window)
    assert window.inspector_dock.isVisible()
    assert "minimise s over (x, y, s)" in text
    assert text.count("− s ≤") == 4 and "the joint's plane" in text  # one row per face, the plane row
    assert "s = -2 < 0 → the joint cuts block 0 into 1 and 2" in text
    assert view.picked.witness is not None  # the witness point is marked

    # 2. Culling. View ▸ Bounding spheres. Right to steps 2-4; the faded blocks; step 5.
    _menu_action(window, "View", "Bounding spheres (Fig. 18)").trigger()
    assert window.options.show_spheres
    _key(qtbot, window, Qt.Key.Key_Right)
    _click(qtbot, window, 5.0, 1.0)  # step 2: the faded lower slab
    assert view.frame.roles[session.selection.block] == "culled"
    assert "Culled: its bounding box lies 2 m to one side of the joint's plane" in _inspector(window)
    assert view.culled_volumes()[session.selection.block] == "box"  # drawn hatched
    _key(qtbot, window, Qt.Key.Key_Right)
    _key(qtbot, window, Qt.Key.Key_Right)
    assert session.step == 4
    _click(qtbot, window, 1.5, 3.0)  # a faded block of the left column
    assert view.frame.roles[session.selection.block] == "culled"
    assert "Culled: its bounding sphere lies 3.7 m clear of the joint's plane (Fig. 18b)" in _inspector(
        window
    )
    assert view.culled_volumes()[session.selection.block] == "sphere"
    _key(qtbot, window, Qt.Key.Key_Right)
    assert "joint J5 (angle 45)" in bar.caption.text() and "tested 5 blocks" in bar.caption.text()
    assert len(StepStory.of(session.result, 5).candidates * [0]) == 9  # of the 9 blocks

    # 3. Non-persistent joints, Eq. 16. Step 6: the 1.5 m trace J6; pick the block it cut.
    _key(qtbot, window, Qt.Key.Key_Right)
    assert session.step == 6 and "joint J6" in bar.caption.text() and "Eq. 16" in bar.explanation.text()
    _click(qtbot, window, 2.25, 5.0)
    text = _inspector(window)
    assert "end 1 of the joint's trace" in text and "end 2 of the joint's trace" in text  # two more rows
    assert text.count("− s ≤") == len(session.result.blocks[10].faces) + 2
    assert "the joint cuts block 10 into" in text  # the trace still cuts the whole block
    assert _blocks(window) == "15 blocks"
    click_mode(qtbot, window, "persistent")
    wait_for_result(qtbot, window)
    assert _blocks(window) == "17 blocks" and session.step == 6
    assert StepStory.of(session.result, 6).persistent  # the same joint is a full line
    _key(qtbot, window, Qt.Key.Key_2, Qt.KeyboardModifier.ControlModifier)
    wait_for_result(qtbot, window)
    assert _blocks(window) == "15 blocks" and session.project.settings.mode == "non-persistent"

    # 4. Redundant faces, Eq. 8. End, the block in the middle of the left column.
    _key(qtbot, window, Qt.Key.Key_End)
    _click(qtbot, window, 1.5, 3.0)
    assert view.picked_marks.summary == "7 faces, 3 redundant"
    picked = session.selection.block
    dashed = [face for block, face in view.dashed_faces() if block == picked]
    view.grab()  # painted: each dashed face named by its joint
    assert len(dashed) == 3 and all(f"face {face}" in view.label_boxes for face in dashed)
    faces, corners = session.result.blocks[picked].faces, session.shapes.geometry(picked).vertices
    assert max(dashed) < len(faces) - 1  # inherited: the block's own cut made its last face
    for face in dashed:  # and no longer touching it (Fig. 9)
        assert np.all(corners @ faces.normals[face] < faces.offsets[face] - 1e-6)
    _menu_action(window, "View", "Redundant faces (Eq. 8), dashed", "Of every block").trigger()
    assert len({block for block, _ in view.dashed_faces()}) > 1

    # 5. Minimum size, Eq. 18. Kim; Minimum size (Ctrl+3; 0.4 m); Jump; Back, Forward.
    _sample(qtbot, window, "Non-persistent joints in a section")
    window.player.set_animate(True)
    click_mode(qtbot, window, "min-size")
    wait_for_result(qtbot, window)
    assert session.project.settings.min_size == 0.4
    menu = bar.jumps.menu()
    next(a for a in menu.actions() if a.text() == "Next step that refuses a cut").trigger()
    refusal = session.step
    assert StepStory.of(session.result, refusal).refusals
    reason = "child inscribed diameters 0.2382 and 0.7196; min_size is 0.4"
    qtbot.mouseClick(bar.back, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: window.player.transition is None, timeout=5000)
    qtbot.mouseClick(bar.forward, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: bool(view.frame.ghosts), timeout=5000)  # the would-be halves part...
    qtbot.waitUntil(lambda: window.player.transition is None, timeout=5000)
    assert not view.frame.ghosts  # ...and snap back
    assert view.frame.reason.startswith(reason)  # "Refused: ..." on screen at rest
    _menu_action(window, "View", "Inscribed and bounding spheres of the picked block (Fig. 17)").trigger()
    refused = StepStory.of(session.result, refusal).refusals[0].block
    session.select(block=refused)
    assert sorted(round(2 * r, 4) for _, r in view.picked_marks.would_be) == [0.2382, 0.7196]
    _key(qtbot, window, Qt.Key.Key_F11)
    qtbot.waitUntil(window.isFullScreen)
    _key(qtbot, window, Qt.Key.Key_F11)
    qtbot.waitUntil(lambda: not window.isFullScreen())


def test_compare_modes(open_window, qtbot):
    window = open_window("kim-2d")
    _activate(qtbot, window)
    qtbot.keyClick(
        window, Qt.Key.Key_M, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier
    )
    comparison = window.comparison
    assert comparison is not None and _menu_action(window, "View", "Compare modes…") is window.compare_action
    qtbot.waitUntil(lambda: comparison.step_bar is not None, timeout=60000)
    project = load_project(SAMPLES / "kim-2d.rockslice.json")
    for column, mode in zip(comparison.columns, ("persistent", "non-persistent", "min-size"), strict=True):
        count = len(run_project(project, {"mode": mode}).final_blocks())  # `rockslice slice --mode M`
        assert re.search(rf"\b{count:,} blocks\b", column.title.text())
    assert window.session.project.settings == project.settings  # the project itself is untouched
    leader = comparison.leader
    leader.player.set_animate(False)
    leader.player.go_to(10)  # one step bar steps the three together: step 10 is the same joint
    stories = [StepStory.of(c.session.result, 10) for c in comparison.columns]
    assert [c.session.step for c in comparison.columns] == [10, 10, 10]
    assert len({s.joint.index for s in stories}) == 1
    assert [len(s.cuts) for s in stories[:2]] == [3, 1]  # cut three blocks, one,
    assert stories[2].refusals and not stories[2].cuts  # or have its cut refused
    assert np.all([c.view.frame.moment.step == 10 for c in comparison.columns])
