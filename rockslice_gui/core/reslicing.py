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

from .block import Faces, box_faces
from .progress import UNWATCHED, SliceMonitor
from .project import Project
from .result import SliceResult
from .sequence import order_joints
from .slicer import resume_slice, slice_blocks, unchanged_steps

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


def reslice(project: Project, previous: Run | None = None, monitor: SliceMonitor = UNWATCHED) -> Run:
    """Slice ``project``, re-using the leading steps of the ``previous`` run its edit left unchanged.

    With no ``previous``, another domain or other settings this is a fresh run (``kept == 0``).
    """
    joints = order_joints(project.joints, project.sequence)
    domain = box_faces(project.domain_lower, project.domain_upper)
    if previous is not None and _same_faces(previous.result.blocks[0].faces, domain):
        old = previous.result
        kept = unchanged_steps(old, joints, project.settings)
        finished = old.stopped is None and old.joint_steps == len(old.joints)
        same_zones = _same_zones(project.excavations, previous.project.excavations)
        if kept == len(joints) == len(old.joints) and finished and same_zones:
            return Run(project, old, kept, unchanged=True)
        if kept > 0:
            return Run(project, resume_slice(old, kept, joints, project.excavations, monitor=monitor), kept)
    return Run(project, slice_blocks(domain, joints, project.settings, project.excavations, monitor=monitor))
