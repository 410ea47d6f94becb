"""The editable project document, its undoable edits and the command stack (no Qt)."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from rockslice_gui.core.editing import edits
from rockslice_gui.core.editing.commands import ABSENT, CommandStack
from rockslice_gui.core.editing.document import ProjectDocument
from rockslice_gui.core.files.project import parse_project
from rockslice_gui.core.rockmass.jointsets import PALETTE
from rockslice_gui.core.validation.errors import InputError

from helpers import SAMPLES, edited


@pytest.fixture
def hudson(tmp_path):
    path = tmp_path / "hudson.rockslice.json"
    path.write_text((SAMPLES / "hudson-limestone-3d.rockslice.json").read_text())
    document = ProjectDocument.open(path)
    return document, CommandStack(document)


def _set_joints(document: ProjectDocument, index: int) -> list:
    return [joint for joint in document.project.joints if joint.joint_set == index]


def test_an_edit_changes_the_project_and_undo_redo_walk_it_back_and_forth(hudson):
    document, stack = hudson
    original = copy.deepcopy(document.tree)
    before = [j.orientation["dip"] for j in _set_joints(document, 1)]
    stack.do(edits.set_set_field(document, 1, "dip", 70))
    assert document.project.joint_sets[1].orientation["dip"] == 70
    after = [j.orientation["dip"] for j in _set_joints(document, 1)]
    assert np.mean(after) == pytest.approx(70, abs=3) and abs(np.mean(after) - np.mean(before)) > 10
    assert document.modified and stack.undo_label == "Undo change dip of set 2"
    stack.undo()
    assert document.tree == original and not document.modified
    assert stack.redo_label == "Redo change dip of set 2" and stack.undo_label == "Undo"
    stack.redo()
    assert document.tree["joint_sets"][1]["dip"] == 70


def test_a_value_the_loader_refuses_is_refused_with_the_loaders_message(hudson):
    document, stack = hudson
    before = copy.deepcopy(document.tree)
    with pytest.raises(InputError) as refused:
        stack.do(edits.set_set_field(document, 0, "dip", 95))
    with pytest.raises(InputError) as loader:
        parse_project(edited(before, ("joint_sets", 0, "dip"), 95), document.source)
    assert (
        str(refused.value)
        == str(loader.value)
        == ("hudson.rockslice.json: joint_sets[0].dip: 95 is not in [0, 90]")
    )
    assert document.tree == before and not stack.can_undo and not document.modified


def test_a_drag_is_one_undo_step_until_sealed(hudson):
    document, stack = hudson
    start = dict(document.tree["joint_sets"][2])
    for dip in (50, 55, 61):
        stack.do(edits.set_orientation(document, 2, {"dip": dip, "dip_direction": dip * 2}, merge_key="drag"))
    assert stack.undo_label == "Undo drag pole of set 3"
    stack.seal()
    stack.do(edits.set_orientation(document, 2, {"dip": 10, "dip_direction": 20}, merge_key="drag"))
    stack.undo()
    assert document.tree["joint_sets"][2]["dip"] == 61
    stack.undo()
    assert document.tree["joint_sets"][2] == start


def test_moving_a_set_changes_the_genesis_order_but_not_its_colour(hudson):
    document, stack = hudson
    names = [s["name"] for s in document.tree["joint_sets"]]
    colours = [s.colour for s in document.project.joint_sets]
    stack.do(edits.move_joint_set(document, 1, -1))
    assert [s["name"] for s in document.tree["joint_sets"]] == [names[1], names[0], *names[2:]]
    assert [s.colour for s in document.project.joint_sets] == [colours[1], colours[0], *colours[2:]]
    assert document.project.joint_sets[0].name == names[1]
    stack.undo()
    assert [s["name"] for s in document.tree["joint_sets"]] == names
    with pytest.raises(IndexError):
        edits.move_joint_set(document, 0, -1)


def test_add_duplicate_remove_sets_keep_the_other_sets_colours(hudson):
    document, stack = hudson
    colours = [s.colour for s in document.project.joint_sets]
    stack.do(edits.duplicate_joint_set(document, 0))
    sets = document.project.joint_sets
    assert sets[1].name == f"{sets[0].name} 2" and sets[1].orientation == sets[0].orientation
    assert [s.colour for s in sets[:1] + sets[2:]] == colours and sets[1].colour not in colours[:1]
    stack.do(edits.remove_joint_set(document, 0))
    assert [s.colour for s in document.project.joint_sets][1:] == colours[1:]
    stack.do(edits.add_joint_set(document))
    added = document.project.joint_sets[-1]
    assert (
        added.name == "A" and added.placement.method == "spacing" and len(_set_joints(document, added.index))
    )
    assert stack.undo_label == "Undo add set A"


def test_renaming_a_set_keeps_the_explicit_joints_that_name_it():
    tree = {
        "format": "rockslice-project", "version": 1, "dimension": 2,
        "domain": {"min": [0, 0], "max": [10, 10]},
        "joint_sets": [{"name": "B", "angle": 10, "placement": {"method": "spacing", "spacing": 3}}],
        "joints": [{"angle": 80, "point": [5, 5], "set": "B"}, {"angle": 40, "point": [5, 5]}],
    }  # fmt: skip
    document = ProjectDocument(tree)
    stack = CommandStack(document)
    stack.do(edits.rename_joint_set(document, 0, "bedding"))
    assert [j.get("set") for j in document.tree["joints"]] == ["bedding", None]
    assert document.project.joints[0].joint_set == 0
    stack.undo()
    assert document.tree == parse_project(tree, "x").raw


def test_settings_edits_and_reset(hudson):
    document, stack = hudson
    stack.do(edits.set_setting(document, "mode", "persistent"))
    assert document.project.settings.mode == "persistent"
    assert stack.undo_label == "Undo change mode to persistent"
    stack.do(edits.set_setting(document, "min_size", ABSENT))
    assert "min_size" not in document.tree["settings"] and document.project.settings.min_size == 0
    with pytest.raises(InputError, match=r"settings\.max_aspect: 1 must be > 1"):
        stack.do(edits.set_setting(document, "max_aspect", 1))


def test_explicit_joints_add_edit_remove():
    document = ProjectDocument.new(3)
    stack = CommandStack(document)
    assert document.source == "untitled.rockslice.json" and len(document.project.joints) == 0
    stack.do(edits.add_joint(document))
    assert np.allclose(document.project.joints[0].centre, [5, 5, 5])
    stack.do(edits.set_joint_field(document, 0, ("point", 2), 2.5))
    assert document.project.joints[0].centre[2] == 2.5
    with pytest.raises(InputError, match=r"joints\[0\]\.point: \[5.0, 5.0, 12\] is outside the domain"):
        stack.do(edits.set_joint_field(document, 0, ("point", 2), 12))
    stack.do(edits.remove_joint(document, 0))
    assert document.project.joints == []
    assert stack.undo_label == "Undo remove joint 1"


def test_save_writes_atomically_clears_modified_and_reopens_equal(hudson, tmp_path):
    document, stack = hudson
    stack.do(edits.set_set_field(document, 0, "kappa", 80))
    target = tmp_path / "copy.rockslice.json"
    document.save(target)
    assert not document.modified and document.source == "copy.rockslice.json"
    assert ProjectDocument.open(target).tree == document.tree
    assert json.loads(target.read_text())["joint_sets"][0]["kappa"] == 80
    stack.undo()
    assert document.modified
    assert not list(tmp_path.glob("*.tmp"))


def test_palette_is_what_an_uncoloured_set_shows(hudson):
    document, _ = hudson
    assert [s.colour for s in document.project.joint_sets] == [
        document.tree["joint_sets"][i].get("colour", PALETTE[i]) for i in range(4)
    ]


def test_undoing_edits_that_add_keys_gives_back_the_tree_exactly():
    """Moving or removing uncoloured sets pins their colours; undo must take the keys away again."""
    tree = {
        "format": "rockslice-project", "version": 1, "dimension": 2,
        "domain": {"min": [0, 0], "max": [10, 10]},
        "joint_sets": [
            {"name": n, "angle": a, "placement": {"method": "spacing", "spacing": 3}}
            for n, a in (("A", 10), ("B", 70), ("C", 130))
        ],
    }  # fmt: skip
    document = ProjectDocument(tree)
    stack = CommandStack(document)
    original = copy.deepcopy(document.tree)
    for command in (
        lambda: edits.move_joint_set(document, 0, 1),
        lambda: edits.remove_joint_set(document, 1),
        lambda: edits.duplicate_joint_set(document, 0),
        lambda: edits.set_setting(document, "mode", "persistent"),
    ):
        stack.do(command())
    while stack.can_undo:
        stack.undo()
    assert document.tree == original
    assert all("colour" not in entry for entry in document.tree["joint_sets"])
