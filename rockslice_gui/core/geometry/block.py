"""Blocks as the paper stores them: a list of faces (half-spaces) and nothing else (section 2.1).

A convex block is ``{x : a_i . x <= d_i, i = 1..N}`` (Eq. 5-6) with unit normals ``a_i``. Each
face remembers where it came from and the joint's friction angle and cohesion (section 2.2).
No vertex or edge is stored; they are computed for display only (``vertices``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .joint import FaceKind, Joint

__all__ = ["Block", "Faces", "box_faces", "flat_ranges"]


@dataclass(frozen=True, eq=False)
class Faces:
    """The half-spaces ``normals @ x <= offsets`` of one block, with each face's origin.

    ``kinds`` holds ``FaceKind`` codes, ``joints`` the index of the joint that made the face
    (-1 for a domain face), ``friction`` (degrees) and ``cohesion`` the face's properties.
    """

    normals: np.ndarray
    offsets: np.ndarray
    kinds: np.ndarray
    joints: np.ndarray
    friction: np.ndarray
    cohesion: np.ndarray

    def __len__(self) -> int:
        return int(self.offsets.shape[0])

    @property
    def dimension(self) -> int:
        return int(self.normals.shape[1])

    def with_joint_face(self, joint: Joint, sign: float) -> Faces:
        """A copy with the joint's face appended: ``sign * n . x <= sign * d`` (section 2.2)."""
        return Faces(
            normals=np.vstack([self.normals, sign * joint.normal]),
            offsets=np.append(self.offsets, sign * joint.offset),
            kinds=np.append(self.kinds, np.int8(joint.kind)),
            joints=np.append(self.joints, np.int32(joint.index)),
            friction=np.append(self.friction, joint.friction),
            cohesion=np.append(self.cohesion, joint.cohesion),
        )

    def subset(self, keep: np.ndarray) -> Faces:
        """The faces where ``keep`` (a boolean mask or index array) selects them."""
        return Faces(
            self.normals[keep],
            self.offsets[keep],
            self.kinds[keep],
            self.joints[keep],
            self.friction[keep],
            self.cohesion[keep],
        )

    def concatenate(self, other: Faces) -> Faces:
        """The faces of both blocks: their intersection as a half-space list."""
        return Faces(
            np.vstack([self.normals, other.normals]),
            np.concatenate([self.offsets, other.offsets]),
            np.concatenate([self.kinds, other.kinds]),
            np.concatenate([self.joints, other.joints]),
            np.concatenate([self.friction, other.friction]),
            np.concatenate([self.cohesion, other.cohesion]),
        )


def box_faces(lower: np.ndarray, upper: np.ndarray, friction: float = 0.0, cohesion: float = 0.0) -> Faces:
    """The 2 x dimension faces of an axis-aligned box: ``x_k <= upper_k`` and ``-x_k <= -lower_k``."""
    lower = np.asarray(lower, dtype=float)
    upper = np.asarray(upper, dtype=float)
    dim = lower.shape[0]
    eye = np.eye(dim)
    normals = np.vstack([eye, -eye])
    offsets = np.concatenate([upper, -lower])
    count = 2 * dim
    return Faces(
        normals=normals,
        offsets=offsets,
        kinds=np.full(count, np.int8(FaceKind.DOMAIN), dtype=np.int8),
        joints=np.full(count, -1, dtype=np.int32),
        friction=np.full(count, float(friction)),
        cohesion=np.full(count, float(cohesion)),
    )


@dataclass(frozen=True, eq=False)
class BlockMeasures:
    """A block's LP measures: Chebyshev centre and inscribed radius (Eq. 18), extents (Eq. 17).

    ``lower`` / ``upper`` are the block's extents along each axis; the bounding sphere of
    section 2.6 has centre ``(lower + upper) / 2`` and radius ``|upper - lower| / 2``.
    ``extreme_points[2k]`` and ``[2k + 1]`` are the optimal points of Eq. 17 for the least and the
    greatest coordinate k: a child that still contains one has the same extent there.
    ``status`` is ``"optimal"`` only if every one of the LPs was.
    """

    status: str
    chebyshev_centre: np.ndarray
    inscribed_radius: float
    lower: np.ndarray
    upper: np.ndarray
    extreme_points: np.ndarray

    @property
    def optimal(self) -> bool:
        return self.status == "optimal"

    @property
    def sphere_centre(self) -> np.ndarray:
        return (self.lower + self.upper) / 2.0

    @property
    def sphere_radius(self) -> float:
        return float(np.linalg.norm(self.upper - self.lower) / 2.0)


