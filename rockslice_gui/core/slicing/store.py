"""Every block of a slicing run as columns of arrays (structure of arrays), one row per block.

A joint step works on all its candidate blocks at once (``batch``), so the blocks live in a few
arrays rather than in one object each: the tree (parent, side, born, died), the flags (boundary,
removed, cluster), the LP measures (Eq. 18 centre and radius, Eq. 17 extents and their extreme
points) and the faces. A face is not stored per block: block faces are codes into one table,
the domain's faces first, then for joint step k the joint's face ``+n . x <= d`` (code
``D + 2 (k - 1)``) and ``-n . x <= -d`` (the next code), with the joint's kind, index, friction
and cohesion (section 2.2). A child's codes are its parent's plus one, so 100,000 blocks of
twenty faces take some 8 MB of codes instead of the faces themselves. A cut block knows its
children (``first_child`` and the next id), so the lineage doubles as a bounding-volume
hierarchy (``culling.reachable_in_tree``).

``Block`` (``block``) is a view of one row, so ``result.blocks[i].faces.normals`` reads as
before; ``BlockList`` is the run's sequence of such views.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from ..geometry.block import Block, BlockMeasures, Faces, flat_ranges
from ..geometry.joint import Joint

__all__ = ["BlockList", "BlockStore"]

UNKNOWN, OPTIMAL, FAILED = 0, 1, 2
"""``BlockStore.status`` codes: measures not yet taken, all optimal, some LP failed."""


class BlockStore:
    """The blocks of one run (see the module docstring); ``size`` blocks, ids ``0 .. size - 1``."""

    _BLOCK_COLUMNS = (
        ("parent", np.int64, -1),
        ("first_child", np.int64, -1),
        ("born", np.int32, 0),
        ("died", np.int32, -1),
        ("side", np.int8, 0),
        ("boundary", np.bool_, False),
        ("removed", np.bool_, False),
        ("cluster", np.int32, -1),
        ("face_start", np.int64, 0),
        ("face_count", np.int32, 0),
        ("status", np.int8, UNKNOWN),
        ("radius", np.float64, np.nan),
        ("has_redundant", np.bool_, False),
    )

    def __init__(self, domain: Faces, joints: Sequence[Joint]) -> None:
        self.dimension = domain.dimension
        self.domain = domain
        self.size = 0
        self.code_size = 0
        self.failed: dict[int, str] = {}
        self.set_joints(joints)
        capacity, dim = 16, self.dimension
        for name, dtype, fill in self._BLOCK_COLUMNS:
            setattr(self, name, np.full(capacity, fill, dtype=dtype))
        self.centre = np.full((capacity, dim), np.nan)
        self.lower = np.full((capacity, dim), -np.inf)
        self.upper = np.full((capacity, dim), np.inf)
        self.extremes = np.full((capacity, 2 * dim, dim), np.nan)
        self.codes = np.zeros(64, dtype=np.int32)
        self.redundant_faces = np.zeros(64, dtype=bool)

    # ---- the face table --------------------------------------------------------------------
    def set_joints(self, joints: Sequence[Joint]) -> None:
        """The face table for a joint sequence: step k's joint gives codes ``joint_code(k, +-1)``."""
        domain, dim = self.domain, self.dimension
        count = len(domain) + 2 * len(joints)
        normals = np.zeros((count, dim))
        offsets = np.zeros(count)
        kinds = np.zeros(count, dtype=np.int8)
        indices = np.full(count, -1, dtype=np.int32)
        friction = np.zeros(count)
        cohesion = np.zeros(count)
        base = len(domain)
        normals[:base], offsets[:base], kinds[:base] = domain.normals, domain.offsets, domain.kinds
        indices[:base], friction[:base], cohesion[:base] = domain.joints, domain.friction, domain.cohesion
        for k, joint in enumerate(joints):
            for side, sign in enumerate((1.0, -1.0)):
                row = base + 2 * k + side
                normals[row] = sign * joint.normal
                offsets[row] = sign * joint.offset
                kinds[row] = np.int8(joint.kind)
                indices[row] = joint.index
                friction[row] = joint.friction
                cohesion[row] = joint.cohesion
        self.table = (normals, offsets, kinds, indices, friction, cohesion)

    def joint_code(self, step: int, sign: float) -> int:
        """The code of the face ``sign * n . x <= sign * d`` of step ``step``'s joint."""
        return len(self.domain) + 2 * (step - 1) + (0 if sign > 0 else 1)

    def faces_of_codes(self, codes: np.ndarray) -> Faces:
        normals, offsets, kinds, indices, friction, cohesion = self.table
        return Faces(
            normals[codes], offsets[codes], kinds[codes], indices[codes], friction[codes], cohesion[codes]
        )

    def rows(self, codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The normals and offsets of the faces ``codes``: an LP's rows."""
        return self.table[0][codes], self.table[1][codes]

    # ---- growing ---------------------------------------------------------------------------
    def _reserve(self, blocks: int, codes: int) -> None:
        if self.size + blocks > len(self.parent):
            capacity = max(len(self.parent) * 3 // 2 + 16, self.size + blocks)
            for name in [c[0] for c in self._BLOCK_COLUMNS] + ["centre", "lower", "upper", "extremes"]:
                old = getattr(self, name)
                fill = {"centre": np.nan, "lower": -np.inf, "upper": np.inf, "extremes": np.nan}.get(name)
                if fill is None:
                    fill = next(c[2] for c in self._BLOCK_COLUMNS if c[0] == name)
                new = np.full((capacity, *old.shape[1:]), fill, dtype=old.dtype)
                new[: self.size] = old[: self.size]
                setattr(self, name, new)
        if self.code_size + codes > len(self.codes):
            capacity = max(len(self.codes) * 3 // 2 + 64, self.code_size + codes)
            for name in ("codes", "redundant_faces"):
                old = getattr(self, name)
                new = np.zeros(capacity, dtype=old.dtype)
                new[: self.code_size] = old[: self.code_size]
                setattr(self, name, new)

    def add_blocks(
        self,
        codes: np.ndarray,
        counts: np.ndarray,
        born: int | np.ndarray,
        parent: np.ndarray,
        side: np.ndarray,
        boundary: np.ndarray,
    ) -> np.ndarray:
        """Append blocks whose faces are ``codes`` (``counts[k]`` each, in order); their new ids."""
        count = len(counts)
        self._reserve(count, len(codes))
        ids = np.arange(self.size, self.size + count)
        starts = self.code_size + np.concatenate([[0], np.cumsum(counts)[:-1]]) if count else np.zeros(0)
        self.codes[self.code_size : self.code_size + len(codes)] = codes
        self.face_start[ids], self.face_count[ids] = starts, counts
        self.born[ids], self.parent[ids], self.side[ids], self.boundary[ids] = born, parent, side, boundary
        self.size += count
        self.code_size += len(codes)
        return ids

    def codes_of(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The face codes of blocks ``ids``, concatenated, and how many each has."""
        counts = self.face_count[ids].astype(np.int64)
        return self.codes[flat_ranges(self.face_start[ids], counts)], counts

    # ---- measures --------------------------------------------------------------------------
    def set_measures(self, ids: np.ndarray, measures: Sequence[BlockMeasures | None]) -> None:
        for block, m in zip(ids, measures, strict=True):
            self.set_one_measures(int(block), m)

    def set_one_measures(self, block: int, m: BlockMeasures | None) -> None:
        self.failed.pop(block, None)
        if m is None:
            self.status[block] = UNKNOWN
            self.centre[block], self.radius[block], self.extremes[block] = np.nan, np.nan, np.nan
            self.lower[block], self.upper[block] = -np.inf, np.inf
            return
        self.status[block] = OPTIMAL if m.optimal else FAILED
        if not m.optimal:
            self.failed[block] = m.status
        self.centre[block], self.radius[block] = m.chebyshev_centre, m.inscribed_radius
        self.lower[block], self.upper[block], self.extremes[block] = m.lower, m.upper, m.extreme_points
        if not m.optimal:  # a box never culls a block whose extents failed
            self.lower[block], self.upper[block] = -np.inf, np.inf

    def measures(self, block: int) -> BlockMeasures | None:
        status = self.status[block]
        if status == UNKNOWN:
            return None
        lower, upper = self.lower[block].copy(), self.upper[block].copy()
        if status == FAILED:
            lower[:], upper[:] = np.nan, np.nan
        return BlockMeasures(
            "optimal" if status == OPTIMAL else self.failed[block],
            self.centre[block].copy(),
            float(self.radius[block]),
            lower,
            upper,
            self.extremes[block].copy(),
        )

    # ---- faces and redundancy --------------------------------------------------------------
    def faces(self, block: int) -> Faces:
        start = self.face_start[block]
        return self.faces_of_codes(self.codes[start : start + self.face_count[block]])

    def redundant(self, block: int) -> np.ndarray | None:
        if not self.has_redundant[block]:
            return None
        start = self.face_start[block]
        return self.redundant_faces[start : start + self.face_count[block]].copy()

    def set_redundant(self, block: int, mask: np.ndarray | None) -> None:
        self.has_redundant[block] = mask is not None
        if mask is not None:
            start = self.face_start[block]
            self.redundant_faces[start : start + self.face_count[block]] = mask

    # ---- queries and copies ----------------------------------------------------------------
    def alive_ids(self) -> np.ndarray:
        return np.flatnonzero(self.died[: self.size] < 0)

    def alive_after(self, step: int) -> np.ndarray:
        born, died = self.born[: self.size], self.died[: self.size]
        return np.flatnonzero((born <= step) & ((died < 0) | (died > step)))

    def extend(self, other: BlockStore) -> None:
        """Append every block of ``other`` (same face table), with the ids that follow this
        store's; ``other.parent`` must already hold ids of this store."""
        first = self.size
        self._reserve(other.size, other.code_size)
        rows = slice(first, first + other.size)
        for name, _, _ in self._BLOCK_COLUMNS:
            getattr(self, name)[rows] = getattr(other, name)[: other.size]
        for name in ("centre", "lower", "upper", "extremes"):
            getattr(self, name)[rows] = getattr(other, name)[: other.size]
        self.face_start[rows] += self.code_size
        self.codes[self.code_size : self.code_size + other.code_size] = other.codes[: other.code_size]
        self.redundant_faces[self.code_size : self.code_size + other.code_size] = other.redundant_faces[
            : other.code_size
        ]
        self.failed.update({first + k: status for k, status in other.failed.items()})
        self.size += other.size
        self.code_size += other.code_size

    def place(self, parts: Sequence[tuple[BlockStore, np.ndarray, np.ndarray]]) -> None:
        """Append the blocks ``parts`` name — (store, its block ids, the ids they take here) —
        whose new ids are exactly the next ``size .. size + n - 1``; each store's ``parent``
        column must already hold ids of this store. One copy, straight into place."""
        count = sum(len(ids) for _, _, ids in parts)
        counts = np.zeros(count, dtype=np.int64)
        for other, others, ids in parts:
            counts[ids - self.size] = other.face_count[others]
        self._reserve(count, int(counts.sum()))
        first = self.size
        starts = self.code_size + np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
        for other, others, ids in parts:
            for name, _, _ in self._BLOCK_COLUMNS:
                getattr(self, name)[ids] = getattr(other, name)[others]
            for name in ("centre", "lower", "upper", "extremes"):
                getattr(self, name)[ids] = getattr(other, name)[others]
            self.face_start[ids] = starts[ids - first]
            mine = flat_ranges(self.face_start[ids], self.face_count[ids])
            theirs = flat_ranges(other.face_start[others], other.face_count[others])
            self.codes[mine] = other.codes[theirs]
            self.redundant_faces[mine] = other.redundant_faces[theirs]
            self.failed.update(_failed_of(other, others, ids))
        self.size += count
        self.code_size += int(counts.sum())

    def update(self, ids: np.ndarray, other: BlockStore, others: np.ndarray) -> None:
        """Blocks ``ids`` take what ``other``'s blocks ``others`` (the same blocks, sliced
        elsewhere) learnt: when they died, their measures and their redundant faces."""
        for name in ("died", "status", "radius", "has_redundant", "centre", "lower", "upper", "extremes"):
            getattr(self, name)[ids] = getattr(other, name)[others]
        mine = flat_ranges(self.face_start[ids], self.face_count[ids])
        self.redundant_faces[mine] = other.redundant_faces[
            flat_ranges(other.face_start[others], other.face_count[others])
        ]
        for block in np.intersect1d(ids, list(self.failed)):
            del self.failed[int(block)]
        self.failed.update(_failed_of(other, others, ids))

    def compact(self) -> BlockStore:
        """This store with its columns cut to its blocks (no room to grow): for shipping."""
        for name in [c[0] for c in self._BLOCK_COLUMNS] + ["centre", "lower", "upper", "extremes"]:
            setattr(self, name, getattr(self, name)[: self.size].copy())
        self.codes = self.codes[: self.code_size].copy()
        self.redundant_faces = self.redundant_faces[: self.code_size].copy()
        return self

    def view(self, block: int) -> Block:
        return Block(self, int(block))

    def subset(self, ids: np.ndarray) -> BlockStore:
        """A store of the blocks ``ids`` (in that order, renumbered 0 ..); ``parent`` keeps the
        ids of this store."""
        ids = np.asarray(ids, dtype=np.int64)
        other = BlockStore.__new__(BlockStore)
        other.dimension, other.domain, other.table = self.dimension, self.domain, self.table
        other.size, other.code_size = len(ids), 0
        for name, _, _ in self._BLOCK_COLUMNS:
            setattr(other, name, getattr(self, name)[ids].copy())
        for name in ("centre", "lower", "upper", "extremes"):
            setattr(other, name, getattr(self, name)[ids].copy())
        positions = flat_ranges(self.face_start[ids], self.face_count[ids])
        other.codes = self.codes[positions].copy()
        other.redundant_faces = self.redundant_faces[positions].copy()
        other.code_size = len(other.codes)
        other.face_start = np.concatenate([[0], np.cumsum(other.face_count)[:-1]]).astype(np.int64)
        other.failed = {int(k): self.failed[int(i)] for k, i in enumerate(ids) if int(i) in self.failed}
        return other

    def copy(self, count: int | None = None) -> BlockStore:
        """The first ``count`` blocks (all by default) as an independent store, ids kept."""
        count = self.size if count is None else count
        return self.subset(np.arange(count))


def _failed_of(other: BlockStore, others: np.ndarray, ids: np.ndarray) -> dict[int, str]:
    """``other.failed`` of its blocks ``others``, keyed by the ids ``ids`` they take: a walk over
    the few failed blocks, not over 100,000 ids."""
    failed = np.array(sorted(other.failed), dtype=np.int64)
    order = np.argsort(others, kind="stable")
    at = np.searchsorted(others, failed, sorter=order)
    found = at < len(others)
    found[found] = others[order[at[found]]] == failed[found]
    return {int(ids[order[k]]): other.failed[int(b)] for k, b in zip(at[found], failed[found], strict=True)}


class BlockList(Sequence[Block]):
    """Every block of a run, ``blocks[i].id == i``: views of a ``BlockStore``'s rows."""

    def __init__(self, store: BlockStore) -> None:
        self.store = store

    def __len__(self) -> int:
        return self.store.size

    def __getitem__(self, index):  # type: ignore[override]
        if isinstance(index, slice):
            return [self.store.view(i) for i in range(*index.indices(len(self)))]
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(index)
        return self.store.view(index)

    def __iter__(self) -> Iterator[Block]:
        return (self.store.view(i) for i in range(len(self)))
