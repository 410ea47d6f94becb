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

__all__ = ["reachable", "reachable_in_tree"]


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
def _box_reaches(lower, upper, b, normal, offset, slack, use_extent, corners_low, corners_high):
    """The box tests alone, which a block's box passes whenever a box inside it does."""
    d = normal.shape[0]
    low, high = 0.0, 0.0
    for k in range(d):
        if not (np.isfinite(lower[b, k]) and np.isfinite(upper[b, k])):
            return True
        a, c = lower[b, k] * normal[k], upper[b, k] * normal[k]
        low += min(a, c)
        high += max(a, c)
    if low > offset + slack or high < offset - slack:
        return False
    if use_extent:
        for k in range(d):
            if lower[b, k] > corners_high[k] + slack or upper[b, k] < corners_low[k] - slack:
                return False
    return True


@njit(cache=True, nogil=True)
def reachable_in_tree(
    roots, died, first_child, lower, upper, normal, offset, slack, margin, use_extent, centre, radius,
    corners_low, corners_high,
):  # fmt: skip
    """The alive blocks (in id order) whose bounding volumes may reach the joint, found without
    scanning them all: the lineage is a bounding-volume hierarchy, a child lying inside its
    parent, so a block that was cut is opened (its two children, ``first_child`` and the next)
    only if its box passes the box tests with ``margin`` to spare; every alive block reached is
    then given the full test of ``reachable``. The same blocks as a scan of all alive blocks,
    since any box inside one that fails by ``margin`` fails too."""
    stack = np.empty(64, dtype=np.int64)
    found = np.empty(64, dtype=np.int64)
    top, count = 0, 0
    for root in roots:
        stack[top] = root
        top += 1
        if top == stack.shape[0]:
            stack = np.concatenate((stack, np.empty_like(stack)))
    one = np.empty(1, dtype=np.int64)
    while top > 0:
        top -= 1
        b = stack[top]
        if died[b] < 0:
            one[0] = b
            if reachable(lower, upper, one, normal, offset, slack, use_extent, centre, radius, corners_low,
                         corners_high)[0]:  # fmt: skip
                if count == found.shape[0]:
                    found = np.concatenate((found, np.empty_like(found)))
                found[count] = b
                count += 1
        elif _box_reaches(
            lower, upper, b, normal, offset, slack + margin, use_extent, corners_low, corners_high
        ):
            if top + 2 > stack.shape[0]:
                stack = np.concatenate((stack, np.empty_like(stack)))
            stack[top] = first_child[b]
            stack[top + 1] = first_child[b] + 1
            top += 2
    return np.sort(found[:count])


def _load() -> None:
    """Load the cached machine code at import (see ``kernel._load``), for the argument types the
    slicer passes (``BlockStore.died`` is int32; the normal contiguous): numba keeps one machine
    code per signature, and one loaded at the first slice would count in that slice's time.
    ``reachable`` is compiled into ``reachable_in_tree``, so it is not loaded apart."""
    box = np.zeros((1, 2))
    zero = np.zeros(1, dtype=np.int64)
    died = np.full(1, -1, dtype=np.int32)
    normal = np.ones(2) / np.sqrt(2)
    reachable_in_tree(zero, died, zero - 1, box, box + 1.0, normal, 0.5, 1e-9, 1e-6, True, np.zeros(2),
                      1.0, np.zeros(2), np.ones(2))  # fmt: skip


_load()
