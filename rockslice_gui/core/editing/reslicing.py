"""Slicing an edited project again, from the first step the edit changed (for the window).

A lecturer drags a set's pole or changes a spacing; the joints before the first changed one are
introduced exactly as before, so their steps need not be run again: ``resume_slice`` carries on
from there and gives the same blocks, ids and step log as a fresh run (section 2.5: the result
depends on the sequence, so everything after the first change is sliced anew).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..files.project import Project
from ..geometry.block import Faces, box_faces
from ..geometry.joint import shared_prefix
from ..slicing.genesis import slice_ending_at_earlier_sets
from ..slicing.progress import UNWATCHED, SliceMonitor
from ..slicing.result import SliceResult
from ..slicing.sequence import order_joints
from ..slicing.slicer import resume_slice, slice_blocks

__all__ = ["Run", "reslice"]


@dataclass(frozen=True)
class Run:
    """A project and the result of slicing it; ``kept`` leading steps came from the run before.

    ``unchanged`` says the edit did not touch anything slicing reads (a set's colour, the
    title): ``result`` is then the previous run's result itself.
    """

    project: Project
    result: SliceResult
    kept: int = 0
    unchanged: bool = False


def _same_faces(a: Faces, b: Faces) -> bool:
    return np.array_equal(a.normals, b.normals) and np.array_equal(a.offsets, b.offsets)


def _same_zones(a: Sequence[Faces], b: Sequence[Faces]) -> bool:
    return len(a) == len(b) and all(_same_faces(x, y) for x, y in zip(a, b, strict=True))


def _kept_steps(project: Project, previous: Run | None, joints: list, domain: Faces) -> int:
    """The leading steps of ``previous`` that slicing ``project`` would repeat exactly."""
    if previous is None or not _same_faces(previous.result.blocks[0].faces, domain):
        return 0
    before = previous.project
    if before.settings != project.settings or before.end_at_earlier_sets != project.end_at_earlier_sets:
        return 0
    old = order_joints(before.joints, before.sequence)  # as given: genesis holds them while slicing
    return min(shared_prefix(old, joints), previous.result.joint_steps)


def reslice(project: Project, previous: Run | None = None, monitor: SliceMonitor = UNWATCHED) -> Run:
    """Slice ``project``, re-using the leading steps of the ``previous`` run its edit left unchanged.

    With no ``previous``, another domain or other settings this is a fresh run (``kept == 0``).
    A project whose joints end at the earlier sets (``genesis``) resumes the same way.
    """
    joints = order_joints(project.joints, project.sequence)
    domain = box_faces(project.domain_lower, project.domain_upper)
    kept = _kept_steps(project, previous, joints, domain)
    if kept:
        old = previous.result
        finished = old.stopped is None and old.joint_steps == len(old.joints)
        same_zones = _same_zones(project.excavations, previous.project.excavations)
        if kept == len(joints) == len(old.joints) and finished and same_zones:
            return Run(project, old, kept, unchanged=True)
    else:
        old = None
    zones, settings = project.excavations, project.settings
    if project.end_at_earlier_sets:
        result = slice_ending_at_earlier_sets(
            domain, joints, settings, zones, monitor=monitor, previous=old, kept=kept
        )
    elif kept:
        result = resume_slice(old, kept, joints, zones, monitor=monitor)
    else:
        result = slice_blocks(domain, joints, settings, zones, monitor=monitor)
    return Run(project, result, kept)
