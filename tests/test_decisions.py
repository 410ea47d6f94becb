"""The method's deciding rules, each pinned by a case whose answer changes when the rule does.

* Eq. 7 / 16: a joint cuts a block when ``s < -cut``, ``cut`` being 1e-9 of the domain's
  diagonal (``Tolerances``): a plane clipping a cube's corner at s = -3e-9 of the diagonal cuts
  it, at -0.5e-9 it does not, so a factor ten times larger or smaller changes the answer; and an
  ``s`` exactly ``-cut`` in exact arithmetic is no cut (the inequality is strict).
* A doubtful decision is the exact one (``slicing.certify``), whatever a float solver said, and
  the ``s`` recorded witnesses the decision taken.
* Section 2.6's self-defence: a cut whose child's measure LP (Eq. 17 / 18) did not end optimal is
  refused, whatever the sizes say.
* Section 3.4: excavation removes a block whose Chebyshev centre (Eq. 18) lies in a zone, not
  one whose bounding sphere's centre (Eq. 17) does.
"""

from __future__ import annotations

import numpy as np
import pytest

from rockslice_gui.core.files.project import parse_project, run_project
from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import Joint, joint_3d
from rockslice_gui.core.geometry.tolerance import Tolerances
from rockslice_gui.core.lp.programs import LPResult
from rockslice_gui.core.slicing.batch import BatchSolver, Rows
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.core.slicing.steplog import JointStep

LOWER, UPPER = np.zeros(3), np.ones(3)
CUBE = box_faces(LOWER, UPPER)
TOLERANCES = Tolerances.for_domain(LOWER, UPPER)
DIAGONAL = TOLERANCES.length
NORMAL = np.ones(3) / np.sqrt(3.0)


def corner_clip(s: float) -> Joint:
    """A plane across the unit cube's corner (1, 1, 1) whose Eq. 7 optimum is ``s`` diagonals:
    the deepest point of the corner beyond it lies ``-s * diagonal`` from each of the corner's
    three faces, so the plane is ``sqrt(3) * -s * diagonal`` in from the corner."""
    depth = np.sqrt(3.0) * -s * DIAGONAL
    return Joint(normal=NORMAL, offset=float(NORMAL @ UPPER) - depth, centre=UPPER - depth * NORMAL, index=0)


def intersections(joint: Joint, backend: str, reference=None, block=CUBE):
    solver = BatchSolver(TOLERANCES, SliceSettings(mode="persistent", lp_backend=backend))
    if reference is not None:
        solver.reference = reference(solver.reference)
    rows = Rows(block.normals, block.offsets, np.array([0, len(block.offsets)]))
    return solver.intersections(rows, joint, use_extent=False)


class Answering:
    """A reference solver that answers every Eq. 7 LP with the objective ``s`` (its own point)."""

    def __init__(self, s: float):
        self.s = s

    def __call__(self, real):
        self.real, self.solves = real, 0
        return self

    def solve_intersection(self, model) -> LPResult:
        self.solves += 1
        return LPResult("optimal", self.s, self.real.solve_intersection(model).point)


def test_the_corner_clip_has_the_s_it_is_built_for():
    for s in (-3e-9, -0.5e-9):
        assert intersections(corner_clip(s), "highs").s[0] / DIAGONAL == pytest.approx(s, rel=1e-3)


@pytest.mark.parametrize("backend", ["batched", "highs"])
@pytest.mark.parametrize(("s", "blocks"), [(-3e-9, 2), (-0.5e-9, 1)])
def test_a_plane_clipping_a_corner_cuts_only_beyond_1e_9_of_the_diagonal(backend, s, blocks):
    # 10x the factor (1e-8) would leave the -3e-9 clip uncut; a tenth (1e-10) would cut at -0.5e-9
    result = slice_blocks(CUBE, [corner_clip(s)], SliceSettings(mode="persistent", lp_backend=backend))
    assert len(result.final_blocks()) == blocks


