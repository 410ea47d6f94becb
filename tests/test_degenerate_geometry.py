"""Geometry that stays right when it is nearly degenerate (issue 9).

Hand-countable cases first, then the property suite: seeds 0 to 7 build each family of
``degenerate`` on purpose (a joint through a block's vertex or edge, 1e-10..1e-9 rad off a
face, the same joint twice, on a domain face, slivers 1e-6..1e-10 of the domain thick) in boxes
1 mm to 10 km across up to 1e6 m from the origin, in 2-D and 3-D and every mode, and
``degenerate.check`` asserts the properties. Cases the fuzz script (``benchmarks/
fuzz_geometry.py``) once failed on are replayed from ``tests/data/degenerate-cases``.

Each case has an answer one can count by hand: a joint that only touches a block at a vertex or
along an edge does not cut it (Fig. 10a; Eq. 7 gives ``s = 0`` there), the same joint twice cuts
once, and a domain far from the origin is cut as the same domain at the origin would be.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import Joint, joint_2d, joint_3d
from rockslice_gui.core.geometry.orientation import dip_from_normal, normal_from_dip
from rockslice_gui.core.geometry.tolerance import Tolerances, coordinate_resolution
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks

from degenerate import FAMILIES, Case, RandomChooser, check, make_case
from helpers import thinnest_radius, volume

MODES = ["persistent", "non-persistent", "min-size"]


def _plane(normal, point, index: int = 0) -> Joint:
    """A persistent joint with exactly this normal (normalised) through ``point``."""
    normal = np.asarray(normal, dtype=float)
    normal = normal / np.linalg.norm(normal)
    point = np.asarray(point, dtype=float)
    return Joint(normal=normal, offset=float(normal @ point), centre=point, index=index)


def _slice(lower, upper, joints, mode: str = "persistent"):
    settings = SliceSettings(mode=mode, min_size=1e-9 if mode == "min-size" else 0.0)
    return slice_blocks(box_faces(np.asarray(lower, float), np.asarray(upper, float)), joints, settings)


def _volumes(result) -> list[float]:
    return sorted(volume(block, result) for block in result.final_blocks())


@pytest.mark.parametrize("mode", MODES)
def test_the_same_joint_twice_cuts_the_unit_cube_once(mode):
    joints = [
        joint_3d(90, 0, [0.5, 0.5, 0.5], index=k, extent={"shape": "square", "length": 4}) for k in (0, 1)
    ]
    result = _slice(np.zeros(3), np.ones(3), joints, mode)
    assert _volumes(result) == pytest.approx([0.5, 0.5], rel=1e-12)
    second = result.steps[1]
    assert len(second.cuts) == 0  # the second copy lies in a face of both halves: s = 0, no cut


@pytest.mark.parametrize("corner", [(1, 1, 1), (0, 0, 0), (1, 0, 1)])
def test_a_joint_through_a_vertex_only_does_not_cut(corner):
    corner = np.asarray(corner, dtype=float)
    outward = np.where(corner > 0.5, 1.0, -1.0)
    result = _slice(np.zeros(3), np.ones(3), [_plane(outward, corner)])
    assert len(result.final_blocks()) == 1
    assert result.steps[0].solves[0].s == pytest.approx(0.0, abs=1e-12)


def test_a_joint_along_an_edge_does_not_cut():
    result = _slice(np.zeros(3), np.ones(3), [_plane([1, 1, 0], [1, 1, 0.5])])
    assert len(result.final_blocks()) == 1


def test_a_2d_joint_through_a_corner_only_does_not_cut():
    result = _slice(np.zeros(2), np.ones(2), [_plane([1, 1], [1, 1]), _plane([1, -1], [1, 0], 1)])
    assert len(result.final_blocks()) == 1


@pytest.mark.parametrize("size", [1.0, 1e-3])
def test_a_domain_a_million_metres_away_is_cut_into_eighths(size):
    lower = np.full(3, 1e6)
    upper = lower + size
    centre = (lower + upper) / 2
    joints = [
        joint_3d(0, 0, centre, index=0),
        joint_3d(90, 0, centre, index=1),
        joint_3d(90, 90, centre, index=2),
    ]
    result = _slice(lower, upper, joints)
    volumes = _volumes(result)
    assert len(volumes) == 8
    domain = float(np.prod(upper - lower))
    assert sum(volumes) == pytest.approx(domain, rel=1e-9)
    # each plane is where the rounding of 1e6 + size / 2 put it: an eighth to that rounding
    assert volumes == pytest.approx([domain / 8] * 8, rel=1e-6 if size < 1 else 1e-12)


@pytest.mark.parametrize("dimension", [2, 3])
def test_volumes_of_a_small_far_domain_add_up_when_a_joint_grazes_a_vertex(dimension):
    """A 1 mm domain 1e6 m away, cut through its centre along the axes and then diagonally: the
    diagonal passes a rounding error from the axes' common vertex. The blocks' volumes add up to
    the domain's (computed in centred coordinates, from Qhull's unmerged corners)."""
    lower = np.full(dimension, 1e6)
    upper = lower + 1e-3
    for centre in (lower + 5e-4, (lower + upper) / 2, lower + 3e-4):
        if dimension == 2:
            joints = [
                joint_2d(0, centre, index=0),
                joint_2d(90, centre, index=1),
                joint_2d(45, centre, index=2),
            ]
        else:
            joints = [joint_3d(0, 0, centre, index=0), joint_3d(90, 0, centre, index=1),
                      joint_3d(90, 90, centre, index=2), joint_3d(54.7356, 45, centre, index=3)]  # fmt: skip
        result = _slice(lower, upper, joints)
        assert sum(_volumes(result)) == pytest.approx(float(np.prod(upper - lower)), rel=1e-9)
        assert thinnest_radius(result) > result.tolerances.cut


def test_a_joint_through_a_far_vertex_does_not_cut_off_a_rounding_error():
    """At 1e6 m a joint's offset (Eq. 4) is rounded to 1.2e-10 m, more than 1e-9 of a 1 mm
    domain's diagonal: a joint through the domain's corner misses it by a rounding error, and
    the tolerance (at least the coordinates' resolution) must not read that as a cut."""
    lower = np.full(3, 1e6)
    upper = lower + 1e-3
    rng = np.random.default_rng(9)
    for index in range(40):
        outward = rng.uniform(0.05, 1.0, 3)  # supports the box at its upper corner
        result = _slice(lower, upper, [_plane(outward, upper, index)])
        assert len(result.final_blocks()) == 1, outward


def test_the_cut_tolerance_is_never_finer_than_the_coordinates():
    near = Tolerances.for_domain(np.zeros(3), np.ones(3))
    assert near.relative_cut == 1e-9
    far = Tolerances.for_domain(np.full(3, 1e6), np.full(3, 1e6 + 1e-3))
    resolution = coordinate_resolution(np.full(3, 1e6), np.full(3, 1e6 + 1e-3))
    assert resolution >= 4 * np.spacing(1e6)
    assert far.cut == pytest.approx(resolution, rel=1e-12)  # 1e-9 of 1.7 mm is finer
    assert far.cut == pytest.approx(far.relative_cut * far.length)


@pytest.mark.parametrize("dip", [0.0, 1e-9, 1e-6, 1e-3, 45.0, 90 - 1e-6, 90.0])
@pytest.mark.parametrize("dip_direction", [0.0, 1e-12, 90.0, 180.0, 270.0, 360.0 - 1e-9])
def test_dip_from_normal_inverts_eq_3_near_horizontal_and_vertical(dip, dip_direction):
    found_dip, found_direction = dip_from_normal(normal_from_dip(dip, dip_direction))
    assert found_dip == pytest.approx(dip, rel=1e-9, abs=1e-12)
    assert 0.0 <= found_direction < 360.0
    if dip > 0:
        turn = (found_direction - dip_direction + 180.0) % 360.0 - 180.0
        assert turn == pytest.approx(0.0, abs=1e-6)


def test_dip_direction_of_a_normal_a_rounding_error_west_of_north_is_below_360():
    dip, dip_direction = dip_from_normal(np.array([-1.0, 1e-18, 0.0]))
    assert dip == 90.0
    assert 0.0 <= dip_direction < 360.0


# ---- properties, on configurations built to be degenerate ---------------------------------------

SEEDS = range(8)
"""The examples of each family: seeded, so the same on every run whatever else it imported (a
derandomized hypothesis run's examples were not: it mixes in constants from every loaded module)."""


# a 2-D edge is a face: the parallel and domain-face families cover it
COMBINATIONS = [(f, d) for f in FAMILIES for d in (2, 3) if (f, d) != ("edge", 2)]


@pytest.mark.parametrize(("family", "dimension"), COMBINATIONS, ids=[f"{f}-{d}d" for f, d in COMBINATIONS])
def test_nearly_degenerate_joints_keep_every_property(family, dimension):
    for seed in SEEDS:
        case = make_case(RandomChooser(seed), family, dimension)
        assert check(case) == [], case.to_json()  # a failure prints its case as JSON


REGRESSIONS = sorted((Path(__file__).parent / "data" / "degenerate-cases").glob("*.json"))


@pytest.mark.parametrize("path", REGRESSIONS, ids=[p.stem for p in REGRESSIONS])
def test_a_case_the_fuzzer_once_failed_on_keeps_every_property(path):
    assert check(Case.from_json(path.read_text())) == []
