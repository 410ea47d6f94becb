"""The compiled LP batches decide as HiGHS does: 100,000 random LPs of every kind, zero differences.

Each case draws blocks (random half-spaces, 2-D and 3-D) that are bounded, unbounded, empty,
or degenerate (faces repeated, parallel, or all through one vertex, and joint planes through
a vertex or in a face, shifted by a few multiples of the cut tolerance), and runs the batched
solver exactly as the slicer does — the kernel decides what it can vouch for, HiGHS the rest —
against HiGHS alone (``LPSolver``) on every LP:

* Eq. 7 / Eq. 16: the joint cuts the block (optimal and ``s < -cut``), and ``s`` itself;
* Eq. 18 and Eq. 17: the measures end optimal or not, the inscribed radius and the extents, and
  the min-size decision on them;
* Eq. 8: the mask of redundant faces.

The kernel's own answers are also counted: how many LPs it handed to HiGHS, so that a kernel
that vouched for nothing could not pass.
"""

from __future__ import annotations

import numpy as np
import pytest

from rockslice_gui.core.geometry.block import Faces
from rockslice_gui.core.geometry.joint import Joint
from rockslice_gui.core.geometry.tolerance import Tolerances
from rockslice_gui.core.lp.highs import LPSolver
from rockslice_gui.core.slicing.batch import AGREEMENT, BatchSolver, Rows
from rockslice_gui.core.slicing.settings import SliceSettings

TOLERANCES = {dim: Tolerances(length=1.0, origin=(0.0,) * dim) for dim in (2, 3)}
SHIFTS = np.array([0.0, 1e-10, -1e-10, 1e-9, -1e-9, 2e-9, -2e-9, 1e-7, -1e-7, 1e-6, -1e-6])


def _unit(rng: np.random.Generator, count: int, dim: int) -> np.ndarray:
    vectors = rng.normal(size=(count, dim))
    return vectors / np.linalg.norm(vectors, axis=1)[:, None]


