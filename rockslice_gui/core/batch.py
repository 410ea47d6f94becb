"""The LPs of one joint step as batches: one compiled call for all of them, HiGHS for the doubtful.

The slicer hands over, per joint step, every tested block's Eq. 7 / Eq. 16 LP at once, then
every child's Eq. 18 and Eq. 17 LPs, and at the end every final block's Eq. 8 LPs. ``lpkernel``
solves each batch in compiled code. A decision the kernel cannot vouch for is taken by a
reference solver instead — HiGHS (``LPSolver``) — on the same LP:

* the kernel did not end optimal (any other status), or its final basis is poorly conditioned
  (``TRUSTED_CONDITION``), or its point violates a row (``TRUSTED_VIOLATION``);
* the decision lies within ``CONFIRM_MARGIN`` of its threshold: ``|s + cut|`` (Eq. 7 / 16),
  ``|max a_i . x - d_i - threshold|`` (Eq. 8), ``|2 r - min_size|`` and the aspect ratio's
  distance from ``max_aspect`` (Eq. 17 / 18).

Outside the margin the kernel's decision is HiGHS's: both solve the same rows, the kernel's
error is below ``TRUSTED_CONDITION`` x machine epsilon (well under the margin) and HiGHS's below
its 1e-7 tolerances, so both lie on the same side of the threshold. ``tests/test_lpkernel.py``
checks this on 100,000 random LPs of every kind. The numbers recorded (``s``, witness points,
centres, extents) are the kernel's whenever it ended optimal and the reference, if asked,
agreed within ``AGREEMENT``; otherwise the reference's. So every backend records the same
numbers and takes the same decisions:

* ``batched`` (the default): the kernel, and HiGHS for the doubtful decisions;
* ``highs``: HiGHS solves every LP and takes every decision (the previous engine's cost);
* ``scipy``: a cold ``scipy.optimize.linprog`` per LP takes every decision (the baseline).

All work is in the centred, unit-diagonal coordinates of ``Tolerances``. ``solves`` counts the
method's LPs (objectives optimised) whichever solver answered; ``confirmed`` the LPs a reference
solver re-solved.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import lpkernel
from .block import BlockMeasures, Faces
from .joint import Joint
from .lp import (
    _RAY_MARGIN,
    LPResult,
    LPSolver,
    ScipyLPSolver,
    inherited_optima,
    intersection_lp,
    scaled_offsets,
)
from .progress import CHECK_EVERY, UNWATCHED, SliceMonitor
from .settings import LP_BACKENDS, SliceSettings
from .tolerance import Tolerances

__all__ = ["AGREEMENT", "CONFIRM_MARGIN", "BatchSolver", "Intersections", "intersection_rows"]

CONFIRM_MARGIN = 1e-6
"""A decision closer than this to its threshold (in units of the domain's diagonal) is HiGHS's."""
TRUSTED_CONDITION = 1e8
TRUSTED_VIOLATION = 1e-11
AGREEMENT = 1e-9
"""How close (domain diagonals) a reference's answer must be to the kernel's for the kernel's
numbers to be recorded."""


@dataclass(frozen=True)
class Intersections:
    """Eq. 7 / Eq. 16 for a batch of blocks: status, ``s`` and witness (global), and the decision."""

    status: list[str]
    s: np.ndarray
    points: np.ndarray
    cuts: np.ndarray


def intersection_rows(
    faces: Sequence[Faces], joint: Joint, use_extent: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rows of every block's Eq. 7 / Eq. 16 LP stacked: ``(normals, offsets, starts)`` with
    block ``k``'s rows from ``starts[k]`` to ``starts[k + 1]``. Block ``k``'s rows are exactly
    those of ``lp.intersection_lp`` (``subdivision.joint_lp``): its faces, then the polygon's edges."""
    parts_n: list[np.ndarray] = []
    parts_d: list[np.ndarray] = []
    edges = 0
    for block in faces:
        parts_n.append(block.normals)
        parts_d.append(block.offsets)
        if use_extent:
            parts_n.append(joint.extent.edge_normals)
            parts_d.append(joint.extent.edge_offsets)
    if use_extent:
        edges = len(joint.extent.edge_offsets)
    counts = np.array([len(block) + edges for block in faces], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)])
    dim = joint.dimension
    if not faces:
        return np.zeros((0, dim)), np.zeros(0), starts
    return np.concatenate(parts_n), np.concatenate(parts_d), starts


