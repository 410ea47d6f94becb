"""Replaying the step log: each step's story, its caption and explanation, and jumps between steps."""

from __future__ import annotations

import numpy as np
import pytest

from rockslice_gui.core.editing.replay import StepStory, joint_names, next_step
from rockslice_gui.core.files.project import load_project, run_project

from helpers import SAMPLES


@pytest.fixture(scope="module")
def cube():
    project = load_project(SAMPLES / "classroom-3d.rockslice.json")
    return project, run_project(project, {"mode": "min-size", "min_size": 1.8})


def test_every_step_tells_what_the_step_log_says(cube):
    _, result = cube
    for step in range(1, result.joint_steps + 1):
        story = StepStory.of(result, step)
        before = {b.id for b in result.alive_after(step - 1)}
        after = {b.id for b in result.alive_after(step)}
        assert story.kind == "joint" and story.candidates == len(before)
        assert len(story.tested) + story.culled == story.candidates
        assert set(story.tested) <= before
        parents = {cut.parent for cut in story.cuts}
        assert after == (before - parents) | set(story.children)
        assert set(story.refused_blocks) <= after


def test_the_caption_of_a_step_that_cuts_and_refuses(cube):
    project, result = cube
    names = joint_names(project)
    captions = [StepStory.of(result, k).caption(names) for k in range(result.last_step + 1)]
    assert captions[0] == "Step 0 / 8 — the domain: one block, 6 faces"
    assert captions[1] == "Step 1 / 8 — joint J1 (dip 0 / dip direction 0): tested 1 block, culled 0, cut 1"
    refused = next_step(result, 0, "refusal")
    assert refused is not None
    story = StepStory.of(result, refused)
    assert captions[refused] == (
        "Step 7 / 8 — joint J7 (dip 0 / dip direction 0): tested 2 blocks, culled 17, cut 0, "
        "refused 2 (minimum size)"
    )  # the 4 m x 2 m rectangle at z = 8 would leave children 1.5 m thick (the sample's description)
    assert len(story.refusals) == 2 and all(r.reason == "min-size" for r in story.refusals)
    assert "smaller than the minimum size (Eq. 18)" in story.explanation(names)
    assert (
        captions[-1]
        == f"Step 8 / 8 — redundant faces (Eq. 8): {StepStory.of(result, 8).redundant} of "
        + str(sum(len(b.faces) for b in result.final_blocks()))
        + " faces"
    )


def test_next_step_jumps_to_cuts_refusals_and_warnings(cube):
    _, result = cube
    cuts = [k for k in range(1, result.joint_steps + 1) if StepStory.of(result, k).cuts]
    assert next_step(result, 0, "cut") == cuts[0]
    assert next_step(result, cuts[-1], "cut") is None
    assert next_step(result, cuts[-1] + 1, "cut", backwards=True) == cuts[-1]
    assert next_step(result, 0, "warning") is None


def test_a_non_persistent_joint_is_explained_by_eq_16_a_persistent_one_by_eq_7():
    project = load_project(SAMPLES / "classroom-2d.rockslice.json")
    names = joint_names(project)
    for mode, equation in (("non-persistent", "Eq. 16"), ("persistent", "Eq. 7")):
        result = run_project(project, {"mode": mode})
        stories = [StepStory.of(result, k) for k in range(1, result.joint_steps + 1)]
        with_extent = [s for s in stories if s.joint.extent is not None]
        assert with_extent and all(equation in s.explanation(names) for s in with_extent)


def test_excavation_and_clustering_steps_are_told_too():
    project = load_project(SAMPLES / "vajont-2d.rockslice.json")
    result = run_project(project)
    kinds = [StepStory.of(result, k).kind for k in range(result.joint_steps + 1, result.last_step + 1)]
    assert kinds == ["excavation", "cluster", "redundancy"]
    excavation = StepStory.of(result, result.joint_steps + 1)
    assert len(excavation.removed) == result.removed_count
    assert excavation.caption().endswith(f"excavation: {result.removed_count} blocks removed")
    clusters = StepStory.of(result, result.joint_steps + 2)
    assert len(clusters.clusters) == result.cluster_count


def test_the_lp_decision_of_every_candidate_agrees_with_the_step_log(cube):
    from rockslice_gui.core.editing.replay import lp_decision
    from rockslice_gui.core.slicing.subdivision import joint_lp

    _, result = cube
    seen = set()
    for step in range(1, result.joint_steps + 1):
        story = StepStory.of(result, step)
        record = result.steps[step - 1]
        for block in result.alive_after(step):
            decision = lp_decision(result, step, block.id)
            seen.add(decision.verdict)
            about = result.blocks[decision.block]
            if block.born == step:
                assert decision.verdict == "cut" and decision.block == block.parent
                assert block.id in decision.cut.children
            if decision.verdict == "culled":
                assert decision.block not in story.tested and decision.solve is None
                continue
            solve = next(s for s in record.solves if s.block == decision.block)
            assert decision.solve == solve
            model = joint_lp(about.faces, story.joint, result.settings)
            assert np.array_equal(decision.model.normals, model.normals)
            assert np.array_equal(decision.model.offsets, model.offsets)
            if decision.verdict == "cut":
                assert solve.s < -result.tolerances.cut and f"{solve.s:+.3g} < 0" in decision.text
            if decision.verdict == "miss":
                assert solve.s > 0 and "misses" in decision.text
    assert {"cut", "culled", "refused"} <= seen


def test_a_culled_block_is_explained_by_the_bounding_volume_that_rules_it_out(cube):
    from rockslice_gui.core.editing.replay import lp_decision

    _, result = cube
    step = next(k for k in range(1, result.joint_steps + 1) if StepStory.of(result, k).culled)
    story = StepStory.of(result, step)
    culled = [b for b in result.alive_after(step - 1) if b.id not in story.tested]
    decision = lp_decision(result, step, culled[0].id)
    assert decision.verdict == "culled" and decision.text.startswith("Culled: its bounding")
    joint, block = story.joint, culled[0]
    centre, radius = block.sphere_centre, block.sphere_radius
    gap = abs(centre @ joint.normal - joint.offset) - radius
    if gap > 0:
        assert f"{gap:.3g} m clear of the joint's plane" in decision.text


def test_redundant_faces_on_demand_are_the_faces_without_area():
    from rockslice_gui.core.slicing.block_shapes import BlockShapes

    project = load_project(SAMPLES / "hudson-limestone-3d.rockslice.json")
    result = run_project(project, {"redundancy": "off"})
    shapes = BlockShapes(result)
    checked = 0
    for block in list(result.blocks)[:120]:
        geometry = shapes.geometry(block.id)
        if geometry is None:
            continue
        mask = shapes.redundant_faces(block.id)
        assert mask.shape == (len(block.faces),)
        with_area = geometry.faces_with_area
        assert {i for i in range(len(mask)) if not mask[i]} == set(with_area)
        checked += int(mask.sum())
    assert checked > 20  # blocks cut later keep faces of their parents that no longer touch them
