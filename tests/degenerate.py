"""Nearly degenerate slicing cases built on purpose, and the properties every one must keep.

Shared by the property suite (``tests/test_degenerate_geometry.py``, seeds 0 to 7 of each
family) and the fuzz script (``benchmarks/fuzz_geometry.py``, seed after seed until time is up):
both draw their choices through a ``Chooser`` (``RandomChooser``, numpy's seeded generator, so
a case depends on its seed alone, never on what else a run imported), and a failing case is
written out as plain JSON (``Case.to_json``) that replays exactly.

A case is a box domain (1 mm to 10 km across, at the origin or up to 1e6 m from it), a few
ordinary joints, then one or two joints of a *family* placed against the blocks the ordinary
joints made (section 2.2, Fig. 10a):

* ``vertex``: through a vertex of a block, supporting it there or crossing it;
* ``edge``: through an edge of a block (3-D), or along a face of one (2-D);
* ``parallel``: within 1e-10..1e-9 rad of parallel to a face, through a point of that face;
* ``duplicate``: the same plane as an earlier joint, twice;
* ``domain-face``: in the plane of a domain face, as a joint or a boundary joint;
* ``sliver``: parallel to an earlier joint, 1e-6 (down to 1e-10) of the domain away.

``check`` slices the case and lists what is wrong: a crash, a block whose inscribed radius
(Eq. 18) is not positive, volumes that do not add up to the domain's within 1e-9, two blocks
that overlap, or an LP that did not end optimal without being in the step log as a refusal
(or that cut).
"""

from __future__ import annotations

import json
import math
import traceback
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, Protocol

import numpy as np

from rockslice_gui.core.geometry.block import box_faces
from rockslice_gui.core.geometry.joint import FaceKind, Joint, segment_extent, square_extent
from rockslice_gui.core.geometry.vertices import geometry_of
from rockslice_gui.core.slicing.result import SliceResult
from rockslice_gui.core.slicing.settings import SliceSettings
from rockslice_gui.core.slicing.slicer import slice_blocks
from rockslice_gui.core.slicing.steplog import JointStep

from helpers import overlapping_pairs, volume

__all__ = [
    "FAMILIES",
    "Case",
    "Chooser",
    "RandomChooser",
    "check",
    "check_result",
    "joint_of",
    "make_case",
    "run_case",
]

FAMILIES = ("vertex", "edge", "parallel", "duplicate", "domain-face", "sliver")
MODES = ("persistent", "non-persistent", "min-size")
VOLUME_RTOL = 1e-9


class Chooser(Protocol):
    """Where a builder's choices come from (a seeded generator: ``RandomChooser``)."""

    def integer(self, low: int, high: int) -> int:
        """An integer in ``low..high`` (both included)."""

    def uniform(self, low: float, high: float) -> float:
        """A float in ``[low, high]``."""

    def choice(self, options: Sequence[Any]) -> Any:
        """One of ``options``."""


class RandomChooser:
    """Choices from ``numpy.random.default_rng(seed)``."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def integer(self, low: int, high: int) -> int:
        return int(self.rng.integers(low, high + 1))

    def uniform(self, low: float, high: float) -> float:
        return float(self.rng.uniform(low, high))

    def choice(self, options: Sequence[Any]) -> Any:
        return options[int(self.rng.integers(len(options)))]


@dataclass
class Case:
    """One slicing case, exactly: the box, the settings and every joint's plane ``normal . x =
    offset`` (Eq. 4) with its centre, its extent (a square of side ``length`` in 3-D, a segment
    in 2-D; ``None`` is persistent) and its kind."""

    family: str
    dimension: int
    lower: list[float]
    upper: list[float]
    mode: str
    min_size: float
    joints: list[dict] = field(default_factory=list)
    note: str = ""
    redundancy: str = "end"

    def to_json(self) -> str:
        return json.dumps(asdict(self), indent=1)

    @classmethod
    def from_json(cls, text: str) -> Case:
        return cls(**json.loads(text))

    @property
    def domain_volume(self) -> float:
        return float(np.prod(np.asarray(self.upper) - np.asarray(self.lower)))


def joint_of(spec: dict, index: int) -> Joint:
    """The ``Joint`` a case's joint entry describes (its extent laid out in a frame of its normal)."""
    normal = np.asarray(spec["normal"], dtype=float)
    centre = np.asarray(spec["centre"], dtype=float)
    extent = None
    if spec.get("length") is not None:
        frame = _frame(normal)
        if len(normal) == 3:
            extent = square_extent(frame, centre, float(spec["length"]))
        else:
            extent = segment_extent(frame, centre, float(spec["length"]))
    kind = FaceKind.from_label(spec.get("kind", "joint"))
    return Joint(
        normal=normal, offset=float(spec["offset"]), centre=centre, kind=kind, extent=extent, index=index
    )


