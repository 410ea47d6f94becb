"""Replaying the step log: what step k did, in the paper's words, for the step player and the class.

Nothing here re-slices. ``StepStory.of(result, k)`` reads step k's record (``steplog``) and says
which blocks the joint was tested against, which it cut into which children, which cuts it
refused and why, which blocks were removed or clustered; ``caption`` and ``explanation`` put it
into words ("Step 12 / 57 — joint B-4 (set B, dip 80 / dip direction 112): tested 9 blocks,
culled 31, cut 3, refused 1 (minimum size)"). ``next_step`` finds the next step that cuts,
refuses or warns. Step 0 is the domain; after the joints come excavation, clustering and the
final redundancy pass (Eq. 8), when they apply.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..files.project import Project
from ..geometry.joint import FaceKind, Joint
from ..lp.programs import IntersectionLP
from ..slicing.result import SliceResult
from ..slicing.steplog import ClusterStep, Cut, ExcavationStep, JointStep, LPSolve, RedundancyStep, Refusal

__all__ = [
    "REFUSAL_WORDS",
    "LPDecision",
    "StepStory",
    "culling_test",
    "joint_names",
    "lp_decision",
    "next_step",
    "why_culled",
]

REFUSAL_WORDS = {
    "min-size": "minimum size",
    "aspect": "aspect ratio",
    "boundary-block": "boundary block",
    "lp-not-optimal": "LP not optimal",
}
"""How a refusal's reason (``steplog.REFUSAL_REASONS``) reads in a caption."""

_WHY = {
    "min-size": "a child would be smaller than the minimum size (Eq. 18)",
    "aspect": "a child would be more elongated than the maximum aspect ratio (Fig. 17b)",
    "boundary-block": "boundary blocks are never cut again (section 3.4)",
    "lp-not-optimal": "its LP did not end optimal, and a failed LP never cuts (section 2.2)",
}


def joint_names(project: Project) -> list[str]:
    """How the window names each joint of a project: ``"J3"`` (explicit joint 3), ``"B-4"`` (the
    4th joint set B generated). ``names[joint.index]``."""
    names = [f"J{i + 1}" for i in range(project.explicit_count)]
    counts: dict[int, int] = {}
    for joint in project.generated_joints:
        counts[joint.joint_set] = counts.get(joint.joint_set, 0) + 1
        names.append(f"{project.joint_sets[joint.joint_set].name}-{counts[joint.joint_set]}")
    return names


def _plural(count: int, word: str) -> str:
    return f"{count} {word}" if count == 1 else f"{count} {word}s"