class _Batch:
    """The argument arrays of ``lpkernel.solve_batch`` for ``count`` LPs in ``width`` variables."""

    def __init__(self, count: int, dim: int) -> None:
        width = dim + 1
        self.lo = np.zeros(count, dtype=np.int64)
        self.hi = np.zeros(count, dtype=np.int64)
        self.slack = np.zeros(count, dtype=bool)
        self.has_plane = np.zeros(count, dtype=bool)
        self.planes = np.zeros((count, dim))
        self.plane_offsets = np.zeros(count)
        self.costs = np.zeros((count, width))
        self.starts = np.zeros((count, width))
        self.points = np.zeros((count, width))
        self.status = np.zeros(count, dtype=np.int64)
        self.condition = np.zeros(count)
        self.violation = np.zeros(count)
        self.multiplier = np.zeros(count)

    def solve(self, normals: np.ndarray, offsets: np.ndarray, monitor: SliceMonitor, per_check: int) -> None:
        off = np.zeros(len(offsets), dtype=bool)
        count = len(self.lo)
        for first in range(0, count, per_check):
            monitor.check()
            lpkernel.solve_batch(
                normals, offsets, off, self.lo, self.hi, self.slack, self.has_plane, self.planes,
                self.plane_offsets, self.costs, self.starts, first, min(count, first + per_check),
                self.points, self.status, self.condition, self.violation, self.multiplier,
            )  # fmt: skip

    @property
    def trusted(self) -> np.ndarray:
        return (
            (self.status == lpkernel.OPTIMAL)
            & (self.condition < TRUSTED_CONDITION)
            & (self.violation < TRUSTED_VIOLATION)
        )


