"""Shared helpers for the engine tests: orthogonal joint sets, block volumes, overlaps."""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import numpy as np

from rockslice_gui.core.editing import edits
from rockslice_gui.core.geometry.block import Block
from rockslice_gui.core.geometry.joint import Joint, joint_2d, joint_3d
from rockslice_gui.core.geometry.tolerance import centred_offsets
from rockslice_gui.core.geometry.vertices import geometry_of
from rockslice_gui.core.lp.highs import LPSolver
from rockslice_gui.core.slicing.result import SliceResult
from rockslice_gui.core.slicing.steplog import JointStep

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def fingerprint(result: SliceResult) -> tuple:
    """Everything a run decided and recorded, bit for bit: blocks, step log and LP count."""
    blocks = [
        (
            b.id,
            b.parent,
            b.born,
            b.died,
            b.boundary,
            b.removed,
            b.cluster,
            b.faces.normals.tobytes(),
            b.faces.offsets.tobytes(),
            b.faces.joints.tobytes(),
            None if b.redundant is None else b.redundant.tobytes(),
            b.chebyshev_centre.tobytes() if b.chebyshev_centre is not None else None,
            b.inscribed_radius,
            b.sphere_radius,
        )
        for b in result.blocks
    ]
    return blocks, result.steps, result.lp_solves


def volume(block: Block, result: SliceResult) -> float:
    """Volume (area in 2-D) of a finished block, from its vertices."""
    return geometry_of(block, result.tolerances).volume


def total_volume(result: SliceResult) -> float:
    return sum(volume(block, result) for block in result.final_blocks())


def thinnest_radius(result: SliceResult) -> float:
    """The smallest inscribed radius (Eq. 18) of the finished blocks."""
    return min(float(block.inscribed_radius) for block in result.final_blocks())


def overlapping_pairs(result: SliceResult, blocks: list[Block] | None = None) -> list[tuple[int, int, float]]:
    """Pairs of blocks (default: the finished ones) whose common part holds a ball of radius
    above the cut tolerance: ``(id, id, radius)``, from Eq. 18 on both blocks' faces. Pairs
    whose bounding spheres (Eq. 17) are apart are skipped.

    The radius is the one HiGHS's centre verifiably has (its least distance to the faces),
    not HiGHS's objective: on nearly coincident faces far from the origin HiGHS can end
    "optimal" at a point 1e-8 outside a face and report that as a radius."""
    blocks = result.final_blocks() if blocks is None else blocks
    lp = LPSolver(result.tolerances)
    found = []
    for i, a in enumerate(blocks):
        for b in blocks[i + 1 :]:
            if a.sphere_centre is None or b.sphere_centre is None:
                continue
            if np.linalg.norm(a.sphere_centre - b.sphere_centre) > a.sphere_radius + b.sphere_radius:
                continue
            both = a.faces.concatenate(b.faces)
            common = lp.chebyshev(both)
            if not common.optimal:
                continue
            origin = np.asarray(result.tolerances.origin)
            offsets = centred_offsets(both.normals, both.offsets, origin)
            radius = float(np.min(offsets - both.normals @ (common.point - origin)))
            if radius > result.tolerances.cut:
                found.append((a.id, b.id, radius))
    return found


def orthogonal_sets(dimension: int, k: int, size: float = 10.0) -> list[Joint]:
    """``dimension`` orthogonal sets of ``k`` evenly spaced persistent joints in a box of ``size``."""
    positions = size * np.arange(1, k + 1) / (k + 1)
    joints: list[Joint] = []
    if dimension == 3:
        # horizontal (normal z), dip 90 towards North (normal x), dip 90 towards East (normal y)
        for axis, (dip, dip_direction) in zip((2, 0, 1), ((0, 0), (90, 0), (90, 90)), strict=True):
            for p in positions:
                point = np.full(3, size / 2)
                point[axis] = p
                joints.append(joint_3d(dip, dip_direction, point, index=len(joints), joint_set=axis))
    else:
        for axis, angle in ((1, 0.0), (0, 90.0)):
            for p in positions:
                point = np.full(2, size / 2)
                point[axis] = p
                joints.append(joint_2d(angle, point, index=len(joints), joint_set=axis))
    return joints


DELETE = object()
"""Stands for "remove this key" in ``edited``."""


def edited(data: dict, path: tuple, value: Any) -> dict:
    """A copy of ``data`` with the value at ``path`` (keys and list positions) replaced or deleted."""
    data = copy.deepcopy(data)
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if value is DELETE:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return data


def open_an_edited_copy(open_window, path: Path):
    """The 2-D classroom sample copied to ``path`` and opened with one unsaved edit; the window
    and the bytes on disk."""
    path.write_text((SAMPLES / "classroom-2d.rockslice.json").read_text())
    before = path.read_bytes()
    window = open_window(path)
    window.session.edit(edits.set_joint_field(window.session.document, 0, "angle", 7))
    return window, before


