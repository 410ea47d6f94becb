"""Excavation zones (section 3.4, Fig. 24): blocks whose Chebyshev centre lies in a zone are removed.

A zone is a convex region given as half-spaces (``Faces``); the Chebyshev centre (Eq. 18) is
the test point because it always lies inside its block, unlike the centroid of a sliver.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry.block import Block, Faces
from ..geometry.tolerance import Tolerances
from .steplog import ExcavationStep

__all__ = ["excavate", "zone_contains"]


def zone_contains(zone: Faces, point: np.ndarray, tolerance: float) -> bool:
    """Whether ``point`` lies in the zone (on its boundary counts as in)."""
    return bool(np.all(zone.normals @ point <= zone.offsets + tolerance))


def excavate(
    blocks: Sequence[Block], zones: Sequence[Faces], step: int, tolerances: Tolerances
) -> ExcavationStep:
    """Mark as removed (dead at ``step``) every block whose Chebyshev centre is in a zone."""
    removed: list[int] = []
    in_zone: list[int] = []
    for block in blocks:
        for index, zone in enumerate(zones):
            if zone_contains(zone, block.chebyshev_centre, tolerances.cut):
                block.removed = True
                block.died = step
                removed.append(block.id)
                in_zone.append(index)
                break
    return ExcavationStep(step=step, removed=tuple(removed), zones=tuple(in_zone))