class BatchSolver:
    """The method's LPs for the blocks of one domain, in batches, with the backend's checks."""

    def __init__(self, tolerances: Tolerances, settings: SliceSettings) -> None:
        if settings.lp_backend not in LP_BACKENDS:
            raise ValueError(f"unknown LP backend {settings.lp_backend!r}; expected one of {LP_BACKENDS}")
        self.tolerances = tolerances
        self.settings = settings
        self.reference: LPSolver = (
            ScipyLPSolver(tolerances) if settings.lp_backend == "scipy" else LPSolver(tolerances)
        )
        self._every = settings.lp_backend != "batched"
        self._origin = np.asarray(tolerances.origin, dtype=float)
        self._scale = tolerances.length
        self.solves = 0
        self.confirmed = 0
        self.disagreements = 0

    def _scaled(self, points: np.ndarray) -> np.ndarray:
        return (points - self._origin) / self._scale

    def _global(self, points: np.ndarray) -> np.ndarray:
        return self._origin + self._scale * points

    def _confirm(self, solve):
        """Run a reference solve, counting it as a confirmation, not as another LP of the method."""
        before = self.reference.solves
        try:
            return solve()
        finally:
            self.confirmed += self.reference.solves - before

    # ---- Eq. 7 / Eq. 16 --------------------------------------------------------------------
    def intersections(
        self, faces: Sequence[Faces], joint: Joint, use_extent: bool, monitor: SliceMonitor = UNWATCHED
    ) -> Intersections:
        """Eq. 7 (or Eq. 16 with the polygon's edges) between ``joint`` and every block of ``faces``."""
        count, dim = len(faces), joint.dimension
        normals, offsets, starts = intersection_rows(faces, joint, use_extent)
        batch = _Batch(count, dim)
        batch.lo, batch.hi = starts[:-1], starts[1:]
        batch.slack[:] = True
        batch.has_plane[:] = True
        batch.planes[:] = joint.normal
        batch.plane_offsets[:] = scaled_offsets(
            joint.normal, np.float64(joint.offset), self._origin, self._scale
        )
        batch.costs[:, dim] = 1.0
        batch.solve(
            normals, scaled_offsets(normals, offsets, self._origin, self._scale), monitor, CHECK_EVERY
        )
        self.solves += count
        cut = self.tolerances.relative_cut
        s = batch.points[:, dim]
        trusted = batch.trusted
        doubtful = ~trusted | (np.abs(s + cut) <= CONFIRM_MARGIN) | self._every
        status = ["optimal"] * count
        s_global = s * self._scale
        points = self._global(batch.points[:, :dim])
        cuts = trusted & (s < -cut)
        for n, k in enumerate(np.flatnonzero(doubtful)):
            if n % CHECK_EVERY == 0:
                monitor.check()
            model = intersection_lp(
                faces[k],
                joint.normal,
                joint.offset,
                joint.extent.edge_normals if use_extent else None,
                joint.extent.edge_offsets if use_extent else None,
            )
            answer: LPResult = self._confirm(lambda model=model: self.reference.solve_intersection(model))
            cuts[k] = answer.optimal and answer.objective < -self.tolerances.cut
            if (
                trusted[k]
                and answer.optimal
                and abs(answer.objective - s_global[k]) <= AGREEMENT * self._scale
            ):
                continue
            self.disagreements += int(trusted[k])
            status[k], s_global[k], points[k] = answer.status, answer.objective, answer.point
        s_global[[st != "optimal" for st in status]] = np.nan
        return Intersections(status, s_global, points, cuts)

    # ---- Eq. 18 and Eq. 17 -----------------------------------------------------------------
    def measures(
        self,
        faces: Sequence[Faces],
        parents: Sequence[BlockMeasures | None],
        monitor: SliceMonitor = UNWATCHED,
    ) -> tuple[list[BlockMeasures], list[BlockMeasures], np.ndarray]:
        """Eq. 18 then Eq. 17 for every block of ``faces``, each the child of ``parents[k]`` (or
        ``None``) and keeping the parent's optima its new face leaves feasible (``inherited_optima``).

        Returns the measures to record, the measures to decide by (the reference's where it was
        asked: min size, aspect, a failed LP) and the LPs each block cost.
        """
        count = len(faces)
        if not count:
            return [], [], np.zeros(0, dtype=np.int64)
        dim = faces[0].dimension
        sides = 2 * dim
        centre_kept = np.zeros(count, dtype=bool)
        extent_kept = np.zeros((count, sides), dtype=bool)
        for k, parent in enumerate(parents):
            if parent is not None and parent.optimal:
                centre_kept[k], extent_kept[k] = inherited_optima(faces[k], parent)
        normals = np.concatenate([f.normals for f in faces])
        offsets = np.concatenate([f.offsets for f in faces])
        offsets = scaled_offsets(normals, offsets, self._origin, self._scale)
        starts = np.concatenate([[0], np.cumsum([len(f) for f in faces])]).astype(np.int64)
        # Eq. 18: minimise t subject to a_i . x - t <= d_i
        centres = np.zeros((count, dim))
        radii = np.zeros(count)
        ok = np.ones(count, dtype=bool)
        solve = np.flatnonzero(~centre_kept)
        cheb = _Batch(len(solve), dim)
        cheb.lo, cheb.hi = starts[solve], starts[solve + 1]
        cheb.slack[:] = True
        cheb.costs[:, dim] = 1.0
        for n, k in enumerate(solve):
            parent = parents[k]
            if parent is not None and parent.optimal:
                cheb.starts[n, :dim] = self._scaled(parent.chebyshev_centre)
        cheb.solve(normals, offsets, monitor, CHECK_EVERY)
        scaled_centres = np.zeros((count, dim))
        scaled_centres[solve] = cheb.points[:, :dim]
        centres[solve] = self._global(cheb.points[:, :dim])
        radii[solve] = -cheb.points[:, dim] * self._scale
        ok[solve] = cheb.trusted
        for k in np.flatnonzero(centre_kept):  # kept exactly, as the reference keeps them
            centres[k], radii[k] = parents[k].chebyshev_centre, parents[k].inscribed_radius
            scaled_centres[k] = self._scaled(centres[k])
        # Eq. 17: minimise +/- x_k subject to a_i . x <= d_i, from the Chebyshev centre
        blocks, which = np.nonzero(~extent_kept & ok[:, None])
        ext = _Batch(len(blocks), dim)
        ext.lo, ext.hi = starts[blocks], starts[blocks + 1]
        ext.costs[np.arange(len(blocks)), which // 2] = np.where(which % 2 == 0, 1.0, -1.0)
        ext.starts[:, :dim] = scaled_centres[blocks]
        ext.solve(normals, offsets, monitor, CHECK_EVERY)
        extremes = np.full((count, sides, dim), np.nan)
        for k in np.flatnonzero(extent_kept.any(axis=1)):
            extremes[k, extent_kept[k]] = parents[k].extreme_points[extent_kept[k]]
        extremes[blocks, which] = self._global(ext.points[:, :dim])
        np.logical_and.at(ok, blocks, ext.trusted)
        lps = (~centre_kept).astype(np.int64) + (~extent_kept).sum(axis=1)
        self.solves += int(lps.sum())
        recorded: list[BlockMeasures] = []
        deciding: list[BlockMeasures] = []
        for k in range(count):
            measures = self._measures_from(centres[k], radii[k], extremes[k]) if ok[k] else None
            if measures is not None and not self._every and not self._near_threshold(measures):
                recorded.append(measures)
                deciding.append(measures)
                continue
            if k % CHECK_EVERY == 0:
                monitor.check()
            answer, _ = self._confirm(lambda k=k: self.reference.analyse(faces[k], False, parent=parents[k]))
            deciding.append(answer)
            agrees = measures is not None and answer.optimal and _agree(measures, answer, self._scale)
            self.disagreements += int(measures is not None and not agrees)
            recorded.append(measures if agrees else answer)
        return recorded, deciding, lps

    @staticmethod
    def _measures_from(centre: np.ndarray, radius: float, extremes: np.ndarray) -> BlockMeasures:
        """Measures from global optima: the extents are the extreme points' own coordinates."""
        axes = np.arange(centre.shape[0])
        lower, upper = extremes[2 * axes, axes], extremes[2 * axes + 1, axes]
        return BlockMeasures("optimal", centre, float(radius), lower, upper, extremes)

    def _near_threshold(self, measures: BlockMeasures) -> bool:
        """Whether a min-size or aspect decision on these measures is within the margin."""
        settings, margin = self.settings, CONFIRM_MARGIN * self._scale
        radius = measures.inscribed_radius
        if settings.checks_min_size and abs(2.0 * radius - settings.min_size) <= margin:
            return True
        if settings.max_aspect is not None:
            return abs(measures.sphere_radius - settings.max_aspect * radius) <= margin * (
                1 + settings.max_aspect
            )
        return False

    # ---- Eq. 8 -------------------------------------------------------------------------------
    def redundant_faces(
        self, faces: Sequence[Faces], measures: Sequence[BlockMeasures], monitor: SliceMonitor = UNWATCHED
    ) -> tuple[list[np.ndarray], np.ndarray]:
        """Eq. 8 for every face of every block (``LPSolver.redundant_faces``, same decisions):
        the redundant-face masks and the LPs each block cost."""
        count = len(faces)
        lps = np.zeros(count, dtype=np.int64)
        masks: list[np.ndarray | None] = [None] * count
        batched = [k for k in range(count) if not self._every and measures[k].optimal]
        for n, k in enumerate(sorted(set(range(count)) - set(batched))):
            if n % CHECK_EVERY == 0:
                monitor.check()
            before = self.reference.solves
            masks[k] = self.reference.redundant_faces(faces[k], measures[k])
            lps[k] = self.reference.solves - before
        if batched:
            found = self._redundant_batched(
                [faces[k] for k in batched], [measures[k] for k in batched], monitor
            )
            for k, (mask, count_k) in zip(batched, found, strict=True):
                masks[k], lps[k] = mask, count_k
        self.solves += int(lps.sum())
        return masks, lps

    def _redundant_batched(
        self, faces: Sequence[Faces], measures: Sequence[BlockMeasures], monitor: SliceMonitor
    ) -> list[tuple[np.ndarray, int]]:
        count = len(faces)
        normals = np.concatenate([f.normals for f in faces])
        offsets = scaled_offsets(
            normals, np.concatenate([f.offsets for f in faces]), self._origin, self._scale
        )
        starts = np.concatenate([[0], np.cumsum([len(f) for f in faces])]).astype(np.int64)
        lo, hi = starts[:-1], starts[1:]
        centres = self._scaled(np.array([m.chebyshev_centre for m in measures]))
        lowers = self._scaled(np.array([m.lower for m in measures]))
        uppers = self._scaled(np.array([m.upper for m in measures]))
        threshold = self.tolerances.relative_redundancy
        settled = np.zeros(len(offsets), dtype=np.int8)
        lpkernel.settle_by_measures(
            normals, offsets, lo, hi, centres, lowers, uppers, threshold, _RAY_MARGIN * threshold, settled
        )
        resume = lo.copy()
        off = np.zeros(len(offsets), dtype=bool)
        redundant = np.zeros(len(offsets), dtype=bool)
        pending = np.full(count, -1, dtype=np.int64)
        lps = np.zeros(count, dtype=np.int64)
        remaining = np.arange(count)
        while len(remaining):
            for first in range(0, len(remaining), CHECK_EVERY):
                monitor.check()
                part = remaining[first : first + CHECK_EVERY]
                sub_pending = np.full(len(part), -1, dtype=np.int64)
                sub_lps = np.zeros(len(part), dtype=np.int64)
                sub_resume = resume[part]
                lpkernel.redundancy_batch(
                    normals, offsets, lo[part], hi[part], centres[part], settled, threshold, CONFIRM_MARGIN,
                    TRUSTED_CONDITION, TRUSTED_VIOLATION, sub_resume, off, redundant, sub_pending, sub_lps,
                )  # fmt: skip
                resume[part], pending[part] = sub_resume, sub_pending
                lps[part] += sub_lps
            waiting = np.flatnonzero(pending >= 0)
            for k in waiting:
                row = pending[k]
                face = int(row - lo[k])
                without = off[lo[k] : hi[k]].copy()
                found = self._confirm(
                    lambda k=k, face=face, without=without: self.reference.redundant_without(
                        faces[k], face, without
                    )
                )
                redundant[row] = off[row] = found
                lps[k] += 1
                resume[k] = row + 1
                pending[k] = -1
            remaining = waiting
        return [(redundant[lo[k] : hi[k]].copy(), int(lps[k])) for k in range(count)]


def _agree(kernel: BlockMeasures, reference: BlockMeasures, scale: float) -> bool:
    """Whether a reference's measures are the kernel's, within ``AGREEMENT``."""
    limit = AGREEMENT * scale
    return bool(
        abs(kernel.inscribed_radius - reference.inscribed_radius) <= limit
        and np.all(np.abs(kernel.lower - reference.lower) <= limit)
        and np.all(np.abs(kernel.upper - reference.upper) <= limit)
    )