def _frame(normal: np.ndarray) -> np.ndarray:
    """Columns spanning the joint plane, then the normal (the role of Eq. 13's ``Q``)."""
    if len(normal) == 2:
        return np.column_stack([[normal[1], -normal[0]], normal])
    helper = np.eye(3)[int(np.argmin(np.abs(normal)))]
    s = np.cross(normal, helper)
    s /= np.linalg.norm(s)
    return np.column_stack([s, np.cross(normal, s), normal])


def run_case(case: Case) -> SliceResult:
    """Slice a case in its mode."""
    settings = SliceSettings(mode=case.mode, min_size=case.min_size, redundancy=case.redundancy)
    domain = box_faces(np.asarray(case.lower), np.asarray(case.upper))
    return slice_blocks(domain, [joint_of(spec, k) for k, spec in enumerate(case.joints)], settings)


# ---- building cases ---------------------------------------------------------------------------


def _unit(vector: np.ndarray) -> np.ndarray:
    return vector / np.linalg.norm(vector)


def _random_unit(choose: Chooser, dimension: int) -> np.ndarray:
    while True:
        vector = np.array([choose.uniform(-1.0, 1.0) for _ in range(dimension)])
        if 0.1 < np.linalg.norm(vector) <= 1.0:
            return _unit(vector)


def _spec(normal: np.ndarray, point: np.ndarray, length: float | None, kind: str = "joint") -> dict:
    normal = _unit(np.asarray(normal, dtype=float))
    point = np.asarray(point, dtype=float)
    return {
        "normal": normal.tolist(),
        "offset": float(normal @ point),
        "centre": point.tolist(),
        "length": length,
        "kind": kind,
    }


def _length(choose: Chooser, size: float) -> float | None:
    """A persistent joint, or an extent from a third of the domain to larger than it."""
    return choose.choice([None, size * choose.uniform(0.3, 2.0)])


def make_case(choose: Chooser, family: str | None = None, dimension: int | None = None) -> Case:
    """A case of ``family`` (chosen if ``None``): a box 1 mm to 10 km across at the origin or up
    to 1e6 m away, one to five ordinary joints, then the family's degenerate joints (once or twice)."""
    family = family or choose.choice(FAMILIES)
    dimension = dimension or choose.choice([2, 3])
    if family == "edge" and dimension == 2:
        family = "parallel" if choose.integer(0, 1) else "domain-face"
    size = 10.0 ** choose.uniform(-3.0, 4.0)
    shift = choose.choice([0.0, 0.0, 1e3, 1e6, -1e6])
    lower = np.array([shift + size * choose.uniform(-1.0, 1.0) for _ in range(dimension)])
    upper = lower + np.array([size * choose.uniform(0.5, 1.5) for _ in range(dimension)])
    mode = choose.choice(MODES)
    min_size = size * choose.choice([1e-9, 1e-3, 0.05]) if mode == "min-size" else 0.0
    extent = upper - lower
    joints = []
    for _ in range(choose.integer(1, 5)):
        point = lower + extent * np.array([choose.uniform(0.1, 0.9) for _ in range(dimension)])
        joints.append(_spec(_random_unit(choose, dimension), point, _length(choose, size)))
    case = Case(family, dimension, lower.tolist(), upper.tolist(), mode, min_size, joints)
    case.redundancy = choose.choice(["end", "end", "each-step"])
    for _ in range(choose.integer(1, 2)):  # a second degenerate joint meets the first one's blocks
        _add_family(choose, case, size)
    return case


