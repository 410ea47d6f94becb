"""Joint sets: the ``joint_sets`` of a project file, validated, and the joints they generate.

Engineers describe a rock mass by joint sets rather than joint by joint. Each entry of a
project's ``joint_sets`` list is one set (keys other than these are refused)::

    {"name": "A",                        # required, unique; an explicit joint's "set" may name it
     "colour": "#1f77b4",                # optional "#rrggbb"; default: a palette colour by position
     "kind": "joint",                    # joint | boundary | construction (default joint)
     "boundary_side": "below",           # below | above; boundary sets only (default below)
     "friction": 30, "cohesion": 0,      # as for explicit joints (defaults 30 and 0)
     "dip": 8, "dip_direction": 122,     # 3-D mean orientation; 2-D uses "angle" in [0, 180)
     "kappa": 50,                        # optional Fisher (3-D) / von Mises (2-D) concentration > 0;
                                         #   absent or null: every joint has the mean orientation
     "placement": {"method": "spacing", "spacing": 2.0, "origin": [x, y, z]}
                | {"method": "exponential", "mean_spacing": 2.0}
                | {"method": "poisson", "density": 0.001} | {"method": "poisson", "count": 300},
     "size": {"distribution": "fixed", "value": 5}
           | {"distribution": "lognormal", "mean": 5, "sd": 1}
           | {"distribution": "exponential", "mean": 5}
           | {"distribution": "power-law", "exponent": 2.5, "min": 1, "max": 20},
                                         # absent or null: persistent joints
     "shape": "square",                  # 3-D only: square (default) | rectangle | polygon
     "aspect": 0.5,                      # rectangle only: width / length, > 0
     "sides": 6}                         # polygon only: whole number >= 3

**Placement.** ``spacing``: parallel planes ``spacing`` apart along the set's mean normal, one of
them through ``origin`` (default: the domain centre), every one that cuts the domain
(``distributions.spacing_offsets``). ``exponential``: a 1-D Poisson process along the mean normal,
gaps negative-exponential with mean ``mean_spacing`` (``exponential_offsets``). With scatter each
plane draws its own orientation and passes through the point where the mean-normal line through
the origin (the domain centre when there is none) meets the unscattered plane; a scattered plane
that misses the domain is dropped. Each plane gets one joint. A sized joint is centred at a
point drawn uniformly on its plane's section of the domain, so the joints of a set spread over
the domain as the planes do, rather than in one line across it. A sized joint of a ``spacing``
set that gives an ``origin``, and every persistent joint, is centred at the point of its plane
*inside the domain* nearest the origin (the foot of the origin on the plane whenever that lies
in the domain): the origin puts such a set where it belongs.
``poisson``: joint centres uniform in the domain (``poisson_centres``), ``density`` per unit volume
(area in 2-D) or exactly ``count`` of them; each joint draws its own orientation if scattered.

**Size.** The sampled size is the square's side, the rectangle's length along strike (its width
along dip is ``aspect`` times that), the regular polygon's inscribed-disc radius (its edges touch
that circle, Fig. 14a) and a 2-D joint's trace length.

**Reproducibility.** Set ``i`` draws from its own stream,
``np.random.default_rng(np.random.SeedSequence([seed, i]))`` with ``seed = settings.seed`` (0 when
absent or null): placement first, then orientations, then sizes, then the centres of sized
joints on planes. Editing one set never changes the joints of another, and the same file always
gives the same joints.

**Safety limit.** Before anything is drawn, the expected number of joints is added up set by set
(``expected_joint_count``), after the project's explicit joints; past ``settings.max_joints``
(default 200,000, at most ``limits.MAX_JOINTS_CEILING``) the file is refused with the count it
would have made. At most ``limits.MAX_JOINT_SETS`` sets are read.

Kind, face properties and the set's index reach every joint (``Joint.joint_set``); so the
``by-set``, ``alternating`` and ``largest-first`` sequences of section 2.5 apply to generated
joints as to explicit ones (Fig. 16/19 genesis order, Fig. 21 alternating sets).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, NoReturn

import numpy as np

from .clipping import joint_shape_in_box
from .distributions import (
    SIZE_DISTRIBUTIONS,
    expected_plane_count,
    expected_poisson_count,
    exponential_offsets,
    fisher_poles,
    offset_range,
    poisson_centres,
    sample_sizes,
    spacing_offsets,
    uniform_point_in_shape,
    von_mises_angles,
)
from .joint import FaceKind, Joint
from .jointfields import (
    NON_NEGATIVE,
    POLYGON_SIDES,
    POSITIVE,
    build_joint,
    face_properties,
    normal_of,
    orientation,
    refuse_other_dimension,
)
from .limits import MAX_JOINT_SETS, MAX_LENGTH
from .orientation import dip_from_normal
from .tolerance import Tolerances
from .validate import ANY_NUMBER, Field, Interval

__all__ = [
    "DEFAULT_MAX_JOINTS",
    "PALETTE",
    "JointSet",
    "Placement",
    "expected_joint_count",
    "generate_joints",
    "generation_seed",
    "nearest_point_on_plane_in_box",
    "parse_joint_sets",
    "set_rng",
]

DEFAULT_MAX_JOINTS = 200_000
PALETTE = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf",
)  # fmt: skip
"""Default set colours, by the set's position in ``joint_sets`` (matplotlib's ``tab10``)."""

_COMMON_KEYS = (
    "name", "colour", "kind", "boundary_side", "friction", "cohesion", "kappa", "placement", "size",
)  # fmt: skip
_SET_KEYS = {
    3: ("dip", "dip_direction", *_COMMON_KEYS, "shape", "aspect", "sides"),
    2: ("angle", *_COMMON_KEYS),
}
_SHAPES = ("square", "rectangle", "polygon")
_SHAPE_OF = {"aspect": "rectangle", "sides": "polygon"}  # the shape each extra key belongs to
_PLACEMENT_KEYS = {
    "spacing": ("spacing", "origin"),
    "exponential": ("mean_spacing",),
    "poisson": ("density", "count"),
}
_ADVICE = {
    "spacing": "raise the spacing",
    "mean_spacing": "raise the mean_spacing",
    "density": "lower the density",
    "count": "lower the count",
}
_SIZE_PARAMETER = {key: Interval(high=MAX_LENGTH) for key in ("value", "mean", "sd", "min", "max")}
"""Bounds on the size parameters that are lengths (beyond the checks of ``distributions``)."""
_COLOUR = re.compile(r"#[0-9a-fA-F]{6}")
_DISTRIBUTION_PROBLEM = re.compile(r"'(?P<key>\w+)' (?P<problem>.*?)(?:, got .*)?")


@dataclass(frozen=True)
class Placement:
    """Where a set's joints go: ``method`` and the one number that says how many.

    ``key`` is that number's field (``spacing``, ``mean_spacing``, ``density`` or ``count``) and
    ``value`` its value; ``origin`` is the point one ``spacing`` plane passes through (``None``:
    the domain centre).
    """

    method: str
    key: str
    value: float
    origin: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class JointSet:
    """One validated entry of ``joint_sets``; ``index`` is its position there.

    ``orientation`` is the mean, as ``Joint.orientation``. ``size`` is a ``sample_sizes`` spec
    (``None``: persistent). ``shape`` is ``{"shape": "square"}``, ``{"shape": "rectangle",
    "aspect": a}`` or ``{"shape": "polygon", "sides": n}`` in 3-D and empty in 2-D.
    """

    index: int
    name: str
    colour: str
    orientation: dict[str, float]
    placement: Placement
    kappa: float | None = None
    size: dict[str, Any] | None = None
    shape: dict[str, Any] = field(default_factory=dict)
    kind: FaceKind = FaceKind.JOINT
    boundary_side: str = "below"
    friction: float = 30.0
    cohesion: float = 0.0

    @property
    def dimension(self) -> int:
        return 2 if "angle" in self.orientation else 3

    @property
    def mean_normal(self) -> np.ndarray:
        return normal_of(self.orientation)

    def properties(self) -> dict[str, Any]:
        """What every joint of the set carries (``Joint`` keyword arguments)."""
        return {
            "kind": self.kind,
            "boundary_side": self.boundary_side,
            "friction": self.friction,
            "cohesion": self.cohesion,
            "joint_set": self.index,
        }


# --- reading ----------------------------------------------------------------------------------


def _name(field: Field) -> str:
    name = field.text()
    if not name:
        field.fail("must not be empty")
    return name


def _colour(field: Field, index: int) -> str:
    colour = field.text(default=PALETTE[index % len(PALETTE)])
    if not _COLOUR.fullmatch(colour):
        field.fail('is not a colour "#rrggbb"')
    return colour


def _placement(field: Field, dimension: int) -> Placement:
    field.mapping()
    method = field.child("method").choice(tuple(_PLACEMENT_KEYS))
    field.only_keys(("method", *_PLACEMENT_KEYS[method]))
    if method == "spacing":
        origin = field.child("origin")
        given = not (origin.missing or origin.value is None)
        point = origin.vector(dimension, what=f"the project is {dimension}-D") if given else None
        return Placement(method, "spacing", field.child("spacing").number(POSITIVE), point)
    if method == "exponential":
        return Placement(method, "mean_spacing", field.child("mean_spacing").number(POSITIVE))
    given = [key for key in ("density", "count") if key in field.value]
    if len(given) != 1:
        field.fail('needs exactly one of "density" and "count"', show_value=False)
    if given[0] == "density":
        return Placement(method, "density", field.child("density").number(NON_NEGATIVE))
    return Placement(method, "count", field.child("count").integer(NON_NEGATIVE))


def _size_problem(field: Field, spec: dict[str, Any], error: ValueError) -> NoReturn:
    """A ``distributions`` ValueError (``'sd' must be ..., got -1``) as the InputError of its field."""
    match = _DISTRIBUTION_PROBLEM.fullmatch(str(error))
    if match is None or match["key"] not in spec:
        field.fail(str(error), show_value=False)
    field.child(match["key"]).fail(match["problem"])


def _size(field: Field) -> dict[str, Any] | None:
    """A size spec for ``sample_sizes``; types here, parameter ranges by ``distributions`` itself."""
    if field.missing or field.value is None:
        return None
    field.mapping()
    distribution = field.child("distribution").choice(tuple(SIZE_DISTRIBUTIONS))
    keys = SIZE_DISTRIBUTIONS[distribution][1]
    field.only_keys(("distribution", *keys))
    spec = {
        "distribution": distribution,
        **{key: field.child(key).number(_SIZE_PARAMETER.get(key, ANY_NUMBER)) for key in keys},
    }
    try:
        sample_sizes(spec, 0, np.random.default_rng(0))  # asking for no sizes runs the checks alone
    except ValueError as error:
        _size_problem(field, spec, error)
    return spec


def _shape(field: Field) -> dict[str, Any]:
    """A 3-D set's polygon shape (the size decides how large each joint's polygon is)."""
    shape = field.child("shape").choice(_SHAPES, default="square")
    for key, owner in _SHAPE_OF.items():
        if key in field.value and shape != owner:
            field.child(key).fail(f'is only for "shape": "{owner}"', show_value=False)
    if shape == "rectangle":
        return {"shape": shape, "aspect": field.child("aspect").number(POSITIVE)}
    if shape == "polygon":
        return {"shape": shape, "sides": field.child("sides").integer(POLYGON_SIDES)}
    return {"shape": shape}


def _joint_set(field: Field, index: int, dimension: int) -> JointSet:
    field.mapping()
    refuse_other_dimension(field, dimension, _SET_KEYS, "joint sets")
    field.only_keys(_SET_KEYS[dimension])
    name = _name(field.child("name"))
    colour = _colour(field.child("colour"), index)
    properties = face_properties(field)
    return JointSet(
        index=index,
        name=name,
        colour=colour,
        orientation=orientation(field, dimension),
        kappa=field.child("kappa").number(POSITIVE, default=None, nullable=True),
        placement=_placement(field.child("placement"), dimension),
        size=_size(field.child("size")),
        shape=_shape(field) if dimension == 3 else {},
        **properties,
    )


def expected_joint_count(joint_set: JointSet, lower: np.ndarray, upper: np.ndarray) -> float:
    """How many joints the set makes in the box: exactly (``count``) or on average (the rest)."""
    placement = joint_set.placement
    if placement.key == "count":
        return placement.value
    if placement.key == "density":
        return expected_poisson_count(lower, upper, placement.value)
    return expected_plane_count(joint_set.mean_normal, placement.value, lower, upper)


def _count_text(count: float) -> str:
    """``1,000,000`` for a count a file could mean; ``1.2e+301`` (not 301 digits) past that."""
    return f"{count:,.0f}" if count < 1e15 else f"{count:.3g}"


def _refuse_too_many(
    field: Field, placement: Placement, count: float, before: float, explicit: int, limit: int
) -> NoReturn:
    about = "" if placement.key == "count" else "about "
    made = f"would generate {about}{_count_text(count)} joints"
    if before > 0:
        earlier = " and the ".join(
            what for what, present in (("explicit joints", explicit), ("sets", before > explicit)) if present
        )
        made += f" ({_count_text(count + before)} with the {earlier} before it)"
    advice = f"{_ADVICE[placement.key]} or raise settings.max_joints"
    field.child("placement").child(placement.key).fail(
        f"{made}, more than settings.max_joints ({limit}); {advice}"
    )


def parse_joint_sets(
    field: Field,
    lower: np.ndarray,
    upper: np.ndarray,
    max_joints: int = DEFAULT_MAX_JOINTS,
    explicit_count: int = 0,
) -> list[JointSet]:
    """Validate ``joint_sets`` for the domain box; refuse more than ``max_joints`` expected joints,
    counting the project's ``explicit_count`` explicit joints first, and more than
    ``MAX_JOINT_SETS`` sets, before any set is read."""
    dimension = len(lower)
    joint_sets: list[JointSet] = []
    expected = float(explicit_count)
    for index, entry in enumerate(field.items(default=[], maximum=MAX_JOINT_SETS, what="joint sets")):
        joint_set = _joint_set(entry, index, dimension)
        for other in joint_sets:
            if other.name == joint_set.name:
                entry.child("name").fail(f"is also the name of joint_sets[{other.index}]")
        count = expected_joint_count(joint_set, lower, upper)
        if expected + count > max_joints:
            _refuse_too_many(entry, joint_set.placement, count, expected, explicit_count, max_joints)
        expected += count
        joint_sets.append(joint_set)
    return joint_sets


# --- generating -------------------------------------------------------------------------------


def generation_seed(seed: int | None) -> int:
    """The seed joint sets are drawn with: ``settings.seed``, or 0 when it is absent or null."""
    return 0 if seed is None else seed


def set_rng(seed: int | None, index: int) -> np.random.Generator:
    """The random stream of set ``index``: independent of every other set's."""
    return np.random.default_rng(np.random.SeedSequence([generation_seed(seed), index]))


