"""Replaying the step log: each step's story, its caption and explanation, and jumps between steps."""

from __future__ import annotations

import pytest

from rockslice_gui.core.project import load_project, run_project
from rockslice_gui.core.replay import StepStory, joint_names, next_step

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
