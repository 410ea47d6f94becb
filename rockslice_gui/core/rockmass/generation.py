"""Drawing the joints of joint sets (``jointsets``): placement, orientation scatter, size.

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

Kind, face properties and the set's index reach every joint (``Joint.joint_set``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from ..geometry.clipping import joint_shape_in_box
from ..geometry.joint import Joint
from ..geometry.orientation import dip_from_normal
from ..geometry.tolerance import Tolerances
from .distributions import (
    exponential_offsets,
    fisher_poles,
    offset_range,
    poisson_centres,
    sample_sizes,
    spacing_offsets,
    uniform_point_in_shape,
    von_mises_angles,
)
from .jointfields import (
    build_joint,
    normal_of,
)
from .jointsets import JointSet

__all__ = ["generate_joints", "generation_seed", "nearest_point_on_plane_in_box", "set_rng"]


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
