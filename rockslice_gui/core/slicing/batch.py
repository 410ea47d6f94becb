"""The LPs of one joint step as batches: one compiled call for all of them, HiGHS for the doubtful.

The slicer hands over, per joint step, every tested block's Eq. 7 / Eq. 16 LP at once, then
every child's Eq. 18 and Eq. 17 LPs, and at the end every final block's Eq. 8 LPs. ``lp.kernel``
solves each batch in compiled code. A decision the kernel cannot vouch for is taken by a
reference solver instead — HiGHS (``LPSolver``) — on the same LP:

* the kernel did not end optimal (any other status), or its final basis is poorly conditioned
  (``TRUSTED_CONDITION``), or its point violates a row (``TRUSTED_VIOLATION``);
* an Eq. 8 decision lies within ``CONFIRM_MARGIN`` of its threshold
  (``|max a_i . x - d_i - threshold|``); HiGHS then has it certified exactly (``LPSolver``).

A decision whose float answer (the kernel's, or HiGHS's where it was asked) lies within
``CONFIRM_MARGIN`` of its threshold is made exactly, in rational arithmetic on the float data
as given (``certify``, ``lp.exact``: exact for the given floating-point planes): ``|s + cut|``
(Eq. 7 / 16), ``|2 r - min_size|`` and the aspect ratio's distance from ``max_aspect`` (Eq. 17 /
18). So are a block's centre that the float filter does not prove strictly inside it, and an
Eq. 17 extent of the kernel's that its dual bound does not prove within the culling slack
(``lp.filters``). Outside the margin the kernel's decision is HiGHS's and the exact one: the
kernel's error is below ``TRUSTED_CONDITION`` x machine epsilon (well under the margin) and
HiGHS's below its tolerances (``lp.FEASIBILITY_TOLERANCE``, 1e-10), so all lie on the same side
of the threshold. ``tests/test_lpkernel.py`` checks this on 100,000 random LPs of every kind. The
numbers recorded (``s``, witness points, centres, extents) are the kernel's whenever it ended
optimal and the reference, if asked, agreed within ``AGREEMENT`` (and, for Eq. 7 / 16, on which
side of ``-cut`` the slack lies: the recorded ``s`` is always the witness of the decision
taken); otherwise the reference's, or the exact ones where a certificate found the float ones
wrong. So every backend records the same numbers and takes the same decisions:

* ``batched`` (the default): the kernel, and HiGHS for the doubtful decisions;
* ``highs``: HiGHS solves every LP and takes every decision (the previous engine's cost);
* ``scipy``: a cold ``scipy.optimize.linprog`` per LP takes every decision (the baseline).

All work is in the centred, unit-diagonal coordinates of ``Tolerances``. ``solves`` counts the
method's LPs (objectives optimised) whichever solver answered; ``confirmed`` the LPs a reference
solver re-solved; ``certified`` the decisions made exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.block import BlockMeasures, Faces, flat_ranges
from ..geometry.joint import Joint
from ..geometry.tolerance import Tolerances
from ..geometry.tolerance import fixed_order_dots as _dots
from ..lp import exact, filters, kernel
from ..lp.highs import LPSolver, ScipyLPSolver
from ..lp.programs import RAY_MARGIN, LPResult, intersection_lp, scaled_offsets
from . import certify
from .progress import CHECK_EVERY, UNWATCHED, SliceMonitor
from .settings import SliceSettings

__all__ = [
    "AGREEMENT",
    "CONFIRM_MARGIN",
    "BatchSolver",
    "Intersections",
    "MeasureArrays",
    "Rows",
    "intersection_rows",
]

CONFIRM_MARGIN = exact.DOUBT_MARGIN
"""A decision closer than this to its threshold (in units of the domain's diagonal) is exact."""
TRUSTED_CONDITION = 1e8
TRUSTED_VIOLATION = 1e-11
AGREEMENT = 1e-7
"""How close (domain diagonals) a reference's answer must be to the kernel's for the kernel's
numbers to be recorded (and then only if both lead to the same decision): HiGHS's default primal
feasibility tolerance, a thousand times the 1e-10 the LP layer asks of it, so a reference that
agrees to this is the same optimum, and the kernel's more exact numbers are recorded."""


@dataclass(frozen=True)
class Rows:
    """Blocks' faces as LP rows, stacked: block ``k``'s rows are ``starts[k]`` to ``starts[k + 1]``."""

    normals: np.ndarray
    offsets: np.ndarray
    starts: np.ndarray

    def __len__(self) -> int:
        return len(self.starts) - 1

    def faces(self, k: int) -> Faces:
        """Block ``k``'s rows as ``Faces`` (for a reference solver: only the half-spaces count)."""
        lo, hi = self.starts[k], self.starts[k + 1]
        count = int(hi - lo)
        zeros = np.zeros(count)
        return Faces(self.normals[lo:hi], self.offsets[lo:hi], zeros.astype(np.int8), zeros.astype(np.int32),
                     zeros, zeros)  # fmt: skip


def intersection_rows(rows: Rows, joint: Joint, use_extent: bool) -> Rows:
    """Every block's Eq. 7 / Eq. 16 rows: exactly those of ``lp.intersection_lp``
    (``subdivision.joint_lp``), the block's faces then the joint polygon's edges."""
    if not use_extent:
        return rows
    edge_normals, edge_offsets = joint.extent.edge_normals, joint.extent.edge_offsets
    edges, count = len(edge_offsets), len(rows)
    sizes = np.diff(rows.starts) + edges
    starts = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    total = int(starts[-1])
    is_edge = np.zeros(total, dtype=bool)
    is_edge[flat_ranges(starts[1:] - edges, np.full(count, edges))] = True
    normals = np.empty((total, rows.normals.shape[1]))
    offsets = np.empty(total)
    normals[~is_edge], offsets[~is_edge] = rows.normals, rows.offsets
    normals[is_edge], offsets[is_edge] = np.tile(edge_normals, (count, 1)), np.tile(edge_offsets, count)
    return Rows(normals, offsets, starts)


@dataclass
class MeasureArrays:
    """Eq. 18 and Eq. 17 for a batch of blocks, as arrays (global coordinates); ``ok`` where every
    LP ended optimal, else ``status`` says how one ended."""

    ok: np.ndarray
    status: list[str]
    centres: np.ndarray
    radii: np.ndarray
    lowers: np.ndarray
    uppers: np.ndarray
    extremes: np.ndarray
    certified: np.ndarray | None = None
    """Where the measures were certified exactly (``certify.measures``); ``None``: nowhere."""

    def one(self, k: int) -> BlockMeasures:
        return BlockMeasures(
            self.status[k],
            self.centres[k],
            float(self.radii[k]),
            self.lowers[k],
            self.uppers[k],
            self.extremes[k],
        )

    def set_one(self, k: int, measures: BlockMeasures) -> None:
        self.ok[k], self.status[k] = measures.optimal, measures.status
        self.centres[k], self.radii[k] = measures.chebyshev_centre, measures.inscribed_radius
        self.lowers[k], self.uppers[k], self.extremes[k] = (
            measures.lower,
            measures.upper,
            measures.extreme_points,
        )

    @property
    def sphere_radii(self) -> np.ndarray:
        return np.sqrt(_dots(self.uppers - self.lowers, self.uppers - self.lowers)) / 2.0

    def copy(self) -> MeasureArrays:
        return MeasureArrays(
            self.ok.copy(), list(self.status), self.centres.copy(), self.radii.copy(), self.lowers.copy(),
            self.uppers.copy(), self.extremes.copy(),
            None if self.certified is None else self.certified.copy(),
        )  # fmt: skip


@dataclass(frozen=True)
class Intersections:
    """Eq. 7 / Eq. 16 for a batch of blocks: status, ``s`` and witness (global), the decision, and
    where it was certified exactly."""

    status: list[str]
    s: np.ndarray
    points: np.ndarray
    cuts: np.ndarray
    certified: np.ndarray


class _Batch:
    """The argument arrays of ``kernel.solve_batch`` for ``count`` LPs."""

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

    def solve(self, normals: np.ndarray, offsets: np.ndarray, monitor: SliceMonitor) -> None:
        """Solve the batch, ``CHECK_EVERY`` LPs a call, looking at the cancel flag between calls."""
        off = np.zeros(len(offsets), dtype=bool)
        count = len(self.lo)
        for first in range(0, count, CHECK_EVERY):
            monitor.check()
            kernel.solve_batch(
                normals, offsets, off, self.lo, self.hi, self.slack, self.has_plane, self.planes,
                self.plane_offsets, self.costs, self.starts, first, min(count, first + CHECK_EVERY),
                self.points, self.status, self.condition, self.violation,
            )  # fmt: skip

    @property
    def trusted(self) -> np.ndarray:
        return (
            (self.status == kernel.OPTIMAL)
            & (self.condition < TRUSTED_CONDITION)
            & (self.violation < TRUSTED_VIOLATION)
        )


class BatchSolver:
    """The method's LPs for the blocks of one domain, in batches, with the backend's checks."""

    def __init__(self, tolerances: Tolerances, settings: SliceSettings) -> None:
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
        self.certified = 0
        self.disagreements = 0

    def _scaled(self, points: np.ndarray) -> np.ndarray:
        return (points - self._origin) / self._scale

    def _global(self, points: np.ndarray) -> np.ndarray:
        return self._origin + self._scale * points

    def _confirm(self, solve):
        """Run a reference solve, counted as a confirmation, not as another LP of the method."""
        before = self.reference.solves
        try:
            return solve()
        finally:
            self.confirmed += self.reference.solves - before

    # ---- Eq. 7 / Eq. 16 --------------------------------------------------------------------
    def intersections(
        self, rows: Rows, joint: Joint, use_extent: bool, monitor: SliceMonitor = UNWATCHED
    ) -> Intersections:
        """Eq. 7 (or Eq. 16 with the polygon's edges) between ``joint`` and every block of ``rows``."""
        count, dim = len(rows), joint.dimension
        lp_rows = intersection_rows(rows, joint, use_extent)
        batch = _Batch(count, dim)
        batch.lo, batch.hi = lp_rows.starts[:-1], lp_rows.starts[1:]
        batch.slack[:] = True
        batch.has_plane[:] = True
        batch.planes[:] = joint.normal
        batch.plane_offsets[:] = scaled_offsets(
            joint.normal, np.float64(joint.offset), self._origin, self._scale
        )
        batch.costs[:, dim] = 1.0
        offsets = scaled_offsets(lp_rows.normals, lp_rows.offsets, self._origin, self._scale)
        batch.solve(lp_rows.normals, offsets, monitor)
        self.solves += count
        cut = self.tolerances.relative_cut
        s = batch.points[:, dim]
        trusted = batch.trusted
        doubtful = ~trusted | self._every
        status = ["optimal"] * count
        s_global = s * self._scale
        points = self._global(batch.points[:, :dim])
        cuts = trusted & (s < -cut)
        edges = (joint.extent.edge_normals, joint.extent.edge_offsets) if use_extent else (None, None)
        for n, k in enumerate(np.flatnonzero(doubtful)):
            if n % CHECK_EVERY == 0:
                monitor.check()
            model = intersection_lp(rows.faces(k), joint.normal, joint.offset, *edges)
            answer: LPResult = self._confirm(lambda model=model: self.reference.solve_intersection(model))
            cuts[k] = answer.optimal and answer.objective < -self.tolerances.cut
            agree = (
                trusted[k]
                and answer.optimal
                and abs(answer.objective - s_global[k]) <= AGREEMENT * self._scale
            )
            if agree and bool(cuts[k]) == bool(s[k] < -cut):
                continue  # the kernel's s, which witnesses the same decision
            # Both within rounding of the threshold but on either side of it: the reference
            # decided, so its s is recorded as the witness (not a disagreement of the solvers).
            self.disagreements += int(trusted[k] and not agree)
            status[k], s_global[k], points[k] = answer.status, answer.objective, answer.point
        failed = np.array([st != "optimal" for st in status], dtype=bool)
        s_global[failed] = np.nan
        near = ~failed & (np.abs(s_global + self.tolerances.cut) <= CONFIRM_MARGIN * self._scale)
        certified = np.zeros(count, dtype=bool)
        if near.any():  # a proven floor above -cut settles "no cut" without the exact LP
            floors = np.full(count, -np.inf)
            at = np.flatnonzero(near)
            local = np.full(len(at), -np.inf)
            plane = np.ascontiguousarray(joint.normal)  # the signature loaded at import
            filters.slack_floors(lp_rows.normals, offsets, lp_rows.starts[at], lp_rows.starts[at + 1], plane,
                                 batch.plane_offsets[0], self._scaled(points[at]), 1.0, local)  # fmt: skip
            floors[at] = local
            proven = near & (floors > -cut)
            certified[proven], cuts[proven] = True, False
            near &= ~proven
            self.certified += int(proven.sum())
        for k in np.flatnonzero(near | failed):  # a failed float LP has an exact answer too
            model = intersection_lp(rows.faces(k), joint.normal, joint.offset, *edges)
            witness = points[k] if np.all(np.isfinite(points[k])) else np.asarray(joint.centre, dtype=float)
            agreement = AGREEMENT * self._scale
            answer = certify.intersection(model, witness, s_global[k], self.tolerances, agreement)
            if answer is None:
                continue
            self.certified += 1
            certified[k], cuts[k], status[k] = True, answer.cuts, "optimal"
            if answer.s is not None:
                s_global[k], points[k] = answer.s, answer.point
        return Intersections(status, s_global, points, cuts, certified)

    # ---- Eq. 18 and Eq. 17 -----------------------------------------------------------------
    def measures(
        self, rows: Rows, parents: MeasureArrays | None, monitor: SliceMonitor = UNWATCHED
    ) -> tuple[MeasureArrays, MeasureArrays, np.ndarray]:
        """Eq. 18 then Eq. 17 for every block of ``rows``; block ``k`` is a child of the block
        ``parents`` row ``k`` measures (its rows are the parent's and one more), or ``parents`` is
        ``None``. A child keeps the parent's optima its new face leaves feasible
        (``lp.inherited_optima``, here for the whole batch at once).

        Returns the measures to record, those to decide by (the reference's where it was asked:
        min size or aspect near their thresholds, a failed LP, or every LP but for ``batched``)
        and the LPs each block cost.
        """
        count, dim = len(rows), rows.normals.shape[1]
        sides = 2 * dim
        centre_kept = np.zeros(count, dtype=bool)
        extent_kept = np.zeros((count, sides), dtype=bool)
        if parents is not None and count:
            last = rows.starts[1:] - 1
            normal, offset = rows.normals[last], rows.offsets[last]
            centre_kept = parents.ok & (offset - _dots(normal, parents.centres) >= parents.radii)
            extent_kept = parents.ok[:, None] & (
                _dots(parents.extremes, normal[:, None, :]) <= offset[:, None]
            )
        offsets = scaled_offsets(rows.normals, rows.offsets, self._origin, self._scale)
        recorded = MeasureArrays(
            np.ones(count, dtype=bool), ["optimal"] * count, np.zeros((count, dim)), np.zeros(count),
            np.zeros((count, dim)), np.zeros((count, dim)), np.full((count, sides, dim), np.nan),
        )  # fmt: skip
        # Eq. 18: minimise t subject to a_i . x - t <= d_i, from the parent's centre
        solve = np.flatnonzero(~centre_kept)
        cheb = _Batch(len(solve), dim)
        cheb.lo, cheb.hi = rows.starts[solve], rows.starts[solve + 1]
        cheb.slack[:] = True
        cheb.costs[:, dim] = 1.0
        if parents is not None:
            with_parent = parents.ok[solve]
            cheb.starts[with_parent, :dim] = self._scaled(parents.centres[solve[with_parent]])
        cheb.solve(rows.normals, offsets, monitor)
        scaled_centres = np.zeros((count, dim))
        scaled_centres[solve] = cheb.points[:, :dim]
        recorded.centres[solve] = self._global(cheb.points[:, :dim])
        recorded.radii[solve] = -cheb.points[:, dim] * self._scale
        recorded.ok[solve] = cheb.trusted
        if parents is not None:  # the centres kept exactly, as the reference keeps them
            kept = np.flatnonzero(centre_kept)
            recorded.centres[kept], recorded.radii[kept] = parents.centres[kept], parents.radii[kept]
            scaled_centres[kept] = self._scaled(recorded.centres[kept])
        # Eq. 17: minimise +/- x_k subject to a_i . x <= d_i, from the Chebyshev centre
        blocks, which = np.nonzero(~extent_kept & recorded.ok[:, None])
        ext = _Batch(len(blocks), dim)
        ext.lo, ext.hi = rows.starts[blocks], rows.starts[blocks + 1]
        ext.costs[np.arange(len(blocks)), which // 2] = np.where(which % 2 == 0, 1.0, -1.0)
        ext.starts[:, :dim] = scaled_centres[blocks]
        ext.solve(rows.normals, offsets, monitor)
        gaps = np.zeros(len(blocks))
        filters.extent_gaps(rows.normals, offsets, ext.lo, ext.hi, ext.costs, ext.points, 1.0, gaps)
        loose = np.zeros((count, sides), dtype=bool)
        loose[blocks, which] = ext.trusted & (gaps > certify.EXTENT_SLACK * self.tolerances.relative_cut)
        if parents is not None:
            recorded.extremes[extent_kept] = parents.extremes[extent_kept]
        recorded.extremes[blocks, which] = self._global(ext.points[:, :dim])
        np.logical_and.at(recorded.ok, blocks, ext.trusted)
        axes = np.arange(dim)
        recorded.lowers[:] = recorded.extremes[:, 2 * axes, axes]
        recorded.uppers[:] = recorded.extremes[:, 2 * axes + 1, axes]
        lps = (~centre_kept).astype(np.int64) + (~extent_kept).sum(axis=1)
        self.solves += int(lps.sum())
        deciding = recorded.copy()
        doubtful = ~recorded.ok | self._near_threshold(recorded) | self._every
        for n, k in enumerate(np.flatnonzero(doubtful)):
            if n % CHECK_EVERY == 0:
                monitor.check()
            parent = parents.one(k) if parents is not None and parents.ok[k] else None
            answer, _ = self._confirm(
                lambda k=k, parent=parent: self.reference.analyse(rows.faces(k), False, parent)
            )
            deciding.set_one(k, answer)
            trusted = bool(recorded.ok[k])
            if not (trusted and answer.optimal and _agree(recorded, k, answer, self._scale)):
                self.disagreements += int(trusted)
                recorded.set_one(k, answer)
        self._certify_measures(rows, recorded, deciding, loose, monitor)
        return recorded, deciding, lps

    def _certify_measures(
        self,
        rows: Rows,
        recorded: MeasureArrays,
        deciding: MeasureArrays,
        loose: np.ndarray,
        monitor: SliceMonitor,
    ) -> None:
        """Certify exactly (``certify.measures``) the measures of the blocks whose centre the float
        filter does not prove strictly inside, whose refusal is near its threshold, or whose
        kernel extent is not proven within the culling slack (``loose``)."""
        ok = recorded.ok & deciding.ok
        with np.errstate(invalid="ignore"):
            margins = filters.interior_margins(rows.normals, rows.offsets, rows.starts, recorded.centres)
            near = self._near_threshold(deciding)
        centre = ok & ~(margins > 0.5 * recorded.radii)  # not proven deep inside: a sliver
        threshold = ~ok | near  # a failed float LP: every measure exactly
        extents = loose & ok[:, None]
        doubtful = np.flatnonzero(centre | threshold | extents.any(axis=1))
        certified = np.zeros(len(ok), dtype=bool)
        min_size = self.settings.min_size if self.settings.checks_min_size else None
        for n, k in enumerate(doubtful):
            if n % CHECK_EVERY == 0:
                monitor.check()
            doubts = certify.Doubts(bool(centre[k]), bool(threshold[k]), extents[k])
            faces, tolerances = rows.faces(k), self.tolerances
            kept, decided = certify.measures(faces, recorded.one(k), doubts, tolerances, min_size)
            recorded.set_one(k, kept)
            deciding.set_one(k, decided)
            certified[k] = True
        self.certified += len(doubtful)
        recorded.certified = deciding.certified = certified

    def _near_threshold(self, measures: MeasureArrays) -> np.ndarray:
        """Where a min-size or aspect decision on these measures is within the margin."""
        settings, margin = self.settings, CONFIRM_MARGIN * self._scale
        near = np.zeros(len(measures.ok), dtype=bool)
        if settings.checks_min_size:
            near |= np.abs(2.0 * measures.radii - settings.min_size) <= margin
        if settings.max_aspect is not None:
            gap = np.abs(measures.sphere_radii - settings.max_aspect * measures.radii)
            near |= gap <= margin * (1 + settings.max_aspect)
        return near

    # ---- Eq. 8 -------------------------------------------------------------------------------
    def redundant_faces(
        self, rows: Rows, measures: MeasureArrays, monitor: SliceMonitor = UNWATCHED
    ) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 8 for every face of every block (the decisions of ``LPSolver.redundant_faces``):
        the redundant-face mask over all rows and the LPs each block cost."""
        count = len(rows)
        lps = np.zeros(count, dtype=np.int64)
        redundant = np.zeros(len(rows.offsets), dtype=bool)
        by_reference = ~measures.ok | self._every
        for n, k in enumerate(np.flatnonzero(by_reference)):
            if n % CHECK_EVERY == 0:
                monitor.check()
            before = self.reference.solves
            found = self.reference.redundant_faces(rows.faces(k), measures.one(k) if measures.ok[k] else None)
            redundant[rows.starts[k] : rows.starts[k + 1]] = found
            lps[k] = self.reference.solves - before
        batched = np.flatnonzero(~by_reference)
        if len(batched):
            self._redundant_batched(rows, measures, batched, redundant, lps, monitor)
        self.solves += int(lps.sum())
        return redundant, lps

    def _redundant_batched(
        self,
        rows: Rows,
        measures: MeasureArrays,
        blocks: np.ndarray,
        redundant: np.ndarray,
        lps: np.ndarray,
        monitor: SliceMonitor,
    ) -> None:
        normals = rows.normals
        offsets = scaled_offsets(normals, rows.offsets, self._origin, self._scale)
        lo, hi = rows.starts[blocks], rows.starts[blocks + 1]
        centres = self._scaled(measures.centres[blocks])
        threshold = self.tolerances.relative_redundancy
        settled = np.zeros(len(offsets), dtype=np.int8)
        kernel.settle_by_measures(
            normals, offsets, lo, hi, centres, self._scaled(measures.lowers[blocks]),
            self._scaled(measures.uppers[blocks]), threshold, RAY_MARGIN * threshold, settled,
        )  # fmt: skip
        resume = lo.copy()
        off = np.zeros(len(offsets), dtype=bool)
        pending = np.full(len(blocks), -1, dtype=np.int64)
        counted = np.zeros(len(blocks), dtype=np.int64)
        remaining = np.arange(len(blocks))
        while len(remaining):
            for first in range(0, len(remaining), CHECK_EVERY):
                monitor.check()
                part = remaining[first : first + CHECK_EVERY]
                sub_pending, sub_lps, sub_resume = (
                    pending[part],
                    np.zeros(len(part), dtype=np.int64),
                    resume[part],
                )
                kernel.redundancy_batch(
                    normals, offsets, lo[part], hi[part], centres[part], settled, threshold, CONFIRM_MARGIN,
                    TRUSTED_CONDITION, TRUSTED_VIOLATION, sub_resume, off, redundant, sub_pending, sub_lps,
                )  # fmt: skip
                resume[part], pending[part] = sub_resume, sub_pending
                counted[part] += sub_lps
            waiting = np.flatnonzero(pending >= 0)
            for j in waiting:
                row, k = pending[j], blocks[j]
                face, without = int(row - lo[j]), off[lo[j] : hi[j]].copy()
                found = self._confirm(
                    lambda k=k, face=face, without=without: self.reference.redundant_without(
                        rows.faces(k), face, without
                    )
                )
                redundant[row] = off[row] = found
                counted[j] += 1
                resume[j], pending[j] = row + 1, -1
            remaining = waiting
        lps[blocks] = counted


def _agree(kernel: MeasureArrays, k: int, reference: BlockMeasures, scale: float) -> bool:
    """Whether a reference's measures are block ``k``'s of the kernel, within ``AGREEMENT``."""
    limit = AGREEMENT * scale
    return bool(
        abs(kernel.radii[k] - reference.inscribed_radius) <= limit
        and np.all(np.abs(kernel.lowers[k] - reference.lower) <= limit)
        and np.all(np.abs(kernel.uppers[k] - reference.upper) <= limit)
    )
