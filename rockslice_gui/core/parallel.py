"""Slicing independent block lineages in parallel processes (DESIGN.md section 5).

Whether joint j cuts block b depends only on b and j, so once the first joints have made a few
dozen blocks, each block's descendants can be sliced by the rest of the sequence on their own,
in another process; spark-rocks distributes the paper's method the same way. The groups' blocks
and step records are then merged and the new blocks renumbered in the order a sequential run
would have made them (step by step, and within a step by parent id), so the result is the
same, block for block and record for record, whatever the number of workers.

The one thing a group cannot know is how many blocks the others have made, so the groups share
one counter of blocks alive and all stop once it reaches ``settings.max_blocks``. The merge then
keeps every step that all groups finished before the one at which a sequential run would reach
the limit, and slices sequentially from there: only a sequential run knows exactly where to stop.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from multiprocessing.sharedctypes import Synchronized

import numpy as np

from .block import Block
from .joint import Joint
from .settings import SliceSettings
from .steplog import JointStep
from .subdivision import AliveBlocks, Slicer, slice_sequentially
from .tolerance import Tolerances

__all__ = ["slice_in_parallel"]

_SPAWN = multiprocessing.get_context("spawn")  # safe beside Qt's threads, unlike fork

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


_alive_count: Synchronized | None = None
"""In a worker: the number of blocks alive in all groups together."""


def _share_count(counter: Synchronized) -> None:
    global _alive_count
    _alive_count = counter


def _count_reaches(added: int, limit: int) -> bool:
    """Add this group's new blocks to the shared count; whether the whole has reached ``limit``."""
    with _alive_count.get_lock():
        _alive_count.value += added
        return _alive_count.value >= limit


def _slice_group(group: _Group) -> _GroupResult:
    """Run in a worker: slice one group of lineages by the rest of the sequence."""
    slicer = Slicer(group.settings, group.tolerances, list(group.blocks), [], group.next_id)
    limited = False
    for offset, joint in enumerate(group.joints):
        slicer.introduce(joint, group.first_step + offset, group.total)
        if _count_reaches(len(slicer.steps[-1].cuts), group.settings.max_blocks):
            limited = True  # the merge keeps the steps before the limit; the rest is sequential
            break
    before = slicer.lp.solves
    if group.final and not limited:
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
        outputs = _slice_groups(slicer, joints, step, last_step, workers, final)
        wanted = last_step - step + 1
        kept = _merge(slicer, outputs, len(slicer.alive.blocks), wanted)
        if kept == wanted:
            return sum(output.measure_lps for output in outputs)
        slice_sequentially(slicer, joints, step + kept, last_step)
        if final:
            return _measure_in_parallel(slicer, workers)
    before = slicer.lp.solves
    if final:
        slicer.measure_final()
    return slicer.lp.solves - before


def _slice_groups(
    slicer: Slicer, joints: Sequence[Joint], step: int, last_step: int, workers: int, final: bool
) -> list[_GroupResult]:
    alive = slicer.alive.blocks
    groups = [
        _Group(
            slicer.settings,
            slicer.tol,
            blocks,
            joints[step - 1 : last_step],
            step,
            len(joints),
            slicer.next_id,
            final,
        )
        for blocks in _balanced(alive, workers)
    ]
    counter = _SPAWN.Value("q", len(alive))
    with ProcessPoolExecutor(
        workers, mp_context=_SPAWN, initializer=_share_count, initargs=(counter,)
    ) as pool:
        return list(pool.map(_slice_group, groups))


def _balanced(blocks: list[Block], workers: int) -> list[list[Block]]:
    """Share the blocks out so that each group holds about the same volume of rock.

    In a rock mass of even joint density a block's descendants are about proportional to its
    volume, which its bounding box (Eq. 17) measures well enough; the largest go first, each to
    the group with the least so far. Without measured extents the blocks are dealt in turn.
    Each group keeps id order.
    """
    if any(block.lower is None for block in blocks):
        return [blocks[w::workers] for w in range(workers)]
    sizes = [float(np.prod(block.upper - block.lower)) for block in blocks]
    groups: list[list[Block]] = [[] for _ in range(workers)]
    totals = [0.0] * workers
    for index in sorted(range(len(blocks)), key=lambda i: -sizes[i]):
        lightest = totals.index(min(totals))
        groups[lightest].append(blocks[index])
        totals[lightest] += sizes[index]
    return [sorted(group, key=lambda block: block.id) for group in groups]


