"""Joints that end against the joint sets older than their own (sections 2.5 and 3.1, Fig. 16, 19).

Hudson (2012) read the order in which a limestone's four joint sets formed from the way they
end: each set stops against the sets that were there before it (Fig. 16). Introducing the sets
in that order (``sequence: by-set``) is how the paper mimics it (section 3.1). But a
non-persistent joint cuts, whole, every block its polygon reaches (Eq. 16), so a joint whose
polygon reaches across an older joint cuts the blocks on both sides and crosses it.

With ``settings.end_at_earlier_sets`` every non-persistent joint is held to its *compartment*:
the block, among those the older sets left, that holds the joint's centre. The joint's polygon
gains the compartment's faces as extra edges (in the joint's plane, as Eq. 16 takes polygon
edges), so the joint cuts only blocks inside its compartment and ends against the older joints
all round, however large it is. These are Heliot's (1988) subdomains (section 1, Fig. 5 and
Table 2), made by the older joint sets themselves.

The older sets of a joint are those whose first joint comes before the first joint of its own
set in the slicing order; the compartments are the blocks alive just before that first joint.
Joints of one set may therefore still cross each other. Persistent joints, and construction
joints (which the slicer always treats as persistent), are left as they are; in persistent mode
nothing changes.

The run is staged: slice up to the first joint of a set, hold that set's joints to their
compartments, go on (``resume_slice``) to the next set, and so on. The result is that of one
sequential run of the held joints, which ``SliceResult.joints`` lists, so the step log, the LP
inspector and the drawing all see the polygons the slicer used.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import replace

import numpy as np

from ..geometry.block import Block, Faces
from ..geometry.clipping import clip_shape, in_plane_halfspaces, shape_measure
from ..geometry.joint import FaceKind, Joint, JointExtent
from .progress import UNWATCHED, SliceMonitor
from .result import SliceResult
from .settings import SliceSettings
from .slicer import resume_slice, slice_blocks

__all__ = ["held_to_compartment", "set_starts", "slice_ending_at_earlier_sets"]


def set_starts(joints: Sequence[Joint]) -> list[int]:
    """The positions in ``joints`` (a slicing order) where a set's first joint is, after the first.

    Joints without a set count as one set of their own.
    """
    seen: set[int | None] = set()
    starts = []
    for position, joint in enumerate(joints):
        if joint.joint_set not in seen:
            seen.add(joint.joint_set)
            if position > 0:
                starts.append(position)
    return starts


def _is_held(joint: Joint) -> bool:
    """Whether the rule applies: a non-persistent joint that is not a construction joint."""
    return joint.extent is not None and joint.kind != FaceKind.CONSTRUCTION


def _compartments(blocks: Sequence[Block], points: np.ndarray) -> np.ndarray:
    """For each point (a row of ``points``), the index in ``blocks`` of the block that holds it:
    the one it lies deepest in (least greatest face slack), so a point on a face between two
    blocks goes to the first of them in id order. All points at once, each block's faces read
    once: a stereonet drag re-holds a whole set for every mouse move."""
    faces = [block.faces for block in blocks]
    normals = np.vstack([f.normals for f in faces])
    offsets = np.concatenate([f.offsets for f in faces])
    firsts = np.cumsum([0] + [len(f.offsets) for f in faces[:-1]])
    slacks = points @ normals.T - offsets  # (points, faces of every block)
    return np.argmin(np.maximum.reduceat(slacks, firsts, axis=1), axis=1)


def held_to_compartment(joint: Joint, compartment: Faces) -> Joint:
    """The joint with its polygon held to the block ``compartment`` (the module docstring).

    The compartment's faces that some corner of the polygon lies outside of become extra edges
    (``clipping.in_plane_halfspaces``); the others cannot clip a convex polygon. ``corners``,
    ``radius`` and ``size`` become those of the clipped polygon, which the culling of Fig. 18
    and the drawing use; ``description`` stays the file's. A polygon with nothing left inside
    its compartment (a joint lying in one of its faces) keeps its own corners: the extra edges
    alone make Eq. 16 infeasible, so it cuts nothing.
    """
    extent = joint.extent
    outside = np.any(extent.corners @ compartment.normals.T > compartment.offsets, axis=0)
    if not outside.any():
        return joint
    normals, offsets = in_plane_halfspaces(
        joint.normal, joint.offset, compartment.normals[outside], compartment.offsets[outside]
    )
    clipped = clip_shape(extent.corners, compartment.normals[outside], compartment.offsets[outside])
    size = shape_measure(clipped)
    corners = clipped if size > 0.0 else extent.corners
    held = JointExtent(
        edge_normals=np.vstack([extent.edge_normals, normals]),
        edge_offsets=np.concatenate([extent.edge_offsets, offsets]),
        radius=float(np.max(np.linalg.norm(corners - joint.centre, axis=1))),
        size=size,
        corners=corners,
        description=extent.description,
    )
    return replace(joint, extent=held)


def slice_ending_at_earlier_sets(
    domain: Faces,
    joints: Sequence[Joint],
    settings: SliceSettings,
    excavations: Sequence[Faces] = (),
    workers: int = 1,
    monitor: SliceMonitor = UNWATCHED,
    previous: SliceResult | None = None,
    kept: int = 0,
    executor: Executor | None = None,
) -> SliceResult:
    """Slice ``domain`` by ``joints`` in the given order, each non-persistent joint held to the
    block of the older sets that holds its centre (the module docstring).

    ``previous`` is an earlier run of this function whose first ``kept`` joints (as given, not
    yet held) were the same as these: its first ``kept`` steps are kept and the slicing resumes
    after them, as ``resume_slice`` does for a plain run. ``workers > 1`` slices the first set's
    joints in parallel; the later stages run in one process. A run that reaches ``max_blocks`` is
    sliced again with the joints held so far, to stop and finish exactly as a single run does.
    """
    started = time.perf_counter()
    joints = list(joints)
    starts = [k for k in set_starts(joints) if settings.uses_extents]
    result: SliceResult | None = previous if kept > 0 else None
    done = kept if result is not None else 0
    for start in starts:
        if start <= done:
            pass  # the blocks the older sets left are the previous run's: hold this set by them
        elif result is None:
            result = slice_blocks(
                domain,
                joints,
                settings,
                stop_after=start,
                workers=workers,
                monitor=monitor,
                executor=executor,
            )
        else:
            result = resume_slice(result, done, joints, stop_after=start, monitor=monitor)
        if result.stopped:
            result = slice_blocks(
                domain, joints, settings, excavations, workers=workers, monitor=monitor, executor=executor
            )
            break
        done = max(done, start)
        compartments = result.alive_after(start)
        group = joints[start].joint_set
        held = [k for k in range(start, len(joints)) if joints[k].joint_set == group and _is_held(joints[k])]
        if held:
            holders = _compartments(compartments, np.array([joints[k].centre for k in held]))
            for position, holder in zip(held, holders, strict=True):
                joints[position] = held_to_compartment(joints[position], compartments[holder].faces)
    else:
        if result is None:
            result = slice_blocks(
                domain, joints, settings, excavations, workers=workers, monitor=monitor, executor=executor
            )
        else:
            result = resume_slice(result, done, joints, excavations, monitor=monitor)
    return replace(result, seconds=time.perf_counter() - started)
