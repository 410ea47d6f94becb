"""The method's small LPs solved exactly, in rational arithmetic, for the decisions floating point
cannot make.

The slicer's LPs (Eq. 7, 16, 17, 18, 8) are solved in floating point (``kernel``, ``highs``).
Far from a threshold a float answer decides safely; within the doubt margin
(``DOUBT_MARGIN``) it may not: a joint that cuts a sliver by ``2.4e-8`` m against a cut
tolerance of ``1.7e-8`` m can be decided either way by a point whose rows are off by ``1e-8``.
Those decisions are certified here, as CGAL's filtered predicates and Shewchuk's adaptive
predicates do: a fast float answer, and an exact one only when the float answer is too close
to call.

"Exact" means exact for the given floating-point planes: every normal, offset and threshold is
the double the program holds, taken as the rational number it is (``fractions.Fraction`` of a
float is exact), and the LP is solved over those rationals with no rounding at all. The answer
is then the same whichever float solver (``--lp-backend``) asked, and it is the true optimum of
the LP the program writes, not of the planes a user meant before they were rounded to doubles.

``minimise`` is the simplex method on the vertices of ``{y : g_i . y <= b_i, e . y = f}``
(the active-set form the compiled kernel uses, done in rationals): it takes an exactly
feasible start and a hint of rows (the basis the float solver ended on), tries the hint's
vertex first — usually it is feasible and optimal, and the certificate costs one solve of an
``n x n`` system — and otherwise moves from the start to a vertex and pivots to the optimum,
by Bland's smallest-index rule so that degenerate vertices cannot make it cycle. The optimum is
certified by primal feasibility of every row and non-negative multipliers of the active rows,
both checked exactly. The LPs have 3-4 variables and a few dozen rows: a certificate costs
about a millisecond.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

__all__ = [
    "DOUBT_MARGIN",
    "ExactOptimum",
    "chebyshev",
    "farthest",
    "inside_by",
    "intersection",
    "minimise",
    "rationals",
]

DOUBT_MARGIN = 1e-6
"""A decision whose float answer is closer than this to its threshold (in units of the domain's
diagonal) is decided exactly. Float answers err by at most ``batch.TRUSTED_CONDITION`` x machine
epsilon (about 2e-8) there, so one outside the margin is on the exact answer's side."""

Vector = tuple[Fraction, ...]


@dataclass(frozen=True)
class ExactOptimum:
    """An LP's exact answer: ``status`` ("optimal" or "unbounded"), the optimal ``value`` and
    ``point`` (rationals; ``None`` unless optimal), the active rows of the optimal vertex
    (``basis``; -1 is the equality) and the pivots it took from the float solver's vertex."""

    status: str
    value: Fraction | None
    point: Vector | None
    basis: tuple[int, ...]
    pivots: int

    @property
    def optimal(self) -> bool:
        return self.status == "optimal"

    def point_as_floats(self) -> np.ndarray:
        """The optimal point rounded to the nearest doubles."""
        return np.array([float(v) for v in self.point])


def rationals(values: np.ndarray) -> list[Fraction]:
    """A float vector as the exact rationals its doubles are."""
    return [Fraction(float(v)) for v in np.ravel(values)]