def _measure_group(group: _Group) -> _GroupResult:
    """Run in a worker: the final measures and redundant faces of one group's blocks."""
    slicer = Slicer(group.settings, group.tolerances, list(group.blocks), [], group.next_id)
    slicer.measure_final()
    return _GroupResult(slicer.blocks, [], slicer.lp.solves)


def _measure_in_parallel(slicer: Slicer, workers: int) -> int:
    """``Slicer.measure_final`` shared out among ``workers`` processes; returns its LP count."""
    alive = slicer.alive.blocks
    groups = [
        _Group(slicer.settings, slicer.tol, alive[w::workers], (), 0, 0, slicer.next_id, True)
        for w in range(workers)
    ]
    with ProcessPoolExecutor(workers, mp_context=_SPAWN) as pool:
        outputs = list(pool.map(_measure_group, groups))
    for output in outputs:
        for block in output.blocks:
            slicer.blocks[block.id] = block
    slicer.alive = AliveBlocks([b for b in slicer.blocks if b.died is None])
    return sum(output.measure_lps for output in outputs)


def _steps_below_limit(outputs: list[_GroupResult], alive: int, limit: int) -> int:
    """How many of the groups' steps a sequential run would complete without reaching ``limit``."""
    for kept, records in enumerate(zip(*(output.steps for output in outputs), strict=False)):
        alive += sum(len(record.cuts) for record in records)
        if alive >= limit:
            return kept
    return min(len(output.steps) for output in outputs)


def _renumber(outputs: list[_GroupResult], next_id: int, kept: int) -> list[dict[int, int]]:
    """Canonical ids for the groups' new blocks of the first ``kept`` steps: by step, then by
    (canonical) parent id."""
    ids = [{b.id: b.id for b in output.blocks if b.id < next_id} for output in outputs]
    for records in list(zip(*(output.steps for output in outputs), strict=False))[:kept]:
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


def _as_born(block: Block, settings: SliceSettings) -> Block:
    """The block without what a group's final pass measured: the sequential run goes on from here."""
    if settings.needs_child_measures:
        return replace(block, redundant=None)
    return replace(block, redundant=None, measures=None)


def _merge(slicer: Slicer, outputs: list[_GroupResult], alive: int, wanted: int) -> int:
    """Fold the groups' blocks and steps into ``slicer``, up to the step at which the whole
    would reach the block limit; returns how many of the ``wanted`` steps were kept."""
    kept = _steps_below_limit(outputs, alive, slicer.max_blocks)
    truncated = kept < wanted
    last_kept = slicer.steps[-1].step + kept if slicer.steps else kept
    ids = _renumber(outputs, slicer.next_id, kept)
    new_blocks = []
    for output, group_ids in zip(outputs, ids, strict=True):
        for block in output.blocks:
            if block.born > last_kept:
                continue
            if block.died is not None and block.died > last_kept:
                block = replace(block, died=None)
            if truncated:
                block = _as_born(block, slicer.settings)
            if block.id < slicer.next_id:
                slicer.blocks[block.id] = block  # the worker's copy knows when it died
            else:
                new_blocks.append(replace(block, id=group_ids[block.id], parent=group_ids[block.parent]))
    new_blocks.sort(key=lambda block: block.id)
    slicer.blocks.extend(new_blocks)
    slicer.next_id += len(new_blocks)
    for records in list(zip(*(output.steps for output in outputs), strict=False))[:kept]:
        slicer.steps.append(_merged_step(records, ids))
    slicer.alive = AliveBlocks([b for b in slicer.blocks if b.died is None])
    return kept
