"""The order in which joints are introduced (section 2.5).

* ``as-listed``: exactly the project's order — useful to show a class that order matters.
* ``by-set``: all joints of the first set, then the second, ... (genesis order, Fig. 16/19).
* ``alternating``: one joint of each set in turn, A, B, C, A, B, ... (random patterns, Fig. 21).
* ``largest-first``: by decreasing extent (area in 3-D, trace length in 2-D), persistent joints
  first, so that slices are not cut deeper than their joints (section 2.5).

For every strategy but ``as-listed``, boundary joints come first and construction joints last,
each group in listed order: boundary joints shape the domain before any rock joint (Fig. 24a),
and construction joints are fictitious, so no real joint may terminate against them (section 3.4).
Sets are taken in the order of their index (joints without a set count as one set of their own,
placed before the indexed ones); within a set joints keep their listed order. Every ordering is
stable, so the same project always gives the same sequence.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import zip_longest

from ..geometry.joint import FaceKind, Joint

__all__ = ["SEQUENCES", "order_joints"]

SEQUENCES = ("as-listed", "by-set", "alternating", "largest-first")


def _set_key(joint: Joint) -> int:
    return -1 if joint.joint_set is None else joint.joint_set


def _by_set(joints: Sequence[Joint]) -> list[Joint]:
    return sorted(joints, key=_set_key)


def _alternating(joints: Sequence[Joint]) -> list[Joint]:
    groups: dict[int, list[Joint]] = {}
    for joint in joints:
        groups.setdefault(_set_key(joint), []).append(joint)
    rounds = zip_longest(*(groups[key] for key in sorted(groups)))
    return [joint for round_ in rounds for joint in round_ if joint is not None]


def _largest_first(joints: Sequence[Joint]) -> list[Joint]:
    return sorted(joints, key=lambda joint: -joint.size)


_STRATEGIES = {"by-set": _by_set, "alternating": _alternating, "largest-first": _largest_first}


def order_joints(joints: Sequence[Joint], strategy: str) -> list[Joint]:
    """The joints in the order the slicer introduces them under ``strategy``."""
    if strategy not in SEQUENCES:
        raise ValueError(f"unknown sequence {strategy!r}; expected one of {', '.join(SEQUENCES)}")
    if strategy == "as-listed":
        return list(joints)
    boundary = [j for j in joints if j.kind == FaceKind.BOUNDARY]
    construction = [j for j in joints if j.kind == FaceKind.CONSTRUCTION]
    rock = [j for j in joints if j.kind not in (FaceKind.BOUNDARY, FaceKind.CONSTRUCTION)]
    return boundary + _STRATEGIES[strategy](rock) + construction
