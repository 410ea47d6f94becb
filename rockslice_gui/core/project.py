"""Project files: ``*.rockslice.json``, format ``rockslice-project`` version 1 (DESIGN.md section 4).

``load_project`` reads and validates a file, ``parse_project`` validates an already parsed
document, ``save_project`` writes one atomically, and ``run_project`` slices it. Validation is
strict: every problem is an ``InputError`` naming the file, the field path (``joints[3].dip``) and
the value; unknown keys are refused so that a typo never passes silently.

The ``Project`` keeps the validated document itself as ``raw`` and saves exactly that, so a file
that is loaded and saved again keeps its key order and its numbers as written.

Explicit joints may name their set with ``"set"``: a whole number ``k >= 0`` is set ``k`` (as
``joint_sets[k]``), and each distinct string label gets the next free set index after every
numbered set and every entry of ``joint_sets``, in order of first appearance.
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from .block import Faces, box_faces
from .joint import FaceKind, Joint, joint_2d, joint_3d
from .jsonfile import read_json, write_json_atomic
from .sequence import SEQUENCES, order_joints
from .settings import MODES, REDUNDANCY, SliceSettings
from .slicer import SliceResult, slice_blocks
from .validate import Field, Interval

__all__ = [
    "DEFAULT_SEQUENCE",
    "FORMAT",
    "SETTING_NAMES",
    "VERSION",
    "Project",
    "check_setting",
    "load_project",
    "parse_project",
    "run_project",
    "save_project",
    "with_settings",
]

FORMAT = "rockslice-project"
VERSION = 1
DEFAULT_SEQUENCE = "as-listed"

_TOP_KEYS = (
    "format",
    "version",
    "title",
    "description",
    "dimension",
    "domain",
    "settings",
    "joint_sets",
    "joints",
    "excavations",
)
_JOINT_COMMON_KEYS = ("point", "extent", "kind", "boundary_side", "friction", "cohesion", "set")
_JOINT_KEYS = {3: ("dip", "dip_direction", *_JOINT_COMMON_KEYS), 2: ("angle", *_JOINT_COMMON_KEYS)}
_EXTENT_KEYS = {
    "square": ("shape", "length"),
    "rectangle": ("shape", "length", "width"),
    "polygon": ("shape", "sides", "radius"),
}
_AXES = "xyz"
_KINDS = tuple(kind.label for kind in FaceKind if kind != FaceKind.DOMAIN)  # joint, boundary, construction
_SIDES = ("below", "above")

_NON_NEGATIVE = Interval(low=0.0)
_POSITIVE = Interval(low=0.0, low_closed=False)
_DIP = Interval(0.0, 90.0)
_DIP_DIRECTION = Interval(0.0, 360.0, high_closed=False)
_ANGLE = Interval(0.0, 180.0, high_closed=False)
_FRICTION = Interval(0.0, 90.0, high_closed=False)
_SIDES_OF_POLYGON = Interval(low=3.0)

# How each setting is read; the slicer's own settings are those ``SliceSettings`` has.
_SETTING_READERS = {
    "mode": lambda f: f.choice(MODES),
    "min_size": lambda f: f.number(_NON_NEGATIVE),
    "max_aspect": lambda f: f.number(Interval(low=1.0, low_closed=False), nullable=True),
    "bounding_spheres": lambda f: f.boolean(),
    "redundancy": lambda f: f.choice(REDUNDANCY),
    "sequence": lambda f: f.choice(SEQUENCES),
    "seed": lambda f: f.integer(_NON_NEGATIVE, nullable=True),
    "max_blocks": lambda f: f.integer(Interval(low=1.0)),
}
SETTING_NAMES = tuple(_SETTING_READERS)
_PROJECT_SETTINGS = ("sequence", "seed")


@dataclass(frozen=True, eq=False)
class Project:
    """A validated project.

    ``joints`` are in the order listed, ``joints[i].index == i``; the slicing order comes from
    ``sequence`` (``run_project``). ``excavations`` are convex zones as half-spaces. ``joint_sets``
    is kept as written (generating joints from it is not done here). ``raw`` is the validated
    document, which ``save_project`` writes; ``source`` names the file in messages.
    """

    title: str
    description: str
    dimension: int
    domain_lower: np.ndarray
    domain_upper: np.ndarray
    settings: SliceSettings
    sequence: str
    seed: int | None
    joints: list[Joint]
    excavations: list[Faces]
    joint_sets: list[dict]
    raw: dict
    source: str = ""


def check_setting(name: str, value: Any, *, source: str = "", path: str | None = None) -> Any:
    """The setting ``name`` (a key of ``settings``) read from ``value``, or ``InputError``.

    ``path`` names the value in messages (``settings.<name>`` by default; the command line
    passes its option, e.g. ``--min-size``).
    """
    field = Field(source, f"settings.{name}" if path is None else path, value)
    if name not in _SETTING_READERS:
        field.fail("is not a known setting", show_value=False)
    return _SETTING_READERS[name](field)


def _check_format_and_version(root: Field) -> None:
    """Refuse other formats and other versions before looking at anything else."""
    file_format = root.child("format")
    if file_format.text() != FORMAT:
        file_format.fail(f'is not "{FORMAT}" (this is not a rockslice project file)')
    version = root.child("version")
    number = version.integer()
    if number > VERSION:
        version.fail(f"is newer than this program understands ({VERSION})")
    if number < VERSION:
        version.fail(f"is not a valid version (this program reads version {VERSION})")


def _box(field: Field, dimension: int) -> tuple[np.ndarray, np.ndarray]:
    """An axis-aligned box ``{"min": [...], "max": [...]}`` with min < max on every axis."""
    field.only_keys(("min", "max"))
    what = f"the project is {dimension}-D"
    lower = field.child("min").vector(dimension, what=what)
    upper = field.child("max").vector(dimension, what=what)
    for axis in range(dimension):
        if not lower[axis] < upper[axis]:
            field.fail(
                f"min must be less than max in every axis ({_AXES[axis]}: min {lower[axis]:g},"
                f" max {upper[axis]:g})",
                show_value=False,
            )
    return lower, upper


def _settings(field: Field) -> dict[str, Any]:
    """The settings given in the file (absent ones are left to their defaults)."""
    if field.missing:
        return {}
    field.only_keys(SETTING_NAMES)
    return {name: _SETTING_READERS[name](field.child(name)) for name in field.mapping()}


def _extent_3d(field: Field) -> dict[str, Any]:
    """A 3-D joint's polygon, as ``joint_3d`` takes it: square, rectangle or regular polygon."""
    field.mapping()
    shape = field.child("shape").choice(tuple(_EXTENT_KEYS))
    field.only_keys(_EXTENT_KEYS[shape])
    extent: dict[str, Any] = {"shape": shape}
    for key in _EXTENT_KEYS[shape][1:]:
        if key == "sides":
            extent[key] = field.child(key).integer(_SIDES_OF_POLYGON)
        else:
            extent[key] = field.child(key).number(_POSITIVE)
    return extent