def _integers(values) -> list[int]:
    """A row of doubles times the smallest power of two that makes every one an integer (a
    positive factor: the half-space, and the sign of every comparison, are the same)."""
    ratios = [float(v).as_integer_ratio() for v in values]
    scale = max(den for _, den in ratios)
    return [num * (scale // den) for num, den in ratios]


def _dot(a: Sequence[int], b: Sequence[int]) -> int:
    return sum(x * y for x, y in zip(a, b, strict=True))


def _solve(matrix: list[list[int]], rhs: list[int]) -> tuple[int, list[int]] | None:
    """``matrix^-1 rhs`` as ``(D, X)`` with the solution ``X / D``, by Bareiss's fraction-free
    elimination (every division exact); ``None`` if singular."""
    n = len(rhs)
    m = [[*row, value] for row, value in zip(matrix, rhs, strict=True)]
    previous = 1
    for k in range(n):
        pivot = next((i for i in range(k, n) if m[i][k] != 0), None)
        if pivot is None:
            return None
        m[k], m[pivot] = m[pivot], m[k]
        head = m[k][k]
        for i in range(k + 1, n):
            lead = m[i][k]
            m[i] = [0] * (k + 1) + [
                (m[i][j] * head - lead * m[k][j]) // previous for j in range(k + 1, n + 1)
            ]
        previous = head
    det = m[n - 1][n - 1]
    solution = [0] * n
    for i in range(n - 1, -1, -1):
        total = m[i][n] * det - sum(m[i][j] * solution[j] for j in range(i + 1, n))
        solution[i] = total // m[i][i]
    return det, solution


class _Program:
    """``minimise c . y`` subject to ``g_i . y <= b_i`` and, if given, ``e . y = f``, in integers."""

    def __init__(self, rows: np.ndarray, bounds: np.ndarray, cost: np.ndarray, equality) -> None:
        self.rows, self.bounds = [], []
        for row, bound in zip(rows, bounds, strict=True):
            scaled = _integers([*row, bound])
            self.rows.append(scaled[:-1])
            self.bounds.append(scaled[-1])
        self.cost = _integers(cost)
        self.equality = None
        if equality is not None:
            scaled = _integers([*equality[0], equality[1]])
            self.equality = (scaled[:-1], scaled[-1])
        self.n = len(self.cost)

    def row(self, i: int) -> list[int]:
        return self.equality[0] if i < 0 else self.rows[i]

    def bound(self, i: int) -> int:
        return self.equality[1] if i < 0 else self.bounds[i]

    def feasible(self, p: Sequence[int], q: int) -> bool:
        if self.equality is not None and _dot(self.equality[0], p) != self.equality[1] * q:
            return False
        return all(_dot(g, p) <= b * q for g, b in zip(self.rows, self.bounds, strict=True))

    def lowest_last(self, p: list[int], q: int) -> tuple[list[int], int]:
        """``p / q`` with its last coordinate (a slack column whose every coefficient is
        negative) the least that satisfies every row."""
        head = [*p[:-1], 0]
        low = max(
            Fraction(_dot(g, head) - b * q, -g[-1] * q) for g, b in zip(self.rows, self.bounds, strict=True)
        )
        common = q * low.denominator
        return _reduced([v * low.denominator for v in p[:-1]] + [low.numerator * q], common)

    def tight(self, p: Sequence[int], q: int) -> list[int]:
        head = [-1] if self.equality is not None else []
        return head + [
            i for i, (g, b) in enumerate(zip(self.rows, self.bounds, strict=True)) if _dot(g, p) == b * q
        ]

    def direction(self, working: list[int]) -> tuple[list[int], list[int]]:
        """The steepest descent of ``c`` within the working rows' null space, scaled to integers,
        and, when that is zero (``c`` spans them), the signs of the multipliers ``mu`` of
        ``c + sum mu_j g_j = 0``."""
        n, c = self.n, self.cost
        if not working:
            return [-v for v in c], []
        w = [self.row(i) for i in working]
        gram = [[_dot(a, b) for b in w] for a in w]
        det, z = _solve(gram, [_dot(a, c) for a in w])
        sign = 1 if det > 0 else -1
        d = [-sign * (det * c[k] - sum(z[j] * w[j][k] for j in range(len(w)))) for k in range(n)]
        return d, [-sign * value for value in z]

    def ratio(self, p: list[int], q: int, d: list[int], working: Sequence[int]) -> tuple[int, int, int]:
        """The first row the ray from ``p / q`` along ``d`` meets (smallest index on ties): its
        index and the step ``num / (q * approach)`` as (row, num, approach); row -2 if none."""
        best, best_num, best_approach = -2, 0, 1
        for i, (g, b) in enumerate(zip(self.rows, self.bounds, strict=True)):
            if i in working:
                continue
            approach = _dot(g, d)
            if approach > 0:
                num = b * q - _dot(g, p)
                if best < 0 or num * best_approach < best_num * approach:
                    best, best_num, best_approach = i, num, approach
        return best, best_num, best_approach


def _reduced(p: list[int], q: int) -> tuple[list[int], int]:
    common = math.gcd(q, *p)
    return [v // common for v in p], q // common


def _start_at_hint(program: _Program, hint: Sequence[int]) -> tuple[list[int], int, list[int]] | None:
    """The vertex of the float solver's basis (the equality and the first independent hint
    rows), if it is exactly feasible: (numerators, denominator, working rows)."""
    working = [-1] if program.equality is not None else []
    for i in hint:
        if len(working) == program.n:
            break
        trial = [*working, i]
        w = [program.row(j) for j in trial]
        if _solve([[_dot(a, b) for b in w] for a in w], [0] * len(w)) is not None:
            working = trial
    if len(working) < program.n:
        return None
    det, x = _solve([program.row(i) for i in working], [program.bound(i) for i in working])
    p, q = (x, det) if det > 0 else ([-v for v in x], -det)
    p, q = _reduced(p, q)
    return (p, q, working) if program.feasible(p, q) else None


def minimise(
    rows: np.ndarray,
    bounds: np.ndarray,
    cost: np.ndarray,
    start: Sequence[Fraction],
    hint: Sequence[int] = (),
    equality: tuple[np.ndarray, float] | None = None,
    slack: bool = False,
) -> ExactOptimum:
    """The exact optimum of ``minimise cost . y`` s.t. ``rows[i] . y <= bounds[i]`` (and
    ``equality[0] . y = equality[1]``), all of them doubles taken exactly, from the exactly
    feasible rational ``start``, trying the vertex of the ``hint`` rows (the float solver's
    basis) first. With ``slack`` the last column is a slack (Eq. 7, 16, 18) and the start's last
    coordinate is set to the least feasible value. Raises ``ValueError`` if ``start`` is not
    feasible."""
    program = _Program(rows, bounds, cost, equality)
    at_hint = _start_at_hint(program, hint)
    if at_hint is not None:
        p, q, working = at_hint
    else:
        q = math.lcm(*(v.denominator for v in start))
        p, q = _reduced([int(v * q) for v in start], q)
        if slack:
            p, q = program.lowest_last(p, q)
        if not program.feasible(p, q):
            raise ValueError("the exact LP's start is not feasible")
        working = []
        for i in program.tight(p, q):  # the independent rows active at the start
            trial = [*working, i]
            w = [program.row(j) for j in trial]
            if _solve([[_dot(a, b) for b in w] for a in w], [0] * len(w)) is not None:
                working = trial
    pivots = 0
    for _ in range(100 + 20 * len(program.rows)):
        d, multipliers = program.direction(working)
        if any(d):
            entering, num, approach = program.ratio(p, q, d, working)
            if entering < 0:
                return ExactOptimum("unbounded", None, None, tuple(working), pivots)
            p, q = _reduced([v * approach + num * w for v, w in zip(p, d, strict=True)], q * approach)
            working.append(entering)
            pivots += 1
            continue
        negative = [(working[j], j) for j, mu in enumerate(multipliers) if working[j] >= 0 and mu < 0]
        if not negative:
            point = tuple(Fraction(v, q) for v in p)
            value = sum((Fraction(float(c)) * v for c, v in zip(cost, point, strict=True)), Fraction(0))
            return ExactOptimum("optimal", value, point, tuple(working), pivots)
        _, leave = min(negative)  # Bland: the smallest row index leaves
        del working[leave]
        pivots += 1
    raise RuntimeError("the exact active-set method did not end (Bland's rule should prevent this)")


def _tightest(normals: np.ndarray, offsets: np.ndarray, point: np.ndarray, count: int) -> list[int]:
    """The rows tightest at a float point, tightest first: the float solver's likely basis."""
    slack = np.asarray(offsets, dtype=float) - np.asarray(normals, dtype=float) @ np.asarray(
        point, dtype=float
    )
    return [int(i) for i in np.argsort(slack, kind="stable")[: 2 * count]]


def _slack_rows(normals: np.ndarray) -> np.ndarray:
    return np.hstack([normals, -np.ones((len(normals), 1))])


def intersection(
    normals: np.ndarray, offsets: np.ndarray, plane_normal: np.ndarray, plane_offset: float, near: np.ndarray
) -> ExactOptimum:
    """Eq. 7 / Eq. 16 exactly: ``minimise s`` s.t. ``a_i . x - s <= d_i``, ``n . x = d`` (global
    coordinates, the rows ``lp.intersection_lp`` writes); ``near`` is the float solver's witness.
    The value is ``s``; the point is ``(x, s)``."""
    n, f = rationals(plane_normal), Fraction(float(plane_offset))
    x = rationals(near)
    shift = (sum((a * b for a, b in zip(n, x, strict=True)), Fraction(0)) - f) / sum(a * a for a in n)
    x = [v - shift * w for v, w in zip(x, n, strict=True)]  # exactly on the plane
    dim = len(x)
    cost = np.zeros(dim + 1)
    cost[dim] = 1.0
    hint = _tightest(normals, offsets, near, dim)
    plane = (np.append(np.asarray(plane_normal, dtype=float), 0.0), float(plane_offset))
    return minimise(_slack_rows(normals), offsets, cost, [*x, Fraction(0)], hint, plane, slack=True)


def chebyshev(normals: np.ndarray, offsets: np.ndarray, near: np.ndarray) -> ExactOptimum:
    """Eq. 18 exactly: ``minimise t`` s.t. ``a_i . x - t <= d_i``; the inscribed radius is
    ``-value`` and the Chebyshev centre the point's first coordinates. ``near`` is the float
    solver's centre."""
    x = rationals(near)
    dim = len(x)
    cost = np.zeros(dim + 1)
    cost[dim] = 1.0
    hint = _tightest(normals, offsets, near, dim + 1)
    return minimise(_slack_rows(normals), offsets, cost, [*x, Fraction(0)], hint, slack=True)


def farthest(
    normals: np.ndarray,
    offsets: np.ndarray,
    direction: np.ndarray,
    inside: Sequence[Fraction],
    near: np.ndarray | None = None,
) -> ExactOptimum:
    """Eq. 17 (``direction = +/- e_k``) or Eq. 8 (a face's normal, the face left out of the rows)
    exactly: ``maximise direction . x`` s.t. ``a_i . x <= d_i``. ``inside`` is an exactly
    feasible point (the exact Chebyshev centre); ``near`` the float solver's optimum, if any.
    The value returned is the maximum (the LP's minimum of ``-direction . x``, negated)."""
    cost = -np.asarray(direction, dtype=float)
    usable = near is not None and bool(np.all(np.isfinite(near)))
    hint = _tightest(normals, offsets, near, len(cost)) if usable else ()
    answer = minimise(np.asarray(normals, dtype=float), offsets, cost, list(inside), hint)
    if not answer.optimal:
        return answer
    return ExactOptimum(answer.status, -answer.value, answer.point, answer.basis, answer.pivots)


def inside_by(normals: np.ndarray, offsets: np.ndarray, point: np.ndarray, depth: Fraction) -> bool:
    """Whether the float ``point`` satisfies every ``a_i . x < d_i - depth``, decided exactly
    (``depth = 0``: strictly inside)."""
    if not np.all(np.isfinite(point)):
        return False
    x = rationals(point)
    return all(
        sum((a * v for a, v in zip(rationals(row), x, strict=True)), Fraction(0)) < Fraction(float(d)) - depth
        for row, d in zip(normals, offsets, strict=True)
    )
