"""Colours of blocks in the views: a stable colour per block, by cluster, or by volume (no Qt here).

* ``block``: each block keeps one colour (from its id, so the same block has the same colour in
  every step and every view); neighbours differ, and a cut block's children differ from it.
* ``cluster``: blocks joined across construction faces share their cluster's colour
  (section 3.4, Fig. 24c); blocks in no cluster are a light stone colour.
* ``volume``: viridis over log10 of the volume, its range from the 2nd to the 98th percentile so
  that one crumb of 1e-8 m³ (non-persistent Hudson has one) cannot flatten the scale.
* ``stability``: Goodman & Shi's classes of the final blocks (``core.stability``): key blocks
  red, potential key blocks orange, safe-removable yellow, locked grey; blocks of an earlier
  step, which the analysis does not judge, stone.

Boundary blocks (section 3.4) are grey in every scheme. Colours are ``uint8`` RGB rows.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = [
    "ARROW",
    "BOUNDARY_GREY",
    "MARKS",
    "SCHEMES",
    "STABILITY_COLOURS",
    "STABILITY_KEY",
    "STEP_JOINT",
    "STONE",
    "UNJUDGED_KEY",
    "block_colours",
    "cluster_colours",
    "faded",
    "hex_rgb",
    "joint_colour",
    "stability_colours",
    "step_joint_colour",
    "viridis",
    "volume_colours",
    "volume_range",
]

SCHEMES = ("block", "cluster", "volume", "stability")
BOUNDARY_GREY = np.array([170, 170, 170], dtype=np.uint8)
STONE = np.array([222, 214, 198], dtype=np.uint8)
STABILITY_COLOURS = {
    "key-block": np.array([214, 39, 40], dtype=np.uint8),
    "potential-key-block": np.array([255, 140, 30], dtype=np.uint8),
    "safe-removable": np.array([240, 215, 60], dtype=np.uint8),
    "non-removable": np.array([150, 150, 150], dtype=np.uint8),
}
"""Colour by stability: red, orange, yellow, grey (the issue's and the README's legend)."""
STABILITY_KEY = (
    ("key-block", "key block: falls or slides, FS < 1"),
    ("potential-key-block", "potential key block: can move, friction holds it"),
    ("safe-removable", "safe-removable: free only upwards, gravity holds it"),
    ("non-removable", "locked: its neighbours hold it in"),
)
"""The key's words for each class (Goodman & Shi's, core.stability), plain enough for a student:
a key block is free to move and nothing holds it; a potential key block is free to move but its
faces' friction holds it (FS >= 1); a safe-removable block could only be lifted out; a locked
(non-removable) block cannot move without pushing into a neighbour."""
UNJUDGED_KEY = "an earlier step's block: not judged"
"""The key's words for ``STONE``: the analysis judges only the last step's blocks."""
ARROW = "#1f3b73"
"""The picked block's direction (its mode's): a dark blue arrow over every colour above."""

# A qualitative palette of muted, light colours (ColorBrewer Set3 and Pastel1, reordered so that
# consecutive ids differ strongly); black edges read well on every one of them.
_BLOCK_PALETTE = np.array(
    [
        (141, 211, 199), (251, 128, 114), (128, 177, 211), (253, 180, 98), (179, 222, 105),
        (252, 205, 229), (190, 186, 218), (255, 237, 111), (204, 235, 197), (217, 217, 217),
        (188, 128, 189), (255, 255, 179), (222, 203, 228), (229, 216, 189), (179, 205, 227),
        (254, 217, 166),
    ],
    dtype=np.uint8,
)  # fmt: skip

_CLUSTER_PALETTE = np.array(
    [
        (31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
        (140, 86, 75), (227, 119, 194), (188, 189, 34), (23, 190, 207), (127, 127, 127),
    ],
    dtype=np.uint8,
)  # fmt: skip

# viridis at 9 evenly spaced points (matplotlib's values), interpolated linearly between them.
_VIRIDIS = np.array(
    [
        (68, 1, 84), (71, 45, 123), (59, 82, 139), (44, 114, 142), (33, 145, 140),
        (39, 173, 129), (92, 200, 99), (170, 220, 50), (253, 231, 37),
    ],
    dtype=float,
)  # fmt: skip


MARKS = {
    "made": "#d6007a",  # the children of the step's cuts (magenta: no joint set is drawn in it)
    "tested": "#00897b",  # an LP was solved and the joint missed (s >= 0)
    "refused": "#cb181d",  # the joint reached the block but the cut was refused
    "culled": "#9e9e9e",  # ruled out by bounding volumes, no LP (Fig. 18)
    "selected": "#111111",  # the block the user picked
    "witness": "#000000",  # the LP's witness point
    "redundant": "#ff7f00",  # a redundant face (Eq. 8), dashed: no edge or block is drawn orange
}
"""How the step player marks blocks: outline colours (culled blocks are faded instead)."""


STEP_JOINT = "#6a3d9a"
"""The step's joint when it belongs to no set with a colour of its own."""

