"""Decisions floating point cannot make, made exactly (issue 17): ``lp.exact``, ``lp.filters``,
``slicing.certify``, and the two inputs that broke the float engine.

* ``sliver-centre-outside``: a sliver 3.6e-8 m thick whose float Chebyshev centre lay 2.2e-8 m
  outside it, so writing the blocks raised ``ValueError`` on every backend;
* ``near-parallel-missed-cut``: three joints 1e-8 rad apart and a fourth across them, which cuts
  a thin wedge by more than the cut tolerance in exact arithmetic where the float witnesses said
  it did not (batched and highs 11 blocks, scipy 10; exact 12).
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

from rockslice_gui.cli import main as rockslice
from rockslice_gui.core.files.project import load_project, run_project
from rockslice_gui.core.lp import exact, filters
from rockslice_gui.core.slicing.steplog import JointStep
from rockslice_gui.core.slicing.subdivision import joint_lp

CASES = Path(__file__).parent / "data" / "exact-cases"
BACKENDS = ("batched", "highs", "scipy")


def _random_block(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    count = int(rng.integers(6, 25))
    normals = rng.normal(size=(count, 3))
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    box = np.vstack([np.eye(3), -np.eye(3)])
    return np.vstack([normals, box]), np.concatenate([rng.uniform(0.5, 2.0, count), np.full(6, 3.0)])


def test_the_exact_lps_agree_with_a_float_solver_from_any_start():
    """Eq. 7, 18 and 17 in rationals against HiGHS (to its rounding), from the float optimum
    and from a start 0.5 away, whose basis is not the optimal one: it pivots there."""
    rng = np.random.default_rng(17)
    pivoted = 0
    for _ in range(40):
        normals, offsets = _random_block(rng)
        plane = rng.normal(size=3)
        plane /= np.linalg.norm(plane)
        rows = np.hstack([normals, -np.ones((len(offsets), 1))])
        free = [(None, None)] * 4
        floats = linprog([0, 0, 0, 1], A_ub=rows, b_ub=offsets, A_eq=[[*plane, 0]], b_eq=[0.1], bounds=free)
        for start in (floats.x[:3], floats.x[:3] + rng.normal(size=3) * 0.5):
            answer = exact.intersection(normals, offsets, plane, 0.1, start)
            assert answer.optimal and abs(float(answer.value) - floats.fun) < 1e-9
            pivoted += answer.pivots > 0
        centre = exact.chebyshev(normals, offsets, np.zeros(3))
        floats = linprog([0, 0, 0, 1], A_ub=rows, b_ub=offsets, bounds=free)
        assert abs(float(centre.value) - floats.fun) < 1e-9
        farthest = exact.farthest(normals, offsets, np.array([0.0, 0.0, 1.0]), centre.point[:3])
        floats = linprog([0, 0, -1], A_ub=normals, b_ub=offsets, bounds=free[:3])
        assert abs(float(farthest.value) + floats.fun) < 1e-9
        assert exact.inside_by(normals, offsets, centre.point_as_floats()[:3], Fraction(0))
    assert pivoted >= 10


def test_an_extent_that_is_not_the_optimum_is_not_certified():
    """The dual bound proves a compiled Eq. 17 extent within the culling slack, and refuses one
    a long way short of the block's farthest point (issue 17, item 3)."""
    normals, offsets = _random_block(np.random.default_rng(3))
    centre = exact.chebyshev(normals, offsets, np.zeros(3))
    best = exact.farthest(normals, offsets, np.array([1.0, 0.0, 0.0]), centre.point[:3])
    optimum = best.point_as_floats()
    short = optimum - np.array([9e-4, 0.0, 0.0])  # a point of the block, 9e-4 short along x
    points = np.vstack([optimum, short])
    costs = np.tile([-1.0, 0.0, 0.0], (2, 1))
    gaps = np.zeros(2)
    lo, hi = np.zeros(2, dtype=np.int64), np.full(2, len(offsets), dtype=np.int64)
    filters.extent_gaps(normals, offsets, lo, hi, costs, points, 4.0, gaps)
    assert 0.0 <= gaps[0] < 1e-12  # proven: the true extent is at most this beyond it
    assert gaps[1] >= 9e-4 - 1e-12  # the bound does not vouch for the short one


def test_the_interior_filter_proves_deep_centres_and_leaves_slivers_to_exact_arithmetic():
    box = np.vstack([np.eye(3), -np.eye(3)])
    starts = np.array([0, 6, 12])
    thin = np.array([1.0, 1.0, 1e-9, 1.0, 1.0, 1e-9])  # a slab 2e-9 thick
    offsets = np.concatenate([np.ones(6), thin])
    centres = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.5e-9]])  # the second is outside the slab
    margins = filters.interior_margins(np.vstack([box, box]), offsets, starts, centres)
    assert margins[0] > 0.99 and not margins[1] > 0.0


