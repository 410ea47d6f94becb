"""Float filters: where a float answer is proven right, and where the exact one (``exact``) is needed.

A filtered predicate (CGAL, Shewchuk) evaluates in floating point together with a bound on its
own rounding error, and asks exact arithmetic only when the answer lies within that bound.
Two answers of the slicer are filtered so:

* ``interior_margins`` — does a block's recorded Chebyshev centre (Eq. 18) lie inside it, as
  deep as its inscribed radius says? Each face's slack ``d_i - a_i . c`` is computed with the
  standard bound on its rounding error (Higham, *Accuracy and Stability of Numerical
  Algorithms*, section 3.1: a dot product of ``m`` terms errs by at most ``gamma_m`` times the
  sum of their magnitudes); the slack less its error bound is proven. The caller asks for half
  the recorded radius; only a centre that fails that (a sliver, or a float solver's centre that
  is not the Chebyshev centre) is checked exactly.
* ``extent_gaps`` — is a compiled Eq. 17 extent the block's true extent? Weak LP duality gives
  a bound (Neumaier & Shcherbina, "Safe bounds in linear and mixed-integer linear
  programming", *Math. Programming* 99, 2004): for multipliers ``lambda >= 0`` of any rows,
  ``w . x <= lambda . b + sum_k |r_k| R`` for every ``x`` of the block, where
  ``r = w - sum lambda_i a_i`` and ``R`` bounds ``|x_k|``. The multipliers are those of the
  rows tightest at the compiled optimum; the bound, with its own rounding error added, less
  the compiled value is how far the true extent can lie beyond it. A gap below the culling
  slack certifies the extent as a bound; a larger one sends the LP to ``exact``.
* ``slack_floors`` — the same duality for Eq. 7 / 16: a proven lower bound on the exact ``s``.
  A joint that only touches a block (``s = 0`` to rounding, Fig. 10a) lies within the doubt
  margin of ``-cut``, yet a floor above ``-cut`` proves it does not cut, without the exact LP.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["UNIT_ROUNDOFF", "extent_gaps", "interior_margins", "slack_floors"]

UNIT_ROUNDOFF = 2.0**-53


def interior_margins(
    normals: np.ndarray, offsets: np.ndarray, starts: np.ndarray, centres: np.ndarray
) -> np.ndarray:
    """For each block ``k`` (rows ``starts[k]`` to ``starts[k + 1]``), a proven lower bound on the
    smallest slack ``d_i - a_i . c_k`` of its centre ``centres[k]``: positive proves the
    centre strictly inside; not positive means only an exact check can tell."""
    margins = np.empty(len(starts) - 1)
    _interior_margins(normals, offsets, starts, centres, margins)
    return margins


@njit(cache=True, nogil=True)
def _interior_margins(normals, offsets, starts, centres, margins):
    d = normals.shape[1]
    gamma = 1.01 * (d + 2) * UNIT_ROUNDOFF / (1.0 - (d + 2) * UNIT_ROUNDOFF)  # Higham's gamma_m
    for b in range(len(margins)):
        least = np.inf
        for i in range(starts[b], starts[b + 1]):
            slack, size = offsets[i], abs(offsets[i])
            for k in range(d):
                slack -= normals[i, k] * centres[b, k]
                size += abs(normals[i, k] * centres[b, k])
            least = min(least, slack - gamma * size)
        margins[b] = least


@njit(cache=True, nogil=True)
def extent_gaps(normals, offsets, lo, hi, costs, points, reach, gaps):
    """For LP ``j`` (``minimise costs[j] . x`` over rows ``lo[j]..hi[j]-1``, answered by
    ``points[j]``), ``gaps[j]``: a proven bound on how far ``max w . x`` (``w = -costs[j]``)
    exceeds ``w . points[j]``, for blocks within ``reach`` of the origin on every axis; inf where
    no basis is found. Rounding of the bound itself is included (Higham's ``gamma``)."""
    d = normals.shape[1]
    basis = np.empty((d, d))
    q = np.empty((d, d))
    lam = np.empty(d)
    w = np.empty(d)
    chosen = np.empty(d, dtype=np.int64)
    widest = 0
    for j in range(lo.shape[0]):
        widest = max(widest, hi[j] - lo[j])
    slack = np.empty(widest)
    for j in range(lo.shape[0]):
        count = hi[j] - lo[j]
        for i in range(count):
            value = offsets[lo[j] + i]
            for k in range(d):
                value -= normals[lo[j] + i, k] * points[j, k]
            slack[i] = value
        found = 0
        for _ in range(count):  # the tightest rows, as long as they are independent
            position = 0
            for i in range(1, count):
                if slack[i] < slack[position]:
                    position = i
            row = lo[j] + position
            slack[position] = np.inf
            for k in range(d):
                q[found, k] = normals[row, k]
            for m in range(found):
                dot = 0.0
                for k in range(d):
                    dot += q[m, k] * q[found, k]
                for k in range(d):
                    q[found, k] -= dot * q[m, k]
            norm = 0.0
            for k in range(d):
                norm += q[found, k] ** 2
            norm = np.sqrt(norm)
            if norm < 1e-6:
                continue
            for k in range(d):
                q[found, k] /= norm
                basis[found, k] = normals[row, k]
            chosen[found] = row
            found += 1
            if found == d:
                break
        for k in range(d):
            w[k] = -costs[j, k]
        if found < d or not _solve_small(basis.T.copy(), w, d, lam):
            gaps[j] = np.inf
            continue
        bound, size = 0.0, 0.0
        for m in range(d):
            lam[m] = max(lam[m], 0.0)
            bound += lam[m] * offsets[chosen[m]]
            size += abs(lam[m] * offsets[chosen[m]])
        for k in range(d):
            residual, magnitude = w[k], abs(w[k])
            for m in range(d):
                residual -= lam[m] * normals[chosen[m], k]
                magnitude += abs(lam[m] * normals[chosen[m], k])
            bound += abs(residual) * reach
            size += magnitude * reach
        value, value_size = 0.0, 0.0
        for k in range(d):
            value += w[k] * points[j, k]
            value_size += abs(w[k] * points[j, k])
        gamma = 1.01 * (2 * d + 4) * 2.0**-53
        gaps[j] = bound - value + 2.0 * gamma * (size + value_size)


@njit(cache=True, nogil=True)
def slack_floors(normals, offsets, lo, hi, plane, plane_offset, points, reach, floors):
    """For Eq. 7 / 16 LP ``j`` (``minimise s`` s.t. ``a_i . x - s <= d_i`` over rows
    ``lo[j]..hi[j]-1``, ``plane . x = plane_offset``; answered at ``points[j]``), ``floors[j]``:
    a proven lower bound on its exact optimum ``s``, for blocks within ``reach`` of the origin on
    every axis; -inf where no basis is found.

    Weak duality: multipliers ``lambda_i >= 0`` of ``d`` rows with ``sum lambda_i = 1`` and a
    multiplier ``mu`` of the plane give, for every feasible ``(x, s)``,
    ``s >= sum lambda_i (a_i . x - d_i) = mu f - sum lambda_i d_i + r . x`` with
    ``r = sum lambda_i a_i - mu n``, so ``s >= mu f - lambda . d - |r|_1 reach``; rounding of
    the bound itself is subtracted (Higham's ``gamma``)."""
    d = normals.shape[1]
    m = d + 1
    chosen = np.empty(d, dtype=np.int64)
    q = np.empty((m, d))
    system = np.empty((m, m))
    rhs = np.zeros(m)
    rhs[d] = 1.0
    solution = np.empty(m)
    widest = 0
    for j in range(lo.shape[0]):
        widest = max(widest, hi[j] - lo[j])
    slack = np.empty(widest)
    for k in range(d):
        q[0, k] = plane[k]
    for j in range(lo.shape[0]):
        count = hi[j] - lo[j]
        for i in range(count):
            value = offsets[lo[j] + i]
            for k in range(d):
                value -= normals[lo[j] + i, k] * points[j, k]
            slack[i] = value
        found = 0
        for _ in range(count):  # the tightest rows independent of the plane and of each other
            position = 0
            for i in range(1, count):
                if slack[i] < slack[position]:
                    position = i
            row = lo[j] + position
            slack[position] = np.inf
            # independent of the plane's normal and the rows chosen, up to the slack column:
            # rows (a_i, -1) and (n, 0); test a_i - a_first against the plane and earlier ones
            for k in range(d):
                q[found + 1, k] = normals[row, k] - (normals[chosen[0], k] if found > 0 else 0.0)
            if found > 0:
                for prior in range(found + 1):
                    if prior == 1:
                        continue  # q[1] is the first row itself, not a difference
                    dot, norm = 0.0, 0.0
                    for k in range(d):
                        dot += q[prior, k] * q[found + 1, k]
                        norm += q[prior, k] ** 2
                    if norm > 0.0:
                        for k in range(d):
                            q[found + 1, k] -= dot / norm * q[prior, k]
                size = 0.0
                for k in range(d):
                    size += q[found + 1, k] ** 2
                if np.sqrt(size) < 1e-6:
                    continue
            chosen[found] = row
            found += 1
            if found == d:
                break
        if found < d:
            floors[j] = -np.inf
            continue
        # [a_B^T  -n] [lambda; mu] = 0 (d equations), sum lambda = 1
        for k in range(d):
            for col in range(d):
                system[k, col] = normals[chosen[col], k]
            system[k, d] = -plane[k]
        for col in range(d):
            system[d, col] = 1.0
        system[d, d] = 0.0
        if not _solve_small(system, rhs, m, solution):
            floors[j] = -np.inf
            continue
        total = 0.0
        for col in range(d):
            solution[col] = max(solution[col], 0.0)
            total += solution[col]
        if not total > 0.0:
            floors[j] = -np.inf
            continue
        mu = solution[d] / total
        bound, size = mu * plane_offset, abs(mu * plane_offset)
        for col in range(d):
            weight = solution[col] / total
            bound -= weight * offsets[chosen[col]]
            size += abs(weight * offsets[chosen[col]])
        for k in range(d):
            residual, magnitude = -mu * plane[k], abs(mu * plane[k])
            for col in range(d):
                weight = solution[col] / total
                residual += weight * normals[chosen[col], k]
                magnitude += abs(weight * normals[chosen[col], k])
            bound -= abs(residual) * reach
            size += magnitude * reach
        gamma = 1.01 * (3 * d + 6) * UNIT_ROUNDOFF
        floors[j] = bound - 2.0 * gamma * size


@njit(cache=True, nogil=True)
def _solve_small(matrix, rhs, n, out):
    """``matrix out = rhs`` by Gaussian elimination with partial pivoting; False if singular."""
    a = np.empty((n, n + 1))
    for i in range(n):
        for k in range(n):
            a[i, k] = matrix[i, k]
        a[i, n] = rhs[i]
    for col in range(n):
        pivot = col
        for i in range(col + 1, n):
            if abs(a[i, col]) > abs(a[pivot, col]):
                pivot = i
        if a[pivot, col] == 0.0:
            return False
        for k in range(n + 1):
            a[col, k], a[pivot, k] = a[pivot, k], a[col, k]
        for i in range(n):
            if i != col:
                factor = a[i, col] / a[col, col]
                for k in range(col, n + 1):
                    a[i, k] -= factor * a[col, k]
    for i in range(n):
        out[i] = a[i, n] / a[i, i]
    return True


def _load() -> None:
    """Load the filters' cached machine code at import (as ``kernel`` does), so that a slice's own
    time never includes it: a unit square, each filter once."""
    normals = np.vstack([np.eye(2), -np.eye(2)])
    offsets = np.ones(4)
    one, four = np.zeros(1, dtype=np.int64), np.full(1, 4, dtype=np.int64)
    centre = np.zeros((1, 2))
    interior_margins(normals, offsets, np.array([0, 4]), centre)
    extent_gaps(normals, offsets, one, four, np.array([[1.0, 0.0, 0.0]]), np.array([[-1.0, 0.0, 0.0]]),
                1.0, np.zeros(1))  # fmt: skip
    slack_floors(normals, offsets, one, four, np.array([1.0, 0.0]), 0.0, centre, 1.0, np.zeros(1))


_load()
