"""Goodman & Shi's removability: can a block leave without pushing into a neighbour?

A body with contact faces of outward unit normals ``n_i`` is *removable* when a translation
``d != 0`` exists with ``n_i . d <= 0`` for every contact (Goodman & Shi 1985, ch. 5: the block
pyramid is not empty). The admissible ``d`` form a convex cone; it holds more than ``d = 0``
exactly when one of the LPs

    maximise  c . d   subject to  n_i . d <= 0 (every contact),  -1 <= d_k <= 1,

with ``c`` gravity's direction first and then ``+e_k`` and ``-e_k`` for every axis, has a positive
optimum: a non-zero admissible ``d`` has some non-zero component, whose sign one of the ``+-e_k``
rewards. Gravity goes first so that the recorded witness is the most downward direction the
block can take. HiGHS solves them (one model, re-solved warm with each objective), at the LP
layer's 1e-10 feasibility tolerance; ``solves`` counts them as the slicer counts its LPs.
"""

from __future__ import annotations

import highspy
import numpy as np

from .highs import _quiet_highs

__all__ = ["REMOVABLE_MARGIN", "RemovabilityLP"]

REMOVABLE_MARGIN = 1e-9
"""The least ``c . d`` (``|d_k| <= 1``) that proves a non-zero admissible direction."""


class RemovabilityLP:
    """Finds a removal direction for a body, or proves there is none (one HiGHS instance)."""

    def __init__(self) -> None:
        self._highs = _quiet_highs()
        self.solves = 0

    def direction(self, normals: np.ndarray, gravity: np.ndarray) -> np.ndarray | None:
        """A unit ``d`` with ``normals @ d <= 0`` (to HiGHS's 1e-10), or ``None``: the body
        is not removable. Without contacts the body may go anywhere: ``d`` is gravity."""
        dim = gravity.shape[0]
        normals = np.asarray(normals, dtype=float).reshape(-1, dim)
        if not len(normals):
            return np.asarray(gravity, dtype=float) / np.linalg.norm(gravity)
        self._pass(normals)
        eye = np.eye(dim)
        for cost in (gravity, *eye, *(-eye)):
            found = self._maximise(np.asarray(cost, dtype=float))
            if found is not None:
                return found / np.linalg.norm(found)
        return None

    def _pass(self, normals: np.ndarray) -> None:
        rows, dim = normals.shape
        lp = highspy.HighsLp()
        lp.num_col_, lp.num_row_ = dim, rows
        lp.col_cost_ = np.zeros(dim)
        lp.col_lower_, lp.col_upper_ = -np.ones(dim), np.ones(dim)
        lp.row_lower_, lp.row_upper_ = np.full(rows, -highspy.kHighsInf), np.zeros(rows)
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.a_matrix_.start_ = np.arange(0, rows * dim + 1, rows, dtype=np.int32)
        lp.a_matrix_.index_ = np.tile(np.arange(rows, dtype=np.int32), dim)
        lp.a_matrix_.value_ = np.ascontiguousarray(normals.T).ravel()
        self._highs.passModel(lp)

    def _maximise(self, cost: np.ndarray) -> np.ndarray | None:
        self.solves += 1
        self._highs.changeColsCost(cost.shape[0], np.arange(cost.shape[0], dtype=np.int32), -cost)
        self._highs.run()
        optimal = self._highs.getModelStatus() == highspy.HighsModelStatus.kOptimal  # d = 0 is feasible
        if not optimal or -self._highs.getInfo().objective_function_value <= REMOVABLE_MARGIN:
            return None
        return np.asarray(self._highs.getSolution().col_value, dtype=float)
