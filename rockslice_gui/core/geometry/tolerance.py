"""Numerical tolerances, scaled to the domain.

Every LP is solved in coordinates centred on the domain and divided by its diagonal
(``LPSolver`` does this), so the thresholds below are fractions of the domain size and behave
the same for a 1 m laboratory sample and a 1 km slope in map coordinates.

* ``cut``: a joint cuts a block when Eq. 7 / Eq. 16 gives ``s < -cut``. The authors' C++ code
  cuts when ``s <= -1e-12`` (absolute); a relative 1e-9 keeps the same meaning (a joint that
  touches a block only at a vertex, an edge, or lies in one of its faces gives ``s = 0`` up to
  rounding, Fig. 10a) while staying ten times clear of the 1e-10 feasibility tolerance HiGHS
  runs at on the scaled problem (``lp.FEASIBILITY_TOLERANCE``).
* ``redundancy``: a face is redundant when, without it, the block reaches no further than
  ``d + redundancy`` along its normal (Eq. 8).
* ``vertex``: vertices closer than this are one vertex (display geometry only).

None of them is finer than what the domain's global coordinates resolve
(``coordinate_resolution``): a few units in the last place of its largest coordinate. That
floor only matters for a small domain far from the origin (1 mm at 1e6 m), where 1e-9 of the
diagonal is below the rounding of the faces' own offsets.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RESOLUTION_ULPS", "Tolerances", "centred_offsets", "coordinate_resolution", "fixed_order_dots"]


@dataclass(frozen=True)
class Tolerances:
    """Tolerances for one domain. ``length`` is the domain's diagonal; the rest are lengths too."""

    length: float
    origin: tuple[float, ...]
    relative_cut: float = 1e-9
    relative_redundancy: float = 1e-9
    relative_vertex: float = 1e-7

    @classmethod
    def for_domain(cls, lower: np.ndarray, upper: np.ndarray) -> Tolerances:
        """The tolerances of the box ``lower..upper``: each relative threshold is the default, or
        the domain's coordinate resolution over its diagonal if that is larger
        (``coordinate_resolution``)."""
        lower = np.asarray(lower, dtype=float)
        upper = np.asarray(upper, dtype=float)
        length = float(np.linalg.norm(upper - lower))
        floor = coordinate_resolution(lower, upper) / length if length > 0 else 0.0
        return cls(
            length=length,
            origin=tuple(float(v) for v in (lower + upper) / 2.0),
            relative_cut=max(cls.relative_cut, floor),
            relative_redundancy=max(cls.relative_redundancy, floor),
            relative_vertex=max(cls.relative_vertex, floor),
        )

    @property
    def cut(self) -> float:
        return self.relative_cut * self.length

    @property
    def redundancy(self) -> float:
        return self.relative_redundancy * self.length

    @property
    def vertex(self) -> float:
        return self.relative_vertex * self.length


RESOLUTION_ULPS = 8
"""How many units in the last place of the domain's largest coordinate a decision must clear."""


def coordinate_resolution(lower: np.ndarray, upper: np.ndarray) -> float:
    """The smallest length the domain's global coordinates resolve, with a margin:
    ``RESOLUTION_ULPS`` units in the last place of its largest coordinate magnitude.

    A face's offset ``d`` (Eq. 5-6) and a joint's (Eq. 4) are rounded to about one unit in the
    last place of the coordinates, and so are the products that test a block's box against a
    joint (``culling``). For a domain 1e6 m from the origin that is 1.2e-10 m, which is more
    than 1e-9 of a 1 mm domain's diagonal: a joint meant to pass through a vertex may then miss
    it by more than the relative tolerance, and a sliver cut there exists only in the rounding.
    """
    magnitude = float(np.max(np.abs(np.concatenate([np.ravel(lower), np.ravel(upper)]))))
    return RESOLUTION_ULPS * float(np.spacing(magnitude))


def fixed_order_dots(vectors: np.ndarray, other: np.ndarray) -> np.ndarray:
    """Row-wise dot products summed in a fixed order, component by component.

    A matrix product may round differently with the shape of the matrix; this does not, so one
    face gives the same bits in a batch as alone, and a face and its negation (the two sides of
    one cut) give results that are exact negatives of each other.
    """
    total = vectors[..., 0] * other[..., 0]
    for k in range(1, vectors.shape[-1]):
        total = total + vectors[..., k] * other[..., k]
    return total


def centred_offsets(normals: np.ndarray, offsets: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """The offsets of ``normals @ x <= offsets`` in coordinates centred on ``origin``:
    ``offsets - normals @ origin``, summed in a fixed order (``fixed_order_dots``)."""
    return offsets - fixed_order_dots(normals, origin)