def wait_for_result(qtbot, window, timeout: int = 60000) -> None:
    """Wait until a window's session has sliced its current project, and the window is drawn."""
    session = window.session
    qtbot.waitUntil(
        lambda: not session.busy and session.result is not None and not session.stale, timeout=timeout
    )
    window.repaint()
    qtbot.wait(10)


def window_script_output(script: str) -> str:
    """The last line ``script`` (a window's session, indented as in the test) prints when run in a
    fresh Python on the tests' X screen: what a cold process loads, or how it builds its views."""
    process = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(script)],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "QT_QPA_PLATFORM": os.environ.get("QT_QPA_PLATFORM", "xcb")},
    )
    assert process.returncode == 0, process.stderr
    return process.stdout.splitlines()[-1]


def show_kims_refused_cut(qtbot, window) -> None:
    """Kim's section (a window on ``kim-2d``) in minimum-size mode at step 7, at rest: the cut
    refused there ("child inscribed diameters 0.2382 and 0.7196; min_size is 0.4") and its banner."""
    session = window.session
    session.edit(edits.set_setting(session.document, "mode", "min-size"))
    wait_for_result(qtbot, window)
    window.player.set_animate(False)
    window.player.go_to(7)


def drag_pole(
    qtbot, net, start: tuple[float, float], end: tuple[float, float], moves: int, pause: int
) -> None:
    """Press on the stereonet ``net`` at the pole (dip, dip direction) ``start``, move to ``end``
    in ``moves`` equal steps of the angles, ``pause`` ms after each (events run), and release."""
    from PySide6.QtCore import Qt

    from rockslice_gui.core.rockmass.stereonet import pole_xy

    def pixel(k: int):
        dip, direction = (a + (b - a) * k / moves for a, b in zip(start, end, strict=True))
        return net.net_to_widget(*pole_xy(dip, direction, net.projection())).toPoint()

    qtbot.mousePress(net, Qt.MouseButton.LeftButton, pos=pixel(0))
    for k in range(1, moves + 1):
        qtbot.mouseMove(net, pixel(k))
        qtbot.wait(pause)
    qtbot.mouseRelease(net, Qt.MouseButton.LeftButton, pos=pixel(moves))


def crossings(result: SliceResult) -> list[tuple[int, int, int]]:
    """Where a joint of a later set crosses a joint of an earlier set: ``(later, earlier, block)``.

    Joint E cut block P in two. A joint J of a later set crosses E at P when J's faces lie on both
    sides of E within P's lineage: J cut a descendant of each of P's two children. Found from
    the blocks' parents and sides alone, not from how the slicer decided.
    """
    sets = {joint.index: joint.joint_set for joint in result.joints}
    made_by = {step.step: step.joint for step in result.steps if isinstance(step, JointStep)}
    blocks = result.blocks
    sides: dict[tuple[int, int, int], set[int]] = {}
    for child in blocks:
        if child.parent is None or child.side != 1:
            continue  # one child of each cut stands for the cut
        later = made_by[child.born]
        ancestor = blocks[child.parent]  # the block ``later`` cut; its own lineage lies above it
        while ancestor.parent is not None:
            earlier = made_by[ancestor.born]
            sides.setdefault((later, earlier, ancestor.parent), set()).add(ancestor.side)
            ancestor = blocks[ancestor.parent]
    return sorted(
        (later, earlier, block)
        for (later, earlier, block), found in sides.items()
        if len(found) == 2
        and sets[later] is not None
        and sets[earlier] is not None
        and sets[earlier] < sets[later]
    )


def version_1(document: dict) -> dict:
    """A version 2 blocks document as version 1 wrote it: each face of each block in full, its
    plane's keys and its ``redundant`` verdict (docs/files.md)."""
    planes = document["planes"]
    blocks = []
    for block in document["blocks"]:
        flags = block["redundant"] or [None] * len(block["faces"])
        faces = [planes[code] | {"redundant": flag} for code, flag in zip(block["faces"], flags, strict=True)]
        rest = {key: value for key, value in block.items() if key not in ("faces", "redundant")}
        blocks.append({"id": rest.pop("id"), "faces": faces, **rest})
    head = {key: value for key, value in document.items() if key not in ("planes", "blocks")}
    return head | {"version": 1, "blocks": blocks}


def streamed_version_1(document: dict) -> str:
    """A version 1 document as version 1 streamed it: a first line ending ``"blocks":[``, then
    one block a line."""
    head = json.dumps({key: value for key, value in document.items() if key != "blocks"})
    lines = ",\n".join(json.dumps(block) for block in document["blocks"])
    return f'{head[:-1]},"blocks":[\n{lines}\n]}}\n'
