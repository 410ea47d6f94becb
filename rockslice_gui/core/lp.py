"""Every linear program of the method, solved with HiGHS.

* Eq. 7 / Eq. 16 — does a joint cut a block? ``minimise s`` subject to ``a_i . x - d_i <= s``
  for the block's faces, ``a_j,bound . x - d_j,bound <= s`` for a non-persistent joint's polygon
  edges, and ``a_new . x = d_new`` on the joint plane. ``s < 0`` means the joint (its polygon)
  passes through the block's interior; the optimum ``x`` is a witness point.
* Eq. 8 — is a face redundant? ``maximise c . x`` over the block's other faces (Caron et al.);
  see ``LPSolver.redundant_faces`` for why the face itself is left out, and for the faces the
  block's measures settle without this LP.
* Eq. 17 — extents: ``maximise +/- e_k . x`` over the faces, giving the bounding sphere.
* Eq. 18 — Chebyshev centre: ``minimise t`` subject to ``a_i . x - d_i <= t``; ``-t`` is the
  radius of the largest inscribed sphere.

Eq. 17, Eq. 18 and Eq. 8 share one constraint set, so ``LPSolver.analyse`` passes it to HiGHS
once and re-solves it warm with a new objective or one bound changed (about 0.04 ms a re-solve
against 0.2 ms for a fresh model). Problems are solved in coordinates centred on the domain and
divided by its diagonal (``Tolerances``). A solve that does not end optimal is returned with its
status and never taken as a decision: the slicer records it (the paper's self-defence, section 2.2).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import highspy
import numpy as np

from .block import BlockMeasures, Faces
from .tolerance import Tolerances

__all__ = ["BlockMeasures", "IntersectionLP", "LPResult", "LPSolver", "intersection_lp"]

_INF = highspy.kHighsInf
_COLWISE = 1
_MINIMISE = 1


@dataclass(frozen=True)
class LPResult:
    """Outcome of one LP: HiGHS's status, the optimal objective and point (global coordinates).

    ``objective`` and ``point`` are NaN unless ``status == "optimal"``.
    """

    status: str
    objective: float
    point: np.ndarray

    @property
    def optimal(self) -> bool:
        return self.status == "optimal"


@dataclass(frozen=True, eq=False)
class IntersectionLP:
    """Eq. 7 (persistent joint) or Eq. 16 (with the polygon's edges) written out as it is solved.

    Over the point ``x`` and the slack ``s``::

        minimise  s
        subject to  a_i . x - s <= d_i    for every row i (``normals[i]``, ``offsets[i]``)
                    n . x = d             (the joint plane: ``plane_normal``, ``plane_offset``)

    in global coordinates. The rows are the block's faces, then the polygon's edges;
    ``sources[i]`` says where row ``i`` comes from: ``("face", k)`` is the block's face ``k``,
    ``("edge", j)`` the polygon's edge ``j``. The solver and anything that shows the LP (the
    window's LP inspector) read this one object, so they cannot disagree.
    """

    normals: np.ndarray
    offsets: np.ndarray
    sources: tuple[tuple[str, int], ...]
    plane_normal: np.ndarray
    plane_offset: float

    @property
    def edges(self) -> int:
        """How many polygon edges the LP has (0 for Eq. 7)."""
        return sum(1 for kind, _ in self.sources if kind == "edge")

    @property
    def equation(self) -> str:
        return "Eq. 16" if self.edges else "Eq. 7"


def intersection_lp(
    faces: Faces,
    plane_normal: np.ndarray,
    plane_offset: float,
    edge_normals: np.ndarray | None = None,
    edge_offsets: np.ndarray | None = None,
) -> IntersectionLP:
    """The LP of Eq. 7 (no edges) or Eq. 16 (a polygon's edges) between a block and a joint plane."""
    normals, offsets = faces.normals, faces.offsets
    sources = tuple(("face", k) for k in range(len(offsets)))
    if edge_normals is not None and len(edge_normals):
        normals = np.vstack([normals, edge_normals])
        offsets = np.concatenate([offsets, edge_offsets])
        sources += tuple(("edge", j) for j in range(len(edge_offsets)))
    return IntersectionLP(
        normals, offsets, sources, np.asarray(plane_normal, dtype=float), float(plane_offset)
    )


def _quiet_highs() -> highspy.Highs:
    """A HiGHS instance that prints nothing (its banner is written to fd 1 on construction)."""
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            highs = highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
    highs.setOptionValue("output_flag", False)
    # These LPs have 3-4 columns and tens of rows: presolve costs more than it saves (0.30 ->
    # 0.12 ms a cold solve here), and the simplex method is what the authors found robust.
    highs.setOptionValue("presolve", "off")
    highs.setOptionValue("solver", "simplex")
    return highs


_RAY_MARGIN = 10.0
"""How far past the redundancy threshold a ray must prove a face, so that rounding in the ray
test and in the LP it replaces cannot tell the two apart."""


def _reached_first(normals: np.ndarray, offsets: np.ndarray, centre: np.ndarray, margin: float) -> np.ndarray:
    """Faces proven non-redundant (Eq. 8) by a ray from the interior point ``centre``.

    Walking from ``centre`` along face ``i``'s unit normal ``a_i`` meets face ``i`` after
    ``t_i = d_i - a_i . c`` and each other face ``j`` with ``a_j . a_i > 0`` after
    ``t_j = (d_j - a_j . c) / (a_j . a_i)``; faces turned away are never met. The point
    ``c + t a_i`` with ``t = min t_j`` satisfies every face but ``i``, so ``max a_i . x`` without
    face ``i`` is at least ``d_i + (t - t_i)``: face ``i`` is not redundant once ``t - t_i``
    exceeds the threshold. One n x n product settles this way every face whose foot, seen from
    the centre, lies on the face itself — most faces of a block that is not a sliver.
    """
    slack = offsets - normals @ centre
    cosines = normals @ normals.T  # row i: the ray along a_i
    with np.errstate(over="ignore"):  # a ray grazing a face meets it at infinity, which is right
        reach = np.divide(slack[None, :], cosines, out=np.full_like(cosines, np.inf), where=cosines > 0.0)
    np.fill_diagonal(reach, np.inf)
    return reach.min(axis=1) - slack > margin


def _holds(faces: Faces, point: np.ndarray) -> bool:
    """Whether ``point`` satisfies the last face of ``faces`` (the one a cut added)."""
    return bool(faces.normals[-1] @ point <= faces.offsets[-1])


_SETTLED = frozenset({"optimal", "infeasible", "unbounded", "unbounded-or-infeasible"})
"""Statuses that answer the LP; any other is retried once from a cold start."""


def _status_name(status: highspy.HighsModelStatus) -> str:
    if status == highspy.HighsModelStatus.kOptimal:
        return "optimal"
    name = status.name.removeprefix("k")
    return "".join("-" + c.lower() if c.isupper() else c for c in name).lstrip("-")


class LPSolver:
    """Solves the method's LPs for blocks of one domain, counting every solve.

    ``solves`` counts objectives optimised (a warm re-solve counts as one LP, as in the paper).
    """

    def __init__(self, tolerances: Tolerances) -> None:
        self.tolerances = tolerances
        self._origin = np.asarray(tolerances.origin, dtype=float)
        self._scale = tolerances.length
        self._highs = _quiet_highs()
        self.solves = 0

    # ---- scaling -------------------------------------------------------------------------
    def _scaled_offsets(self, normals: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """Offsets of ``normals @ x <= offsets`` in the centred, unit-diagonal coordinates."""
        return (offsets - normals @ self._origin) / self._scale

    def _scaled_point(self, point: np.ndarray) -> np.ndarray:
        return (point - self._origin) / self._scale

    def _global_point(self, scaled: np.ndarray) -> np.ndarray:
        return self._origin + self._scale * scaled

    # ---- model handling ------------------------------------------------------------------
    def _pass_model(
        self,
        cost: np.ndarray,
        matrix: np.ndarray,
        row_lower: np.ndarray,
        row_upper: np.ndarray,
        col_lower: np.ndarray,
        col_upper: np.ndarray,
    ) -> None:
        """Give HiGHS ``min cost . y`` s.t. ``row_lower <= matrix @ y <= row_upper``.

        The matrix is passed dense, column by column: with a handful of columns that is cheaper
        to build than a sparse pattern, and HiGHS drops the zeros itself.
        """
        num_row, num_col = matrix.shape
        self._highs.passModel(
            num_col,
            num_row,
            num_row * num_col,
            _COLWISE,
            _MINIMISE,
            0.0,
            np.ascontiguousarray(cost, dtype=float),
            col_lower,
            col_upper,
            row_lower,
            row_upper,
            np.arange(0, num_row * num_col, num_row, dtype=np.int32),
            np.tile(np.arange(num_row, dtype=np.int32), num_col),
            np.ascontiguousarray(matrix.T).ravel(),
            np.zeros(num_col, dtype=np.int32),
        )

    def _run(self) -> tuple[str, float, np.ndarray]:
        self.solves += 1
        try:
            self._highs.run()
            status = _status_name(self._highs.getModelStatus())
            if status not in _SETTLED:
                # A warm start from the basis an unbounded re-solve left can end "unknown" and
                # leave the next warm solves "unknown" too; a cold solve of the same LP settles it.
                self._highs.clearSolver()
                self._highs.run()
                status = _status_name(self._highs.getModelStatus())
        except Exception as error:  # HiGHS raising is a failed LP, reported like any other
            return f"error: {error}", float("nan"), np.array([])
        if status != "optimal":
            return status, float("nan"), np.array([])
        objective = float(self._highs.getInfo().objective_function_value)
        return status, objective, np.asarray(self._highs.getSolution().col_value, dtype=float)

    # ---- Eq. 7 / Eq. 16 ------------------------------------------------------------------
    def intersection(
        self,
        faces: Faces,
        plane_normal: np.ndarray,
        plane_offset: float,
        edge_normals: np.ndarray | None = None,
        edge_offsets: np.ndarray | None = None,
    ) -> LPResult:
        """Eq. 7 (persistent joint) or Eq. 16 (with the polygon's edges): the most negative
        slack ``s`` of a point on the plane ``plane_normal . x = plane_offset``.

        Returns ``s`` (a length, in global units) and the witness point ``x``.
        """
        return self.solve_intersection(
            intersection_lp(faces, plane_normal, plane_offset, edge_normals, edge_offsets)
        )

    def solve_intersection(self, model: IntersectionLP) -> LPResult:
        """Solve an ``IntersectionLP``: ``objective`` is ``s``, ``point`` the witness ``x``."""
        normals, offsets, plane_normal = model.normals, model.offsets, model.plane_normal
        count, dim = normals.shape
        matrix = np.zeros((count + 1, dim + 1))
        matrix[:count, :dim] = normals
        matrix[:count, dim] = -1.0
        matrix[count, :dim] = plane_normal
        plane = self._scaled_offsets(plane_normal[None, :], np.array([model.plane_offset]))
        row_upper = np.concatenate([self._scaled_offsets(normals, offsets), plane])
        row_lower = np.concatenate([np.full(count, -_INF), plane])
        cost = np.zeros(dim + 1)
        cost[dim] = 1.0
        free = np.full(dim + 1, _INF)
        self._pass_model(cost, matrix, row_lower, row_upper, -free, free)
        status, objective, solution = self._run()
        if status != "optimal":
            return LPResult(status, float("nan"), np.full(dim, np.nan))
        return LPResult(status, objective * self._scale, self._global_point(solution[:dim]))

    # ---- Eq. 18, Eq. 17 and Eq. 8 on one constraint set --------------------------------------
    def _pass_block(self, faces: Faces) -> None:
        """Pass ``a_i . x - t <= d_i`` with ``t`` free: Eq. 18's constraints. Fixing ``t = 0``
        turns them into the block itself, for Eq. 17 and Eq. 8."""
        count, dim = faces.normals.shape
        matrix = np.hstack([faces.normals, -np.ones((count, 1))])
        cost = np.zeros(dim + 1)
        cost[dim] = 1.0
        free = np.full(dim + 1, _INF)
        upper = self._scaled_offsets(faces.normals, faces.offsets)
        self._pass_model(cost, matrix, np.full(count, -_INF), upper, -free, free)

    def _set_cost(self, cost: np.ndarray) -> None:
        self._highs.changeColsCost(cost.size, np.arange(cost.size, dtype=np.int32), cost.astype(float))

    def chebyshev(self, faces: Faces) -> LPResult:
        """Eq. 18 alone: ``objective`` is the inscribed radius, ``point`` the Chebyshev centre."""
        self._pass_block(faces)
        return self._chebyshev_on_passed(faces.dimension)

    def _chebyshev_on_passed(self, dim: int) -> LPResult:
        status, objective, solution = self._run()
        if status != "optimal":
            return LPResult(status, float("nan"), np.full(dim, np.nan))
        return LPResult(status, -objective * self._scale, self._global_point(solution[:dim]))

    def _extents_on_passed(
        self, faces: Faces, parent: BlockMeasures | None
    ) -> tuple[str, np.ndarray, np.ndarray, np.ndarray]:
        """Eq. 17 along -/+ each axis, with ``t`` already fixed at 0.

        A parent's optimal point that satisfies the child's new (last) face is the child's
        optimum too — the child is the parent less a part that does not hold it — so that LP
        is not solved again.
        """
        dim = faces.dimension
        lower = np.full(dim, np.nan)
        upper = np.full(dim, np.nan)
        points = np.full((2 * dim, dim), np.nan)
        status = "optimal"
        for axis in range(dim):
            for side, (sign, out) in enumerate(((1.0, lower), (-1.0, upper))):
                index = 2 * axis + side
                if parent is not None and _holds(faces, parent.extreme_points[index]):
                    points[index] = parent.extreme_points[index]
                    out[axis] = points[index][axis]
                    continue
                cost = np.zeros(dim + 1)
                cost[axis] = sign
                self._set_cost(cost)
                run_status, _, solution = self._run()
                if run_status != "optimal":
                    status = run_status
                    continue
                points[index] = self._global_point(solution[:dim])
                out[axis] = points[index][axis]
        return status, lower, upper, points

    def measures(self, faces: Faces) -> BlockMeasures:
        """Eq. 18 then Eq. 17 on one warm model: Chebyshev centre, inscribed radius, extents."""
        measures, _ = self.analyse(faces, redundancy=False)
        return measures

    def analyse(
        self, faces: Faces, redundancy: bool, parent: BlockMeasures | None = None
    ) -> tuple[BlockMeasures, np.ndarray | None]:
        """Measures (Eq. 18, Eq. 17) and, if asked, the redundant-face mask (Eq. 8), on one model.

        ``parent`` are the measures of the block that ``faces`` less its last face bound (the
        block this child was cut from): each of the parent's optima that the new face leaves
        feasible is kept without an LP. The parent's inscribed sphere, when wholly on this side
        of the new face, is the child's; so is each extreme point on this side.
        """
        dim = faces.dimension
        self._pass_block(faces)
        centre = None
        if parent is not None and parent.optimal:
            slack = faces.offsets[-1] - faces.normals[-1] @ parent.chebyshev_centre
            if slack >= parent.inscribed_radius:
                centre = LPResult("optimal", parent.inscribed_radius, parent.chebyshev_centre)
        if centre is None:
            centre = self._chebyshev_on_passed(dim)
        self._highs.changeColBounds(dim, 0.0, 0.0)  # t = 0: the block itself
        parent = parent if parent is not None and parent.optimal else None
        status, lower, upper, points = self._extents_on_passed(faces, parent)
        if not centre.optimal:
            status = centre.status
        measures = BlockMeasures(status, centre.point, centre.objective, lower, upper, points)
        mask = self._redundant_on_passed(faces, measures) if redundancy else None
        return measures, mask

    def redundant_faces(self, faces: Faces, measures: BlockMeasures | None = None) -> np.ndarray:
        """Eq. 8 for every face: a boolean mask of the geometrically redundant ones.

        Face ``i`` is redundant when, with face ``i`` itself left out, ``max a_i . x`` over the
        remaining faces does not exceed ``d_i`` (Caron et al. 1989). Eq. 8 as printed keeps
        face ``i`` in the constraints and tests ``|c . x* - d| < eps``; that reads a face which
        touches the block only along an edge or at a vertex, or a second copy of a face, as
        non-redundant. Faces are tested in order and a redundant one stays out of the later
        tests, so of two coincident faces exactly one is kept.

        The block's ``measures`` (Eq. 17, 18), when known and optimal, settle most faces without
        an LP, with the LP's own answer: a face the whole extent box lies inside is redundant
        (it does not even touch the block), and a face that the ray from the Chebyshev centre
        along its normal reaches before any other face is not (``_reached_first``).
        """
        self._pass_block(faces)
        self._highs.changeColBounds(faces.dimension, 0.0, 0.0)
        return self._redundant_on_passed(faces, measures)

    def _redundant_on_passed(self, faces: Faces, measures: BlockMeasures | None) -> np.ndarray:
        count, dim = faces.normals.shape
        upper = self._scaled_offsets(faces.normals, faces.offsets)
        threshold = self.tolerances.relative_redundancy
        redundant = np.zeros(count, dtype=bool)
        essential = np.zeros(count, dtype=bool)
        if measures is not None and measures.optimal:
            low, high = self._scaled_point(measures.lower), self._scaled_point(measures.upper)
            box_reach = np.maximum(faces.normals * low, faces.normals * high).sum(axis=1)  # max a_i . x
            redundant = box_reach < upper - threshold
            centre = self._scaled_point(measures.chebyshev_centre)
            essential = _reached_first(faces.normals, upper, centre, _RAY_MARGIN * threshold) & ~redundant
        for i in np.flatnonzero(~redundant & ~essential):
            self._highs.changeRowBounds(int(i), -_INF, _INF)
            cost = np.zeros(dim + 1)
            cost[:dim] = -faces.normals[i]
            self._set_cost(cost)
            status, objective, _ = self._run()
            # Unbounded without face i (or any failure): face i is kept — the safe side.
            if status == "optimal" and -objective <= upper[i] + threshold:
                redundant[i] = True
            else:
                self._highs.changeRowBounds(int(i), -_INF, float(upper[i]))
        return redundant
