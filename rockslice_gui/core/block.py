"""Blocks as the paper stores them: a list of faces (half-spaces) and nothing else (section 2.1).

A convex block is ``{x : a_i . x <= d_i, i = 1..N}`` (Eq. 5-6) with unit normals ``a_i``. Each
face remembers where it came from and the joint's friction angle and cohesion (section 2.2).
No vertex or edge is stored; they are computed for display only (``geometry``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .joint import FaceKind, Joint

__all__ = ["Block", "Faces", "box_faces"]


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


@dataclass(eq=False)
class Block:
    """A convex block: its faces, where it sits in the subdivision, and its LP measures.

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

    id: int
    faces: Faces
    born: int = 0
    parent: int | None = None
    side: int = 0
    boundary: bool = False
    died: int | None = None
    removed: bool = False
    cluster: int | None = None
    measures: BlockMeasures | None = field(default=None, repr=False)
    redundant: np.ndarray | None = field(default=None, repr=False)

    @property
    def dimension(self) -> int:
        return self.faces.dimension

    def alive_after(self, step: int) -> bool:
        """Whether the block exists once step ``step`` is done."""
        return self.born <= step and (self.died is None or self.died > step)

    @property
    def chebyshev_centre(self) -> np.ndarray | None:
        return None if self.measures is None else self.measures.chebyshev_centre

    @property
    def inscribed_radius(self) -> float | None:
        return None if self.measures is None else self.measures.inscribed_radius

    @property
    def lower(self) -> np.ndarray | None:
        return None if self.measures is None else self.measures.lower

    @property
    def upper(self) -> np.ndarray | None:
        return None if self.measures is None else self.measures.upper

    @property
    def sphere_centre(self) -> np.ndarray | None:
        """Centre of the bounding sphere: the middle of the extents (section 2.6)."""
        return None if self.measures is None else self.measures.sphere_centre

    @property
    def sphere_radius(self) -> float | None:
        """Radius of the bounding sphere: half the diagonal of the extents, ``0.5 |x_p - x_n|``."""
        return None if self.measures is None else self.measures.sphere_radius

    @property
    def aspect_ratio(self) -> float | None:
        """Bounding radius over inscribed radius (Fig. 17b); ``None`` until both are known."""
        if self.sphere_radius is None or not self.inscribed_radius:
            return None
        return self.sphere_radius / self.inscribed_radius

    def essential_faces(self) -> Faces:
        """The faces that are not geometrically redundant (all of them if redundancy is unknown)."""
        if self.redundant is None:
            return self.faces
        return self.faces.subset(~self.redundant)

    def revived(self) -> Block:
        """A copy that is alive again (for resuming a slice from an earlier step)."""
        return replace(self, died=None, removed=False, cluster=None, redundant=None)
