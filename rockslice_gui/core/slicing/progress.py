"""Watching a slicing run: progress reports and a cancel flag, for the window and the command line.

A run that takes minutes (Table 3 in persistent mode reaches 100,000 blocks) must say how far it
is and must be stoppable. The slicer calls ``SliceMonitor.step_done`` after every joint step and
``SliceMonitor.check`` every few LPs inside a step and while measuring the final blocks;
``check`` raises ``Cancelled`` once the flag is set. The slicer never changes the blocks of an
earlier result (``resume_slice`` copies the ones it revives), so a cancelled run leaves the
previous result as it was.

The monitor is plain Python (a ``threading.Event`` or anything with ``is_set``), so the window
sets the flag from its thread while the slice runs in another.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

__all__ = ["CHECK_EVERY", "Cancelled", "Progress", "SliceMonitor"]

CHECK_EVERY = 32
"""Blocks tested (or measured) between two looks at the cancel flag: a few milliseconds."""


class Cancelled(Exception):
    """The run was cancelled through its monitor; nothing it made is kept."""


@dataclass(frozen=True)
class Progress:
    """Where a run is: ``step`` of ``total`` joint steps done, ``blocks`` alive, ``lp_solves`` so far.

    ``phase`` is ``"joints"`` while joints are introduced and ``"final"`` while the final blocks
    are measured (Eq. 17, 18) and their redundant faces found (Eq. 8).
    """

    step: int
    total: int
    blocks: int
    lp_solves: int
    phase: str = "joints"

    @property
    def fraction(self) -> float:
        """How much of the joint sequence is done, in [0, 1]."""
        return 1.0 if self.total == 0 else min(1.0, self.step / self.total)


class CancelFlag(Protocol):
    def is_set(self) -> bool: ...


@dataclass
class SliceMonitor:
    """A progress callback and a cancel flag; either may be ``None``."""

    on_progress: Callable[[Progress], None] | None = None
    cancel: CancelFlag | None = None

    def check(self) -> None:
        """Raise ``Cancelled`` if the cancel flag is set."""
        if self.cancel is not None and self.cancel.is_set():
            raise Cancelled("slicing was cancelled")

    def step_done(self, progress: Progress) -> None:
        """Report ``progress``, then look at the cancel flag."""
        if self.on_progress is not None:
            self.on_progress(progress)
        self.check()


UNWATCHED = SliceMonitor()
"""The monitor of a run nobody watches: no reports, never cancelled."""