def _add_family(choose: Chooser, case: Case, size: float) -> None:
    lower, upper = np.asarray(case.lower), np.asarray(case.upper)
    dim = case.dimension
    if case.family == "duplicate":
        copied = dict(choose.choice(case.joints))
        copied["length"] = choose.choice([copied["length"], None, size * choose.uniform(0.3, 2.0)])
        case.joints.append(copied)
        if choose.integer(0, 1):
            case.joints.append(dict(copied))
        return
    if case.family == "domain-face":
        axis, top = choose.integer(0, dim - 1), choose.integer(0, 1)
        normal = np.eye(dim)[axis] * (1.0 if top else -1.0)
        point = lower + (upper - lower) * np.array([choose.uniform(0.2, 0.8) for _ in range(dim)])
        point[axis] = upper[axis] if top else lower[axis]
        normal = _tilted(choose, normal, choose.choice([0.0, 0.0, 1e-10, 1e-9]))
        kind = choose.choice(["joint", "boundary"])
        case.joints.append(_spec(normal, point, _length(choose, size), kind))
        return
    if case.family == "sliver":
        base = choose.choice(case.joints)
        normal = np.asarray(base["normal"])
        gap = float(np.linalg.norm(upper - lower)) * choose.choice([1e-6, 1e-7, 1e-8, 1e-9, 1e-10])
        for sign in (1.0, -1.0)[: choose.integer(1, 2)]:
            point = np.asarray(base["centre"]) + sign * gap * normal
            case.joints.append(_spec(normal, point, _length(choose, size)))
        return
    # vertex, edge, parallel: against a block the ordinary joints made, in the case's mode
    result = run_case(case)
    block = choose.choice(result.final_blocks())
    geometry = geometry_of(block, result.tolerances)
    faces = block.faces
    if case.family == "vertex":
        k = choose.integer(0, len(geometry.vertices) - 1)
        vertex = geometry.vertices[k]
        touching = np.abs(vertex @ faces.normals.T - faces.offsets) <= result.tolerances.vertex
        support = _unit(faces.normals[touching].sum(axis=0)) if touching.any() else _random_unit(choose, dim)
        normal = choose.choice([support, _random_unit(choose, dim), _tilted(choose, support, 1e-9)])
        case.joints.append(_spec(normal, vertex, _length(choose, size)))
        case.note = f"through vertex {vertex.tolist()} of block {block.id}"
        return
    face, loop = choose.choice(geometry.face_loops)
    points = geometry.vertices[list(loop)]
    if case.family == "edge":
        j = choose.integer(0, len(points) - 1)
        p, q = points[j], points[(j + 1) % len(points)]
        along = _unit(q - p)
        normal = _random_unit(choose, dim)
        normal = _unit(normal - (normal @ along) * along)
        if choose.integer(0, 1):  # supporting: between the two faces that meet there
            normal = _unit(faces.normals[face] + normal * choose.uniform(0.0, 0.5))
            normal = _unit(normal - (normal @ along) * along)
        case.joints.append(_spec(normal, (p + q) / 2, _length(choose, size)))
        case.note = f"along the edge {p.tolist()} - {q.tolist()} of block {block.id}"
        return
    # parallel: a face tilted by 1e-10..1e-9 rad about a point of it
    point = points.mean(axis=0)
    angle = 10.0 ** choose.uniform(-10.0, -9.0)
    case.joints.append(_spec(_tilted(choose, faces.normals[face], angle), point, _length(choose, size)))
    case.note = f"{angle:.3g} rad off face {face} of block {block.id}"


