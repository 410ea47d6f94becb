"""Progress reports, cancelling a run, and resuming from the first step an edit changes."""

from __future__ import annotations

import threading
from dataclasses import replace

import numpy as np
import pytest

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import joint_3d
from rockslice_gui.core.slicing.progress import Cancelled, Progress, SliceMonitor
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import resume_slice, slice_blocks, unchanged_steps

from helpers import orthogonal_sets

DOMAIN = box_faces(np.zeros(3), np.full(3, 10.0))


def test_every_joint_step_is_reported_then_the_final_pass():
    joints = orthogonal_sets(3, 2)
    heard: list[Progress] = []
    result = slice_blocks(
        DOMAIN, joints, SliceSettings(mode="persistent"), monitor=SliceMonitor(heard.append)
    )
    steps = [p for p in heard if p.phase == "joints"]
    assert [p.step for p in steps] == list(range(1, len(joints) + 1))
    assert all(p.total == len(joints) for p in heard)
    assert [p.blocks for p in steps] == [len(result.alive_after(p.step)) for p in steps]
    assert steps[-1].blocks == 27 and steps[-1].fraction == 1.0
    assert heard[-1].phase == "final" and heard[-1].blocks == 27
    lps = [p.lp_solves for p in heard]
    assert lps == sorted(lps) and lps[-1] <= result.lp_solves


class _SetAfter:
    """A cancel flag that turns on after it has been looked at ``count`` times."""

    def __init__(self, count: int) -> None:
        self.left = count

    def is_set(self) -> bool:
        self.left -= 1
        return self.left < 0


def test_a_cancelled_run_raises_and_leaves_the_previous_result_unchanged():
    joints = orthogonal_sets(3, 3)
    settings = SliceSettings(mode="persistent")
    previous = slice_blocks(DOMAIN, joints, settings)
    before = [(b.id, b.born, b.died, len(b.faces)) for b in previous.blocks]
    moved = [*joints[:4], joint_3d(30, 40, [5, 5, 5], index=4), *joints[5:]]
    with pytest.raises(Cancelled):
        resume_slice(previous, 4, moved, monitor=SliceMonitor(cancel=_SetAfter(3)))
    assert [(b.id, b.born, b.died, len(b.faces)) for b in previous.blocks] == before
    assert len(previous.final_blocks()) == 64


def test_cancel_is_seen_inside_a_long_step_not_only_between_steps():
    """A joint crossing thousands of blocks looks at the flag every few blocks it tests."""
    joints = orthogonal_sets(3, 6)  # 343 blocks before the last joint below
    last = joint_3d(35, 20, [5, 5, 5], index=len(joints))
    settings = SliceSettings(mode="persistent", bounding_spheres=False)
    looks = []

    class Counting:
        def is_set(self) -> bool:
            looks.append(1)
            return False

    slice_blocks(DOMAIN, [*joints, last], settings, monitor=SliceMonitor(cancel=Counting()))
    assert len(looks) > len(joints) + 343 // 32


def test_cancelling_from_another_thread_stops_the_run():
    flag = threading.Event()
    reached = []

    def on_progress(progress: Progress) -> None:
        reached.append(progress.step)
        if progress.step == 2:
            flag.set()

    with pytest.raises(Cancelled):
        slice_blocks(DOMAIN, orthogonal_sets(3, 3), SliceSettings(), monitor=SliceMonitor(on_progress, flag))
    assert reached == [1, 2]


def test_unchanged_steps_finds_the_first_changed_joint_and_resuming_there_equals_a_fresh_run():
    joints = orthogonal_sets(3, 3)
    settings = SliceSettings(mode="persistent")
    previous = slice_blocks(DOMAIN, joints, settings)
    assert unchanged_steps(previous, joints, settings) == len(joints)
    edited = list(joints)
    edited[5] = joint_3d(70, 10, [5, 5, 5], index=5)
    k = unchanged_steps(previous, edited, settings)
    assert k == 5
    heard: list[Progress] = []
    resumed = resume_slice(previous, k, edited, monitor=SliceMonitor(heard.append))
    fresh = slice_blocks(DOMAIN, edited, settings)
    assert [(b.id, b.parent, b.born, b.died) for b in resumed.blocks] == [
        (b.id, b.parent, b.born, b.died) for b in fresh.blocks
    ]
    assert resumed.lp_solves == fresh.lp_solves
    assert [p.step for p in heard if p.phase == "joints"] == list(range(6, len(joints) + 1))
    solved_now = heard[-1].lp_solves  # before the final pass; this run's solver counts its own LPs
    assert solved_now == sum(step.lp_solves for step in fresh.steps[k : len(joints)])
    assert unchanged_steps(previous, edited, replace(settings, mode="non-persistent")) == 0
    moved_point = [*joints[:2], joint_3d(0, 0, [5, 5, 5.000001], index=2, joint_set=2), *joints[3:]]
    assert unchanged_steps(previous, moved_point, settings) == 2
