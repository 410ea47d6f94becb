"""Slicing independent block lineages in parallel processes, or on a Dask cluster (DESIGN.md section 5).

Whether joint j cuts block b depends only on b and j, so once the first joints have made a few
dozen blocks, each block's descendants can be sliced by the rest of the sequence on their own,
in another process; spark-rocks distributes the paper's method the same way. The groups' blocks
and step records are then merged and the new blocks renumbered in the order a sequential run
would have made them (step by step, and within a step by parent id), so the result is the
same, block for block and record for record, whatever the number of workers.

A group travels as a ``store.BlockStore`` of its blocks (a few numpy arrays, quick to pickle)
and comes back as one, with its step records in its own ids. ``Executor`` is anything with
``concurrent.futures``' ``map``: a pool of spawned processes (``--workers N``) or a Dask
``Client``'s executor (``--scheduler``, ``cluster``).

The one thing a group cannot know is how many blocks the others have made, so processes of
one pool share a counter of blocks alive and all stop once it reaches ``settings.max_blocks``
(on a cluster, where no memory is shared, a group stops at the limit on its own). The merge
then keeps every step that all groups finished before the one at which a sequential run would
reach the limit, and slices sequentially from there: only a sequential run knows exactly where
to stop.
"""

from __future__ import annotations

import multiprocessing
import sys
import threading
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass
from multiprocessing.sharedctypes import Synchronized

import numpy as np

from .joint import Joint
from .settings import SliceSettings
from .steplog import Cuts, JointStep, LPSolves
from .store import UNKNOWN, BlockStore
from .subdivision import Slicer, slice_sequentially
from .tolerance import Tolerances

__all__ = ["BLOCKS_PER_WORKER", "process_pool", "slice_in_parallel"]

_GUI_TOOLKITS = ("PySide6", "PyQt6", "PyQt5")


def _processes() -> multiprocessing.context.BaseContext:
    """How worker processes start: ``fork`` from the main thread of a process without a GUI
    toolkit (the command line, the benchmarks: a worker is up in milliseconds, against 0.8 s for
    a fresh interpreter to import numpy, scipy, HiGHS and load the compiled kernels), ``spawn``
    anywhere else — beside Qt's threads, or from a thread of the window, fork is unsafe."""
    gui = any(name in sys.modules for name in _GUI_TOOLKITS)
    main = threading.current_thread() is threading.main_thread()
    if main and not gui and "fork" in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")


BLOCKS_PER_WORKER = 16
"""Slice sequentially until there are this many blocks per worker, then share them out."""
MEASURE_SHARES = 4
"""Groups per worker for measuring the final blocks of a run that reached ``max_blocks``."""


@dataclass(frozen=True)
class _Group:
    settings: SliceSettings
    tolerances: Tolerances
    store: BlockStore
    joints: Sequence[Joint]
    first_step: int
    total: int
    final: bool


@dataclass(frozen=True)
class _GroupResult:
    store: BlockStore
    steps: list[JointStep]
    measure_lps: int


_alive_count: Synchronized | None = None
"""In a worker of a process pool: the number of blocks alive in all groups together."""


def _share_count(counter: Synchronized) -> None:
    global _alive_count
    _alive_count = counter


def _warm() -> None:
    """Nothing: submitted as a pool starts, so its processes import the engine (and load its
    compiled kernels) while the first joints are sliced sequentially."""


def _count_reaches(added: int, alive: int, limit: int) -> bool:
    """Add this group's new blocks to the shared count; whether the whole has reached ``limit``
    (``alive``, the group's own count, where no count is shared)."""
    if _alive_count is None:
        return alive >= limit
    with _alive_count.get_lock():
        _alive_count.value += added
        return _alive_count.value >= limit


def _slice_group(group: _Group) -> _GroupResult:
    """Run in a worker: slice one group of lineages by the rest of the sequence."""
    slicer = Slicer(group.settings, group.tolerances, group.store, [])
    limited = False
    for offset, joint in enumerate(group.joints):
        slicer.introduce(joint, group.first_step + offset, group.total)
        if _count_reaches(len(slicer.steps[-1].cuts), slicer.alive_count, group.settings.max_blocks):
            limited = True  # the merge keeps the steps before the limit; the rest is sequential
            break
    before = slicer.lp.solves
    if group.final and not limited:
        slicer.measure_final()
    return _GroupResult(slicer.store.compact(), slicer.steps, slicer.lp.solves - before)


