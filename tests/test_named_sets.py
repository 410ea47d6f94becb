"""Sets a student can follow: the explicit joints that share a ``set`` (the classroom cube's
"bedding", "J1", "J2") are listed as sets, turned as one, told apart from the joints of the same
name, and their poles can be dragged on the stereonet."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from test_window import _edit_cell

from rockslice_gui.core.editing.document import ProjectDocument
from rockslice_gui.core.editing.named_sets import named_sets, set_words
from rockslice_gui.ui.stereonet.panel import drag_hint

from helpers import SAMPLES, drag_pole, wait_for_result


def _cells(model, column: str) -> list[str]:
    return [model.data(model.index(row, model.column(column))) for row in range(model.rowCount())]


def test_the_classroom_cube_s_sets_of_explicit_joints():
    project = ProjectDocument.open(SAMPLES / "classroom-3d.rockslice.json").project
    assert [(s.name, s.joints) for s in named_sets(project)] == [
        ("bedding", (0, 1, 6)),
        ("J1", (2, 3)),
        ("J2", (4, 5)),
    ]
    assert set_words("J1", ["J1", "J2"]) == "set J1" and set_words("bedding", ["J1"]) == "bedding"


def test_the_joint_sets_panel_lists_the_sets_the_joints_table_names(open_window):
    window = open_window("classroom-3d")
    panel, joints = window.sets_panel, window.joints_panel.model
    assert panel.named_table.isVisible() and not panel.table.isVisible()  # no generated sets
    named = panel.named_model
    assert _cells(named, "name") == ["bedding", "set J1", "set J2"]  # set J1 is not joint J1
    assert _cells(named, "joints") == ["J1, J2, J7", "J3, J4", "J5, J6"]
    assert _cells(named, "dip") == ["0°", "90°", "90°"]
    assert _cells(joints, "set") == ["bedding", "bedding", "set J1", "set J1", "set J2", "set J2", "bedding"]
    # a set's colour is the colour of its joints' poles on the stereonet, in both tables
    content = window.stereonet.net.content()
    for row, named_set in enumerate(named.sets()):
        colour = named.data(named.index(row, 0), Qt.ItemDataRole.DecorationRole).name()
        assert colour == content.joint_colours[named_set.joints[0]]
        first = joints.index(named_set.joints[0], joints.column("name"))
        assert joints.data(first, Qt.ItemDataRole.DecorationRole).name() == colour


def test_a_new_dip_for_a_set_turns_all_its_joints_and_undoes_in_one_step(open_window, qtbot):
    window = open_window("classroom-3d")
    session, table = window.session, window.sets_panel.named_table
    _edit_cell(qtbot, table, 0, window.sets_panel.named_model.column("dip"), "20")
    dips = [joint.orientation["dip"] for joint in session.project.joints]
    assert dips == [20, 20, 90, 90, 90, 90, 20]  # bedding: joints 1, 2 and 7
    assert window.undo_action.text() == "Undo change orientation of set bedding"
    wait_for_result(qtbot, window)
    window.undo_action.trigger()
    assert [joint.orientation["dip"] for joint in session.project.joints] == [0, 0, 90, 90, 90, 90, 0]


def test_dragging_an_explicit_joint_s_pole_turns_that_joint_in_one_undo_step(open_window, qtbot):
    window = open_window("classroom-3d")
    session, panel = window.session, window.stereonet
    assert panel.hint.text() == "Drag a joint's pole to change its orientation."
    before = [dict(joint.orientation) for joint in session.project.joints]
    drag_pole(qtbot, panel.net, (90.0, 90.0), (60.0, 120.0), moves=6, pause=30)  # J5 and J6 share it
    wait_for_result(qtbot, window)
    after = [joint.orientation for joint in session.project.joints]
    moved = [i for i in range(len(after)) if after[i] != before[i]]
    assert moved in ([4], [5])  # the one pole under the cursor, not its set
    assert after[moved[0]] == pytest.approx({"dip": 60.0, "dip_direction": 120.0}, abs=1.0)  # to the pixel
    assert window.undo_action.text() == f"Undo drag pole of joint {moved[0] + 1}"
    window.undo_action.trigger()
    assert session.project.joints[moved[0]].orientation == {"dip": 90, "dip_direction": 90}


@pytest.mark.parametrize(
    ("sample", "hint"),
    [
        ("classroom-3d", "Drag a joint's pole to change its orientation."),
        ("classroom-2d", "Drag a joint's dot to change its orientation."),
        ("hudson-limestone-3d", "Drag a set's large marker to change its orientation."),
    ],
)
def test_the_line_under_the_net_says_what_can_be_dragged(sample, hint):
    project = ProjectDocument.open(SAMPLES / f"{sample}.rockslice.json").project
    assert drag_hint(project) == hint