def _tilted(choose: Chooser, normal: np.ndarray, angle: float) -> np.ndarray:
    """``normal`` turned by ``angle`` radians towards a direction perpendicular to it."""
    if angle == 0.0:
        return np.asarray(normal, dtype=float)
    other = _random_unit(choose, len(normal))
    other = other - (other @ normal) * normal
    if np.linalg.norm(other) < 1e-3:
        other = np.roll(normal, 1) - (np.roll(normal, 1) @ normal) * normal
    other = _unit(other)
    return _unit(math.cos(angle) * normal + math.sin(angle) * other)


# ---- checking them ----------------------------------------------------------------------------


def check_result(result: SliceResult, domain_volume: float) -> list[str]:
    """What is wrong with a finished slicing, as sentences (empty when nothing is):

    every block solid (Eq. 18 radius > 0, optimal measures, a Qhull geometry), the volumes
    adding up to ``domain_volume`` within ``VOLUME_RTOL``, no two blocks sharing an inscribed
    ball of radius above the cut tolerance, and every Eq. 7 / 16 LP that did not end optimal
    named in its step's refusals and not cut.
    """
    problems: list[str] = []
    blocks = result.final_blocks()
    total = 0.0
    for block in blocks:
        radius = block.inscribed_radius
        if radius is None or not radius > 0.0:
            problems.append(f"block {block.id} has inscribed radius {radius}")
            continue
        if block.measures is None or not block.measures.optimal:
            problems.append(f"block {block.id}'s measures ended {getattr(block.measures, 'status', None)!r}")
        try:
            total += volume(block, result)
        except ValueError as error:
            problems.append(f"block {block.id} (radius {radius:.3g}) has no geometry: {error}")
    if not problems and abs(total - domain_volume) > VOLUME_RTOL * domain_volume:
        problems.append(f"volumes add up to {total!r}, the domain's is {domain_volume!r}")
    problems += [
        f"blocks {a} and {b} overlap: a ball of radius {r:.3g}"
        for a, b, r in overlapping_pairs(result, blocks)
    ]
    for step in result.steps:
        if not isinstance(step, JointStep):
            continue
        refused = {(r.block, r.reason) for r in step.refusals}
        refused_blocks = {r.block for r in step.refusals}
        parents = {cut.parent for cut in step.cuts}
        for solve in step.solves:
            if solve.status == "optimal":
                # the recorded slack is the witness of the decision (Eq. 7 / 16): a cut exactly
                # when s < -cut, unless the cut was refused for another reason
                # (at the threshold itself, within rounding of the scaling, either way is right)
                tolerance = result.tolerances.cut
                cut = solve.s < -tolerance
                tie = abs(solve.s + tolerance) <= 1e-9 * tolerance
                if (
                    (solve.block in parents) != cut
                    and not tie
                    and not (cut and solve.block in refused_blocks)
                ):
                    problems.append(
                        f"step {step.step}: block {solve.block} has s = {solve.s:.3g} "
                        f"(cut tolerance {result.tolerances.cut:.3g}) but was "
                        f"{'' if solve.block in parents else 'not '}cut"
                    )
                continue
            if (solve.block, "lp-not-optimal") not in refused:
                problems.append(
                    f"step {step.step}: Eq. 7/16 on block {solve.block} ended {solve.status!r} unreported"
                )
            if solve.block in parents:
                problems.append(
                    f"step {step.step}: block {solve.block} was cut by an LP that ended {solve.status!r}"
                )
    return problems


def check(case: Case) -> list[str]:
    """Slice ``case`` and list what is wrong (``check_result``); a crash is one problem."""
    try:
        result = run_case(case)
    except Exception as error:  # the property is "no crash": report it, with where it happened
        where = traceback.extract_tb(error.__traceback__)[-1]
        return [f"crash: {type(error).__name__}: {error} ({where.filename}:{where.lineno})"]
    return check_result(result, case.domain_volume)
