"""Joints that end against the sets older than theirs (settings.end_at_earlier_sets, Fig. 16, 19)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rockslice_gui.core.editing.reslicing import reslice
from rockslice_gui.core.files.project import parse_project, run_project
from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import FaceKind, joint_2d, joint_3d
from rockslice_gui.core.slicing.genesis import held_to_compartment, set_starts
from rockslice_gui.core.slicing.progress import Progress, SliceMonitor
from rockslice_gui.core.slicing.sequence import order_joints
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.core.validation.errors import InputError

from helpers import crossings, total_volume

SIZE = 10.0


def document(dimension: int, joint_sets: list[dict], **settings: Any) -> dict[str, Any]:
    return {
        "format": "rockslice-project",
        "version": 1,
        "dimension": dimension,
        "domain": {"min": [0] * dimension, "max": [SIZE] * dimension},
        "settings": {"sequence": "by-set", "end_at_earlier_sets": True, **settings},
        "joint_sets": joint_sets,
    }


@st.composite
def genesis_projects(draw, dimension: int) -> dict[str, Any]:
    """2 to 4 joint sets of random orientation, placement and size, in genesis (by-set) order."""
    sets = []
    for index in range(draw(st.integers(2, 4))):
        if dimension == 3:
            orientation = {"dip": draw(st.floats(0, 90)), "dip_direction": draw(st.floats(0, 359))}
        else:
            orientation = {"angle": draw(st.floats(0, 179))}
        placement = draw(
            st.sampled_from(
                [
                    {"method": "spacing", "spacing": draw(st.floats(2.5, 6))},
                    {"method": "exponential", "mean_spacing": draw(st.floats(2.5, 6))},
                    {"method": "poisson", "count": draw(st.integers(1, 6))},
                ]
            )
        )
        size = {"distribution": "lognormal", "mean": draw(st.floats(1.5, 12)), "sd": 1}
        persistent = index == 0 and draw(st.booleans())
        sets.append(
            {
                "name": f"set {index + 1}",
                **orientation,
                "kappa": draw(st.sampled_from([None, 50])),
                "placement": placement,
                "size": None if persistent else size,
            }
        )
    return document(dimension, sets, seed=draw(st.integers(0, 1000)))


few = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@few
@given(data=genesis_projects(3), mode=st.sampled_from(["non-persistent", "min-size"]))
def test_no_joint_crosses_a_joint_of_an_older_set_in_3d(data, mode):
    project = parse_project(document_with(data, mode=mode, min_size=0.3), "p")
    result = run_project(project)
    assert crossings(result) == []
    assert total_volume(result) == pytest.approx(SIZE**3, rel=1e-9)


@few
@given(data=genesis_projects(2), mode=st.sampled_from(["non-persistent", "min-size"]))
def test_no_joint_crosses_a_joint_of_an_older_set_in_2d(data, mode):
    project = parse_project(document_with(data, mode=mode, min_size=0.3), "p")
    result = run_project(project)
    assert crossings(result) == []
    assert total_volume(result) == pytest.approx(SIZE**2, rel=1e-9)


def document_with(data: dict[str, Any], **settings: Any) -> dict[str, Any]:
    return {**data, "settings": {**data["settings"], **settings}}


# Persistent vertical joints x = 1, 4 and 7 (set A), then three 9 m squares of set B in planes
# y = const, centred at random: each reaches across at least one joint of set A.
MASTER = {"name": "A", "dip": 90, "dip_direction": 0, "placement": {"method": "spacing", "spacing": 3}}
MASTER["placement"]["origin"] = [4, 5, 5]
CROSS = {"name": "B", "dip": 90, "dip_direction": 90, "placement": {"method": "poisson", "count": 3}}
CROSS["size"] = {"distribution": "fixed", "value": 9}
CROSSING = document(3, [MASTER, CROSS], seed=3)


def test_without_the_rule_the_same_joints_cross_and_the_measure_finds_it():
    held = run_project(parse_project(CROSSING, "p"))
    free = run_project(parse_project(document_with(CROSSING, end_at_earlier_sets=False), "p"))
    assert crossings(held) == [] and crossings(free)
    assert len(held.final_blocks()) < len(free.final_blocks())


@pytest.mark.parametrize("mode", ["non-persistent", "min-size"])
def test_the_staged_run_is_one_sequential_run_of_the_held_joints(mode):
    project = parse_project(document_with(CROSSING, mode=mode, min_size=0.5), "p")
    staged = run_project(project)
    domain = box_faces(np.zeros(3), np.full(3, SIZE))
    replayed = slice_blocks(domain, staged.joints, project.settings)
    faces = [(b.faces.normals.tolist(), b.faces.offsets.tolist()) for b in staged.final_blocks()]
    assert faces == [(b.faces.normals.tolist(), b.faces.offsets.tolist()) for b in replayed.final_blocks()]
    assert staged.lp_solves == replayed.lp_solves and len(staged.steps) == len(replayed.steps)


def test_persistent_mode_and_a_single_set_are_left_as_they_are():
    project = parse_project(document_with(CROSSING, mode="persistent"), "p")
    plain = run_project(
        parse_project(document_with(CROSSING, mode="persistent", end_at_earlier_sets=False), "p")
    )
    assert [b.faces.offsets.tolist() for b in run_project(project).final_blocks()] == [
        b.faces.offsets.tolist() for b in plain.final_blocks()
    ]
    only_b = document(3, [CROSS], seed=3)
    held, free = (
        run_project(parse_project(document_with(only_b, end_at_earlier_sets=rule), "p"))
        for rule in (True, False)
    )
    assert len(held.final_blocks()) == len(free.final_blocks())


def test_with_workers_the_blocks_are_the_same():
    project = parse_project(CROSSING, "p")
    one, two = run_project(project), run_project(project, workers=2)
    assert [b.faces.offsets.tolist() for b in one.final_blocks()] == [
        b.faces.offsets.tolist() for b in two.final_blocks()
    ]


def test_a_run_that_reaches_max_blocks_in_a_later_set_stops_as_a_single_run_does():
    project = parse_project(document_with(CROSSING, max_blocks=4), "p")
    result = run_project(project)
    assert len(result.final_blocks()) == 4 and "settings.max_blocks" in result.stopped
    assert total_volume(result) == pytest.approx(SIZE**3, rel=1e-9)
    assert crossings(result) == []


@pytest.mark.parametrize("rule", [True, False])
def test_run_project_reports_every_step_once_in_order_then_the_final_blocks(rule):
    project = parse_project(document_with(CROSSING, end_at_earlier_sets=rule), "p")
    heard: list[Progress] = []
    result = run_project(project, monitor=SliceMonitor(heard.append))
    joints = [p for p in heard if p.phase == "joints"]
    assert [p.step for p in joints] == list(range(1, len(project.joints) + 1))
    assert {p.total for p in joints} == {len(project.joints)}
    assert [p.phase for p in heard[len(joints) :]] == ["final"]
    assert heard[-1].blocks == len(result.final_blocks())


def test_a_square_across_its_compartment_is_clipped_to_it():
    # the compartment 0 <= x <= 4 of the 10 m cube; a vertical 6 m square centred at x = 2
    compartment = box_faces(np.zeros(3), np.array([4.0, SIZE, SIZE]))
    joint = joint_3d(90, 90, [2, 5, 5], extent={"shape": "square", "length": 6})  # in the plane y = 5
    held = held_to_compartment(joint, compartment)
    assert held.extent.size == pytest.approx(4 * 6)  # x from 0 to 4 of -1 to 5, z from 2 to 8
    assert held.extent.corners[:, 0].min() == pytest.approx(0) and held.extent.corners[
        :, 0
    ].max() == pytest.approx(4)
    inside = np.array([[3.9, 5, 5], [0.1, 5, 7.9]])
    outside = np.array([[4.1, 5, 5]])
    edges = held.extent
    assert np.all(inside @ edges.edge_normals.T <= edges.edge_offsets + 1e-12)
    assert np.any(outside @ edges.edge_normals.T > edges.edge_offsets)
    assert held.extent.description == joint.extent.description
    small = joint_3d(90, 90, [2, 5, 5], extent={"shape": "square", "length": 2})
    assert held_to_compartment(small, compartment) is small  # nothing of it lies outside


def test_a_2d_trace_is_shortened_to_its_compartment():
    compartment = box_faces(np.zeros(2), np.array([SIZE, 3.0]))
    joint = joint_2d(90, [5, 2], length=6)  # from y = -1 to 5
    held = held_to_compartment(joint, compartment)
    assert held.extent.size == pytest.approx(3.0)


def test_sets_start_where_their_first_joint_is_in_the_slicing_order():
    joints = [
        joint_3d(0, 0, [5, 5, z], index=i, joint_set=s, kind=kind)
        for i, (z, s, kind) in enumerate(
            [
                (1, None, FaceKind.BOUNDARY),
                (2, 0, FaceKind.JOINT),
                (3, 0, FaceKind.JOINT),
                (4, 1, FaceKind.JOINT),
            ]
        )
    ]
    assert set_starts(joints) == [1, 3]
    assert set_starts(order_joints(joints, "by-set")) == [1, 3]


def test_end_at_earlier_sets_is_true_or_false():
    with pytest.raises(InputError, match=r"settings\.end_at_earlier_sets: 1 must be true or false$"):
        parse_project(document_with(CROSSING, end_at_earlier_sets=1), "p")



def _crossing_sets(b2_centre: list[float]) -> dict[str, Any]:
    data = document(2, [], sequence="as-listed", mode="non-persistent")
    data["joints"] = [
        {"angle": 90, "point": [5, 5], "set": "A"},
        {"angle": 0, "point": [2.5, 5], "extent": {"length": 4}, "set": "B"},
        {"angle": 90, "point": b2_centre, "extent": {"length": 4}, "set": "B"},
    ]
    return data


def test_a_later_sets_joint_is_held_to_the_block_before_its_own_sets_first_joint():
    # Set A: the persistent line x = 5. Set B: B1, a segment along y = 5 held to the left
    # compartment (x < 5), cuts it in two; B2, a vertical segment across B1 centred above it. Its
    # compartment is the block alive just before B's first joint (the left half, whole), so B2
    # crosses B1, a joint of its own set, and cuts both halves: 5 blocks. Held to the blocks
    # alive after B1 instead, it would end against B1 and cut only the upper one (4). The window
    # re-slices an edit of B2 from the run before, whose later blocks exist: it must hold B2 the same.
    fresh = reslice(parse_project(_crossing_sets([2.5, 5.5]), "genesis"))
    assert len(fresh.result.final_blocks()) == 5
    assert crossings(fresh.result) == []  # no joint crosses an older set's
    before = reslice(parse_project(_crossing_sets([2.5, 2.0]), "genesis"))
    edited = reslice(parse_project(_crossing_sets([2.5, 5.5]), "genesis"), before)
    assert edited.kept == 2 and len(edited.result.final_blocks()) == 5
