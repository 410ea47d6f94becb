"""The step player, driven as in class: buttons, keys, the timeline, playing, the animation."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from test_window import _view_image

from rockslice_gui.core.editing import edits
from rockslice_gui.core.editing.replay import StepStory

from helpers import wait_for_result


def _shown(window):
    view = window.block_view if window.views.currentWidget() is window.block_view else window.section_view
    return view.frame


def test_stepping_forward_and_back_shows_the_blocks_the_step_log_says(open_window, qtbot):
    window = open_window("classroom-2d")
    player, session, bar = window.player, window.session, window.step_bar
    player.set_animate(False)
    result = session.result
    qtbot.mouseClick(bar.first, Qt.MouseButton.LeftButton)
    assert session.step == 0 and _shown(window).moment.ids.tolist() == [0]
    for step in range(1, result.last_step + 1):
        qtbot.mouseClick(bar.forward, Qt.MouseButton.LeftButton)
        assert session.step == step
        assert _shown(window).moment.ids.tolist() == [b.id for b in result.alive_after(step)]
        assert bar.caption.text() == StepStory.of(result, step).caption(
            bar._names, session.project.set_labels
        )
    assert not bar.forward.isEnabled()
    for step in range(result.last_step - 1, -1, -1):
        qtbot.mouseClick(bar.back, Qt.MouseButton.LeftButton)
        assert _shown(window).moment.ids.tolist() == [b.id for b in result.alive_after(step)]
    assert session.step == 0 and not bar.back.isEnabled()


def test_keys_and_a_presenters_clicker_step_too(open_window, qtbot):
    window = open_window("classroom-2d")
    window.player.set_animate(False)
    view, session = window.section_view, window.session
    qtbot.mouseClick(window.step_bar.first, Qt.MouseButton.LeftButton)
    window.activateWindow()  # shortcuts fire in the active window
    qtbot.waitUntil(window.isActiveWindow)
    view.setFocus()
    qtbot.keyClick(view, Qt.Key.Key_Right)
    qtbot.keyClick(view, Qt.Key.Key_Right)
    assert session.step == 2
    qtbot.keyClick(view, Qt.Key.Key_Left)
    assert session.step == 1
    qtbot.keyClick(view, Qt.Key.Key_End)
    assert session.step == session.result.last_step
    qtbot.keyClick(view, Qt.Key.Key_Home)
    assert session.step == 0
    table = window.sets_panel.table  # Page Down works wherever the focus is
    table.setFocus()
    qtbot.keyClick(table, Qt.Key.Key_PageDown)
    assert session.step == 1


def test_play_reaches_the_last_step_and_stops(open_window, qtbot):
    window = open_window("classroom-3d")
    player, session = window.player, window.session
    player.set_animate(False)
    window.step_bar.speed.setCurrentIndex(window.step_bar.speed.count() - 1)  # 8 steps a second
    player.first()
    qtbot.mouseClick(window.step_bar.play, Qt.MouseButton.LeftButton)
    assert player.playing
    qtbot.waitUntil(lambda: not player.playing, timeout=10000)
    assert session.step == session.result.last_step


def test_an_animation_ends_on_the_steps_picture_and_back_restores_the_one_before(open_window, qtbot):
    for sample in ("classroom-2d", "classroom-3d"):
        window = open_window(sample)
        player = window.player
        window.step_bar.speed.setCurrentIndex(0)  # the longest animation, so a busy machine sees its middle
        cut = next(k for k in range(1, 6) if StepStory.of(window.session.result, k).cuts)
        player.set_animate(False)
        player.go_to(cut - 1)
        before = _view_image(window)
        player.set_animate(True)
        player.forward()
        assert player.transition is not None
        qtbot.waitUntil(lambda p=player: p.transition is not None and p.transition.phase > 0.3, timeout=5000)
        assert _shown(window).offsets, "the cut's children move apart during the animation"
        middle = _view_image(window)
        qtbot.waitUntil(lambda p=player: p.transition is None, timeout=5000)
        frame = _shown(window)
        assert not frame.offsets and not frame.ghosts and frame.moment.step == cut
        after = _view_image(window)
        assert np.mean(np.any(middle != after, axis=-1)) > 0.001
        player.back()
        qtbot.waitUntil(lambda p=player: p.transition is None, timeout=5000)
        assert window.session.step == cut - 1
        assert np.array_equal(_view_image(window), before), f"{sample}: back did not restore the picture"


def test_a_new_step_request_finishes_the_animation_under_way(open_window, qtbot):
    window = open_window("classroom-2d")
    player = window.player
    player.go_to(0)
    player.forward()
    assert player.transition is not None
    player.forward()  # at once: the first transition ends, the second starts
    assert window.session.step == 2 and player.transition.start == 1
    qtbot.waitUntil(lambda: player.transition is None, timeout=5000)


def test_a_refused_cut_snaps_back_and_says_why(open_window, qtbot):
    window = open_window("classroom-3d")
    session, player = window.session, window.player
    session.edit(edits.set_setting(session.document, "mode", "min-size"))
    session.edit(edits.set_setting(session.document, "min_size", 1.8))
    wait_for_result(qtbot, window)
    player.first()
    assert player.jump("refusal")
    story = StepStory.of(session.result, session.step)
    assert story.refusals and "refused 2 (minimum size)" in window.step_bar.caption.text()
    assert "smaller than the minimum size (Eq. 18)" in window.step_bar.explanation.text()
    frame = _shown(window)
    assert {b for b, role in frame.roles.items() if role == "refused"} == set(story.refused_blocks)
    player.go_to(session.step - 1)
    player.forward()
    qtbot.waitUntil(lambda: bool(_shown(window).ghosts), timeout=5000)
    assert _shown(window).reason.startswith("child inscribed diameters")
    qtbot.waitUntil(lambda: player.transition is None, timeout=5000)
    assert not _shown(window).ghosts


def test_the_timeline_marks_refusals_and_follows_a_drag(open_window, qtbot):
    window = open_window("kim-2d")
    session, timeline = window.session, window.step_bar.timeline
    session.edit(edits.set_setting(session.document, "mode", "min-size"))
    wait_for_result(qtbot, window)
    refused = [
        k for k in range(1, session.result.joint_steps + 1) if StepStory.of(session.result, k).refusals
    ]
    assert timeline.refused == refused and refused
    assert timeline.maximum() == session.result.last_step
    timeline.setFocus()
    timeline.setValue(refused[0])
    assert session.step == refused[0]
    window.player.set_animate(False)
    for _ in range(5):
        qtbot.keyClick(timeline, Qt.Key.Key_PageUp)  # the slider's own page step, dragging it back
    assert session.step == timeline.value()


def test_the_lp_inspector_shows_the_lp_the_slicer_solved_for_the_picked_block(open_window, qtbot):
    from rockslice_gui.core.slicing.subdivision import joint_lp

    window = open_window("classroom-2d")
    session, inspector = window.session, window.inspector
    window.player.set_animate(False)
    result = session.result
    step = next(k for k in range(1, result.joint_steps + 1) if StepStory.of(result, k).cuts)
    story = StepStory.of(result, step)
    window.player.go_to(step)
    child = story.cuts[0].children[0]
    session.select(block=child)
    decision = inspector.decision
    parent = story.cuts[0].parent
    assert decision.verdict == "cut" and decision.block == parent
    record = next(s for s in result.steps[step - 1].solves if s.block == parent)
    assert decision.solve == record and decision.solve.s < 0
    model = joint_lp(result.blocks[parent].faces, story.joint, result.settings)
    assert np.array_equal(decision.model.normals, model.normals)
    assert np.array_equal(decision.model.offsets, model.offsets)
    text = inspector.text.toPlainText()
    assert f"s = {record.s:+.3g} < 0 → the joint cuts block {parent} into" in text
    assert text.count("− s ≤") == len(model.offsets)  # one printed row per row of the LP
    drawn = window.section_view.picked  # the picked child's marks: its parent's LP witness point
    assert drawn is not None and np.allclose(drawn.witness, record.point)


def test_a_culled_block_says_which_bounding_volume_ruled_it_out(open_window, qtbot):
    window = open_window("classroom-3d")
    session = window.session
    window.player.set_animate(False)
    result = session.result
    step = next(k for k in range(1, result.joint_steps + 1) if StepStory.of(result, k).culled)
    window.player.go_to(step)
    culled = next(b for b in result.alive_after(step - 1) if b.id not in StepStory.of(result, step).tested)
    session.select(block=culled.id)
    assert window.inspector.decision.verdict == "culled"
    assert "no LP was solved" in window.inspector.text.toPlainText()


def test_the_dashed_faces_of_a_block_are_the_faces_eq_8_calls_redundant(open_window, qtbot):
    from rockslice_gui.core.lp.highs import LPSolver

    for sample in ("classroom-2d", "hudson-limestone-3d"):
        window = open_window(sample)
        session = window.session
        view = window.block_view if window.views.currentWidget() is window.block_view else window.section_view
        result = session.result
        solver = LPSolver(result.tolerances)
        window.player.set_animate(False)
        checked = 0
        for step in (result.joint_steps // 2, result.joint_steps):
            window.player.go_to(step)
            for block in result.alive_after(step)[:8]:
                session.select(block=block.id)
                dashed = view.dashed_faces()
                expected = solver.redundant_faces(block.faces, block.measures)  # Eq. 8 by LP, anew
                assert [face for b, face in dashed if b == block.id] == list(np.flatnonzero(expected))
                assert (
                    view.picked_marks.summary == f"{len(block.faces)} faces, {int(expected.sum())} redundant"
                )
                checked += int(expected.sum())
        assert checked > 0, f"{sample}: no redundant face to check"
        window.options.set(redundant_faces="all")
        assert {b for b, _ in view.dashed_faces()} <= {b.id for b in result.alive_after(session.step)}
        window.options.set(redundant_faces="off")
        assert view.dashed_faces() == []


def test_presentation_mode_shows_the_view_and_the_step_bar_large_then_gives_the_window_back(
    open_window, qtbot
):
    window = open_window("classroom-2d")
    docks = [d for d in (window.sets_dock, window.joints_dock, window.stereonet_dock, window.block_dock)]
    caption_size = window.step_bar.caption.font().pointSizeF()
    before = _view_image(window)
    window.presentation_action.trigger()  # F11
    qtbot.waitUntil(lambda: window.isFullScreen())
    assert not any(d.isVisible() for d in docks) and not window.menuBar().isVisible()
    assert window.step_bar.isVisible() and window.step_bar.caption.isVisible()
    assert window.step_bar.caption.font().pointSizeF() > 1.5 * caption_size
    assert window.options.line_scale == 2.0
    thick = _view_image(window)
    assert thick.shape != before.shape or np.mean(np.any(thick != before, axis=-1)) > 0.01
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow)
    window.player.set_animate(False)
    step = window.session.step
    window.player.first()
    qtbot.keyClick(window.section_view, Qt.Key.Key_PageDown)  # the clicker still steps
    assert window.session.step == 1 != step
    window.cancel_action.trigger()  # Esc leaves it
    qtbot.waitUntil(lambda: not window.isFullScreen())
    assert all(d.isVisible() for d in docks) and window.menuBar().isVisible()
    assert window.options.line_scale == 1.0 and window.step_bar.caption.font().pointSizeF() == caption_size
