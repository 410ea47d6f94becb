"""Re-slicing an edited project from the first step it changed, and the display shapes of any block."""

from __future__ import annotations

import numpy as np
import pytest

from rockslice_gui.core.editing import edits
from rockslice_gui.core.editing.commands import CommandStack
from rockslice_gui.core.editing.document import ProjectDocument
from rockslice_gui.core.editing.reslicing import reslice
from rockslice_gui.core.files.project import run_project
from rockslice_gui.core.slicing.block_shapes import BlockShapes
from rockslice_gui.core.slicing.sequence import order_joints

from helpers import SAMPLES


def _signature(result):
    return [(b.id, b.parent, b.born, b.died, len(b.faces), b.removed, b.cluster) for b in result.blocks]


@pytest.fixture
def hudson():
    document = ProjectDocument.open(SAMPLES / "hudson-limestone-3d.rockslice.json")
    return document, CommandStack(document)


def test_an_edit_of_a_later_set_keeps_the_steps_of_the_sets_before_it(hudson):
    document, stack = hudson
    first = reslice(document.project)
    assert first.kept == 0 and not first.unchanged
    stack.do(edits.set_set_field(document, 2, "dip", 70))
    edited = reslice(document.project, first)
    sequence = order_joints(document.project.joints, document.project.sequence)
    first_of_set_2 = next(k for k, joint in enumerate(sequence) if joint.joint_set == 2)
    assert edited.kept == first_of_set_2 > 0
    fresh = reslice(document.project)
    assert document.project.end_at_earlier_sets  # Hudson's joints end at the older sets (genesis)
    assert _signature(edited.result) == _signature(fresh.result) == _signature(run_project(document.project))
    assert len(edited.result.final_blocks()) == len(fresh.result.final_blocks())


def test_an_edit_slicing_does_not_read_keeps_the_result_and_a_mode_change_starts_again(hudson):
    document, stack = hudson
    first = reslice(document.project)
    stack.do(edits.set_set_field(document, 0, "colour", "#000000"))
    recoloured = reslice(document.project, first)
    assert recoloured.unchanged and recoloured.result is first.result
    stack.do(edits.set_setting(document, "mode", "persistent"))
    persistent = reslice(document.project, recoloured)
    assert persistent.kept == 0 and len(persistent.result.final_blocks()) > len(first.result.final_blocks())


def test_shapes_of_the_blocks_alive_after_every_step_fill_the_domain():
    """Volume is conserved at every step, for blocks the slicer never measured too."""
    document = ProjectDocument.open(SAMPLES / "classroom-3d.rockslice.json")
    stack = CommandStack(document)
    stack.do(edits.set_setting(document, "bounding_spheres", False))
    stack.do(edits.set_setting(document, "mode", "persistent"))
    run = reslice(document.project)
    shapes = BlockShapes(run.result)
    assert run.result.blocks[1].chebyshev_centre is None  # never measured: its shape needs an LP
    for step in range(run.result.last_step + 1):
        volumes = [shapes.geometry(b.id).volume for b in run.result.alive_after(step)]
        assert sum(volumes) == pytest.approx(1000.0, rel=1e-9)
    assert not shapes.failed


def test_a_resumed_run_shares_the_shapes_of_the_blocks_born_before_the_edit(hudson):
    document, stack = hudson
    first = reslice(document.project)
    shapes = BlockShapes(first.result)
    shapes.prepare(b.id for b in first.result.blocks)
    stack.do(edits.set_set_field(document, 3, "dip", 60))
    second = reslice(document.project, first)
    carried = shapes.carried_into(second.result, second.kept)
    kept_ids = [b.id for b in second.result.blocks if b.born <= second.kept]
    assert kept_ids and all(carried.known(i) for i in kept_ids)
    assert all(carried.geometry(i) is shapes.geometry(i) for i in kept_ids)
    new = [b for b in second.result.blocks if b.born > second.kept]
    assert new and not any(carried.known(b.id) for b in new)
    final = second.result.final_blocks()
    total = sum(carried.geometry(b.id).volume for b in final)
    assert total == pytest.approx(
        float(np.prod(document.project.domain_upper - document.project.domain_lower))
    )


def test_a_plain_project_resumes_too(hudson):
    document, stack = hudson
    stack.do(edits.set_setting(document, "end_at_earlier_sets", False))
    first = reslice(document.project)
    stack.do(edits.set_set_field(document, 3, "dip_direction", 150))
    edited = reslice(document.project, first)
    assert edited.kept > 0
    assert _signature(edited.result) == _signature(run_project(document.project))