def nearest_point_on_plane_in_box(
    normal: np.ndarray,
    offset: float,
    point: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    margin: float = 0.0,
) -> np.ndarray | None:
    """The point of ``{x : normal . x = offset}`` in the box nearest ``point``, which is inside the box.

    ``None`` if the plane does not cut the box by more than ``margin`` (a length): a plane that
    only touches a face, edge or corner, up to rounding, cuts no block. The minimiser of
    ``|x - point|`` on the plane within the box is ``x(t) = clip(point + t normal, lower, upper)``
    for the ``t`` with ``normal . x(t) = offset`` (its optimality conditions); ``normal . x(t)`` is
    piecewise linear and increasing between the breakpoints ``t`` where a coordinate reaches a box
    face, so ``t`` is interpolated exactly between them. Components below 1e-12 of the largest
    are left out of the breakpoints (dividing by them would overflow); they move ``x(t)`` by
    less than 1e-12 of the box.
    """
    low, high = offset_range(normal, lower, upper)
    scale = float(np.linalg.norm(normal))
    if not low + margin < offset / scale < high - margin:
        return None
    moving = np.abs(normal) > 1e-12 * np.max(np.abs(normal))  # a 1e-308 component moves nothing
    reach = np.concatenate([lower[moving] - point[moving], upper[moving] - point[moving]])
    breaks = np.sort(reach / np.tile(normal[moving], 2))
    values = np.clip(point + breaks[:, None] * normal, lower, upper) @ normal
    t = float(np.interp(offset, values, breaks))
    return np.clip(point + t * normal, lower, upper)


