"""A batch of the method's small LPs solved in compiled code: one call, no Python per LP.

Every LP of the method (Eq. 7, 16, 17, 18, 8) has at most four variables and a few dozen rows::

    minimise  c . y   subject to  g_i . y <= b_i  (rows lo..hi-1 of a shared table, but those ``off``)
                                  e . y  = f      (Eq. 7 / 16 only: the joint plane)

where ``y = (x, s)`` and ``g_i = (a_i, -1)`` when the LP has the slack column (Eq. 7, 16, 18),
else ``y = x`` and ``g_i = a_i`` (Eq. 17, 8: the block itself). The rows are the faces (and
polygon edges) exactly as the slicer writes them (``lp.intersection_lp``); many LPs share one
block's rows (Eq. 17's six objectives, Eq. 8's one per face), so rows are given by range.

``solve_batch`` runs a primal active-set method (the simplex method on the vertices of the
constraint set, entered from any feasible point): the working set holds up to ``n``
linearly independent active rows; the step is the steepest descent of ``c`` projected on their
null space, the ratio test finds the first row it meets, and when ``c`` lies in the span of the
working set the row with the most negative multiplier leaves (Bland's smallest-index rule once
steps stall, against cycling). The final vertex is recomputed from its active rows, and the
condition of that basis and the largest row violation are returned, so that the caller
(``batch``) can tell a trustworthy answer from one HiGHS must confirm.

Numba compiles this once per machine and caches the machine code beside the module
(``cache=True``): the first slice on a fresh install pays a few seconds, later ones load it.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["ITERATION_LIMIT", "NO_START", "OPTIMAL", "UNBOUNDED", "solve_batch"]

OPTIMAL = 0
UNBOUNDED = 1
NO_START = 2
"""The given start violates a row: the caller had no feasible point (an empty block)."""
ITERATION_LIMIT = 3

_NULL = 1e-12
"""A projected step shorter than this (objectives are unit vectors) means ``c`` is spanned."""
_DIRECTION = 1e-14
"""A row the step does not approach by at least this much per unit step is not met."""
_MULTIPLIER = 1e-12
"""A multiplier above minus this is not negative."""
_START = 1e-12
"""How far a start may violate a row (scaled coordinates: the domain's diagonal is 1)."""


@njit(cache=True, nogil=True)
def _row(normals, i, n, slack, out):
    d = normals.shape[1]
    for k in range(d):
        out[k] = normals[i, k]
    if slack:
        out[n - 1] = -1.0


@njit(cache=True, nogil=True)
def _orthonormal(rows, count, q, r):
    """Modified Gram-Schmidt, twice: ``rows[j] = sum_k r[j, k] q[k]``; False if dependent."""
    n = rows.shape[1]
    for j in range(count):
        for k in range(n):
            q[j, k] = rows[j, k]
        for k in range(count):
            r[j, k] = 0.0
        for _ in range(2):
            for m in range(j):
                dot = 0.0
                for k in range(n):
                    dot += q[m, k] * q[j, k]
                r[j, m] += dot
                for k in range(n):
                    q[j, k] -= dot * q[m, k]
        norm = 0.0
        for k in range(n):
            norm += q[j, k] * q[j, k]
        norm = np.sqrt(norm)
        if norm < 1e-13:
            return False
        r[j, j] = norm
        for k in range(n):
            q[j, k] /= norm
    return True


@njit(cache=True, nogil=True)
def _solve_square(matrix, rhs, n, out):
    """``out = matrix^-1 rhs`` by Gaussian elimination with partial pivoting; returns the
    1-norm condition number of ``matrix`` (inf if singular)."""
    a = np.empty((n, 2 * n + 1))
    for i in range(n):
        for k in range(n):
            a[i, k] = matrix[i, k]
            a[i, n + k] = 1.0 if i == k else 0.0
        a[i, 2 * n] = rhs[i]
    for col in range(n):
        pivot = col
        for i in range(col + 1, n):
            if abs(a[i, col]) > abs(a[pivot, col]):
                pivot = i
        if a[pivot, col] == 0.0:
            return np.inf
        if pivot != col:
            for k in range(2 * n + 1):
                a[col, k], a[pivot, k] = a[pivot, k], a[col, k]
        for i in range(n):
            if i != col:
                factor = a[i, col] / a[col, col]
                if factor != 0.0:
                    for k in range(col, 2 * n + 1):
                        a[i, k] -= factor * a[col, k]
    for i in range(n):
        out[i] = a[i, 2 * n] / a[i, i]
    norm, inverse_norm = 0.0, 0.0
    for k in range(n):
        column, inverse_column = 0.0, 0.0
        for i in range(n):
            column += abs(matrix[i, k])
            inverse_column += abs(a[i, n + k] / a[i, i])
        norm = max(norm, column)
        inverse_norm = max(inverse_norm, inverse_column)
    return norm * inverse_norm


@njit(cache=True, nogil=True)
def _solve_one(normals, offsets, off, lo, hi, slack, has_plane, plane, plane_offset, cost, start, y):
    """One LP (see the module docstring); ``y`` holds the start on entry and the answer on exit.

    Returns (status, condition of the final basis, largest row violation).
    """
    d = normals.shape[1]
    n = d + 1 if slack else d
    g = np.empty(n)
    for k in range(n):
        y[k] = start[k]
    if has_plane:  # onto the plane (|e| = 1), along its normal
        gap = -plane_offset
        for k in range(d):
            gap += plane[k] * y[k]
        for k in range(d):
            y[k] -= gap * plane[k]
    if slack:  # the slack starts where the most violated row puts it: feasible by construction
        worst = -np.inf
        for i in range(lo, hi):
            if off[i]:
                continue
            value = -offsets[i]
            for k in range(d):
                value += normals[i, k] * y[k]
            worst = max(worst, value)
        y[n - 1] = worst
    else:
        for i in range(lo, hi):
            if off[i]:
                continue
            value = -offsets[i]
            for k in range(d):
                value += normals[i, k] * y[k]
            if value > _START:
                return NO_START, np.inf, value
    working = np.empty(n, dtype=np.int64)  # row indices; -1 is the plane
    rows = np.zeros((n, n))
    q = np.zeros((n, n))
    r = np.zeros((n, n))
    count = 0
    if has_plane:
        working[0] = -1
        for k in range(d):
            rows[0, k] = plane[k]
        if slack:
            rows[0, n - 1] = 0.0
        count = 1
    step = np.empty(n)
    stalled = 0
    limit = 20 + 4 * (hi - lo)
    status = ITERATION_LIMIT
    for _ in range(limit):
        if not _orthonormal(rows, count, q, r):
            status = ITERATION_LIMIT
            break
        for k in range(n):
            step[k] = -cost[k]
        for _ in range(2):
            for j in range(count):
                dot = 0.0
                for k in range(n):
                    dot += q[j, k] * step[k]
                for k in range(n):
                    step[k] -= dot * q[j, k]
        length = 0.0
        for k in range(n):
            length += step[k] * step[k]
        if np.sqrt(length) > _NULL:
            best, best_ratio = -1, np.inf
            for i in range(lo, hi):
                if off[i]:
                    continue
                member = False
                for j in range(count):
                    if working[j] == i:
                        member = True
                if member:
                    continue
                _row(normals, i, n, slack, g)
                approach, activity = 0.0, 0.0
                for k in range(n):
                    approach += g[k] * step[k]
                    activity += g[k] * y[k]
                if approach <= _DIRECTION * np.sqrt(length):
                    continue
                ratio = max(offsets[i] - activity, 0.0) / approach
                if ratio < best_ratio:
                    best, best_ratio = i, ratio
            if best < 0:
                status = UNBOUNDED
                break
            stalled = stalled + 1 if best_ratio == 0.0 else 0
            for k in range(n):
                y[k] += best_ratio * step[k]
            working[count] = best
            _row(normals, best, n, slack, g)
            for k in range(n):
                rows[count, k] = g[k]
            count += 1
            continue
        # c is spanned by the working rows: c = -sum lambda_j rows[j]; R^T lambda = -Q c
        qc = np.empty(count)
        for j in range(count):
            dot = 0.0
            for k in range(n):
                dot += q[j, k] * cost[k]
            qc[j] = -dot
        multiplier = np.empty(count)
        for j in range(count - 1, -1, -1):
            value = qc[j]
            for m in range(j + 1, count):
                value -= r[m, j] * multiplier[m]
            multiplier[j] = value / r[j, j]
        leave, smallest = -1, np.inf
        for j in range(count):
            if working[j] < 0:
                continue  # the plane is an equality: its multiplier has no sign
            if stalled > n:  # Bland: the smallest row index with a negative multiplier
                if multiplier[j] < -_MULTIPLIER and (leave < 0 or working[j] < working[leave]):
                    leave = j
                smallest = min(smallest, multiplier[j])
            elif multiplier[j] < smallest:
                leave, smallest = j, multiplier[j]
        if count == 0 or smallest >= -_MULTIPLIER:
            status = OPTIMAL
            break
        for j in range(leave, count - 1):
            working[j] = working[j + 1]
            for k in range(n):
                rows[j, k] = rows[j + 1, k]
        count -= 1
    condition = np.inf
    if status == OPTIMAL:
        if count == n:  # a vertex: recompute it from its rows, and how well they fix it
            rhs = np.empty(n)
            for j in range(n):
                rhs[j] = plane_offset if working[j] < 0 else offsets[working[j]]
            vertex = np.empty(n)
            condition = _solve_square(rows, rhs, n, vertex)
            if np.isfinite(condition):
                for k in range(n):
                    y[k] = vertex[k]
        else:  # an optimal face: the point is where the steps left it
            big, little = 0.0, np.inf
            for j in range(count):
                big = max(big, abs(r[j, j]))
                little = min(little, abs(r[j, j]))
            condition = big / little if count > 0 else 1.0
    violation = -np.inf
    for i in range(lo, hi):
        if off[i]:
            continue
        _row(normals, i, n, slack, g)
        activity = 0.0
        for k in range(n):
            activity += g[k] * y[k]
        violation = max(violation, activity - offsets[i])
    if has_plane:
        activity = -plane_offset
        for k in range(d):
            activity += plane[k] * y[k]
        violation = max(violation, abs(activity))
    return status, condition, violation


@njit(cache=True, nogil=True)
def solve_batch(
    normals, offsets, off, lo, hi, slack, has_plane, planes, plane_offsets, costs, starts, first, last,
    points, status, condition, violation,
):  # fmt: skip
    """Solve LP ``j`` for ``first <= j < last``: rows ``lo[j]..hi[j]-1`` of ``normals``/``offsets``
    but those ``off``, the slack column if ``slack[j]``, the plane ``planes[j] . x =
    plane_offsets[j]`` if ``has_plane[j]``, objective ``costs[j]`` (width d + 1; the last entry
    is the slack's), start ``starts[j]``. Writes the answer to ``points[j]`` and its diagnostics."""
    for j in range(first, last):
        result = _solve_one(
            normals, offsets, off, lo[j], hi[j], slack[j], has_plane[j], planes[j],
            plane_offsets[j], costs[j], starts[j], points[j],
        )  # fmt: skip
        status[j], condition[j], violation[j] = result


SETTLED_BY_LP = 0
SETTLED_REDUNDANT = 1
SETTLED_ESSENTIAL = 2


@njit(cache=True, nogil=True)
def settle_by_measures(normals, offsets, lo, hi, centres, lowers, uppers, threshold, ray_margin, settled):
    """Eq. 8 without an LP, for the faces of blocks ``b`` (rows ``lo[b]..hi[b]-1``) whose measures
    are known: a face the whole extent box ``lowers[b]..uppers[b]`` lies inside by more than
    ``threshold`` is redundant; a face that the ray from the Chebyshev centre ``centres[b]``
    along its normal meets before any other face, by more than ``ray_margin``, is not (the point
    reached satisfies every other face and passes face i, so ``max a_i . x`` without face i
    exceeds ``d_i``). Every other face gets ``SETTLED_BY_LP``."""
    d = normals.shape[1]
    for b in range(lo.shape[0]):
        for i in range(lo[b], hi[b]):
            reach = 0.0
            for k in range(d):
                reach += max(normals[i, k] * lowers[b, k], normals[i, k] * uppers[b, k])
            if reach < offsets[i] - threshold:
                settled[i] = SETTLED_REDUNDANT
                continue
            own = offsets[i]
            for k in range(d):
                own -= normals[i, k] * centres[b, k]
            first = np.inf
            for j in range(lo[b], hi[b]):
                if j == i:
                    continue
                cosine = 0.0
                for k in range(d):
                    cosine += normals[i, k] * normals[j, k]
                if cosine > 0.0:
                    gap = offsets[j]
                    for k in range(d):
                        gap -= normals[j, k] * centres[b, k]
                    first = min(first, gap / cosine)
            settled[i] = SETTLED_ESSENTIAL if first - own > ray_margin else SETTLED_BY_LP


@njit(cache=True, nogil=True)
def redundancy_batch(
    normals, offsets, lo, hi, centres, settled, threshold, margin, trusted_condition, trusted_violation,
    resume, off, redundant, pending, lps,
):  # fmt: skip
    """Eq. 8 (Caron's variant) by LP for the faces ``settle_by_measures`` left, block by block.

    Faces are tested in order from ``resume[b]``; face i is redundant when, without it and
    without the faces already found redundant by LP (``off``), ``max a_i . x`` from the Chebyshev
    centre stays within ``threshold`` of ``d_i``. A decision this solver cannot vouch for (not
    optimal, a poorly conditioned basis, a violated row, or within ``margin`` of the threshold)
    stops the block at that face: ``pending[b]`` names it for HiGHS, and ``resume[b]`` says where
    to go on. ``pending[b]`` is -1 and ``resume[b]`` is -1 once a block is done; ``lps[b]`` counts
    the LPs decided here."""
    d = normals.shape[1]
    cost = np.zeros(d + 1)
    plane = np.zeros(d)
    start = np.zeros(d + 1)
    y = np.zeros(d + 1)
    for b in range(lo.shape[0]):
        pending[b] = -1
        if resume[b] < 0:
            continue
        for k in range(d):
            start[k] = centres[b, k]
        i = resume[b]
        while i < hi[b]:
            if settled[i] == SETTLED_REDUNDANT:
                redundant[i] = True
            elif settled[i] == SETTLED_BY_LP:
                off[i] = True
                for k in range(d):
                    cost[k] = -normals[i, k]
                status, condition, violation = _solve_one(
                    normals, offsets, off, lo[b], hi[b], False, False, plane, 0.0, cost, start, y
                )
                reach = 0.0
                for k in range(d):
                    reach += normals[i, k] * y[k]
                gap = reach - (offsets[i] + threshold)
                trusted = status == OPTIMAL and condition < trusted_condition
                if not (trusted and violation < trusted_violation and abs(gap) > margin):
                    off[i] = False
                    pending[b] = i
                    break
                lps[b] += 1
                redundant[i] = gap <= 0.0
                off[i] = redundant[i]
            i += 1
        resume[b] = i if pending[b] >= 0 else -1


def _load() -> None:
    """Load every kernel's cached machine code (or compile it, on a fresh install) at import, so
    that a slice's own time never includes it: a tiny box, one LP of each entry point."""
    normals = np.vstack([np.eye(2), -np.eye(2)])
    offsets = np.ones(4)
    one = np.zeros(1, dtype=np.int64)
    four = np.full(1, 4, dtype=np.int64)
    off = np.zeros(4, dtype=bool)
    width = np.zeros((1, 3))
    solve_batch(
        normals, offsets, off, one, four, np.ones(1, dtype=bool), np.zeros(1, dtype=bool), np.zeros((1, 2)),
        np.zeros(1), width.copy(), width.copy(), 0, 1, width.copy(), one.copy(), np.zeros(1), np.zeros(1),
    )  # fmt: skip
    settled = np.zeros(4, dtype=np.int8)
    centre = np.zeros((1, 2))
    settle_by_measures(normals, offsets, one, four, centre, centre - 1.0, centre + 1.0, 1e-9, 1e-8, settled)
    redundancy_batch(
        normals, offsets, one, four, centre, settled, 1e-9, 1e-6, 1e8, 1e-11, one.copy(), off,
        off.copy(), one.copy(), one.copy(),
    )  # fmt: skip


_load()
