"""The LPs of the method written out, as the HiGHS reference (``highs``) and the compiled batches
(``kernel``, ``slicing.batch``) both read them.

* ``IntersectionLP`` — Eq. 7 (persistent joint) or Eq. 16 (with the polygon's edges): the rows of
  one block and one joint plane, the one source the solver, the batches and the window's LP
  inspector share.
* ``LPResult`` — what any LP of the method answers: status, objective, point.
* ``scaled_offsets`` — offsets in the centred, unit-diagonal coordinates every LP is solved in.
* ``inherited_optima`` — which of a parent's Eq. 17 / Eq. 18 optima a child keeps without an LP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.block import BlockMeasures, Faces
from ..geometry.tolerance import centred_offsets
from ..geometry.tolerance import fixed_order_dots as _dots

__all__ = [
    "RAY_MARGIN",
    "IntersectionLP",
    "LPResult",
    "inherited_optima",
    "intersection_lp",
    "scaled_offsets",
]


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


RAY_MARGIN = 10.0
"""How far past the redundancy threshold a ray must prove a face, so that rounding in the ray
test and in the LP it replaces cannot tell the two apart."""


def scaled_offsets(normals: np.ndarray, offsets: np.ndarray, origin: np.ndarray, scale: float) -> np.ndarray:
    """``(offsets - normals @ origin) / scale``, the offsets in centred, unit-diagonal coordinates,
    summed column by column so that one face gives the same bits in a batch as alone."""
    return centred_offsets(normals, offsets, origin) / scale


def inherited_optima(faces: Faces, parent: BlockMeasures) -> tuple[bool, np.ndarray]:
    """Which of the parent's optima the child ``faces`` (the parent's faces and one more) keeps.

    The parent's inscribed sphere, when wholly on the inner side of the new (last) face, is the
    child's (Eq. 18); each of the parent's Eq. 17 extreme points that satisfies the new face is
    the child's optimum too — the child is the parent less a part that does not hold it.
    Returns (Chebyshev centre kept, mask of the 2 x dimension extreme points kept).
    """
    normal, offset = faces.normals[-1], faces.offsets[-1]
    centre_kept = bool(offset - _dots(normal, parent.chebyshev_centre) >= parent.inscribed_radius)
    return centre_kept, _dots(parent.extreme_points, normal) <= offset
