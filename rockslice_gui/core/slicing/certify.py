"""Doubtful decisions of a joint step made exactly (``lp.exact``), for every backend alike.

``batch`` solves the method's LPs in floating point and hands over the answers too close to
call; this module certifies them in rational arithmetic on the float data as given — exact for
the given floating-point planes — and says which it certified:

* Eq. 7 / Eq. 16 (``intersection``): a slack ``s`` within ``exact.DOUBT_MARGIN`` of ``-cut``. The
  float witness is the start; the exact ``s`` decides the cut.
* Eq. 18 and Eq. 17 (``measures``): a block whose recorded Chebyshev centre is not proven
  strictly inside it by the float filter (``filters.interior_margins``: a sliver), a child whose
  inscribed diameter or aspect ratio is within the margin of ``min_size`` / ``max_aspect``
  (section 2.6's refusals), and an extent the compiled solver found that its dual bound does not
  prove within the culling slack (``filters.extent_gaps``, Fig. 18's bounding spheres and boxes).

The numbers recorded stay the float solver's when they agree with the exact ones (to
``AGREEMENT``, on the same side of the threshold, a centre strictly inside, an extent within the
culling slack), so a certificate changes the output only where the float answer was wrong.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..geometry.block import BlockMeasures, Faces
from ..geometry.tolerance import Tolerances
from ..lp import exact
from ..lp.programs import IntersectionLP

__all__ = ["EXTENT_SLACK", "CertifiedIntersection", "intersection", "measures"]

EXTENT_SLACK = 0.5
"""The share of the cut tolerance an Eq. 17 extent may be short by: culling (``lp.culling``)
gives every test the whole cut tolerance as slack, so an extent proven within half of it is a
bound for culling."""


@dataclass(frozen=True)
class CertifiedIntersection:
    """Eq. 7 / 16 decided exactly: ``cuts`` (``s < -cut``), and the ``s`` and witness point to
    record (``None`` when the float ones, which agree and witness the same decision, stay)."""

    cuts: bool
    s: float | None
    point: np.ndarray | None


def intersection(
    model: IntersectionLP, witness: np.ndarray, s: float, tolerances: Tolerances, agreement: float
) -> CertifiedIntersection | None:
    """The exact decision of ``model`` from the float solver's ``witness`` and slack ``s``;
    ``None`` if the exact LP is not optimal (the float answer then stands)."""
    answer = exact.intersection(model.normals, model.offsets, model.plane_normal, model.plane_offset, witness)
    if not answer.optimal:
        return None
    cuts = answer.value < -Fraction(tolerances.cut)
    if cuts == (s < -tolerances.cut) and abs(float(answer.value) - s) <= agreement:
        return CertifiedIntersection(bool(cuts), None, None)
    point = answer.point_as_floats()[:-1]
    return CertifiedIntersection(bool(cuts), _on_side(answer.value, -tolerances.cut, bool(cuts)), point)


def _on_side(value: Fraction, threshold: float, below: bool) -> float:
    """``value`` rounded to a double on the same side of ``threshold`` as ``value`` itself
    (``below``: ``value < threshold``), so that the number recorded witnesses the decision."""
    rounded = float(value)
    while (rounded < threshold) != below:
        rounded = float(np.nextafter(rounded, -np.inf if below else np.inf))
    return rounded


@dataclass(frozen=True)
class Doubts:
    """Why a block's measures are certified: its centre (``centre``), a refusal near its threshold
    (``threshold``: centre and every extent), the extents ``extents`` marks (2 x dimension)."""

    centre: bool
    threshold: bool
    extents: np.ndarray


def measures(
    faces: Faces,
    recorded: BlockMeasures,
    doubts: Doubts,
    tolerances: Tolerances,
    min_size: float | None,
) -> tuple[BlockMeasures, BlockMeasures]:
    """A block's measures certified exactly: (to record, to decide by).

    The recorded centre is kept if it lies inside by at least half the exact inscribed radius
    (checked exactly: deep enough to seed the vertex computation), else the exact Chebyshev
    centre is recorded (a block without an interior the doubles can hold is reported
    ``"flat"``); an extent is kept if within ``EXTENT_SLACK`` of the cut tolerance of the exact
    one; the decision's radius lies on the exact radius's side of ``min_size / 2``. Measures the
    float solvers failed to find (``recorded`` not optimal) are found here, all of them."""
    normals, offsets = faces.normals, faces.offsets
    dim = faces.dimension
    found = recorded.optimal and bool(np.all(np.isfinite(recorded.chebyshev_centre)))
    near = recorded.chebyshev_centre if found else np.asarray(tolerances.origin, dtype=float)
    cheb = exact.chebyshev(normals, offsets, near)
    if not cheb.optimal or cheb.value >= 0:  # unbounded, or no interior: empty or flat
        status = cheb.status if not cheb.optimal else "flat"
        flat = BlockMeasures(status, near, 0.0, recorded.lower, recorded.upper, recorded.extreme_points)
        return flat, flat
    inside = cheb.point[:dim]
    radius = -cheb.value
    centre, radius_float = near, recorded.inscribed_radius
    if not (found and exact.inside_by(normals, offsets, centre, radius / 2)):
        centre, radius_float = cheb.point_as_floats()[:dim], float(radius)
        if not exact.inside_by(normals, offsets, centre, Fraction(0)):
            flat = BlockMeasures("flat", centre, radius_float, recorded.lower, recorded.upper,
                                 recorded.extreme_points)  # fmt: skip
            return flat, flat
    extremes = np.array(recorded.extreme_points, dtype=float)
    deciding_extremes = extremes.copy()
    slack = EXTENT_SLACK * tolerances.cut
    for side in range(2 * dim):
        if not (doubts.threshold or doubts.extents[side]):
            continue
        axis, sign = divmod(side, 2)
        direction = np.zeros(dim)
        direction[axis] = 1.0 if sign else -1.0
        answer = exact.farthest(normals, offsets, direction, inside, extremes[side])
        if not answer.optimal:  # unbounded along this axis
            unbounded = BlockMeasures(answer.status, centre, radius_float, recorded.lower, recorded.upper,
                                      recorded.extreme_points)  # fmt: skip
            return unbounded, unbounded
        point = answer.point_as_floats()
        deciding_extremes[side] = point
        if not (found and abs(float(answer.value) - direction @ extremes[side]) <= slack):
            extremes[side] = point
    recorded_radius = radius_float
    if not (found and abs(recorded_radius - float(radius)) <= slack):
        recorded_radius = float(radius)
    deciding_radius = float(radius)
    if min_size is not None:
        deciding_radius = _on_side(radius, min_size / 2.0, radius < Fraction(min_size) / 2)
    return (
        _assembled("optimal", centre, recorded_radius, extremes),
        _assembled("optimal", centre, deciding_radius, deciding_extremes),
    )


def _assembled(status: str, centre: np.ndarray, radius: float, extremes: np.ndarray) -> BlockMeasures:
    dim = len(centre)
    axes = np.arange(dim)
    return BlockMeasures(
        status, centre, radius, extremes[2 * axes, axes], extremes[2 * axes + 1, axes], extremes
    )