def _orientations(joint_set: JointSet, count: int, rng: np.random.Generator) -> list[dict[str, float]]:
    """Each joint's orientation: the mean, or drawn about it with concentration ``kappa``."""
    mean, kappa = joint_set.orientation, joint_set.kappa
    if kappa is None:
        return [mean] * count
    if joint_set.dimension == 2:
        return [{"angle": float(angle)} for angle in von_mises_angles(mean["angle"], kappa, count, rng)]
    drawn = []
    for pole in fisher_poles(joint_set.mean_normal, kappa, count, rng):
        dip, dip_direction = dip_from_normal(pole)
        drawn.append({"dip": dip, "dip_direction": dip_direction if dip_direction < 360.0 else 0.0})
    return drawn


def _extents(joint_set: JointSet, count: int, rng: np.random.Generator) -> list[dict | None]:
    """Each joint's extent in the file's form (``None`` for a persistent set)."""
    if joint_set.size is None:
        return [None] * count
    sizes = [float(size) for size in sample_sizes(joint_set.size, count, rng)]
    if joint_set.dimension == 2:
        return [{"length": size} for size in sizes]
    shape = joint_set.shape["shape"]
    if shape == "rectangle":
        aspect = joint_set.shape["aspect"]
        return [{"shape": shape, "length": size, "width": aspect * size} for size in sizes]
    if shape == "polygon":
        return [{"shape": shape, "sides": joint_set.shape["sides"], "radius": size} for size in sizes]
    return [{"shape": shape, "length": size} for size in sizes]