def _block(rng: np.random.Generator, dim: int, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """The half-spaces of one random block of ``kind``, in a domain of unit diagonal at 0."""
    box = np.vstack([np.eye(dim), -np.eye(dim)])
    half, centre = rng.uniform(0.05, 0.3, dim), rng.uniform(-0.05, 0.05, dim)
    box_offsets = np.concatenate([centre + half, half - centre])  # x <= c + h, -x <= h - c
    count = int(rng.integers(0, 14))
    normals = _unit(rng, count, dim)
    offsets = rng.uniform(0.01, 0.3, count)
    if kind == "bounded":
        return np.vstack([box, normals]), np.concatenate([box_offsets, offsets])
    if kind == "unbounded":  # every normal turned away from a direction: the region is a cone
        away = _unit(rng, 1, dim)[0]
        normals = _unit(rng, count + dim, dim)
        normals -= np.maximum(normals @ away + 0.05, 0.0)[:, None] * away
        normals /= np.linalg.norm(normals, axis=1)[:, None]
        return normals, rng.uniform(0.01, 0.3, count + dim)
    if kind == "empty":  # two opposite faces that leave no room between them
        normal = _unit(rng, 1, dim)
        gap = rng.choice([1e-3, 1e-8, 1e-12])
        return np.vstack([box, normals, normal, -normal]), np.concatenate(
            [box_offsets, offsets, [-gap, -gap]]
        )
    # degenerate: faces repeated, parallel pairs (slabs), and faces through one box corner
    corner = box_offsets[:dim] * rng.choice([-1.0, 1.0], dim)
    through = _unit(rng, int(rng.integers(1, 5)), dim)
    through = through[through @ corner > 0]  # keep the corner's side: they touch the box there
    parts_n = [box, normals, normals[: count // 2], through, -box[: dim // 2 + 1]]
    parts_d = [
        box_offsets,
        offsets,
        offsets[: count // 2],
        through @ corner,
        box_offsets[: dim // 2 + 1] * 0.5,
    ]
    return np.vstack(parts_n), np.concatenate(parts_d)


def _faces(normals: np.ndarray, offsets: np.ndarray) -> Faces:
    zeros = np.zeros(len(offsets))
    return Faces(normals, offsets, zeros.astype(np.int8), zeros.astype(np.int32), zeros, zeros)


def _rows(blocks: list[Faces]) -> Rows:
    starts = np.concatenate([[0], np.cumsum([len(b) for b in blocks])]).astype(np.int64)
    return Rows(np.vstack([b.normals for b in blocks]), np.concatenate([b.offsets for b in blocks]), starts)


def _joint(rng: np.random.Generator, faces: Faces, dim: int, polygon: bool) -> Joint:
    """A joint plane through the block, or through one of its faces' points or a vertex-like
    point of the box, shifted by a few tolerances; with a random polygon when ``polygon``."""
    normal = _unit(rng, 1, dim)[0]
    choice = rng.integers(0, 3)
    if choice == 0:
        point = rng.uniform(-0.2, 0.2, dim)
        offset = float(normal @ point)
    elif choice == 1:  # in the plane of a face
        k = int(rng.integers(0, len(faces)))
        normal, offset = faces.normals[k], float(faces.offsets[k])
        point = normal * offset
    else:  # through a corner of the block's first 2 d faces (the box), if it has them
        box = faces.offsets[: 2 * dim]
        point = (
            np.where(rng.random(dim) < 0.5, box[:dim], -box[dim : 2 * dim])
            if len(box) == 2 * dim
            else np.zeros(dim)
        )
        offset = float(normal @ point)
    offset += float(rng.choice(SHIFTS))
    extent = None
    if polygon:
        from rockslice_gui.core.geometry.joint import polygon_extent, segment_extent
        from rockslice_gui.core.geometry.orientation import line_frame

        if dim == 3:
            helper = np.array([1.0, 0, 0]) if abs(normal[0]) < 0.9 else np.array([0, 1.0, 0])
            s = np.cross(normal, helper)
            s /= np.linalg.norm(s)
            frame = np.column_stack([s, np.cross(normal, s), normal])
            extent = polygon_extent(frame, point, int(rng.integers(3, 9)), float(rng.uniform(0.01, 0.3)))
        else:
            angle = np.degrees(np.arctan2(normal[1], normal[0])) - 90.0
            extent = segment_extent(line_frame(angle), point, float(rng.uniform(0.01, 0.4)))
            normal = line_frame(angle)[:, -1]
            offset = float(normal @ point) + float(rng.choice(SHIFTS))
    return Joint(normal=normal, offset=offset, centre=point, extent=extent)


KINDS = ("bounded", "unbounded", "empty", "degenerate")


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("part", range(4))
def test_batched_decisions_are_highs_decisions(dim, part):
    """Eight cases of 12,500+ LPs each (100,000+ in all): Eq. 7, 16, 18, 17 and 8."""
    rng = np.random.default_rng(1000 * dim + part)
    tolerances = TOLERANCES[dim]
    highs = LPSolver(tolerances)
    blocks = [_faces(*_block(rng, dim, KINDS[k % 4])) for k in range(720)]
    rows = _rows(blocks)
    lps = 0
    certified = 0
    differences: list[str] = []

    # Eq. 18 and Eq. 17 (and the min-size decision), no parents: 1 + 2 d LPs a block
    min_size = float(rng.uniform(0.02, 0.3))
    batch = BatchSolver(tolerances, SliceSettings(mode="min-size", min_size=min_size))
    recorded, deciding, counted = batch.measures(rows, None)
    lps += int(counted.sum())
    for k, faces in enumerate(blocks):
        if deciding.certified[k]:
            certified += 1
            continue  # decided exactly (lp.exact), where HiGHS's tolerances may decide otherwise
        reference = highs.measures(faces)
        if reference.optimal != bool(deciding.ok[k]):
            differences.append(f"Eq. 17/18 block {k}: {reference.status} / {deciding.status[k]}")
            continue
        if not reference.optimal:
            continue
        if abs(reference.inscribed_radius - recorded.radii[k]) > AGREEMENT:
            differences.append(f"Eq. 18 block {k}: {reference.inscribed_radius} / {recorded.radii[k]}")
        if np.any(np.abs(reference.lower - recorded.lowers[k]) > AGREEMENT) or np.any(
            np.abs(reference.upper - recorded.uppers[k]) > AGREEMENT
        ):
            differences.append(f"Eq. 17 block {k}")
        if (2 * reference.inscribed_radius < min_size) != (2 * deciding.radii[k] < min_size):
            differences.append(f"min-size block {k}")

    # Eq. 8 on the blocks whose measures are optimal (the slicer's path: measures first)
    found, counted = batch.redundant_faces(rows, recorded)
    lps += int(counted.sum())
    for k, faces in enumerate(blocks):
        mask = found[rows.starts[k] : rows.starts[k + 1]]
        expected = highs.redundant_faces(faces, recorded.one(k) if recorded.ok[k] else None)
        if mask.tolist() != expected.tolist():
            differences.append(f"Eq. 8 block {k}: {expected.tolist()} / {mask.tolist()}")

    # Eq. 7 and Eq. 16: several joints against every block
    for polygon in (False, True):
        for _ in range(4):
            for k in range(0, len(blocks), 40):
                group = blocks[k : k + 40]
                joints = [_joint(rng, faces, dim, polygon) for faces in group]
                for faces, joint in zip(group, joints, strict=True):
                    found = batch.intersections(_rows([faces]), joint, polygon)
                    lps += 1
                    if found.certified[0]:
                        certified += 1
                        continue
                    edges = (
                        (joint.extent.edge_normals, joint.extent.edge_offsets) if polygon else (None, None)
                    )
                    reference = highs.intersection(faces, joint.normal, joint.offset, *edges)
                    cuts = reference.optimal and reference.objective < -tolerances.cut
                    if cuts != bool(found.cuts[0]) or reference.status != found.status[0]:
                        differences.append(
                            f"Eq. 7/16: {reference.status} {reference.objective} / {found.s[0]}"
                        )
                    elif reference.optimal and abs(reference.objective - found.s[0]) > AGREEMENT:
                        differences.append(f"Eq. 7/16 s: {reference.objective} / {found.s[0]}")
    assert differences == []
    assert lps >= 12_500
    assert batch.disagreements == 0
    assert batch.confirmed < lps / 3  # the kernel vouched for most decisions itself
    assert certified < lps / 4  # exact arithmetic decided only the doubtful (here sought out)
    print(f"{lps} LPs, {batch.confirmed} confirmed by HiGHS, {certified} decisions certified exactly")
