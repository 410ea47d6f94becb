"""Sequential subdivision (section 2, Fig. 12): joints are introduced one at a time and every block
a joint passes through is cut in two.

For each joint, in the sequence's order:

1. The blocks alive are the candidates. With bounding spheres on, a candidate whose sphere
   cannot reach the joint is culled without an LP (Fig. 18): for a persistent joint, the
   distance from the sphere's centre to the plane exceeds its radius (Fig. 18b); for a
   non-persistent one, also the two spheres do not overlap (Fig. 18a).
2. For every other candidate, Eq. 7 (persistent) or Eq. 16 (with the polygon's edges) is
   solved. ``s < -cut`` cuts the block; anything but an optimal LP never cuts (section 2.2).
3. The children inherit the parent's faces plus ``+n . x <= d`` and ``-n . x <= -d``. In
   ``min-size`` mode, or with ``max_aspect``, the children's inscribed spheres (Eq. 18) and
   bounding spheres (Eq. 17) are measured and the cut is refused — the parent stays — if a
   child is too small or too elongated (section 2.6).
4. A boundary joint's child on the side it names is a boundary block and is never cut again;
   construction joints cut like persistent joints, and are never refused (section 3.4).

Then, once: the final blocks' measures and redundant faces (Eq. 8), removal of the blocks whose
Chebyshev centre lies in an excavation zone, and clustering across construction faces.

Block ids follow the order of a sequential run: step by step, and within a step in the order of
the blocks cut. Whether a joint cuts a block depends only on that block, so a block's
descendants can be sliced apart from the rest (``parallel``) and still get the same ids.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .batch import BatchSolver
from .block import Block, BlockMeasures, Faces
from .clustering import cluster_construction_faces
from .excavation import excavate
from .joint import FaceKind, Joint
from .lp import IntersectionLP, intersection_lp
from .progress import UNWATCHED, Progress, SliceMonitor
from .settings import SliceSettings
from .steplog import Cut, JointStep, LPSolve, RedundancyStep, Refusal, Step
from .tolerance import Tolerances

__all__ = ["AliveBlocks", "Slicer", "joint_lp", "slice_sequentially", "uses_extent"]


def uses_extent(settings: SliceSettings, joint: Joint) -> bool:
    """Whether the joint's polygon (segment) edges enter its LPs: Eq. 16 rather than Eq. 7.

    Only outside persistent mode, for a joint that has an extent, and never for a construction
    joint, which always cuts like a persistent one (section 3.4).
    """
    return settings.uses_extents and joint.extent is not None and joint.kind != FaceKind.CONSTRUCTION


def joint_lp(faces: Faces, joint: Joint, settings: SliceSettings) -> IntersectionLP:
    """The LP the slicer solves to decide whether ``joint`` cuts the block ``faces`` (Eq. 7 / 16)."""
    if uses_extent(settings, joint):
        return intersection_lp(
            faces, joint.normal, joint.offset, joint.extent.edge_normals, joint.extent.edge_offsets
        )
    return intersection_lp(faces, joint.normal, joint.offset)


@dataclass(frozen=True)
class _Children:
    """The two would-be children of one cut: faces, measures to record and to decide by, the
    faces each lost to Eq. 8 (``each-step``), and the LPs they cost."""

    faces: tuple[Faces, Faces]
    recorded: tuple[BlockMeasures | None, BlockMeasures | None]
    deciding: tuple[BlockMeasures | None, BlockMeasures | None]
    dropped: tuple[int, int]
    lps: int


@dataclass
class AliveBlocks:
    """The alive blocks in id order, with their bounding boxes and spheres as arrays, so that a
    joint is tested against all of them at once (vectorised culling)."""

    blocks: list[Block]
    lower: np.ndarray = field(init=False)
    upper: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.lower, self.upper = self._boxes(self.blocks)

    def _boxes(self, blocks: list[Block]) -> tuple[np.ndarray, np.ndarray]:
        """The blocks' extents as arrays; a block not yet measured gets an infinite box, never culled."""
        dim = self.blocks[0].dimension if self.blocks else 0  # a group may be handed no blocks
        unknown = np.full(dim, np.inf)
        rows = (len(blocks), dim)
        lower = np.array([-unknown if b.lower is None else b.lower for b in blocks]).reshape(rows)
        upper = np.array([unknown if b.upper is None else b.upper for b in blocks]).reshape(rows)
        return lower, upper

    def replace(self, cut_ids: set[int], children: list[Block]) -> None:
        """Drop the blocks that were cut and append their children (whose ids are all larger)."""
        if not cut_ids:
            return
        keep = np.array([b.id not in cut_ids for b in self.blocks], dtype=bool)
        lower, upper = self._boxes(children)
        self.lower = np.vstack([self.lower[keep], lower])
        self.upper = np.vstack([self.upper[keep], upper])
        self.blocks = [b for b, k in zip(self.blocks, keep, strict=True) if k] + children

    def reachable(self, joint: Joint, use_extent: bool, slack: float) -> np.ndarray:
        """Mask of the alive blocks whose bounding volumes may reach the joint.

        The paper's tests (Fig. 18): the plane within a bounding sphere's radius of its centre
        (18b) and, for a non-persistent joint, the joint's sphere overlapping the block's (18a).
        Each sphere is built from the block's extents (Eq. 17), so the box of those extents is
        also tested: the plane must pass between the box's extreme corners, and a joint's polygon
        must overlap the box (the prismatic bounding boxes of Yu et al. 2009, section 2.6). Both
        are necessary for an intersection, so culling never changes which blocks are cut.
        """
        with np.errstate(invalid="ignore"):  # infinite boxes give nan where a normal component is 0
            centres = (self.lower + self.upper) / 2.0
            radii = np.linalg.norm(self.upper - self.lower, axis=1) / 2.0
            reach = np.abs(centres @ joint.normal - joint.offset) <= radii + slack
            low = np.minimum(self.lower * joint.normal, self.upper * joint.normal).sum(axis=1)
            high = np.maximum(self.lower * joint.normal, self.upper * joint.normal).sum(axis=1)
            reach &= (low <= joint.offset + slack) & (high >= joint.offset - slack)
            if use_extent:
                extent = joint.extent
                reach &= np.linalg.norm(centres - joint.centre, axis=1) <= radii + extent.radius + slack
                corners_low, corners_high = extent.corners.min(axis=0), extent.corners.max(axis=0)
                reach &= np.all(
                    (self.lower <= corners_high + slack) & (self.upper >= corners_low - slack), axis=1
                )
        return reach | ~np.isfinite(radii)


