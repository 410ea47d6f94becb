"""Bounding volumes that cannot reach a joint (Fig. 18), tested for all alive blocks in one pass.

The paper's tests: the plane within a bounding sphere's radius of its centre (Fig. 18b) and, for
a non-persistent joint, the joint's sphere overlapping the block's (Fig. 18a). Each sphere is
built from the block's extents (Eq. 17), so the box of those extents is also tested: the plane
must pass between the box's extreme corners, and a joint's polygon must overlap the box (the
prismatic bounding boxes of Yu et al. 2009, section 2.6). Every test is necessary for an
intersection, so culling never changes which blocks are cut. Compiled (numba, cached), since a
scan of 20,000 boxes for each of 5,000 joints is 10^8 box tests.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["reachable"]


@njit(cache=True)
def reachable(
    lower, upper, alive, normal, offset, slack, use_extent, centre, radius, corners_low, corners_high
):
    """Mask over ``alive`` (block ids): whose box ``lower..upper`` (and sphere) may reach the joint
    ``normal . x = offset`` (with, if ``use_extent``, its sphere ``centre``/``radius`` and the box
    ``corners_low..corners_high`` of its polygon). A block with an unknown (infinite) box is kept."""
    d = normal.shape[0]
    out = np.empty(alive.shape[0], dtype=np.bool_)
    for index in range(alive.shape[0]):
        b = alive[index]
        finite = True
        for k in range(d):
            if not (np.isfinite(lower[b, k]) and np.isfinite(upper[b, k])):
                finite = False
        if not finite:
            out[index] = True
            continue
        distance, half, low, high, gap = -offset, 0.0, 0.0, 0.0, 0.0
        for k in range(d):
            mid = (lower[b, k] + upper[b, k]) / 2.0
            distance += mid * normal[k]
            half += (upper[b, k] - lower[b, k]) ** 2
            a, c = lower[b, k] * normal[k], upper[b, k] * normal[k]
            low += min(a, c)
            high += max(a, c)
            gap += (mid - centre[k]) ** 2
        half = np.sqrt(half) / 2.0
        reach = abs(distance) <= half + slack and low <= offset + slack and high >= offset - slack
        if reach and use_extent:
            reach = np.sqrt(gap) <= half + radius + slack
            for k in range(d):
                if lower[b, k] > corners_high[k] + slack or upper[b, k] < corners_low[k] - slack:
                    reach = False
        out[index] = reach
    return out


def _load() -> None:
    """Load the cached machine code at import (see ``lpkernel._load``)."""
    box = np.zeros((1, 2))
    reachable(box, box + 1.0, np.zeros(1, dtype=np.int64), np.ones(2) / np.sqrt(2), 0.5, 1e-9, True,
              np.zeros(2), 1.0, np.zeros(2), np.ones(2))  # fmt: skip


_load()