def _plane_offsets(
    joint_set: JointSet, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    placement, normal = joint_set.placement, joint_set.mean_normal
    if placement.method == "exponential":
        return exponential_offsets(normal, placement.value, lower, upper, rng)
    origin = (lower + upper) / 2.0 if placement.origin is None else placement.origin
    return spacing_offsets(normal, placement.value, origin, lower, upper)


def _planes(
    joint_set: JointSet,
    offsets: np.ndarray,
    angles: Sequence[dict[str, float]],
    reference: np.ndarray,
) -> list[tuple[np.ndarray, float]]:
    """Each plane as ``(normal, offset)``: with scatter it draws its own orientation and passes
    through the point where the mean-normal line through ``reference`` meets the unscattered plane."""
    mean = joint_set.mean_normal
    anchors = reference + np.outer(offsets - mean @ reference, mean)
    planes = []
    for angle, anchor in zip(angles, anchors, strict=True):
        normal = normal_of(angle)
        planes.append((normal, float(normal @ anchor)))
    return planes


def _plane_centres(
    joint_set: JointSet,
    planes: Sequence[tuple[np.ndarray, float]],
    reference: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
) -> list[np.ndarray | None]:
    """Each plane's joint centre (the module docstring's *Placement*).

    A persistent joint, and a sized one of a ``spacing`` set with an ``origin``, is centred at the
    point of its plane in the box nearest ``reference`` (the origin clipped to the box, or the
    box's centre), so a set of finite joints sits where its origin puts it (the Vajont sample's
    bedding, Fig. 24c). Any other sized joint is centred at a point drawn uniformly on its plane's
    section of the box (``uniform_point_in_shape``), from the set's stream after its sizes.

    ``None`` for a plane that cuts no block: within the slicer's cut tolerance of the box's
    extreme (``cos 90`` leaves ``1e-16`` in a vertical normal, so a plane lying in a face of the
    box would otherwise seem to cut it).
    """
    margin = Tolerances.for_domain(lower, upper).cut
    nearest = [
        nearest_point_on_plane_in_box(normal, offset, reference, lower, upper, margin)
        for normal, offset in planes
    ]
    if joint_set.size is None or joint_set.placement.origin is not None:
        return nearest
    centres: list[np.ndarray | None] = []
    for point, (normal, offset) in zip(nearest, planes, strict=True):
        if point is not None:
            section = joint_shape_in_box(normal, offset, None, lower, upper)
            point = np.clip(uniform_point_in_shape(section, rng, fallback=point), lower, upper)
        centres.append(point)
    return centres


def _set_key(joint_set: JointSet, lower: np.ndarray, upper: np.ndarray, seed: int | None) -> tuple:
    """Everything a set's joints depend on, hashable: its fields but the name and colour (which no
    joint carries), the domain and the seed."""
    placement = joint_set.placement
    origin = None if placement.origin is None else tuple(placement.origin.tolist())
    return (
        joint_set.index,
        tuple(sorted(joint_set.orientation.items())),
        (placement.method, placement.key, placement.value, origin),
        joint_set.kappa,
        None if joint_set.size is None else tuple(sorted(joint_set.size.items())),
        tuple(sorted(joint_set.shape.items())),
        tuple(sorted(joint_set.properties().items())),
        tuple(lower.tolist()),
        tuple(upper.tolist()),
        seed,
    )


_GENERATED: dict[tuple, list[Joint]] = {}
"""The joints of the sets generated lately, by ``_set_key``: an edit of one set (a stereonet drag
validates the whole project on every mouse move) draws only that set's joints again."""
_GENERATED_KEPT = 64


def _set_joints(
    joint_set: JointSet, lower: np.ndarray, upper: np.ndarray, seed: int | None, first_index: int
) -> list[Joint]:
    """One set's joints, numbered from ``first_index`` (``_draw_set_joints``, remembered)."""
    key = _set_key(joint_set, lower, upper, seed)
    joints = _GENERATED.get(key)
    if joints is None:
        joints = _draw_set_joints(joint_set, lower, upper, seed)
        if len(_GENERATED) >= _GENERATED_KEPT:
            _GENERATED.pop(next(iter(_GENERATED)))
        _GENERATED[key] = joints
    return [replace(joint, index=first_index + i) for i, joint in enumerate(joints)]


def _draw_set_joints(
    joint_set: JointSet, lower: np.ndarray, upper: np.ndarray, seed: int | None
) -> list[Joint]:
    """One set's joints from the set's own stream: placement, orientations, sizes, then the
    centres of sized joints on planes (numbered from 0)."""
    rng = set_rng(seed, joint_set.index)
    placement = joint_set.placement
    if placement.method == "poisson":
        centres = list(poisson_centres(lower, upper, rng, **{placement.key: placement.value}))
        angles = _orientations(joint_set, len(centres), rng)
        extents = _extents(joint_set, len(centres), rng)
    else:
        origin = placement.origin
        reference = (lower + upper) / 2.0 if origin is None else np.clip(origin, lower, upper)
        offsets = _plane_offsets(joint_set, lower, upper, rng)
        angles = _orientations(joint_set, len(offsets), rng)
        extents = _extents(joint_set, len(offsets), rng)
        planes = _planes(joint_set, offsets, angles, reference)
        centres = _plane_centres(joint_set, planes, reference, lower, upper, rng)
    kept = [(a, c, e) for a, c, e in zip(angles, centres, extents, strict=True) if c is not None]
    return [
        build_joint(angle, centre, extent, index=i, **joint_set.properties())
        for i, (angle, centre, extent) in enumerate(kept)
    ]


def generate_joints(
    joint_sets: Sequence[JointSet],
    lower: np.ndarray,
    upper: np.ndarray,
    seed: int | None,
    first_index: int = 0,
) -> list[Joint]:
    """The joints of every set, set by set in listed order; ``index`` counts on from ``first_index``."""
    joints: list[Joint] = []
    for joint_set in joint_sets:
        joints.extend(_set_joints(joint_set, lower, upper, seed, first_index + len(joints)))
    return joints
