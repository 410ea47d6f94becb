"""What the views draw on the block the user picked: its redundant faces, its spheres, the LP's point.

* Redundant faces (Eq. 8, Fig. 9): each as its plane (line) drawn dashed across the block's
  neighbourhood — a chord (2-D) or a circle (3-D) of the plane inside the block's bounding sphere
  enlarged by ``REACH``, since a redundant face does not touch the block at all.
* The inscribed sphere (Eq. 18) and the bounding sphere (Eq. 17) of Fig. 17, on demand; for a
  block whose cut the step refused, the inscribed spheres of the two children it would have had
  (``would_be``), the ones the minimum size was tested on.
* The witness point of the step's LP (Eq. 7 / 16) that decided about the block (or, for a block the
  step made, about its parent), when an LP was solved.

Pure numpy (no Qt, no VTK): the 2-D and the 3-D view both draw from ``BlockMarks``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.editing.replay import lp_decision
from ..core.slicing.block_shapes import BlockShapes
from ..core.slicing.result import SliceResult
from .frame import bounding_sphere

__all__ = ["REACH", "BlockMarks", "face_chord", "face_circle"]

REACH = 1.6
"""How far past the block a redundant face is drawn: this many bounding radii from its centre."""


@dataclass(frozen=True)
class BlockMarks:
    """The marks of one picked block at one step (see the module docstring)."""

    block: int
    faces: int
    redundant: tuple[int, ...]
    bounding: tuple[np.ndarray, float] | None
    inscribed: tuple[np.ndarray, float] | None
    witness: np.ndarray | None
    would_be: tuple[tuple[np.ndarray, float], ...] = ()

    @property
    def summary(self) -> str:
        """``"7 faces, 3 redundant"``."""
        return f"{self.faces} faces, {len(self.redundant)} redundant"

    @classmethod
    def of(cls, result: SliceResult, shapes: BlockShapes, step: int, block_id: int) -> BlockMarks | None:
        if block_id >= len(result.blocks) or shapes.geometry(block_id) is None:
            return None
        block = result.blocks[block_id]
        mask = shapes.redundant_faces(block_id)
        inscribed = None
        if block.chebyshev_centre is not None:
            inscribed = (np.asarray(block.chebyshev_centre), float(block.inscribed_radius))
        witness, would_be = None, ()
        if 0 < step <= result.last_step:
            decision = lp_decision(result, step, block_id)
            if decision.solve is not None and decision.solve.status == "optimal":
                witness = np.asarray(decision.solve.point, dtype=float)  # the LP of the block or its parent
            if decision.verdict == "refused" and decision.block == block_id:
                would_be = _children_spheres(result, step, block_id)
        return cls(
            block_id,
            len(block.faces),
            tuple(int(i) for i in np.flatnonzero(mask)),
            bounding_sphere(result, shapes, block_id),
            inscribed,
            witness,
            would_be,
        )


def _children_spheres(result: SliceResult, step: int, block_id: int) -> tuple[tuple[np.ndarray, float], ...]:
    """The inscribed spheres (Eq. 18) of the two children a refused cut would have made."""
    joint = next(j for j in result.joints if j.index == result.steps[step - 1].joint)
    faces = result.blocks[block_id].faces
    from ..core.lp.highs import LPSolver  # its compiled kernels load on the first pick

    solver = LPSolver(result.tolerances)
    spheres = []
    for sign in (1.0, -1.0):
        centre = solver.chebyshev(faces.with_joint_face(joint, sign))
        if centre.status == "optimal":
            spheres.append((np.asarray(centre.point, dtype=float), float(centre.objective)))
    return tuple(spheres)


def _neighbourhood(bounding: tuple[np.ndarray, float], normal: np.ndarray, offset: float, far: bool = False):
    """The foot of the face's plane nearest the block's centre and how far the plane is drawn
    either side of it: across the block's neighbourhood; with ``far``, for a face far from the
    block, a piece long enough to be seen there (a 2-D line, never a dot)."""
    centre, radius = bounding
    distance = float(offset - normal @ centre)
    reach = max(REACH * radius, abs(distance) + 0.75 * radius) if far else REACH * radius
    foot = centre + distance * normal
    across = np.sqrt(max(reach**2 - distance**2, (0.35 * reach) ** 2))
    return foot, across


def face_chord(bounding: tuple[np.ndarray, float], normal: np.ndarray, offset: float) -> np.ndarray:
    """2-D: the face's line ``normal . x = offset`` across the block's neighbourhood, ``(2, 2)``."""
    foot, across = _neighbourhood(bounding, normal, offset, far=True)
    along = np.array([-normal[1], normal[0]])
    return np.array([foot - across * along, foot + across * along])


def face_circle(
    bounding: tuple[np.ndarray, float], normal: np.ndarray, offset: float, points: int = 64
) -> np.ndarray:
    """3-D: the circle the face's plane cuts from the block's neighbourhood, ``(points, 3)``."""
    foot, across = _neighbourhood(bounding, normal, offset)
    helper = np.eye(3)[int(np.argmin(np.abs(normal)))]
    first = np.cross(normal, helper)
    first /= np.linalg.norm(first)
    second = np.cross(normal, first)
    angle = np.linspace(0.0, 2.0 * np.pi, points, endpoint=False)
    return foot + across * (np.outer(np.cos(angle), first) + np.outer(np.sin(angle), second))