@dataclass(frozen=True)
class StepStory:
    """What step ``step`` of a run did.

    ``kind`` is ``"domain"`` (step 0), ``"joint"``, ``"excavation"``, ``"cluster"`` or
    ``"redundancy"``. For a joint step: ``joint``, the ``candidates`` (blocks alive before it),
    ``tested`` (the blocks an LP was solved for, in block order) and ``culled`` (candidates ruled
    out by their bounding volumes, Fig. 18), the ``cuts`` (parent into two children) and the
    ``refusals``. ``removed`` are the blocks an excavation took away, ``clusters`` the groups a
    cluster step joined. ``warnings`` are the step log's.
    """

    step: int
    last_step: int
    kind: str
    joint: Joint | None = None
    candidates: int = 0
    tested: tuple[int, ...] = ()
    culled: int = 0
    cuts: tuple[Cut, ...] = ()
    refusals: tuple[Refusal, ...] = ()
    removed: tuple[int, ...] = ()
    clusters: tuple[tuple[int, ...], ...] = ()
    redundant: int = 0
    faces: int = 0
    warnings: tuple[str, ...] = ()
    persistent: bool = True

    @classmethod
    def of(cls, result: SliceResult, step: int) -> StepStory:
        from ..slicing.subdivision import uses_extent  # the compiled kernels load with it

        last = result.last_step
        if step <= 0:
            return cls(0, last, "domain", faces=len(result.blocks[0].faces))
        record = result.steps[step - 1]
        common = {"step": step, "last_step": last, "warnings": tuple(record.warnings)}
        if isinstance(record, JointStep):
            joint = next(j for j in result.joints if j.index == record.joint)
            return cls(
                kind="joint",
                joint=joint,
                candidates=record.candidates,
                tested=tuple(solve.block for solve in record.solves),
                culled=record.culled,
                cuts=tuple(record.cuts),
                refusals=tuple(record.refusals),
                persistent=not uses_extent(result.settings, joint),
                **common,
            )
        if isinstance(record, ExcavationStep):
            return cls(kind="excavation", removed=tuple(record.removed), **common)
        if isinstance(record, ClusterStep):
            return cls(kind="cluster", clusters=tuple(record.clusters), **common)
        assert isinstance(record, RedundancyStep)
        faces = int(result.blocks.store.face_count[np.asarray(record.blocks, dtype=np.int64)].sum())
        return cls(kind="redundancy", redundant=sum(record.redundant), faces=faces, **common)

    # ---- what the caption and the explanation say -------------------------------------------
    @property
    def children(self) -> tuple[int, ...]:
        """The blocks this step made (both children of every cut)."""
        return tuple(child for cut in self.cuts for child in cut.children)

    @property
    def refused_blocks(self) -> tuple[int, ...]:
        return tuple(refusal.block for refusal in self.refusals)

    def _joint_words(self, names: Sequence[str], set_names: Mapping[int, str | int]) -> str:
        joint = self.joint
        name = names[joint.index] if joint.index < len(names) else f"#{joint.index + 1}"
        where = []
        if joint.joint_set is not None and joint.joint_set in set_names:
            where.append(f"set {set_names[joint.joint_set]}")
        if "dip" in joint.orientation:
            where.append(
                f"dip {round(joint.orientation['dip'])} / "
                f"dip direction {round(joint.orientation['dip_direction']) % 360}"
            )
        else:
            where.append(f"angle {round(joint.orientation['angle']) % 180}")
        if joint.kind != FaceKind.JOINT:
            where.append(joint.kind.label)
        return f"joint {name} ({', '.join(where)})"

    def caption(self, names: Sequence[str] = (), set_names: Mapping[int, str | int] | None = None) -> str:
        """One line for the step bar: the step, the joint and what it did. ``names`` name the joints
        by index (``joint_names``), ``set_names`` the sets (``Project.set_labels``)."""
        set_names = set_names or {}
        head = f"Step {self.step} / {self.last_step}"
        if self.kind == "domain":
            return f"{head} — the domain: one block, {self.faces} faces"
        if self.kind == "excavation":
            return f"{head} — excavation: {_plural(len(self.removed), 'block')} removed"
        if self.kind == "cluster":
            pieces = sum(len(group) for group in self.clusters)
            return f"{head} — clustering: {_plural(len(self.clusters), 'concave block')} from {pieces} pieces"
        if self.kind == "redundancy":
            return f"{head} — redundant faces (Eq. 8): {self.redundant} of {self.faces} faces"
        counts = f"tested {_plural(len(self.tested), 'block')}, culled {self.culled}, cut {len(self.cuts)}"
        if self.refusals:
            reasons = sorted({REFUSAL_WORDS.get(r.reason, r.reason) for r in self.refusals})
            counts += f", refused {len(self.refusals)} ({', '.join(reasons)})"
        return f"{head} — {self._joint_words(names, set_names)}: {counts}"

    def explanation(self, names: Sequence[str] = (), set_names: Mapping[int, str | int] | None = None) -> str:
        """The step in plain words, for students (``names`` and ``set_names`` as for ``caption``)."""
        set_names = set_names or {}
        if self.kind == "domain":
            return (
                f"The rock mass starts as one convex block, the domain, stored only as its "
                f"{self.faces} faces (half-spaces a·x ≤ d). Each step introduces one joint."
            )
        if self.kind == "excavation":
            return (
                f"The excavation removes the {_plural(len(self.removed), 'block')} whose Chebyshev centre "
                "(the centre of the largest sphere inside, Eq. 18) lies in an excavation zone (section 3.4)."
            )
        if self.kind == "cluster":
            return (
                "Blocks that share a construction face of positive area are joined into concave blocks "
                f"(section 3.4): {_plural(len(self.clusters), 'cluster')}."
            )
        if self.kind == "redundancy":
            return (
                "Eq. 8 asks, face by face, whether the block reaches beyond the face's plane without it: "
                f"if not, the face is redundant. {self.redundant} of the {self.faces} faces of the final "
                "blocks are redundant: pick a block to see its own dashed (View ▸ Redundant faces ▸ "
                "Of every block shows them all)."
            )
        joint = self._joint_words(names, set_names)
        lp = "Eq. 7, its whole plane" if self.persistent else "Eq. 16, its plane within its polygon's edges"
        parts = [f"Joint {joint[len('joint ') :]} meets the {_plural(self.candidates, 'block')} alive."]
        if self.culled:
            verb = "is" if self.culled == 1 else "are"
            parts.append(
                f"{self.culled} {verb} too far to reach (bounding spheres or boxes, Fig. 18): no LP."
            )
        if self.tested:
            parts.append(
                f"For {len(self.tested)} an LP ({lp}) looks for a point of the joint inside the block."
            )
        reached = len(self.cuts) + sum(1 for r in self.refusals if r.reason != "lp-not-optimal")
        if self.cuts:
            parts.append(
                f"It finds one (s < 0) in {_plural(reached, 'block')}: {_plural(len(self.cuts), 'block')} "
                "cut in two along the plane, each half with the joint as a new face."
            )
        elif reached:
            parts.append(f"It finds one (s < 0) in {_plural(reached, 'block')}.")
        elif self.tested:
            parts.append(
                "It finds none (s ≥ 0): the joint misses every block, or only touches one (Fig. 10a)."
            )
        for reason in sorted({r.reason for r in self.refusals}):
            count = sum(1 for r in self.refusals if r.reason == reason)
            parts.append(
                f"{_plural(count, 'cut')} refused: {_WHY.get(reason, reason)}; the block stays whole."
            )
        return " ".join(parts)


