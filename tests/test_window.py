"""The window, driven as a lecturer drives it: tables edited in place, modes switched, files opened
and saved, a long slice cancelled — and then what the model, the status bar and the picture show."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest
from PySide6.QtCore import QPointF, Qt, QTimer
from PySide6.QtWidgets import QAbstractSpinBox, QMessageBox

from rockslice_gui.core.editing import edits
from rockslice_gui.core.files.project import load_project, parse_project, run_project
from rockslice_gui.core.validation.limits import MAX_POLYGON_SIDES
from rockslice_gui.ui.editors.fields import ExtentEditor, ShapeEditor

from helpers import SAMPLES, edited, wait_for_result
from lecture_steps import edit_cell as _edit_cell


def _blocks_label(window) -> str:
    return window.status.labels["blocks"].text()


def _image(widget) -> np.ndarray:
    """The widget as drawn, an (h, w, 3) array (copied: the QImage's buffer dies with it)."""
    image = widget.grab().toImage()
    image = image.convertToFormat(image.Format.Format_RGB888)
    rows = np.frombuffer(bytes(image.constBits()), dtype=np.uint8)
    rows = rows.reshape(image.height(), image.bytesPerLine())
    return rows[:, : image.width() * 3].reshape(image.height(), image.width(), 3).copy()


def _view_image(window) -> np.ndarray:
    if window.block_view is not None and window.views.currentWidget() is window.block_view:
        window.block_view.flush()
        window.block_view.plotter.render()
        return np.asarray(window.block_view.plotter.screenshot(None, return_img=True))
    return _image(window.section_view)


def test_the_joint_set_models_pass_qt_s_model_tester(open_window, qtmodeltester):
    window = open_window("hudson-limestone-3d")
    qtmodeltester.check(window.sets_panel.model, force_py=True)
    qtmodeltester.check(window.joints_panel.model, force_py=True)


def test_editing_a_dip_in_the_table_changes_the_project_and_the_blocks(open_window, qtbot):
    window = open_window("classroom-3d")
    session = window.session
    session.edit(edits.add_joint_set(session.document))  # persistent set, dip 60
    wait_for_result(qtbot, window)
    before = len(session.result.final_blocks())
    model = window.sets_panel.model
    _edit_cell(qtbot, window.sets_panel.table, 0, model.column("dip"), "0")
    assert session.project.joint_sets[0].orientation["dip"] == 0
    net = window.stereonet.net.content()
    assert net.sets[0].orientation[0] == 0  # the mean pole moved to the centre of the net
    assert np.all(net.joint_orientations[net.joint_sets == 0, 0] == 0)
    wait_for_result(qtbot, window)
    after = len(session.result.final_blocks())
    fresh = len(run_project(session.project).final_blocks())
    assert after == fresh != before
    assert _blocks_label(window) == f"{after} blocks"
    assert window.undo_action.text() == "Undo change dip of set A"


def test_a_value_the_file_would_refuse_is_refused_with_the_loaders_reason(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    session = window.session
    tree = json.loads(json.dumps(session.document.tree))
    model = window.sets_panel.model
    heard: list[str] = []
    session.edit_refused.connect(heard.append)
    table = window.sets_panel.table
    centre = table.visualRect(model.index(1, model.column("dip"))).center()
    qtbot.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, pos=centre)
    qtbot.mouseDClick(table.viewport(), Qt.MouseButton.LeftButton, pos=centre)
    editor = next(w for w in table.viewport().findChildren(QAbstractSpinBox) if w.isVisible())
    editor.selectAll()
    qtbot.keyClicks(editor, "95")
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    with pytest.raises(Exception) as loader:
        parse_project(edited(tree, ("joint_sets", 1, "dip"), 95), session.document.source)
    assert str(loader.value) == "hudson-limestone-3d.rockslice.json: joint_sets[1].dip: 95 is not in [0, 90]"
    assert heard == ["Row 2, Dip: 95 is not in [0, 90]"]  # the loader's reason, in the table's words
    assert session.document.tree == tree and not session.document.modified
    assert window.statusBar().currentMessage() == f"Not changed: {heard[0]}"
    assert model.data(model.index(1, model.column("dip"))) == "86°"
    assert editor.isVisible()  # still open, to be corrected


def test_the_polygon_editors_reach_the_files_limit_of_sides_and_no_further(qtbot):
    for editor in (ShapeEditor(), ExtentEditor(3)):
        qtbot.addWidget(editor)
        editor.set_value({"shape": "polygon", "sides": MAX_POLYGON_SIDES, "radius": 2.0})
        assert editor.value()["sides"] == MAX_POLYGON_SIDES
        editor.sides.setFocus()
        qtbot.keyClick(editor.sides, Qt.Key.Key_Up)
        assert editor.value()["sides"] == MAX_POLYGON_SIDES


def test_modes_toggle_from_the_toolbar_and_the_block_count_follows(open_window, qtbot):
    window = open_window("kim-2d")
    counts = {}
    for mode in ("persistent", "non-persistent", "min-size"):
        window.mode_bar.mode_actions[mode].trigger()
        wait_for_result(qtbot, window)
        counts[mode] = len(window.session.result.final_blocks())
        assert window.session.project.settings.mode == mode
        assert _blocks_label(window) == f"{counts[mode]} blocks"
    cli = {
        m: len(run_project(load_project(SAMPLES / "kim-2d.rockslice.json"), {"mode": m}).final_blocks())
        for m in counts
    }
    assert counts == cli
    assert counts["persistent"] >= counts["non-persistent"] >= counts["min-size"]
    assert counts["persistent"] > counts["min-size"]
    assert window.mode_bar.min_size.isEnabled()


def test_the_picture_differs_between_modes_in_2d_and_3d(open_window, qtbot):
    for sample in ("classroom-2d", "classroom-3d"):
        window = open_window(sample)
        first = _view_image(window)
        window.mode_bar.mode_actions["persistent"].trigger()
        wait_for_result(qtbot, window)
        second = _view_image(window)
        assert first.shape == second.shape
        changed = np.mean(np.any(first != second, axis=-1))
        assert changed > 0.01, f"{sample}: only {changed:.2%} of the pixels changed"
        window.session.undo()
        wait_for_result(qtbot, window)
        assert np.array_equal(_view_image(window), first), f"{sample}: undo did not restore the picture"


def test_open_edit_save_reopen_round_trip(open_window, qtbot, tmp_path):
    path = tmp_path / "hudson.rockslice.json"
    path.write_text((SAMPLES / "hudson-limestone-3d.rockslice.json").read_text())
    window = open_window(path)
    session = window.session
    session.edit(edits.set_set_field(session.document, 0, "kappa", 90))
    assert window.isWindowModified() and window.windowTitle() == "hudson.rockslice.json[*] — rockslice"
    assert window.files.save_project()
    assert not window.isWindowModified()
    reopened = load_project(path)
    assert reopened.joint_sets[0].kappa == 90
    assert json.loads(path.read_text()) == session.document.tree


def test_unsaved_changes_are_not_lost_without_asking(open_window, qtbot, monkeypatch):
    window = open_window("classroom-2d")
    session = window.session
    session.edit(edits.set_joint_field(session.document, 0, "angle", 20))
    asked: list[str] = []

    def answer(reply):
        def question(parent, title, text, *rest):
            asked.append(text)
            return reply

        return question

    monkeypatch.setattr(QMessageBox, "question", answer(QMessageBox.StandardButton.Cancel))
    window.files.new(3)
    assert asked == ["Save the changes to classroom-2d.rockslice.json?"]
    assert session.project.dimension == 2 and session.document.modified
    window.close()
    assert window.isVisible() and len(asked) == 2
    monkeypatch.setattr(QMessageBox, "question", answer(QMessageBox.StandardButton.Discard))
    window.files.new(3)
    assert session.project.dimension == 3 and not session.document.modified
    wait_for_result(qtbot, window)


def test_undo_and_redo_every_kind_of_edit(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    session = window.session
    original = json.loads(json.dumps(session.document.tree))
    document = session.document
    edits_made = [
        (lambda: edits.set_set_field(document, 2, "dip", 60), "change dip of set 3"),
        (lambda: edits.add_joint_set(document), "add set A"),
        (lambda: edits.move_joint_set(document, 1, 1), "move set 2 down"),
        (lambda: edits.remove_joint_set(document, 0), "remove set 1 (master joints)"),
        (lambda: edits.set_setting(document, "mode", "persistent"), "change mode to persistent"),
        (lambda: edits.add_joint(document), "add joint 1"),
        (lambda: edits.set_joint_field(document, 0, "dip", 10), "change dip of joint 1"),
    ]
    trees = [original]
    for make, label in edits_made:
        assert session.edit(make())
        assert window.undo_action.text() == f"Undo {label}"
        trees.append(json.loads(json.dumps(session.document.tree)))
    for tree, (_, label) in zip(reversed(trees[:-1]), reversed(edits_made), strict=True):
        window.undo_action.trigger()
        assert session.document.tree == tree
        assert window.redo_action.text() == f"Redo {label}"
    assert not window.undo_action.isEnabled() and not session.document.modified
    for tree in trees[1:]:
        window.redo_action.trigger()
        assert session.document.tree == tree
    wait_for_result(qtbot, window)
    assert len(session.result.final_blocks()) == len(run_project(session.project).final_blocks())


def test_a_long_slice_can_be_cancelled_keeping_the_old_result_and_the_window_responsive(open_window, qtbot):
    window = open_window("classroom-3d")
    session = window.session
    old = session.result
    for name, dip, direction in (("flat", 0, 0), ("north", 90, 0), ("east", 90, 90)):
        spaced = {"method": "spacing", "spacing": 0.2}  # 50 planes a set: 51**3 blocks, past max_blocks
        entry = {"name": name, "dip": dip, "dip_direction": direction, "placement": spaced}
        session.edit(edits.add_joint_set(session.document, entry))
    session.edit(edits.set_setting(session.document, "mode", "persistent"))
    qtbot.waitUntil(lambda: session.last_progress is not None, timeout=30000)
    ticks: list[float] = []  # while the slice runs, a 20 ms timer must keep firing
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(time.monotonic()))
    timer.start(20)
    qtbot.waitUntil(lambda: session.last_progress.blocks >= 20000, timeout=30000)
    assert session.busy and window.status.cancel.isEnabled()
    assert window.status.progress.text.startswith("joint ")
    qtbot.mouseClick(window.status.cancel, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: not session.busy, timeout=10000)  # how soon: benchmarks/window_benchmark.py
    timer.stop()
    assert session.result is old and len(session.result.final_blocks()) == 21
    assert not window.status.cancel.isEnabled() and window.status.progress.text == ""
    assert session.stale and "Slicing cancelled" in window.statusBar().currentMessage()
    assert [s["name"] for s in session.document.tree["joint_sets"]] == ["flat", "north", "east"]
    assert len(ticks) >= 5, "the GUI thread's event loop stood still while the slice ran"


def test_picking_a_block_shows_its_measures(open_window, qtbot):
    window = open_window("classroom-2d")
    view = window.section_view
    result = window.session.result
    block = result.final_blocks()[0]
    centre = block.chebyshev_centre
    point = view.screen_point(float(centre[0]), float(centre[1]))
    qtbot.mouseClick(view, Qt.MouseButton.LeftButton, pos=point.toPoint())
    assert window.session.selection.block == block.id
    info = window.block_info.values
    assert info["block"].text() == str(block.id)
    assert info["inscribed radius"].text().startswith(f"{block.inscribed_radius:.4g} m")
    volume = window.session.shapes.geometry(block.id).volume
    assert info["volume"].text() == f"{volume:.4g} m²"
    assert window.block_info.faces.topLevelItemCount() == len(block.faces)


def test_the_3d_view_picks_the_block_under_the_cursor(open_window, qtbot):
    window = open_window("classroom-3d")
    view = window.block_view
    view.view_plan()
    widget = view.plotter.interactor
    centre = QPointF(widget.width() / 2, widget.height() / 2).toPoint()
    picked = view.block_at(centre)
    assert picked is not None
    block = window.session.result.blocks[picked]
    geometry = window.session.shapes.geometry(picked)
    # looking down on the centre of the cube: the block under it contains the cube's centre column
    assert geometry.vertices[:, 0].min() <= 5 <= geometry.vertices[:, 0].max()
    assert geometry.vertices[:, 1].min() <= 5 <= geometry.vertices[:, 1].max()
    assert geometry.vertices[:, 2].min() == pytest.approx(0) and block.alive_after(window.session.step)