_NO_SET = "#5a5a5a"


def joint_colour(project, joint) -> str:
    """A joint's colour: its set's (an entry of ``joint_sets``), else a neutral grey."""
    sets = project.joint_sets
    if joint.joint_set is not None and joint.joint_set < len(sets):
        return sets[joint.joint_set].colour
    return _NO_SET


def step_joint_colour(project, joint) -> str:
    """How the step player draws the step's joint: its set's colour, or a colour that stands out
    when its set has none of its own (``STEP_JOINT``)."""
    if joint.joint_set is not None and joint.joint_set < len(project.joint_sets):
        return project.joint_sets[joint.joint_set].colour
    return STEP_JOINT


def faded(colours: np.ndarray, amount: float = 0.65) -> np.ndarray:
    """Colours washed towards white: blocks the step's joint could not reach."""
    colours = np.asarray(colours, dtype=float)
    return np.rint(colours + amount * (255.0 - colours)).astype(np.uint8)


def hex_rgb(colour: str) -> np.ndarray:
    """``"#1f77b4"`` as a ``uint8`` RGB row."""
    return np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)], dtype=np.uint8)


def block_colours(ids: Sequence[int] | np.ndarray) -> np.ndarray:
    """Each block's own colour, from its id (a multiplicative hash, so near ids look different)."""
    ids = np.asarray(ids, dtype=np.int64)
    slots = (ids * 2654435761) % (2**32) % len(_BLOCK_PALETTE)
    return _BLOCK_PALETTE[slots]


def cluster_colours(clusters: Sequence[int | None]) -> np.ndarray:
    """The colour of each block's cluster; stone for a block in none."""
    rows = [STONE if c is None else _CLUSTER_PALETTE[c % len(_CLUSTER_PALETTE)] for c in clusters]
    return np.array(rows, dtype=np.uint8).reshape(-1, 3)


def viridis(fraction: np.ndarray) -> np.ndarray:
    """viridis at ``fraction`` in [0, 1] (clipped)."""
    position = np.clip(np.asarray(fraction, dtype=float), 0.0, 1.0) * (len(_VIRIDIS) - 1)
    low = np.minimum(position.astype(int), len(_VIRIDIS) - 2)
    weight = (position - low)[..., None]
    return np.rint(_VIRIDIS[low] * (1 - weight) + _VIRIDIS[low + 1] * weight).astype(np.uint8)


def volume_range(volumes: np.ndarray) -> tuple[float, float]:
    """The log10 volume range the scale spans: the 2nd to 98th percentile of the blocks'."""
    logs = np.log10(np.maximum(np.asarray(volumes, dtype=float), np.finfo(float).tiny))
    if logs.size == 0:
        return 0.0, 1.0
    low, high = np.percentile(logs, [2.0, 98.0])
    if high - low < 1e-9:
        low, high = low - 0.5, high + 0.5
    return float(low), float(high)


def volume_colours(volumes: np.ndarray, log_range: tuple[float, float] | None = None) -> np.ndarray:
    """viridis over log10 volume; blocks outside the range take its end colours."""
    volumes = np.asarray(volumes, dtype=float)
    low, high = volume_range(volumes) if log_range is None else log_range
    logs = np.log10(np.maximum(volumes, np.finfo(float).tiny))
    return viridis((logs - low) / (high - low))


def stability_colours(ids: np.ndarray, classes: dict[int, str] | None) -> np.ndarray:
    """Each block's class colour (``STABILITY_COLOURS``); stone for a block with no class."""
    classes = classes or {}
    colours = np.tile(STONE, (len(ids), 1))
    for row, block in enumerate(ids):
        if int(block) in classes:
            colours[row] = STABILITY_COLOURS[classes[int(block)]]
    return colours