class Slicer:
    """One slicing run's state: the solver, the blocks made so far and the steps so far.

    ``blocks`` holds every block this slicer made or was given, ``alive`` those not yet cut;
    new blocks get ids from ``next_id`` on. ``max_blocks`` is the settings' limit unless a
    caller slicing part of the rock mass sets it otherwise. ``monitor`` hears of every step and
    may cancel the run (``progress``).
    """

    def __init__(
        self,
        settings: SliceSettings,
        tolerances: Tolerances,
        blocks: list[Block],
        steps: list[Step],
        next_id: int,
        monitor: SliceMonitor = UNWATCHED,
    ) -> None:
        self.settings = settings
        self.tol = tolerances
        self.lp = BatchSolver(tolerances, settings)
        self.blocks = blocks
        self.steps = steps
        self.next_id = next_id
        self.max_blocks = settings.max_blocks
        self.stopped: str | None = None
        self.monitor = monitor
        self.alive = AliveBlocks([b for b in blocks if b.died is None])

    def measure_domain(self) -> None:
        """Bounding sphere and inscribed sphere of the domain block, before the first joint."""
        (self.blocks[0].measures,), _, _ = self.lp.measures([self.blocks[0].faces], [None], self.monitor)
        self.alive = AliveBlocks([self.blocks[0]])

    # ---- one joint ----------------------------------------------------------------------
    def introduce(self, joint: Joint, step: int, total: int) -> None:
        """Introduce ``joint`` as step ``step`` (of ``total``) and record the step.

        The tested blocks' LPs (Eq. 7 / 16) are solved as one batch, then the would-be
        children's measures (Eq. 18, 17) and, at ``each-step``, their redundant faces (Eq. 8) as
        another; the decisions are then taken block by block in id order, as a sequential run
        takes them, and a run that reaches ``max_blocks`` keeps nothing after the block that
        reached it (its LPs included).
        """
        settings = self.settings
        solves_before = self.lp.solves
        use_extent = uses_extent(settings, joint)
        candidates = self.alive.blocks
        if settings.bounding_spheres:
            tested = [
                candidates[i] for i in np.flatnonzero(self.alive.reachable(joint, use_extent, self.tol.cut))
            ]
        else:
            tested = list(candidates)
        found = self.lp.intersections([b.faces for b in tested], joint, use_extent, self.monitor)
        cutting = [k for k in range(len(tested)) if found.cuts[k] and not tested[k].boundary]
        children = self._children([tested[k] for k in cutting], joint)
        solves: list[LPSolve] = []
        cuts: list[Cut] = []
        refusals: list[Refusal] = []
        born: list[Block] = []
        cut_ids: set[int] = set()
        lps = 0
        edges = len(joint.extent.edge_offsets) if use_extent else 0
        pairs = iter(children)
        for k, block in enumerate(tested):
            lps += 1
            status = found.status[k]
            solves.append(
                LPSolve(block.id, float(found.s[k]), tuple(found.points[k].tolist()), status, edges)
            )
            if status != "optimal":
                refusals.append(Refusal(block.id, "lp-not-optimal", f"Eq. 7/16 ended {status!r}"))
                continue
            if not found.cuts[k]:
                continue
            if block.boundary:
                refusals.append(Refusal(block.id, "boundary-block", "boundary blocks are never cut again"))
                continue
            child = next(pairs)
            lps += child.lps
            pair = self._cut(block, joint, step, child, refusals)
            if pair is None:
                continue
            cuts.append(pair[0])
            born.extend(pair[1])
            cut_ids.add(block.id)
            block.died = step
            if len(self.alive.blocks) - len(cut_ids) + len(born) >= self.max_blocks:
                self.stopped = (
                    f"stopped at {self.max_blocks} blocks (settings.max_blocks) during joint step "
                    f"{step} of {total}; raise settings.max_blocks to slice further"
                )
                break
        self.lp.solves = solves_before + lps  # LPs after a stop were never the method's
        self.alive.replace(cut_ids, born)
        self.steps.append(
            JointStep(
                step=step,
                joint=joint.index,
                candidates=len(candidates),
                culled=len(candidates) - len(tested),
                solves=tuple(solves),
                cuts=tuple(cuts),
                refusals=tuple(refusals),
                lp_solves=lps,
                stopped=self.stopped,
            )
        )

    def _children(self, parents: list[Block], joint: Joint) -> list[_Children]:
        """The two children of each parent the joint would cut, measured when the settings
        need it (Eq. 18, 17; one batch) and at ``each-step`` rid of their redundant faces (Eq. 8)."""
        settings = self.settings
        faces = [parent.faces.with_joint_face(joint, sign) for parent in parents for sign in (1.0, -1.0)]
        count = len(faces)
        recorded: list[BlockMeasures | None] = [None] * count
        deciding: list[BlockMeasures | None] = [None] * count
        lps = np.zeros(count, dtype=np.int64)
        dropped = np.zeros(count, dtype=np.int64)
        if count and (settings.needs_child_measures or settings.redundancy == "each-step"):
            recorded, deciding, lps = self.lp.measures(
                faces, [parent.measures for parent in parents for _ in (0, 1)], self.monitor
            )
            if settings.redundancy == "each-step":
                masks, eq8 = self.lp.redundant_faces(faces, recorded, self.monitor)
                lps = lps + eq8
                for i, mask in enumerate(masks):
                    dropped[i] = int(mask.sum())
                    faces[i] = faces[i].subset(~mask)
        return [
            _Children(
                (faces[i], faces[i + 1]),
                (recorded[i], recorded[i + 1]),
                (deciding[i], deciding[i + 1]),
                (int(dropped[i]), int(dropped[i + 1])),
                int(lps[i] + lps[i + 1]),
            )
            for i in range(0, count, 2)
        ]

    def _cut(
        self, parent: Block, joint: Joint, step: int, child: _Children, refusals: list[Refusal]
    ) -> tuple[Cut, list[Block]] | None:
        """Make the two children, or refuse the cut (returning None) for size or aspect."""
        settings = self.settings
        if settings.needs_child_measures or settings.redundancy == "each-step":
            failed = [m for m in child.deciding if not m.optimal]
            if failed:
                refusals.append(Refusal(parent.id, "lp-not-optimal", f"Eq. 17/18 ended {failed[0].status!r}"))
                return None
            conditioned = joint.kind != FaceKind.CONSTRUCTION
            if conditioned and self._refuse_for_size(parent, list(child.deciding), refusals):
                return None
        below = 1 if joint.below_sign() > 0 else 0
        boundary_child = below if joint.boundary_side == "below" else 1 - below
        pair = []
        for i in range(2):
            block = Block(
                id=self.next_id + i,
                faces=child.faces[i],
                born=step,
                parent=parent.id,
                side=1 if i == 0 else -1,
                boundary=joint.kind == FaceKind.BOUNDARY and i == boundary_child,
            )
            block.measures = child.recorded[i]
            pair.append(block)
        self.next_id += 2
        self.blocks.extend(pair)
        return Cut(parent.id, (pair[0].id, pair[1].id), child.dropped), pair

    def _refuse_for_size(self, parent: Block, measures: list[BlockMeasures], refusals: list[Refusal]) -> bool:
        settings = self.settings
        diameters = [2.0 * m.inscribed_radius for m in measures]
        if settings.checks_min_size and min(diameters) < settings.min_size:
            detail = (
                f"child inscribed diameters {diameters[0]:.4g} and {diameters[1]:.4g}; "
                f"min_size is {settings.min_size:g}"
            )
            refusals.append(Refusal(parent.id, "min-size", detail))
            return True
        if settings.max_aspect is not None:
            ratios = [
                m.sphere_radius / m.inscribed_radius if m.inscribed_radius > 0 else np.inf for m in measures
            ]
            if max(ratios) > settings.max_aspect:
                detail = (
                    f"child aspect ratios {ratios[0]:.4g} and {ratios[1]:.4g}; "
                    f"max_aspect is {settings.max_aspect:g}"
                )
                refusals.append(Refusal(parent.id, "aspect", detail))
                return True
        return False

    # ---- after the last joint -----------------------------------------------------------------
    def measure_final(self) -> None:
        """Measures (Eq. 17, 18) and redundant faces (Eq. 8) of every alive block that lacks them."""
        alive = self.alive.blocks
        unmeasured = [b for b in alive if b.chebyshev_centre is None]
        recorded, _, _ = self.lp.measures(
            [b.faces for b in unmeasured], [None] * len(unmeasured), self.monitor
        )
        for block, measures in zip(unmeasured, recorded, strict=True):
            block.measures = measures
        if self.settings.redundancy == "end":
            masks, _ = self.lp.redundant_faces(
                [b.faces for b in alive], [b.measures for b in alive], self.monitor
            )
        else:
            masks = [
                np.zeros(len(b.faces), dtype=bool) if self.settings.redundancy == "each-step" else None
                for b in alive
            ]  # fmt: skip  (each-step: dropped as the block was made)
        for block, mask in zip(alive, masks, strict=True):
            block.redundant = mask

    def finish(self, excavations: Sequence[Faces], measuring_lps: int) -> None:
        """Excavation, clustering and the redundancy record, once the final blocks are measured."""
        final = self.alive.blocks
        if excavations:
            self.steps.append(excavate(final, excavations, len(self.steps) + 1, self.tol))
            final = [b for b in final if not b.removed]
        if any((b.faces.kinds == FaceKind.CONSTRUCTION).any() for b in final):
            self.steps.append(cluster_construction_faces(final, len(self.steps) + 1, self.lp.reference))
        if self.settings.redundancy == "end":
            self.steps.append(
                RedundancyStep(
                    step=len(self.steps) + 1,
                    blocks=tuple(b.id for b in final),
                    redundant=tuple(int(b.redundant.sum()) for b in final),
                    lp_solves=measuring_lps,
                )
            )


def slice_sequentially(slicer: Slicer, joints: Sequence[Joint], first_step: int, last_step: int) -> None:
    """Introduce ``joints[first_step - 1 : last_step]`` as steps ``first_step..last_step``,
    reporting each to the slicer's monitor."""
    for k in range(first_step, last_step + 1):
        slicer.introduce(joints[k - 1], k, len(joints))
        slicer.monitor.step_done(Progress(k, len(joints), len(slicer.alive.blocks), slicer.lp.solves))
        if slicer.stopped:
            break
