"""Slicing a domain by a sequence of joints: a fresh run (``slice_blocks``) or a run resumed from
step k of an earlier one (``resume_slice``), sequential or in parallel processes.

The work of one joint step is ``subdivision.Slicer``'s (section 2, Fig. 12); ``parallel`` shares
independent lineages out among processes. This module chooses between them, finishes the run
(the final blocks' measures, excavation, clustering, Eq. 8) and gathers the ``SliceResult``.
A ``SliceMonitor`` hears of every step and can cancel the run (``progress``).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from concurrent.futures import Executor

import numpy as np

from ..geometry.block import Faces
from ..geometry.joint import Joint, shared_prefix
from ..geometry.tolerance import Tolerances
from ..lp.highs import LPSolver
from .parallel import slice_in_parallel
from .progress import UNWATCHED, Progress, SliceMonitor
from .result import SliceResult
from .settings import SliceSettings
from .store import BlockStore
from .subdivision import Slicer, slice_sequentially

__all__ = ["resume_slice", "slice_blocks", "unchanged_steps"]


def _complete(
    slicer: Slicer,
    joints: Sequence[Joint],
    first_step: int,
    excavations: Sequence[Faces],
    stop_after: int | None,
    started: float,
    workers: int,
    domain_lps: int,
    executor: Executor | None = None,
) -> SliceResult:
    """Introduce the joints from ``first_step`` on, finish, and gather the result."""
    last = len(joints) if stop_after is None else min(stop_after, len(joints))
    processes = 1
    if workers > 1 or executor is not None:
        final = stop_after is None
        measured_lps, processes = slice_in_parallel(
            slicer, joints, first_step, last, workers, final, executor
        )
    else:
        slice_sequentially(slicer, joints, first_step, last)
        before = slicer.lp.solves
        if stop_after is None:
            done = slicer.steps[-1].step if slicer.steps else 0
            slicer.monitor.step_done(
                Progress(done, len(joints), slicer.alive_count, slicer.lp.solves, phase="final")
            )
            slicer.measure_final()
        measured_lps = slicer.lp.solves - before
    if stop_after is None:
        slicer.finish(excavations, measured_lps)
    # Every LP belongs to a step but the domain's measures and, unless a redundancy step took
    # them, the final blocks' measures.
    in_redundancy_step = slicer.settings.redundancy == "end" and stop_after is None
    outside_steps = domain_lps + (0 if in_redundancy_step else measured_lps)
    return SliceResult(
        dimension=slicer.blocks[0].dimension,
        settings=slicer.settings,
        tolerances=slicer.tol,
        joints=tuple(joints),
        blocks=slicer.blocks,
        steps=slicer.steps,
        lp_solves=sum(step.lp_solves for step in slicer.steps) + outside_steps,
        seconds=time.perf_counter() - started,
        stopped=slicer.stopped,
        processes=processes,
    )


def slice_blocks(
    domain: Faces,
    joints: Sequence[Joint],
    settings: SliceSettings,
    excavations: Sequence[Faces] = (),
    tolerances: Tolerances | None = None,
    stop_after: int | None = None,
    workers: int = 1,
    monitor: SliceMonitor = UNWATCHED,
    executor: Executor | None = None,
) -> SliceResult:
    """Slice the convex ``domain`` by ``joints``, introduced in the given order.

    ``stop_after=k`` introduces only the first k joints and skips the final passes, so the
    result's blocks are exactly those alive after step k of a full run. ``workers > 1`` slices
    independent lineages in that many processes, or in that many groups on ``executor`` (anything
    with ``concurrent.futures``' ``map``: a Dask cluster's, ``cluster.dask_executor``); the
    result is the same, block for block. ``settings.lp_backend`` says who solves the LPs.
    ``monitor`` hears of every step and may cancel the run (raising ``progress.Cancelled``).
    """
    started = time.perf_counter()
    if tolerances is None:
        lower, upper = _box_of(domain)
        tolerances = Tolerances.for_domain(lower, upper)
    store = BlockStore(domain, joints)
    count = len(domain)
    store.add_blocks(np.arange(count, dtype=np.int32), np.array([count]), 0, -1, 0, False)  # block 0
    slicer = Slicer(settings, tolerances, store, [], monitor=monitor)
    if settings.needs_child_measures:
        slicer.measure_domain()
    return _complete(slicer, joints, 1, excavations, stop_after, started, workers, slicer.lp.solves, executor)


def resume_slice(
    previous: SliceResult,
    step: int,
    joints: Sequence[Joint],
    excavations: Sequence[Faces] = (),
    stop_after: int | None = None,
    monitor: SliceMonitor = UNWATCHED,
) -> SliceResult:
    """Re-slice from step ``step`` of ``previous`` with a new joint sequence.

    ``joints[:step]`` must be the joints ``previous`` introduced in its first ``step`` steps
    (a stereonet drag changes one joint: resume from the step before it; ``unchanged_steps``
    finds that step). The result is the same as a fresh ``slice_blocks`` run — same blocks, same
    ids — for a fraction of the LPs. ``previous`` is not changed, even by a cancelled run.
    """
    started = time.perf_counter()
    if step > previous.joint_steps:
        raise ValueError(
            f"cannot resume from step {step}: the previous run introduced {previous.joint_steps}"
        )
    old = previous.blocks.store
    store = old.copy(int(np.count_nonzero(old.born[: old.size] <= step)))  # ids are in birth order
    store.set_joints(joints)
    revived = store.alive_after(step)
    store.died[revived], store.removed[revived], store.cluster[revived] = -1, False, -1
    store.has_redundant[revived] = False
    slicer = Slicer(
        previous.settings, previous.tolerances, store, list(previous.steps[:step]), monitor=monitor
    )
    domain_lps = 2 * previous.dimension + 1 if previous.settings.needs_child_measures else 0  # Eq. 18, Eq. 17
    return _complete(slicer, joints, step + 1, excavations, stop_after, started, 1, domain_lps)


def unchanged_steps(previous: SliceResult, joints: Sequence[Joint], settings: SliceSettings) -> int:
    """How many of ``previous``'s joint steps a run of ``joints`` with ``settings`` would repeat.

    That is the number of leading joints both sequences share (``same_joint``), at most the
    steps ``previous`` finished; 0 when the settings differ. ``resume_slice(previous, k, joints)``
    with this ``k`` gives the same result as a fresh run, re-slicing only what the edit reached.
    """
    if previous.settings != settings:
        return 0
    return shared_prefix(previous.joints[: previous.joint_steps], joints)


def _box_of(domain: Faces) -> tuple[np.ndarray, np.ndarray]:
    """The extents of a domain given as faces (Eq. 17), for scaling the tolerances."""
    dim = domain.dimension
    rough = Tolerances(length=1.0, origin=tuple([0.0] * dim))
    measures = LPSolver(rough).measures(domain)
    return measures.lower, measures.upper