def _run(name: str, backend: str):
    return run_project(load_project(CASES / f"{name}.rockslice.json"), {"lp_backend": backend})


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_sliver_whose_float_centre_lay_outside_it_is_written(backend, tmp_path):
    """Item 1: slice --out and --vtk write every kept block; each centre is strictly inside."""
    project = CASES / "sliver-centre-outside.rockslice.json"
    out, vtk = tmp_path / "blocks.json", tmp_path / "blocks.vtu"
    assert (
        rockslice(["slice", str(project), "--lp-backend", backend, "--out", str(out), "--vtk", str(vtk)]) == 0
    )
    blocks = json.loads(out.read_text())["blocks"]
    assert len(blocks) == 10 and vtk.exists()
    assert all(block["volume"] > 0.0 for block in blocks)
    sliver = min(blocks, key=lambda block: block["inscribed_radius"])
    assert sliver["inscribed_radius"] < 3e-8  # the sliver is there, and it has its vertices
    for block in _run("sliver-centre-outside", backend).final_blocks():
        faces = block.faces
        assert exact.inside_by(faces.normals, faces.offsets, block.chebyshev_centre, Fraction(0))


def _exact_decisions(result) -> tuple[int, list[str]]:
    """Every Eq. 7 decision of the step log against the exact ``s`` (an oracle independent of
    the slicer's own certificates): the certified count and the disagreements."""
    cut = Fraction(result.tolerances.cut)
    certified, wrong = 0, []
    for step in result.steps:
        if not isinstance(step, JointStep):
            continue
        joint, parents = result.joints[step.step - 1], {c.parent for c in step.cuts}
        for solve in step.solves:
            model = joint_lp(result.blocks[solve.block].faces, joint, result.settings)
            answer = exact.intersection(
                model.normals, model.offsets, model.plane_normal, model.plane_offset, np.asarray(solve.point)
            )
            if (answer.value < -cut) != (solve.block in parents):
                wrong.append(f"step {step.step} block {solve.block}: exact s {float(answer.value):.4g}")
            certified += solve.certified
    return certified, wrong


@pytest.mark.parametrize("backend", BACKENDS)
def test_three_joints_1e8_rad_apart_cut_as_exact_arithmetic_says(backend):
    """Item 2: every backend gives the exact answer, 12 blocks, and the step log says which
    decisions were too close to call in floating point and were certified."""
    result = _run("near-parallel-missed-cut", backend)
    certified, wrong = _exact_decisions(result)
    assert wrong == []
    assert len(result.final_blocks()) == 12
    assert certified > 0
    wedge_cuts = [
        solve
        for step in result.steps
        if isinstance(step, JointStep)
        for solve in step.solves
        if solve.certified and -2 * result.tolerances.cut < solve.s < -result.tolerances.cut
    ]
    assert wedge_cuts  # a cut within a tolerance of the threshold, made exactly


def test_the_slack_floor_proves_a_touching_joint_does_not_cut_and_stays_below_the_exact_s():
    """Eq. 7's dual floor: a plane through a cube's corner (exact ``s = 0``) is proven above
    ``-cut`` by a float bound, without the exact LP; for planes through the cube the floor is a
    lower bound on the exact ``s``, and tight."""
    box = np.vstack([np.eye(3), -np.eye(3)])
    offsets = np.full(6, 0.25)
    rng = np.random.default_rng(5)
    planes = [np.ones(3) / np.sqrt(3)] + [n / np.linalg.norm(n) for n in rng.normal(size=(20, 3))]
    for k, plane in enumerate(planes):
        offset = float(plane @ np.full(3, 0.25)) if k == 0 else float(rng.uniform(-0.1, 0.1))
        answer = exact.intersection(box, offsets, plane, offset, np.zeros(3))
        floor = np.full(1, -np.inf)
        lo, hi = np.zeros(1, dtype=np.int64), np.full(1, 6, dtype=np.int64)
        point = answer.point_as_floats()[None, :3]
        filters.slack_floors(box, offsets, lo, hi, plane, offset, point, 1.0, floor)
        assert floor[0] <= answer.value  # a bound
        assert float(answer.value) - floor[0] < 1e-12  # and tight at the float optimum
    corner = exact.intersection(box, offsets, planes[0], float(planes[0] @ np.full(3, 0.25)), np.zeros(3))
    assert 0 < corner.value < 1e-16  # exact for the doubles: their plane misses the corner by 1.6e-17
