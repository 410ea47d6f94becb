"""Slicing independent block lineages in parallel processes (DESIGN.md section 5).

Whether joint j cuts block b depends only on b and j, so once the first joints have made a few
dozen blocks, each block's descendants can be sliced by the rest of the sequence on their own,
in another process; spark-rocks distributes the paper's method the same way. The groups' blocks
and step records are then merged and the new blocks renumbered in the order a sequential run
would have made them (step by step, and within a step by parent id), so the result is the
same, block for block and record for record, whatever the number of workers.

The one thing a group cannot know is how many blocks the others have made: if the merged run
reaches ``settings.max_blocks``, the groups' work is set aside and the rest of the run is
sliced sequentially, which knows exactly where to stop.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace

from .block import Block
from .joint import Joint
from .settings import SliceSettings
from .slicer import AliveBlocks, Slicer, slice_sequentially
from .steplog import JointStep
from .tolerance import Tolerances

__all__ = ["slice_in_parallel"]

BLOCKS_PER_WORKER = 16
"""Slice sequentially until there are this many blocks per worker, then share them out."""


@dataclass(frozen=True)
class _Group:
    settings: SliceSettings
    tolerances: Tolerances
    blocks: list[Block]
    joints: Sequence[Joint]
    first_step: int
    total: int
    next_id: int
    final: bool


@dataclass(frozen=True)
class _GroupResult:
    blocks: list[Block]
    steps: list[JointStep]
    measure_lps: int


def _slice_group(group: _Group) -> _GroupResult:
    """Run in a worker: slice one group of lineages by the rest of the sequence."""
    slicer = Slicer(group.settings, group.tolerances, list(group.blocks), [], group.next_id)
    for offset, joint in enumerate(group.joints):
        slicer.introduce(joint, group.first_step + offset, group.total)
    before = slicer.lp.solves
    if group.final:
        slicer.measure_final()
    return _GroupResult(slicer.blocks, slicer.steps, slicer.lp.solves - before)


def slice_in_parallel(
    slicer: Slicer, joints: Sequence[Joint], first_step: int, last_step: int, workers: int, final: bool
) -> int:
    """Introduce steps ``first_step..last_step`` using ``workers`` processes; measure the final
    blocks if ``final``. Returns the LPs spent measuring the final blocks."""
    step = first_step
    while step <= last_step and len(slicer.alive.blocks) < workers * BLOCKS_PER_WORKER and not slicer.stopped:
        slicer.introduce(joints[step - 1], step, len(joints))
        step += 1
    if step <= last_step and not slicer.stopped:
        alive = slicer.alive.blocks
        groups = [
            _Group(
                slicer.settings,
                slicer.tol,
                alive[w::workers],
                joints[step - 1 : last_step],
                step,
                len(joints),
                slicer.next_id,
                final,
            )
            for w in range(workers)
        ]
        context = multiprocessing.get_context("spawn")  # safe beside Qt threads, unlike fork
        with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            outputs = list(pool.map(_slice_group, groups))
        if _merge(slicer, outputs, len(alive)):
            return sum(output.measure_lps for output in outputs)
        slice_sequentially(slicer, joints, step, last_step)
    before = slicer.lp.solves
    if final:
        slicer.measure_final()
    return slicer.lp.solves - before


def _reaches_limit(outputs: list[_GroupResult], alive: int, limit: int) -> bool:
    for records in zip(*(output.steps for output in outputs), strict=True):
        alive += sum(len(record.cuts) for record in records)
        if alive >= limit:
            return True
    return False


def _renumber(outputs: list[_GroupResult], next_id: int) -> list[dict[int, int]]:
    """Canonical ids for every group's new blocks: by step, then by (canonical) parent id."""
    ids = [{b.id: b.id for b in output.blocks if b.id < next_id} for output in outputs]
    for records in zip(*(output.steps for output in outputs), strict=True):
        cuts = sorted((ids[w][cut.parent], w, cut) for w, record in enumerate(records) for cut in record.cuts)
        for _, w, cut in cuts:
            ids[w][cut.children[0]] = next_id
            ids[w][cut.children[1]] = next_id + 1
            next_id += 2
    return ids


def _merged_step(records: Sequence[JointStep], ids: list[dict[int, int]]) -> JointStep:
    first = records[0]
    solves = sorted(
        (replace(solve, block=ids[w][solve.block]) for w, r in enumerate(records) for solve in r.solves),
        key=lambda solve: solve.block,
    )
    cuts = sorted(
        (
            replace(
                cut, parent=ids[w][cut.parent], children=(ids[w][cut.children[0]], ids[w][cut.children[1]])
            )
            for w, r in enumerate(records)
            for cut in r.cuts
        ),
        key=lambda cut: cut.parent,
    )
    refusals = sorted(
        (
            replace(refusal, block=ids[w][refusal.block])
            for w, r in enumerate(records)
            for refusal in r.refusals
        ),
        key=lambda refusal: refusal.block,
    )
    return JointStep(
        step=first.step,
        joint=first.joint,
        candidates=sum(r.candidates for r in records),
        culled=sum(r.culled for r in records),
        solves=tuple(solves),
        cuts=tuple(cuts),
        refusals=tuple(refusals),
        lp_solves=sum(r.lp_solves for r in records),
    )


def _merge(slicer: Slicer, outputs: list[_GroupResult], alive: int) -> bool:
    """Fold the groups' blocks and steps into ``slicer``; False (and no change) at the block limit."""
    if _reaches_limit(outputs, alive, slicer.max_blocks):
        return False
    ids = _renumber(outputs, slicer.next_id)
    new_blocks = []
    for output, group_ids in zip(outputs, ids, strict=True):
        for block in output.blocks:
            if block.id < slicer.next_id:
                slicer.blocks[block.id] = block  # the worker's copy knows when it died
            else:
                parent = group_ids[block.parent]
                new_blocks.append(replace(block, id=group_ids[block.id], parent=parent))
    new_blocks.sort(key=lambda block: block.id)
    slicer.blocks.extend(new_blocks)
    slicer.next_id += len(new_blocks)
    for records in zip(*(output.steps for output in outputs), strict=True):
        slicer.steps.append(_merged_step(records, ids))
    slicer.alive = AliveBlocks([b for b in slicer.blocks if b.died is None])
    return True