def _extent_2d(field: Field) -> float:
    """A 2-D joint's trace length."""
    field.only_keys(("length",))
    return field.child("length").number(_POSITIVE)


def _set_label(field: Field) -> int | str | None:
    """A joint's ``set``: a whole number >= 0, a non-empty string, or absent."""
    if field.missing:
        return None
    if isinstance(field.value, str):
        if not field.value:
            field.fail("must not be empty")
        return field.value
    if isinstance(field.value, bool) or not isinstance(field.value, int | float):
        field.fail("must be a set number or a set name")
    return field.integer(_NON_NEGATIVE)


def _set_indices(labels: list[int | str | None], joint_set_count: int) -> list[int | None]:
    """Set indices for the joints' labels (see the module docstring)."""
    numbered = [label for label in labels if isinstance(label, int)]
    next_free = max([*numbered, joint_set_count - 1], default=-1) + 1
    names: dict[str, int] = {}
    for label in labels:
        if isinstance(label, str) and label not in names:
            names[label] = next_free + len(names)
    return [names[label] if isinstance(label, str) else label for label in labels]


def _joint(field: Field, index: int, joint_set: int | None, lower: np.ndarray, upper: np.ndarray) -> Joint:
    """One explicit joint (3-D: dip, dip direction; 2-D: angle) through a point in the domain."""
    dimension = len(lower)
    other = 5 - dimension
    for key in field.mapping():
        if key in _JOINT_KEYS[other] and key not in _JOINT_KEYS[dimension]:
            field.child(key).fail(f"is for {other}-D joints (the project is {dimension}-D)", show_value=False)
    field.only_keys(_JOINT_KEYS[dimension])
    point_field = field.child("point")
    point = point_field.vector(dimension, what=f"the project is {dimension}-D")
    if np.any(point < lower) or np.any(point > upper):
        point_field.fail("is outside the domain")
    extent_field = field.child("extent")
    has_extent = not (extent_field.missing or extent_field.value is None)
    properties = {
        "kind": FaceKind.from_label(field.child("kind").choice(_KINDS, default="joint")),
        "boundary_side": field.child("boundary_side").choice(_SIDES, default="below"),
        "friction": field.child("friction").number(_FRICTION, default=30.0),
        "cohesion": field.child("cohesion").number(_NON_NEGATIVE, default=0.0),
        "index": index,
        "joint_set": joint_set,
    }
    if dimension == 3:
        dip = field.child("dip").number(_DIP)
        dip_direction = field.child("dip_direction").number(_DIP_DIRECTION)
        extent = _extent_3d(extent_field) if has_extent else None
        return joint_3d(dip, dip_direction, point, extent, **properties)
    angle = field.child("angle").number(_ANGLE)
    length = _extent_2d(extent_field) if has_extent else None
    return joint_2d(angle, point, length, **properties)