def _measure_group(group: _Group) -> _GroupResult:
    """Run in a worker: the final measures and redundant faces of one group's blocks."""
    slicer = Slicer(group.settings, group.tolerances, group.store, [])
    slicer.measure_final()
    return _GroupResult(slicer.store.compact(), [], slicer.lp.solves)


@contextmanager
def process_pool(workers: int, context: multiprocessing.context.BaseContext, counter: Synchronized):
    """``workers`` processes (``_processes``) sharing ``counter``, started at once (``_warm``)."""
    with ProcessPoolExecutor(
        workers, mp_context=context, initializer=_share_count, initargs=(counter,)
    ) as pool:
        for _ in range(workers):
            pool.submit(_warm)
        yield pool


def slice_in_parallel(
    slicer: Slicer,
    joints: Sequence[Joint],
    first_step: int,
    last_step: int,
    workers: int,
    final: bool,
    executor: Executor | None = None,
) -> int:
    """Introduce steps ``first_step..last_step`` in ``workers`` groups, on ``executor`` or else on
    a pool of spawned processes; measure the final blocks if ``final``. Returns the LPs spent
    measuring the final blocks."""
    if executor is None:
        context = _processes()
        counter = context.Value("q", 0)
        with process_pool(workers, context, counter) as pool:
            return _slice_on(slicer, joints, first_step, last_step, workers, final, pool.map, counter)
    return _slice_on(slicer, joints, first_step, last_step, workers, final, executor.map, None)


def _slice_on(
    slicer: Slicer,
    joints: Sequence[Joint],
    first_step: int,
    last_step: int,
    workers: int,
    final: bool,
    run: Callable[[Callable, Iterable], Iterable],
    counter: Synchronized | None,
) -> int:
    step = first_step
    while step <= last_step and slicer.alive_count < workers * BLOCKS_PER_WORKER and not slicer.stopped:
        slicer.introduce(joints[step - 1], step, len(joints))
        step += 1
    if step <= last_step and not slicer.stopped:
        shares = _balanced(slicer.store, slicer.alive, workers)
        if counter is not None:
            counter.value = slicer.alive_count
        groups = [
            _Group(
                slicer.settings,
                slicer.tol,
                slicer.store.subset(ids),
                joints[step - 1 : last_step],
                step,
                len(joints),
                final,
            )
            for ids in shares
        ]
        outputs = list(run(_slice_group, groups))
        wanted = last_step - step + 1
        kept = _merge(slicer, shares, outputs, slicer.alive_count, wanted)
        if kept == wanted:
            return sum(output.measure_lps for output in outputs)
        slice_sequentially(slicer, joints, step + kept, last_step)
        if final:
            return _measure_on(slicer, workers, run)
    before = slicer.lp.solves
    if final:
        slicer.measure_final()
    return slicer.lp.solves - before


def _balanced(store: BlockStore, alive: np.ndarray, workers: int) -> list[np.ndarray]:
    """Share the blocks out in slabs of about the same volume of rock.

    In a rock mass of even joint density a block's descendants are about proportional to its
    volume, which its bounding box (Eq. 17) measures well enough. The blocks are ordered along
    the axis their centres spread furthest on and cut into ``workers`` runs of equal volume, so
    that a small joint mostly reaches one group's blocks and the others skip the step. Without
    measured extents the blocks are dealt in turn. Each group keeps id order.
    """
    if np.any(store.status[alive] == UNKNOWN):
        return [alive[w::workers] for w in range(workers)]
    lower, upper = store.lower[alive], store.upper[alive]
    centres = (lower + upper) / 2.0
    axis = int(np.argmax(centres.max(axis=0) - centres.min(axis=0)))
    order = np.argsort(centres[:, axis], kind="stable")
    volumes = np.cumsum(np.prod(upper - lower, axis=1)[order])
    cuts = np.searchsorted(volumes, volumes[-1] * np.arange(1, workers) / workers)
    return [np.sort(alive[part]) for part in np.split(order, cuts)]


def _measure_on(slicer: Slicer, workers: int, run: Callable[[Callable, Iterable], Iterable]) -> int:
    """``Slicer.measure_final`` shared out among ``workers`` (in ``MEASURE_SHARES`` groups each,
    taken back one by one, so that the parent never holds all the copies at once); returns its
    LP count."""
    alive = slicer.alive
    shares = [alive[k :: workers * MEASURE_SHARES] for k in range(workers * MEASURE_SHARES)]
    groups = (_Group(slicer.settings, slicer.tol, slicer.store.subset(ids), (), 0, 0, True) for ids in shares)
    lps = 0
    for ids, output in zip(shares, run(_measure_group, groups), strict=True):
        slicer.store.update(ids, output.store, np.arange(len(ids)))
        lps += output.measure_lps
    return lps