@pytest.mark.parametrize("backend", ["batched", "highs"])
def test_an_s_exactly_at_the_threshold_is_no_cut(backend):
    # The plane x = 0 through a block whose face is x <= d: s = max(-d, ...) = -d exactly, so
    # d = cut is a tie (no cut) and the next double above it a cut, in exact arithmetic.
    plane = Joint(normal=np.array([1.0, 0.0, 0.0]), offset=0.0, centre=np.zeros(3), index=0)
    for d, cuts in ((TOLERANCES.cut, False), (np.nextafter(TOLERANCES.cut, 1.0), True)):
        block = box_faces(np.array([-0.5, 0.0, 0.0]), np.array([d, 1.0, 1.0]))
        answer = intersections(plane, backend, block=block)
        assert bool(answer.cuts[0]) is cuts and answer.certified[0]


def test_a_doubtful_decision_is_the_exact_one_and_its_recorded_s_witnesses_it():
    # The kernel finds s = -1.5e-9 diagonals: a cut, but within the doubt margin of the threshold,
    # so it is decided exactly. A reference that says -0.5e-9 (no cut) is overruled, and the exact
    # s, the witness of the cut taken, is recorded; one that agrees leaves the kernel's s.
    kernel_only = intersections(corner_clip(-1.5e-9), "batched")
    assert kernel_only.cuts[0] and kernel_only.certified[0] and kernel_only.s[0] < -TOLERANCES.cut
    overruled = intersections(corner_clip(-1.5e-9), "batched", Answering(-0.5e-9 * DIAGONAL))
    assert overruled.cuts[0] and overruled.certified[0]
    assert overruled.s[0] != -0.5e-9 * DIAGONAL
    assert overruled.s[0] == pytest.approx(kernel_only.s[0], rel=1e-6)
    agreeing = intersections(corner_clip(-1.5e-9), "batched", Answering(-1.6e-9 * DIAGONAL))
    assert agreeing.cuts[0] and agreeing.s[0] == kernel_only.s[0]  # same side: the kernel's s


def test_a_cut_whose_child_measure_lp_did_not_end_optimal_is_refused(monkeypatch):
    original = BatchSolver.measures

    def second_child_fails(self, rows, parents, monitor):
        recorded, deciding, lps = original(self, rows, parents, monitor)
        if parents is not None or len(rows) == 2:  # the children of a cut, not the domain
            deciding.ok[1] = False
            deciding.status[1] = "unknown"
        return recorded, deciding, lps

    joint = joint_3d(90, 0, [0.5, 0.5, 0.5], index=0)  # x = 0.5: two children of radius 0.25
    whole = slice_blocks(CUBE, [joint], SliceSettings(mode="non-persistent"))
    assert len(whole.final_blocks()) == 2
    monkeypatch.setattr(BatchSolver, "measures", second_child_fails)
    result = slice_blocks(CUBE, [joint], SliceSettings(mode="non-persistent"))
    assert len(result.final_blocks()) == 1
    (refusal,) = next(step for step in result.steps if isinstance(step, JointStep)).refusals
    assert (refusal.reason, refusal.detail) == ("lp-not-optimal", "Eq. 17/18 ended 'unknown'")


def test_excavation_removes_a_block_by_its_chebyshev_centre_not_its_bounding_sphere_centre():
    # the line x + y = 10 halves the square into two right triangles; the lower-left one has its
    # inscribed circle's centre at (2.93, 2.93), inside the zone, and its box's centre at (5, 5), outside
    document = {
        "format": "rockslice-project",
        "version": 1,
        "dimension": 2,
        "domain": {"min": [0, 0], "max": [10, 10]},
        "settings": {"mode": "persistent"},
        "joints": [{"angle": 135, "point": [5, 5]}],
        "excavations": [{"min": [0, 0], "max": [4, 4]}],
    }
    result = run_project(parse_project(document, "triangles"))
    assert result.removed_count == 1
    (kept,) = result.final_blocks()
    assert kept.chebyshev_centre == pytest.approx([10 - 2.9289, 10 - 2.9289], abs=1e-3)