def next_step(result: SliceResult, step: int, what: str, backwards: bool = False) -> int | None:
    """The next step after ``step`` (or before it) that ``what``: ``"cut"``, ``"refusal"`` or
    ``"warning"``; ``None`` if there is none."""
    positions = range(step - 1, 0, -1) if backwards else range(step + 1, result.last_step + 1)
    for position in positions:
        record = result.steps[position - 1]
        if what == "warning" and record.warnings:
            return position
        if isinstance(record, JointStep):
            if what == "cut" and len(record.cuts):
                return position
            if what == "refusal" and len(record.refusals):
                return position
    return None


@dataclass(frozen=True)
class LPDecision:
    """How joint step ``step`` decided about one block, as the LP inspector shows it.

    ``block`` is the block the decision was about: the one picked, or, for a block the step made,
    its parent. ``verdict`` is ``"cut"`` (s < 0), ``"miss"`` (s > 0: the joint passes it by),
    ``"touch"`` (s = 0 within the tolerance: a face, an edge or a vertex, Fig. 10a),
    ``"refused"``, ``"failed"`` (the LP did not end optimal), ``"culled"`` (no LP: its bounding
    volumes could not reach the joint, Fig. 18) or ``"absent"`` (the block did not exist before the
    step). ``model`` is the LP as the slicer posed it (``subdivision.joint_lp``, the one source of
    its rows), ``solve`` the step log's record of it; ``text`` says it in a sentence.
    """

    step: int
    block: int
    verdict: str
    text: str
    model: IntersectionLP | None = None
    solve: LPSolve | None = None
    refusal: Refusal | None = None
    cut: Cut | None = None