class Block:
    """A convex block: its faces, where it sits in the subdivision, and its LP measures.

    A view of one row of its run's ``store.BlockStore`` (the blocks live there as columns), so
    reading and setting an attribute reads and sets the store.

    ``born`` is the step that created the block (0 for the domain) and ``died`` the step that
    cut or removed it (``None`` while it is alive), so the blocks alive after step k are those
    with ``born <= k`` and ``died is None or died > k``. ``parent`` is the block it was cut from.
    ``side`` is -1 or +1: which side of its parent's cutting joint it lies on (``sign`` in
    ``Faces.with_joint_face``).

    ``measures`` come from LPs and are filled in when the slicer needs them, or at the end; the
    properties ``lower`` / ``upper`` (the extents along each axis, Eq. 17, which give the bounding
    box and the bounding sphere of section 2.6) and ``chebyshev_centre`` / ``inscribed_radius``
    (Eq. 18) read them, ``None`` until they are known.
    ``redundant`` marks the faces found geometrically redundant by Eq. 8 (``None`` when
    redundancy was not checked).
    """

    __slots__ = ("_store", "id")

    def __init__(self, store, id: int) -> None:
        self._store = store
        self.id = id

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Block) and other._store is self._store and other.id == self.id

    def __hash__(self) -> int:
        return hash((id(self._store), self.id))

    def __repr__(self) -> str:
        return f"Block(id={self.id}, born={self.born}, died={self.died}, faces={len(self.faces)})"

    @property
    def faces(self) -> Faces:
        return self._store.faces(self.id)

    @property
    def born(self) -> int:
        return int(self._store.born[self.id])

    @property
    def parent(self) -> int | None:
        parent = int(self._store.parent[self.id])
        return None if parent < 0 else parent

    @property
    def side(self) -> int:
        return int(self._store.side[self.id])

    @property
    def boundary(self) -> bool:
        return bool(self._store.boundary[self.id])

    @property
    def died(self) -> int | None:
        died = int(self._store.died[self.id])
        return None if died < 0 else died

    @died.setter
    def died(self, step: int | None) -> None:
        self._store.died[self.id] = -1 if step is None else step

    @property
    def removed(self) -> bool:
        return bool(self._store.removed[self.id])

    @removed.setter
    def removed(self, value: bool) -> None:
        self._store.removed[self.id] = value

    @property
    def cluster(self) -> int | None:
        cluster = int(self._store.cluster[self.id])
        return None if cluster < 0 else cluster

    @cluster.setter
    def cluster(self, value: int | None) -> None:
        self._store.cluster[self.id] = -1 if value is None else value

    @property
    def measures(self) -> BlockMeasures | None:
        return self._store.measures(self.id)

    @measures.setter
    def measures(self, value: BlockMeasures | None) -> None:
        self._store.set_one_measures(self.id, value)

    @property
    def redundant(self) -> np.ndarray | None:
        return self._store.redundant(self.id)

    @redundant.setter
    def redundant(self, mask: np.ndarray | None) -> None:
        self._store.set_redundant(self.id, mask)

    @property
    def dimension(self) -> int:
        return self._store.dimension

    def alive_after(self, step: int) -> bool:
        """Whether the block exists once step ``step`` is done."""
        died = self.died
        return self.born <= step and (died is None or died > step)

    def _measure(self, name: str):
        measures = self.measures
        return None if measures is None else getattr(measures, name)

    @property
    def chebyshev_centre(self) -> np.ndarray | None:
        return self._measure("chebyshev_centre")

    @property
    def inscribed_radius(self) -> float | None:
        return self._measure("inscribed_radius")

    @property
    def lower(self) -> np.ndarray | None:
        return self._measure("lower")

    @property
    def upper(self) -> np.ndarray | None:
        return self._measure("upper")

    @property
    def sphere_centre(self) -> np.ndarray | None:
        """Centre of the bounding sphere: the middle of the extents (section 2.6)."""
        return self._measure("sphere_centre")

    @property
    def sphere_radius(self) -> float | None:
        """Radius of the bounding sphere: half the diagonal of the extents, ``0.5 |x_p - x_n|``."""
        return self._measure("sphere_radius")

    @property
    def aspect_ratio(self) -> float | None:
        """Bounding radius over inscribed radius (Fig. 17b); ``None`` until both are known."""
        if self.sphere_radius is None or not self.inscribed_radius:
            return None
        return self.sphere_radius / self.inscribed_radius

    def essential_faces(self) -> Faces:
        """The faces that are not geometrically redundant (all of them if redundancy is unknown)."""
        redundant = self.redundant
        if redundant is None:
            return self.faces
        return self.faces.subset(~redundant)


def flat_ranges(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The indices ``starts[k] .. starts[k] + counts[k] - 1`` for every k, concatenated."""
    counts = np.asarray(counts, dtype=np.int64)
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    ends = np.cumsum(counts)
    shift = np.repeat(np.asarray(starts, dtype=np.int64) - (ends - counts), counts)
    return shift + np.arange(total, dtype=np.int64)
