"""The joint tables (issue 15): a refused value keeps its editor open with the reason beside the
cell in the table's own words, a good edit clears old messages, and the generated joints are
loaded as the view scrolls, so a mode switch never measures a thousand rows."""

from __future__ import annotations

from PySide6.QtCore import Qt
from shiboken6 import isValid

from rockslice_gui.ui.editors.joint_table import CHUNK, JointTableModel

from helpers import wait_for_result
from lecture_steps import open_cell_editor


def _closed(editor) -> bool:
    return not isValid(editor) or not editor.isVisible()


def _type(qtbot, editor, text: str) -> None:
    editor.selectAll()
    qtbot.keyClicks(editor, text)
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.wait(20)


def test_a_refused_value_keeps_the_editor_open_with_the_reason_beside_the_cell(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    session, panel = window.session, window.sets_panel
    table, model = panel.table, panel.model
    message = table.itemDelegate().message
    dip = model.column("dip")
    editor, cell = open_cell_editor(qtbot, table, 1, dip)
    for typed, reason in (("abc", '"abc" must be a number'), ("95", "95 is not in [0, 90]")):
        _type(qtbot, editor, typed)
        assert editor.isVisible(), f"{typed!r}: the editor closed on a refused value"
        assert message.isVisible() and message.text() == f"Row 2, Dip: {reason}"
        beside = message.geometry()
        assert beside.left() > cell.right() or beside.top() > cell.bottom()  # beside, not over it
        assert window.statusBar().currentMessage() == f"Not changed: Row 2, Dip: {reason}"
        assert "joint_sets" not in window.statusBar().currentMessage()
        assert not session.document.modified
    _type(qtbot, editor, "80")
    qtbot.waitUntil(lambda: _closed(editor))
    assert session.project.joint_sets[1].orientation["dip"] == 80
    assert not message.isVisible() and model.refusal == ""
    assert window.statusBar().currentMessage() == ""  # the old refusal is gone


def test_a_good_edit_elsewhere_clears_an_old_refusal(open_window, qtbot):
    window = open_window("hudson-limestone-3d")
    table, model = window.sets_panel.table, window.sets_panel.model
    editor, _ = open_cell_editor(qtbot, table, 0, model.column("kappa"))
    _type(qtbot, editor, "-3")
    assert window.statusBar().currentMessage() == "Not changed: Row 1, Fisher κ: -3 must be > 0"
    qtbot.keyClick(editor, Qt.Key.Key_Escape)
    qtbot.waitUntil(lambda: _closed(editor))
    editor, _ = open_cell_editor(qtbot, table, 0, model.column("friction"))
    _type(qtbot, editor, "33")
    qtbot.waitUntil(lambda: _closed(editor))
    assert window.session.project.joint_sets[0].friction == 33
    assert window.statusBar().currentMessage() == ""


def test_a_mode_switch_on_table_3_measures_a_few_rows_not_a_thousand(open_window, qtbot, monkeypatch):
    window = open_window("table3-box", wait=False)
    wait_for_result(qtbot, window, timeout=120000)
    model, table = window.joints_panel.model, window.joints_panel.table
    total = len(window.session.project.joints)
    assert total > 1000 and model.rowCount() == window.session.project.explicit_count + CHUNK
    calls = [0]

    def counted(index, role=Qt.ItemDataRole.DisplayRole):
        calls[0] += 1
        return JointTableModel.data(model, index, role)

    monkeypatch.setattr(model, "data", counted)  # Qt's calls of the model's data() are counted
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow)
    for key in (Qt.Key.Key_2, Qt.Key.Key_3):
        qtbot.keyClick(window, key, Qt.KeyboardModifier.ControlModifier)
        wait_for_result(qtbot, window, timeout=120000)
        qtbot.wait(300)  # the table's coalesced repaint
    assert window.session.project.settings.mode == "min-size"
    assert 0 < calls[0] < 20000, f"{calls[0]} reads of the joints table for two mode switches"
    while model.canFetchMore():  # scrolled to the end, every joint is there
        table.scrollToBottom()
        qtbot.wait(10)
    assert model.rowCount() == total
    generated = window.session.project.generated_joints
    last = model.index(total - 1, model.column("name"))
    assert model.data(last) == f"C-{sum(j.joint_set == 2 for j in generated)}"