def culling_test(block, joint: Joint, settings) -> tuple[str, str]:
    """Which bounding-volume test (Fig. 18) rules the block out, and its words with the gap it
    leaves: ``("sphere", ...)`` (the plane clear of the block's bounding sphere, Fig. 18b),
    ``("box", ...)`` (the plane passes beside its bounding box, while the sphere reaches it),
    ``("joint sphere", ...)`` (Fig. 18a), ``("polygon box", ...)``; ``("", ...)`` if none does
    (the block was ruled out with its parent). The order is the slicer's (``core.lp.culling``)."""
    from ..slicing.subdivision import uses_extent  # the compiled kernels load with it

    if block.lower is None:
        return "", "its bounding volumes were not measured"
    lower, upper = np.asarray(block.lower), np.asarray(block.upper)
    centre, radius = (lower + upper) / 2.0, float(np.linalg.norm(upper - lower) / 2.0)
    plane_gap = abs(float(centre @ joint.normal) - joint.offset) - radius
    if plane_gap > 0:
        return "sphere", f"its bounding sphere lies {plane_gap:.3g} m clear of the joint's plane (Fig. 18b)"
    low = np.minimum(lower * joint.normal, upper * joint.normal).sum()
    high = np.maximum(lower * joint.normal, upper * joint.normal).sum()
    if low > joint.offset or high < joint.offset:
        side = max(low - joint.offset, joint.offset - high)
        return "box", (
            f"its bounding box lies {side:.3g} m to one side of the joint's plane "
            "(its bounding sphere reaches the plane: the box rules it out)"
        )
    if uses_extent(settings, joint):
        extent = joint.extent
        sphere_gap = float(np.linalg.norm(centre - joint.centre)) - radius - extent.radius
        if sphere_gap > 0:
            return (
                "joint sphere",
                f"its bounding sphere and the joint's are {sphere_gap:.3g} m apart (Fig. 18a)",
            )
        corners_low, corners_high = extent.corners.min(axis=0), extent.corners.max(axis=0)
        apart = np.maximum(lower - corners_high, corners_low - upper).max()
        if apart > 0:
            return "polygon box", f"its bounding box and the joint polygon's are {apart:.3g} m apart"
    return "", "its bounding volumes, or those of the block it was cut from, cannot reach the joint"


def why_culled(block, joint: Joint, settings) -> str:
    """``culling_test``'s words alone."""
    return culling_test(block, joint, settings)[1]


def lp_decision(result: SliceResult, step: int, block: int) -> LPDecision:
    """How step ``step`` (a joint step) decided about ``block`` (see ``LPDecision``)."""
    from ..slicing.subdivision import joint_lp  # the compiled kernels load with it

    story = StepStory.of(result, step)
    if story.kind != "joint":
        return LPDecision(step, block, "absent", f"Step {step} introduces no joint: no LP decides it.")
    record = result.steps[step - 1]
    this = result.blocks[block]
    about = this.parent if this.born == step and this.parent is not None else block
    about_block = result.blocks[about]
    if not about_block.alive_after(step - 1):
        return LPDecision(step, block, "absent", f"Block {block} did not exist before step {step}.")
    joint = story.joint
    cut = next((c for c in story.cuts if c.parent == about), None)
    refusal = next((r for r in story.refusals if r.block == about), None)
    where = np.flatnonzero(np.asarray(record.solves.blocks) == about)
    if not len(where):
        reason = why_culled(about_block, joint, result.settings)
        return LPDecision(step, about, "culled", f"Culled: {reason}; no LP was solved for block {about}.")
    solve = record.solves[int(where[0])]
    model = joint_lp(about_block.faces, joint, result.settings)
    s = solve.s
    if solve.status != "optimal":
        text = (
            f"The LP ended {solve.status!r}: a failed LP never cuts (section 2.2), block {about} stays whole."
        )
        return LPDecision(step, about, "failed", text, model, solve, refusal)
    if refusal is not None:
        words = REFUSAL_WORDS.get(refusal.reason, refusal.reason)
        text = (
            f"s = {s:+.3g} < 0: the joint reaches block {about}, but the cut is refused ({words}): "
            f"{refusal.detail}."
        )
        return LPDecision(step, about, "refused", text, model, solve, refusal)
    if cut is not None:
        a, b = cut.children
        text = f"s = {s:+.3g} < 0 → the joint cuts block {about} into {a} and {b}."
        return LPDecision(step, about, "cut", text, model, solve, cut=cut)
    if s <= result.tolerances.cut:
        text = (
            f"s = {s:+.2g} ≈ 0 → no cut: the joint only touches block {about} "
            "(along a face, an edge or at a vertex, Fig. 10a)."
        )
        return LPDecision(step, about, "touch", text, model, solve)
    text = f"s = {s:+.3g} > 0 → no cut: the joint misses block {about} by {s:.3g} m."
    return LPDecision(step, about, "miss", text, model, solve)