def _steps_below_limit(outputs: list[_GroupResult], alive: int, limit: int) -> int:
    """How many of the groups' steps a sequential run would complete without reaching ``limit``."""
    for kept, records in enumerate(zip(*(output.steps for output in outputs), strict=False)):
        alive += sum(len(record.cuts) for record in records)
        if alive >= limit:
            return kept
    return min(len(output.steps) for output in outputs)


def _renumber(
    shares: list[np.ndarray], outputs: list[_GroupResult], next_id: int, kept: int
) -> list[np.ndarray]:
    """Each group's ids in the whole: its given blocks keep theirs, the blocks of its first
    ``kept`` steps get the ids a sequential run gives them (by step, then by parent id)."""
    ids = []
    for share, output in zip(shares, outputs, strict=True):
        mapping = np.full(output.store.size, -1, dtype=np.int64)
        mapping[: len(share)] = share
        ids.append(mapping)
    for records in list(zip(*(output.steps for output in outputs), strict=False))[:kept]:
        parents = np.concatenate([ids[w][record.cuts.parents] for w, record in enumerate(records)])
        owner = np.concatenate([np.full(len(record.cuts), w) for w, record in enumerate(records)])
        local = np.concatenate([record.cuts.children for record in records]).reshape(-1, 2)
        for rank, k in enumerate(np.argsort(parents, kind="stable")):
            ids[owner[k]][local[k]] = next_id + 2 * rank + np.arange(2)
        next_id += 2 * len(parents)
    return ids


def _merged_step(records: Sequence[JointStep], ids: list[np.ndarray]) -> JointStep:
    first = records[0]
    blocks = np.concatenate([ids[w][r.solves.blocks] for w, r in enumerate(records)])
    order = np.argsort(blocks, kind="stable")
    status = [s for r in records for s in r.solves.status]
    solves = LPSolves(
        blocks[order],
        np.concatenate([r.solves.s for r in records])[order],
        np.concatenate([r.solves.points for r in records])[order],
        [status[k] for k in order],
        first.solves.edges,
    )
    parents = np.concatenate([ids[w][r.cuts.parents] for w, r in enumerate(records)])
    children = np.concatenate([ids[w][r.cuts.children] for w, r in enumerate(records)]).reshape(-1, 2)
    dropped = np.concatenate([r.cuts.dropped for r in records]).reshape(-1, 2)
    order = np.argsort(parents, kind="stable")
    refusals = sorted(
        (
            type(refusal)(int(ids[w][refusal.block]), refusal.reason, refusal.detail)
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
        solves=solves,
        cuts=Cuts(parents[order], children[order], dropped[order]),
        refusals=tuple(refusals),
        lp_solves=sum(r.lp_solves for r in records),
    )


def _merge(
    slicer: Slicer, shares: list[np.ndarray], outputs: list[_GroupResult], alive: int, wanted: int
) -> int:
    """Fold the groups' blocks and steps into ``slicer``, up to the step at which the whole
    would reach the block limit; returns how many of the ``wanted`` steps were kept."""
    store = slicer.store
    kept = _steps_below_limit(outputs, alive, slicer.max_blocks)
    truncated = kept < wanted
    last_kept = slicer.steps[-1].step + kept if slicer.steps else kept
    ids = _renumber(shares, outputs, store.size, kept)
    parts = []
    for share, output, mapping in zip(shares, outputs, ids, strict=True):
        group = output.store
        group.died[: group.size][group.died[: group.size] > last_kept] = -1
        if truncated:  # the sequential run goes on from here: forget what a final pass measured
            group.has_redundant[: group.size] = False
            if not slicer.settings.needs_child_measures:
                group.status[: group.size] = UNKNOWN
                group.lower[: group.size], group.upper[: group.size] = -np.inf, np.inf
        store.update(share, group, np.arange(len(share)))
        children = group.first_child[: group.size]
        group.first_child[: group.size] = np.where(children >= 0, mapping[children], -1)
        store.first_child[share] = group.first_child[: len(share)]
        new = np.arange(len(share), group.size)
        new = new[group.born[new] <= last_kept]
        group.parent[new] = mapping[group.parent[new]]
        parts.append((group, new, mapping[new]))
    store.place(parts)
    for records in list(zip(*(output.steps for output in outputs), strict=False))[:kept]:
        slicer.steps.append(_merged_step(records, ids))
    slicer.alive = store.alive_ids()
    return kept
