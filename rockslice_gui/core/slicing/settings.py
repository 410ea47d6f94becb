"""Slicing settings: the mode and the conditioning of block sizes (sections 2.3 and 2.6)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DEFAULT_LP_BACKEND", "LP_BACKENDS", "MODES", "REDUNDANCY", "SliceSettings"]

MODES = ("persistent", "non-persistent", "min-size")
REDUNDANCY = ("end", "each-step", "off")
LP_BACKENDS = ("batched", "highs", "scipy")
DEFAULT_LP_BACKEND = "batched"
"""Who solves the LPs (``batch``): the compiled batches with HiGHS for doubtful decisions, HiGHS
for every LP, or a cold ``scipy.optimize.linprog`` per LP. All three give the same result."""


@dataclass(frozen=True)
class SliceSettings:
    """How the slicer treats joints and child blocks.

    * ``mode``: ``persistent`` ignores every extent (Eq. 7); ``non-persistent`` adds each
      joint's polygon edges to the LP (Eq. 16); ``min-size`` does that and also refuses a cut —
      the parent is restored — when either child's inscribed diameter (Eq. 18) is below
      ``min_size`` (section 2.6).
    * ``max_aspect``: if set, in any mode, a cut is refused when a child's bounding radius over
      its inscribed radius exceeds it (Fig. 17b).
    * ``bounding_spheres``: cull blocks whose bounding sphere cannot reach the joint before
      solving any LP (Eq. 17, Fig. 18). Off gives the same blocks, more slowly.
    * ``redundancy``: find redundant faces (Eq. 8) at the ``end`` (kept and marked), at
      ``each-step`` (dropped from both children after every cut), or ``off``.
    * ``max_blocks``: a safety limit; slicing stops, with a message, when it is reached.
    * ``lp_backend``: who solves the LPs (``LP_BACKENDS``); it changes the time, not the result.
    """

    mode: str = "non-persistent"
    min_size: float = 0.0
    max_aspect: float | None = None
    bounding_spheres: bool = True
    redundancy: str = "end"
    max_blocks: int = 100_000
    lp_backend: str = DEFAULT_LP_BACKEND

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"unknown mode {self.mode!r}; expected one of {', '.join(MODES)}")
        if self.redundancy not in REDUNDANCY:
            raise ValueError(
                f"unknown redundancy {self.redundancy!r}; expected one of {', '.join(REDUNDANCY)}"
            )
        if self.min_size < 0:
            raise ValueError(f"min_size must not be negative, got {self.min_size}")
        if self.max_aspect is not None and self.max_aspect <= 1:
            raise ValueError(f"max_aspect must be greater than 1, got {self.max_aspect}")
        if self.lp_backend not in LP_BACKENDS:
            raise ValueError(
                f"unknown LP backend {self.lp_backend!r}; expected one of {', '.join(LP_BACKENDS)}"
            )
        if self.max_blocks < 1:
            raise ValueError(f"max_blocks must be at least 1, got {self.max_blocks}")

    @property
    def uses_extents(self) -> bool:
        return self.mode != "persistent"

    @property
    def checks_min_size(self) -> bool:
        return self.mode == "min-size" and self.min_size > 0

    @property
    def needs_child_measures(self) -> bool:
        """Whether each child's LP measures (Eq. 17, 18) are needed as soon as it is born."""
        return self.checks_min_size or self.max_aspect is not None or self.bounding_spheres
