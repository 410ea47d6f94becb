"""Every linear program of the method, one at a time, with HiGHS: the reference solver.

The slicer solves its LPs in batches (``batch``, compiled in ``lp.kernel``) and asks this module
to decide whatever the batch cannot vouch for; the window's LP inspector asks it for one
block's LP, measures (``LPSolver.measures``) or redundant faces (``LPSolver.redundant_faces``).
The written-out Eq. 7 / Eq. 16 LP (``IntersectionLP``) is the one source of the rows both read.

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
from fractions import Fraction

import highspy
import numpy as np

from ..geometry.block import BlockMeasures, Faces
from ..geometry.tolerance import Tolerances
from ..geometry.tolerance import fixed_order_dots as _dots
from . import exact, kernel
from .programs import RAY_MARGIN, IntersectionLP, LPResult, inherited_optima, intersection_lp, scaled_offsets

__all__ = ["FEASIBILITY_TOLERANCE", "LPSolver", "ScipyLPSolver"]

_INF = highspy.kHighsInf
FEASIBILITY_TOLERANCE = 1e-10
"""HiGHS's primal and dual feasibility tolerances, in the centred, unit-diagonal coordinates."""
_COLWISE = 1
_MINIMISE = 1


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
    # HiGHS's default 1e-7 feasibility tolerances (on the centred, unit-diagonal problem) are a
    # hundred times the cut tolerance: on a sliver 1e-8 of the domain thick HiGHS could report
    # s = -1e-8 for a joint that misses the block by as much, and it decides exactly the LPs
    # near the threshold. 1e-10 keeps its error below the threshold it decides.
    highs.setOptionValue("primal_feasibility_tolerance", FEASIBILITY_TOLERANCE)
    highs.setOptionValue("dual_feasibility_tolerance", FEASIBILITY_TOLERANCE)
    return highs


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
        self.certified = 0

    # ---- scaling -------------------------------------------------------------------------
    def _scaled_offsets(self, normals: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """Offsets of ``normals @ x <= offsets`` in the centred, unit-diagonal coordinates."""
        return scaled_offsets(normals, offsets, self._origin, self._scale)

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
        status, _, solution = self._run()
        if status != "optimal":
            return LPResult(status, float("nan"), np.full(dim, np.nan))
        # The witness (Eq. 7 / 16): HiGHS's point moved onto the plane, and the largest slack
        # of the rows there. HiGHS can end "optimal" a little outside a row of nearly
        # coincident faces, and its objective would then claim more than the point shows.
        point = solution[:dim] - (_dots(plane_normal, solution[:dim]) - plane[0]) * plane_normal
        witness = float(np.max(_dots(normals, point) - row_upper[:count]))
        return LPResult(status, witness * self._scale, self._global_point(point))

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

    def _fix_column(self, column: int, value: float) -> None:
        self._highs.changeColBounds(column, value, value)

    def _set_row_upper(self, row: int, upper: float) -> None:
        self._highs.changeRowBounds(row, -_INF, upper)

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
        self, faces: Faces, parent: BlockMeasures | None, kept: np.ndarray
    ) -> tuple[str, np.ndarray, np.ndarray, np.ndarray]:
        """Eq. 17 along -/+ each axis, with ``t`` already fixed at 0; the parent's extreme points
        that ``kept`` marks (``inherited_optima``) are the child's without an LP."""
        dim = faces.dimension
        lower = np.full(dim, np.nan)
        upper = np.full(dim, np.nan)
        points = np.full((2 * dim, dim), np.nan)
        status = "optimal"
        for axis in range(dim):
            for side, (sign, out) in enumerate(((1.0, lower), (-1.0, upper))):
                index = 2 * axis + side
                if kept[index]:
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
        parent = parent if parent is not None and parent.optimal else None
        centre_kept, kept = inherited_optima(faces, parent) if parent else (False, np.zeros(2 * dim, bool))
        if centre_kept:
            centre = LPResult("optimal", parent.inscribed_radius, parent.chebyshev_centre)
        else:
            centre = self._chebyshev_on_passed(dim)
        self._fix_column(dim, 0.0)  # t = 0: the block itself
        status, lower, upper, points = self._extents_on_passed(faces, parent, kept)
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
        along its normal reaches before any other face is not (``settled_by_measures``, one
        compiled routine shared with the batches).
        """
        self._pass_block(faces)
        self._fix_column(faces.dimension, 0.0)
        return self._redundant_on_passed(faces, measures)

    def settled_by_measures(self, faces: Faces, measures: BlockMeasures | None) -> np.ndarray:
        """Eq. 8 decided without an LP where the block's optimal measures allow it
        (``kernel.settle_by_measures``: the extent box, and the rays from the Chebyshev centre);
        ``kernel.SETTLED_*`` codes per face, all ``SETTLED_BY_LP`` without measures."""
        settled = np.zeros(len(faces), dtype=np.int8)
        if measures is None or not measures.optimal:
            return settled
        upper = self._scaled_offsets(faces.normals, faces.offsets)
        threshold = self.tolerances.relative_redundancy
        kernel.settle_by_measures(
            faces.normals,
            upper,
            np.array([0]),
            np.array([len(faces)]),
            self._scaled_point(measures.chebyshev_centre)[None, :],
            self._scaled_point(measures.lower)[None, :],
            self._scaled_point(measures.upper)[None, :],
            threshold,
            RAY_MARGIN * threshold,
            settled,
        )
        return settled

    def _redundant_on_passed(self, faces: Faces, measures: BlockMeasures | None) -> np.ndarray:
        settled = self.settled_by_measures(faces, measures)
        redundant = settled == kernel.SETTLED_REDUNDANT
        off = np.zeros(len(faces), dtype=bool)
        for i in np.flatnonzero(settled == kernel.SETTLED_BY_LP):
            redundant[i] = off[i] = self._redundant_without(faces, int(i), off)
        return redundant

    def _redundant_without(self, faces: Faces, face: int, off: np.ndarray) -> bool:
        """Eq. 8 for one face on the passed block (``t`` fixed at 0), whose rows already leave
        out the faces found redundant (``off``): relax ``face``, maximise its normal, and leave it
        out if the block reaches no further than its offset plus the threshold. A decision
        within ``exact.DOUBT_MARGIN`` of the threshold is made exactly (``_exactly_redundant``)."""
        dim = faces.dimension
        upper = float(self._scaled_offsets(faces.normals[face : face + 1], faces.offsets[face : face + 1])[0])
        self._set_row_upper(face, _INF)
        cost = np.zeros(dim + 1)
        cost[:dim] = -faces.normals[face]
        self._set_cost(cost)
        status, objective, _ = self._run()
        # Unbounded without the face (or any failure): the face is kept — the safe side.
        threshold = upper + self.tolerances.relative_redundancy
        if status == "optimal" and abs(-objective - threshold) <= exact.DOUBT_MARGIN:
            redundant = self._exactly_redundant(faces, face, off)
        else:
            redundant = status == "optimal" and -objective <= threshold
        if redundant:
            return True
        self._set_row_upper(face, upper)
        return False

    def redundant_without(self, faces: Faces, face: int, without: np.ndarray) -> bool:
        """Eq. 8 for face ``face`` alone, with the faces ``without`` marks already left out as
        redundant (the batched solver's confirmation of one decision)."""
        self._pass_block(faces)
        self._fix_column(faces.dimension, 0.0)
        for i in np.flatnonzero(without):
            self._set_row_upper(int(i), _INF)
        return self._redundant_without(faces, face, without)

    def _exactly_redundant(self, faces: Faces, face: int, off: np.ndarray) -> bool:
        """Eq. 8 for ``face`` in rational arithmetic on the faces as given (``exact``): whether
        ``max a_face . x`` over the faces but ``face`` and those ``off`` stays within the
        redundancy threshold of ``d_face``; started from the block's exact Chebyshev centre."""
        self.certified += 1
        normals, offsets = faces.normals, faces.offsets
        centre = exact.chebyshev(normals, offsets, self._origin)
        if not centre.optimal or centre.value > 0:  # no point of the block: keep the face (safe)
            return False
        keep = ~off
        keep[face] = False
        answer = exact.farthest(normals[keep], offsets[keep], normals[face], centre.point[:-1])
        if not answer.optimal:
            return False
        return bool(answer.value <= Fraction(float(offsets[face])) + Fraction(self.tolerances.redundancy))


_LINPROG_STATUS = {0: "optimal", 1: "iteration-limit", 2: "infeasible", 3: "unbounded", 4: "numerical-error"}


class ScipyLPSolver(LPSolver):
    """The same LPs, each one a cold ``scipy.optimize.linprog(method="highs")`` call: the baseline a
    newcomer would write (``--lp-backend scipy``), about ten times slower than a warm HiGHS."""

    def __init__(self, tolerances: Tolerances) -> None:
        self.tolerances = tolerances
        self._origin = np.asarray(tolerances.origin, dtype=float)
        self._scale = tolerances.length
        self.solves = 0
        self.certified = 0
        self._model: dict[str, np.ndarray] = {}

    def _pass_model(
        self,
        cost: np.ndarray,
        matrix: np.ndarray,
        row_lower: np.ndarray,
        row_upper: np.ndarray,
        col_lower: np.ndarray,
        col_upper: np.ndarray,
    ) -> None:
        self._model = {
            "cost": np.array(cost, dtype=float),
            "matrix": np.array(matrix, dtype=float),
            "row_lower": np.array(row_lower, dtype=float),
            "row_upper": np.array(row_upper, dtype=float),
            "col_lower": np.array(col_lower, dtype=float),
            "col_upper": np.array(col_upper, dtype=float),
        }

    def _set_cost(self, cost: np.ndarray) -> None:
        self._model["cost"] = np.array(cost, dtype=float)

    def _fix_column(self, column: int, value: float) -> None:
        self._model["col_lower"][column] = self._model["col_upper"][column] = value

    def _set_row_upper(self, row: int, upper: float) -> None:
        self._model["row_upper"][row] = upper

    def _run(self) -> tuple[str, float, np.ndarray]:
        from scipy.optimize import linprog

        self.solves += 1
        model = self._model
        lower, upper, matrix = model["row_lower"], model["row_upper"], model["matrix"]
        equal = lower == upper
        bounded = ~equal & np.isfinite(upper)
        bounds = [
            (None if not np.isfinite(low) else low, None if not np.isfinite(high) else high)
            for low, high in zip(model["col_lower"], model["col_upper"], strict=True)
        ]
        result = linprog(
            model["cost"],
            A_ub=matrix[bounded] if bounded.any() else None,
            b_ub=upper[bounded] if bounded.any() else None,
            A_eq=matrix[equal] if equal.any() else None,
            b_eq=upper[equal] if equal.any() else None,
            bounds=bounds,
            method="highs",
        )
        status = _LINPROG_STATUS.get(result.status, f"status-{result.status}")
        if status != "optimal":
            return status, float("nan"), np.array([])
        return status, float(result.fun), np.asarray(result.x, dtype=float)
