"""What a slicing run leaves behind: every block ever made, and the step log."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.block import Block
from ..geometry.joint import Joint
from ..geometry.tolerance import Tolerances
from .settings import SliceSettings
from .steplog import ClusterStep, ExcavationStep, JointStep, Step
from .store import BlockList

__all__ = ["SliceResult"]


@dataclass(repr=False)
class SliceResult:
    """The blocks (``blocks[i].id == i``, the domain is block 0) and the steps that made them.

    ``blocks`` is a sequence of ``Block`` views of the run's ``store.BlockStore``.

    ``joints`` are in slicing order: step k introduced ``joints[k - 1]``. ``steps[k - 1]`` is the
    record of step k. Because every block knows the step it was born and the step it died,
    the blocks after any step are a filter (``alive_after``), not a re-run.
    """

    dimension: int
    settings: SliceSettings
    tolerances: Tolerances
    joints: tuple[Joint, ...]
    blocks: BlockList
    steps: list[Step]
    lp_solves: int
    seconds: float
    stopped: str | None = None
    processes: int = 1
    """How many processes sliced the lineages (``parallel``: more than one only where shared out)."""

    def __repr__(self) -> str:
        """Short: a run of 100,000 blocks must not print them all (in a failed test, say)."""
        final, made = len(self.final_blocks()), len(self.blocks)
        return (
            f"SliceResult({self.dimension}-D, {self.settings.mode}, {final} final blocks of {made}, "
            f"{len(self.steps)} steps, {self.lp_solves} LP solves)"
        )

    @property
    def joint_steps(self) -> int:
        """How many joints were introduced (fewer than ``len(joints)`` if the run stopped early)."""
        return sum(1 for step in self.steps if isinstance(step, JointStep))

    @property
    def last_step(self) -> int:
        return len(self.steps)

    def alive_after(self, step: int) -> list[Block]:
        """The blocks that exist once step ``step`` is done, in id order (a filter of two columns)."""
        store = self.blocks.store
        return [store.view(b) for b in store.alive_after(step)]

    def final_count(self) -> int:
        """How many blocks ``final_blocks`` has, without making them."""
        return len(self.blocks.store.alive_after(self.last_step))

    def final_blocks(self) -> list[Block]:
        """The blocks of the finished rock mass: alive after the last step, excavated ones gone."""
        return self.alive_after(self.last_step)

    def removed_blocks(self) -> list[Block]:
        store = self.blocks.store
        return [store.view(b) for b in np.flatnonzero(store.removed[: store.size])]

    def candidates(self, step: int) -> list[Block]:
        """The blocks a joint step looked at: those alive before it."""
        return self.alive_after(step - 1)

    def culled(self, step: int) -> list[Block]:
        """The candidates of joint step ``step`` whose bounding sphere ruled out an LP (Fig. 18)."""
        record = self.steps[step - 1]
        assert isinstance(record, JointStep)
        tested = {solve.block for solve in record.solves}
        return [block for block in self.candidates(step) if block.id not in tested]

    @property
    def cluster_count(self) -> int:
        return sum(len(step.clusters) for step in self.steps if isinstance(step, ClusterStep))

    @property
    def removed_count(self) -> int:
        return sum(len(step.removed) for step in self.steps if isinstance(step, ExcavationStep))

    @property
    def warnings(self) -> tuple[str, ...]:
        """Every step's warnings, in step order (a stop for ``max_blocks`` is one of them)."""
        return tuple(warning for step in self.steps for warning in step.warnings)