def _joints(field: Field, joint_set_count: int, lower: np.ndarray, upper: np.ndarray) -> list[Joint]:
    """The explicit joints, ``index`` = position; set labels are resolved across all of them first."""
    entries = field.items(default=[])
    for entry in entries:
        entry.mapping()
    labels = [_set_label(entry.child("set")) for entry in entries]
    sets = _set_indices(labels, joint_set_count)
    return [_joint(entry, i, sets[i], lower, upper) for i, entry in enumerate(entries)]


def _zone_faces(normals: np.ndarray, offsets: np.ndarray) -> Faces:
    """Half-spaces of an excavation zone, marked as domain faces (they belong to no joint)."""
    count = len(offsets)
    return Faces(
        normals=normals,
        offsets=offsets,
        kinds=np.full(count, np.int8(FaceKind.DOMAIN), dtype=np.int8),
        joints=np.full(count, -1, dtype=np.int32),
        friction=np.zeros(count),
        cohesion=np.zeros(count),
    )


def _hull(field: Field, dimension: int) -> Faces:
    """The convex hull of ``{"vertices": [[...], ...]}`` as unit-normal half-spaces."""
    field.only_keys(("vertices",))
    vertices_field = field.child("vertices")
    corners = vertices_field.items(minimum=dimension + 1, what=f"points ({dimension}-D)")
    points = np.array([corner.vector(dimension, what=f"the project is {dimension}-D") for corner in corners])
    try:
        hull = ConvexHull(points)
    except QhullError:
        vertices_field.fail(f"do not enclose {'an area' if dimension == 2 else 'a volume'}", show_value=False)
    # Qhull triangulates, so one flat side may come as several facets with the same plane.
    scale = max(float(np.max(np.abs(points))), 1.0)
    equations = hull.equations
    key = np.round(np.column_stack([equations[:, :-1], equations[:, -1] / scale]), 9)
    _, first = np.unique(key, axis=0, return_index=True)
    unique = equations[np.sort(first)]
    return _zone_faces(unique[:, :-1], -unique[:, -1])


def _excavation(field: Field, dimension: int) -> Faces:
    """An excavation zone: a box or the convex hull of given vertices."""
    keys = field.mapping()
    if "vertices" in keys:
        return _hull(field, dimension)
    if "min" in keys or "max" in keys:
        return box_faces(*_box(field, dimension))
    field.fail('must be a box {"min": [...], "max": [...]} or a convex zone {"vertices": [...]}')


def _joint_sets(field: Field) -> list[dict]:
    """The joint sets as written; only their shape (objects) and finite numbers are checked here."""
    entries = field.items(default=[])
    for entry in entries:
        entry.mapping()
        entry.finite_everywhere()
    return [entry.value for entry in entries]


def parse_project(data: Any, source: str) -> Project:
    """Validate a parsed project document; ``source`` names it in error messages."""
    root = Field(source, "", data)
    if not isinstance(data, dict):
        root.fail("must contain a JSON object {...} at the top level", show_value=False)
    _check_format_and_version(root)
    root.only_keys(_TOP_KEYS)
    dimension = root.child("dimension").choice((2, 3))
    lower, upper = _box(root.child("domain"), dimension)
    given = _settings(root.child("settings"))
    joint_sets = _joint_sets(root.child("joint_sets"))
    excavations = [_excavation(entry, dimension) for entry in root.child("excavations").items(default=[])]
    return Project(
        title=root.child("title").text(default=""),
        description=root.child("description").text(default=""),
        dimension=int(dimension),
        domain_lower=lower,
        domain_upper=upper,
        settings=SliceSettings(**{k: v for k, v in given.items() if k not in _PROJECT_SETTINGS}),
        sequence=given.get("sequence", DEFAULT_SEQUENCE),
        seed=given.get("seed"),
        joints=_joints(root.child("joints"), len(joint_sets), lower, upper),
        excavations=excavations,
        joint_sets=joint_sets,
        raw=copy.deepcopy(data),
        source=source,
    )


def load_project(path: str | os.PathLike[str]) -> Project:
    """Read and validate a project file; errors name the file as given."""
    return parse_project(read_json(path), str(path))


def save_project(project: Project | dict, path: str | os.PathLike[str]) -> None:
    """Write a project (or a project document, validated first) atomically to ``path``."""
    if not isinstance(project, Project):
        project = parse_project(project, str(path))
    write_json_atomic(path, project.raw)


def with_settings(project: Project, overrides: dict[str, Any]) -> Project:
    """The project with some settings replaced (keys as in the file's ``settings``), re-validated."""
    document = copy.deepcopy(project.raw)
    document["settings"] = {**document.get("settings", {}), **overrides}
    return parse_project(document, project.source)


def run_project(project: Project, overrides: dict[str, Any] | None = None) -> SliceResult:
    """Slice the project's domain by its joints, in the order its sequence gives."""
    if overrides:
        project = with_settings(project, overrides)
    joints = order_joints(project.joints, project.sequence)
    domain = box_faces(project.domain_lower, project.domain_upper)
    return slice_blocks(domain, joints, project.settings, project.excavations)
