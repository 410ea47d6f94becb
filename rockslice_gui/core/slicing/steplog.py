"""The step log: immutable records of what the slicer decided, one record per step.

Step 0 is the domain. Step k (1 <= k <= number of joints introduced) introduces one joint
(``JointStep``). After the joints come, in this order and only when they apply, an
``ExcavationStep`` (blocks removed), a ``ClusterStep`` (blocks joined across construction
faces) and a ``RedundancyStep`` (Eq. 8 at the end). The user interface, the step player, the LP
inspector and the tests all read these records; nothing re-runs the slicer to explain itself.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "REFUSAL_REASONS",
    "ClusterStep",
    "Cut",
    "Cuts",
    "ExcavationStep",
    "JointStep",
    "LPSolve",
    "LPSolves",
    "RedundancyStep",
    "Refusal",
    "Step",
]

REFUSAL_REASONS = ("min-size", "aspect", "boundary-block", "lp-not-optimal")


@dataclass(frozen=True)
class LPSolve:
    """One intersection LP (Eq. 7, or Eq. 16 when ``edges`` > 0) between the joint and a block.

    ``s`` is the optimal slack (negative: the joint passes through the block), ``point`` the
    witness point on the joint plane, ``edges`` the number of polygon edges in the LP.
    ``certified``: the decision for this block (cut or not, and a refusal by its children's
    Eq. 17 / 18 measures) was too close to call in floating point and was made exactly, in
    rational arithmetic on the given floating-point planes (``lp.exact``).
    """

    block: int
    s: float
    point: tuple[float, ...]
    status: str
    edges: int
    certified: bool = False

    @property
    def equation(self) -> str:
        return "Eq. 16" if self.edges else "Eq. 7"


@dataclass(frozen=True)
class Cut:
    """A block cut in two: ``children[0]`` keeps ``n . x <= d``, ``children[1]`` ``-n . x <= -d``.

    ``dropped`` counts the inherited faces found redundant in each child when redundancy is
    checked at each step (``(0, 0)`` otherwise).
    """

    parent: int
    children: tuple[int, int]
    dropped: tuple[int, int] = (0, 0)


class _Columns(Sequence):
    """Records kept as columns of arrays (a step of 20,000 LPs holds a handful of arrays, not
    20,000 objects); indexing and iterating give the records themselves."""

    _fields: tuple[str, ...] = ()

    def __len__(self) -> int:
        return len(getattr(self, self._fields[0]))

    def __getitem__(self, index):  # type: ignore[override]
        if isinstance(index, slice):
            return [self._record(i) for i in range(*index.indices(len(self)))]
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(index)
        return self._record(index)

    def __iter__(self) -> Iterator:
        return (self._record(i) for i in range(len(self)))

    def _record(self, i: int):
        raise NotImplementedError

    def __eq__(self, other: object) -> bool:
        if type(other) is type(self):
            return all(_same(getattr(self, f), getattr(other, f)) for f in self._fields)
        if isinstance(other, Sequence):
            return list(self) == list(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(tuple(np.asarray(getattr(self, f)).tobytes() for f in self._fields))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({list(self)!r})"


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))
    return a == b


class LPSolves(_Columns):
    """A joint step's intersection LPs (``LPSolve`` records) as columns: ``blocks``, ``s``,
    ``points`` (one row each), ``status`` (strings), the step's polygon ``edges`` and where the
    decision was ``certified`` exactly (none if not given)."""

    _fields = ("blocks", "s", "points", "status", "edges", "certified")

    def __init__(
        self,
        blocks: np.ndarray,
        s: np.ndarray,
        points: np.ndarray,
        status: Sequence[str],
        edges: int,
        certified: np.ndarray | None = None,
    ) -> None:
        self.blocks = np.asarray(blocks, dtype=np.int64)
        self.s = np.asarray(s, dtype=float)
        self.points = np.asarray(points, dtype=float)
        self.status = tuple(status)
        self.edges = int(edges)
        self.certified = (
            np.zeros(len(self.blocks), dtype=bool) if certified is None else np.asarray(certified, dtype=bool)
        )

    def __len__(self) -> int:
        return len(self.blocks)

    def _record(self, i: int) -> LPSolve:
        return LPSolve(
            int(self.blocks[i]), float(self.s[i]), tuple(self.points[i].tolist()), self.status[i], self.edges,
            bool(self.certified[i]),
        )  # fmt: skip


class Cuts(_Columns):
    """A joint step's cuts (``Cut`` records) as columns: ``parents``, ``children`` and
    ``dropped`` (two per cut)."""

    _fields = ("parents", "children", "dropped")

    def __init__(self, parents: np.ndarray, children: np.ndarray, dropped: np.ndarray) -> None:
        self.parents = np.asarray(parents, dtype=np.int64)
        self.children = np.asarray(children, dtype=np.int64).reshape(len(self.parents), 2)
        self.dropped = np.asarray(dropped, dtype=np.int64).reshape(len(self.parents), 2)

    def _record(self, i: int) -> Cut:
        child, dropped = self.children[i], self.dropped[i]
        return Cut(int(self.parents[i]), (int(child[0]), int(child[1])), (int(dropped[0]), int(dropped[1])))


@dataclass(frozen=True)
class Refusal:
    """A block the joint reached but did not cut, with the reason (one of ``REFUSAL_REASONS``)."""

    block: int
    reason: str
    detail: str


@dataclass(frozen=True)
class JointStep:
    """Step ``step``: joint ``joint`` (its index in the project) was introduced.

    The candidates are the blocks alive before the step (``SliceResult.candidates``);
    ``culled`` of them had a bounding sphere that could not reach the joint (Fig. 18) and so
    no LP (``SliceResult.culled`` lists them). ``solves`` are the LPs run, in block order, and
    ``cuts`` and ``refusals`` what came of them, in block order too. Only counts are stored for
    candidates and culled blocks: with 20,000 blocks and 20,000 joints the lists themselves
    would not fit in memory; ``solves`` and ``cuts`` are kept as columns (``LPSolves``, ``Cuts``)
    that read as sequences of ``LPSolve`` and ``Cut``. ``lp_solves`` counts every LP of the
    step, the children's measures included. ``stopped`` is the message of a run that reached
    ``max_blocks`` during this step.
    """

    step: int
    joint: int
    candidates: int
    culled: int
    solves: Sequence[LPSolve]
    cuts: Sequence[Cut]
    refusals: tuple[Refusal, ...]
    lp_solves: int
    stopped: str | None = None

    kind = "joint"

    @property
    def warnings(self) -> tuple[str, ...]:
        """LPs that did not end optimal (the paper's self-defence, section 2.2), then a stop."""
        failed = tuple(
            f"joint {self.joint}: block {r.block}: {r.detail}; the block was left uncut"
            for r in self.refusals
            if r.reason == "lp-not-optimal"
        )
        return failed + ((self.stopped,) if self.stopped else ())


@dataclass(frozen=True)
class ExcavationStep:
    """Blocks whose Chebyshev centre lies in an excavation zone were removed: ``removed[i]``
    was in zone ``zones[i]``."""

    step: int
    removed: tuple[int, ...]
    zones: tuple[int, ...]
    warnings: tuple[str, ...] = ()
    lp_solves: int = 0

    kind = "excavation"


@dataclass(frozen=True)
class ClusterStep:
    """Blocks that share a construction face of positive area were joined into concave blocks.

    ``pairs`` lists every pair found touching (block, block, construction joint); ``clusters``
    the resulting groups of two or more blocks, each sorted, numbered by position.
    """

    step: int
    pairs: tuple[tuple[int, int, int], ...]
    clusters: tuple[tuple[int, ...], ...]
    warnings: tuple[str, ...] = ()
    lp_solves: int = 0

    kind = "cluster"


@dataclass(frozen=True)
class RedundancyStep:
    """Eq. 8 run on every final block: ``redundant[i]`` faces of block ``blocks[i]`` are redundant."""

    step: int
    blocks: tuple[int, ...]
    redundant: tuple[int, ...]
    warnings: tuple[str, ...] = ()
    lp_solves: int = 0

    kind = "redundancy"


Step = JointStep | ExcavationStep | ClusterStep | RedundancyStep
