"""Stereonet math: poles, great and small circles, Fisher cones and the 2-D rose (density: ``density``).

Pure numpy/scipy, so the widget (``rockslice_gui.ui.stereonet.net``) only draws what this computes.

**Frames.** A plane's *pole* is its unit normal of Eq. 1-3, ``n = (-sin d cos a, -sin d sin a,
cos d)`` in the 3-D frame (x North, y East, z **down**; ``orientation.normal_from_dip``), which
points into the lower hemisphere: trend ``a + 180``, plunge ``90 - d``. The net is the unit disc
(primitive radius 1) of the **lower hemisphere** seen from above, net x East, net y North. An axis
``u`` (folded to ``u_z >= 0``) at angle ``t = arccos(u_z)`` from the vertical lands at radius
``r = sqrt(2) sin(t / 2)`` on the equal-area (Schmidt, Lambert) net and ``r = tan(t / 2)`` on the
equal-angle (Wulff) net, towards its trend; in components ``(x, y) = (u_E, u_N) / sqrt(1 + u_z)``
and ``(u_E, u_N) / (1 + u_z)`` respectively. A horizontal plane's pole is the centre, a vertical
plane's pole lies on the primitive.

**Axes, not directions.** A pole and its antipode are the same plane. Everything here treats poles
as undirected axes: a small circle crossing the primitive continues from the antipodal point,
counting circles count a pole near the primitive on both sides of the net, and the mean of a set
is the principal axis of its orientation tensor, not the resultant vector (which cancels for a
set of steep joints whose poles straddle the primitive).

**2-D rose.** A 2-D joint is a line at ``angle`` in [0, 180) counter-clockwise from the section's
+x (x right, y up). Its direction is shown on the upper half of the unit disc at
``(cos angle, sin angle)``: net x is the section's +x, net y ("north") its +y.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..geometry.joint import Joint
from ..geometry.orientation import dips_from_normals, orthonormal_frame, plane_frame
from .jointsets import PALETTE, JointSet

__all__ = [
    "NEUTRAL_COLOUR",
    "PROJECTIONS",
    "StereonetContent",
    "StereonetSet",
    "axes_xy",
    "fisher_cone_angle",
    "great_circle",
    "mean_axis",
    "mean_plane",
    "plane_at",
    "plane_of_axes",
    "pole_axes",
    "pole_xy",
    "rose_angle",
    "rose_counts",
    "rose_xy",
    "set_colour",
    "small_circle",
    "stereonet_content",
    "von_mises_half_width",
    "xy_axes",
]

PROJECTIONS = ("equal-area", "equal-angle")
NEUTRAL_COLOUR = "#606060"
"""The colour of explicit joints that belong to no set."""


def _check_projection(projection: str) -> None:
    if projection not in PROJECTIONS:
        raise ValueError(f"projection must be one of {PROJECTIONS}, got {projection!r}")


def _scalar_or_array(value: np.ndarray, scalar: bool) -> float | np.ndarray:
    return float(value) if scalar else value


# --- points --------------------------------------------------------------------------------------


def pole_axes(dip: float | np.ndarray, dip_direction: float | np.ndarray) -> np.ndarray:
    """The poles (Eq. 1-3 unit normals, lower hemisphere) of planes given in degrees; shape ``(..., 3)``.

    The vectorised form of ``orientation.normal_from_dip``: ``(-sin d cos a, -sin d sin a, cos d)``.
    """
    d = np.radians(np.asarray(dip, dtype=float))
    a = np.radians(np.asarray(dip_direction, dtype=float))
    return np.stack([-np.sin(d) * np.cos(a), -np.sin(d) * np.sin(a), np.cos(d)], axis=-1)


def plane_of_axes(axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Dip and dip direction (degrees) of the planes normal to ``axes`` (shape ``(..., 3)``, either sign).

    ``orientation.dips_from_normals``: an axis is first turned down (``z >= 0``); a
    horizontal plane gets dip direction 0; dip direction is in [0, 360). The dip comes from
    ``arctan2``, so even a pole a nanometre from the centre of the net keeps its place.
    """
    return dips_from_normals(axes)


def _project(u: np.ndarray, projection: str) -> tuple[np.ndarray, np.ndarray]:
    """Net coordinates of unit vectors already in the lower hemisphere (``z`` rounding below 0 is clipped)."""
    z = np.clip(u[..., 2], 0.0, 1.0)
    scale = 1.0 / np.sqrt(1.0 + z) if projection == "equal-area" else 1.0 / (1.0 + z)
    return u[..., 1] * scale + 0.0, u[..., 0] * scale + 0.0  # + 0.0: the centre is (0, 0), not (-0, -0)


def axes_xy(axes: np.ndarray, projection: str = "equal-area") -> tuple[np.ndarray, np.ndarray]:
    """Net coordinates ``(x East, y North)`` of axes (shape ``(..., 3)``; each folded to ``z >= 0``)."""
    _check_projection(projection)
    u = np.asarray(axes, dtype=float)
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    return _project(np.where(u[..., 2:] < 0.0, -u, u), projection)


def xy_axes(x: float | np.ndarray, y: float | np.ndarray, projection: str = "equal-area") -> np.ndarray:
    """The lower-hemisphere unit axes at net points; shape ``(..., 3)``. The inverse of ``axes_xy``.

    A point outside the primitive is taken as the point of the primitive in its direction (a
    horizontal axis). Equal-area: ``u_z = 1 - r^2``, ``(u_E, u_N) = (x, y) sqrt(2 - r^2)``;
    equal-angle: ``u_z = (1 - r^2) / (1 + r^2)``, ``(u_E, u_N) = 2 (x, y) / (1 + r^2)``.
    """
    _check_projection(projection)
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    r = np.hypot(x, y)
    shrink = np.where(r > 1.0, 1.0 / np.where(r > 1.0, r, 1.0), 1.0)
    x, y, r2 = x * shrink, y * shrink, np.minimum(r * r, 1.0)
    if projection == "equal-area":
        z, k = 1.0 - r2, np.sqrt(2.0 - r2)
    else:
        z, k = (1.0 - r2) / (1.0 + r2), 2.0 / (1.0 + r2)
    return np.stack([y * k, x * k, z], axis=-1)


def pole_xy(
    dip: float | np.ndarray, dip_direction: float | np.ndarray, projection: str = "equal-area"
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """The pole of a plane (degrees) on the unit net: ``(x East, y North)``, lower hemisphere.

    ``projection`` is ``"equal-area"`` (Schmidt, ``r = sqrt(2) sin(t / 2)``) or ``"equal-angle"``
    (Wulff, ``r = tan(t / 2)``), ``t`` the pole's angle from the vertical (= the dip). A horizontal
    plane's pole is ``(0, 0)``; a vertical plane dipping East (90/090) has its pole at West,
    ``(-1, 0)``. Scalars give floats, arrays give arrays.
    """
    scalar = np.ndim(dip) == 0 and np.ndim(dip_direction) == 0
    x, y = axes_xy(pole_axes(dip, dip_direction), projection)
    return _scalar_or_array(x, scalar), _scalar_or_array(y, scalar)


def plane_at(
    x: float | np.ndarray, y: float | np.ndarray, projection: str = "equal-area"
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """The plane ``(dip, dip direction)`` whose pole is at the net point ``(x, y)``; inverse of ``pole_xy``.

    Points outside the primitive clamp to it (a vertical plane). Scalars give floats.
    """
    scalar = np.ndim(x) == 0 and np.ndim(y) == 0
    dip, dip_direction = plane_of_axes(xy_axes(x, y, projection))
    return _scalar_or_array(dip, scalar), _scalar_or_array(dip_direction, scalar)


# --- circles -------------------------------------------------------------------------------------


def great_circle(
    dip: float, dip_direction: float, projection: str = "equal-area", points: int = 181
) -> np.ndarray:
    """The great circle (cyclographic trace) of a plane: an ``(m, 2)`` polyline of net points.

    The lines of the plane ``cos p s + sin p t`` for ``p`` in [0, 180 deg], ``s`` the strike and
    ``t`` the dip vector of Eq. 11-12 (``t_z = sin d >= 0``): an arc from the strike point on the
    primitive to the opposite one. A horizontal plane's trace is the whole primitive (closed).
    """
    _check_projection(projection)
    frame = plane_frame(dip, dip_direction)
    stop = 2.0 * np.pi if dip < 1e-9 else np.pi
    p = np.linspace(0.0, stop, points)
    u = np.outer(np.cos(p), frame[:, 0]) + np.outer(np.sin(p), frame[:, 1])
    return np.column_stack(_project(u, projection))


def small_circle(
    axis: Sequence[float] | np.ndarray, half_angle: float, projection: str = "equal-area", points: int = 361
) -> list[np.ndarray]:
    """The small circle of ``half_angle`` degrees (clipped to [0, 90]) about an undirected ``axis``.

    ``axis`` is a vector in the 3-D frame (x North, y East, z down), of either sign.

    Returns a list of ``(m, 2)`` net polylines. The cone ``cos h a + sin h (cos p e1 + sin p e2)``
    crosses the horizontal where ``z(p) = A + B cos p + C sin p = 0``; solved exactly, the two
    crossings split it into an arc in the lower hemisphere, drawn as it is, and an arc in the
    upper one, drawn as its antipode (the same axes). Both end on the primitive, on opposite sides
    of the net, so no chord is ever drawn across it. A cone that does not cross the horizontal is
    one closed polyline. ``points`` is the number of points of a whole circle.
    """
    _check_projection(projection)
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    if a[2] < 0.0:
        a = -a
    e1, e2, _ = orthonormal_frame(a).T
    h = np.radians(np.clip(half_angle, 0.0, 90.0))

    def arc(start: float, stop: float, side: float) -> np.ndarray:
        count = max(2, int(np.ceil((points - 1) * (stop - start) / (2.0 * np.pi))) + 1)
        p = np.linspace(start, stop, count)
        u = np.cos(h) * a + np.sin(h) * (np.outer(np.cos(p), e1) + np.outer(np.sin(p), e2))
        return np.column_stack(_project(side * u, projection))

    big_a, big_b, big_c = np.cos(h) * a[2], np.sin(h) * e1[2], np.sin(h) * e2[2]
    reach = np.hypot(big_b, big_c)
    if reach <= big_a:  # a[2] >= 0, so the whole cone is in the lower hemisphere (or touches it)
        return [arc(0.0, 2.0 * np.pi, 1.0)]
    middle = np.arctan2(big_c, big_b)  # z is largest here: the middle of the lower arc
    width = np.arccos(-big_a / reach)
    return [arc(middle - width, middle + width, 1.0), arc(middle + width, middle - width + 2.0 * np.pi, -1.0)]


def fisher_cone_angle(kappa: float, probability: float = 0.95) -> float:
    """Half-angle (degrees) of the cone about the mean that holds ``probability`` of a Fisher distribution.

    This is a **variability cone**: the angle ``h`` with ``P(angle to the mean <= h) = probability``
    for the Fisher distribution of concentration ``kappa`` that ``distributions.fisher_poles``
    draws a set's joints from. With ``P(t <= h) = (1 - exp(-kappa (1 - cos h))) / (1 - exp(-2 kappa))``,
    ``1 - cos h = -ln(1 - P (1 - exp(-2 kappa))) / kappa``, which is ``cos h = 1 + ln(1 - P) / kappa``
    for any kappa above about 3 (computed with ``log1p``/``expm1``, exact for every kappa).

    The default ``P = 0.95`` because it is a statement a class can check by eye on the net: about
    one pole in twenty of the set falls outside its cone (``h ~ 140 deg / sqrt(kappa)``); the
    63 % cone (``h ~ 81 deg / sqrt(kappa)``, the analogue of one standard deviation) is
    ``probability=0.63``. It is *not* the ``alpha95`` confidence cone of the mean direction, which
    shrinks with the number of joints. The result can exceed 90 deg (kappa below about 3): such a
    set fills the hemisphere and has no cone worth drawing.
    """
    if not kappa > 0.0:
        raise ValueError(f"kappa must be > 0, got {kappa}")
    if not 0.0 < probability < 1.0:
        raise ValueError(f"probability must be in (0, 1), got {probability}")
    one_minus_cos = -np.log1p(probability * np.expm1(-2.0 * kappa)) / kappa
    return float(np.degrees(2.0 * np.arcsin(np.sqrt(np.clip(one_minus_cos / 2.0, 0.0, 1.0)))))


def von_mises_half_width(kappa: float, probability: float = 0.95) -> float:
    """Half-width (degrees) of the central interval holding ``probability`` of a von Mises distribution.

    The 2-D counterpart of ``fisher_cone_angle``: the angles of a 2-D set's joints
    (``distributions.von_mises_angles``) lie within this many degrees of the set's angle with
    that probability. Up to 180 deg for a very dispersed set.
    """
    if not kappa > 0.0:
        raise ValueError(f"kappa must be > 0, got {kappa}")
    if not 0.0 < probability < 1.0:
        raise ValueError(f"probability must be in (0, 1), got {probability}")
    from scipy.stats import vonmises  # 0.5 s to import: not at the window's start

    return float(np.degrees(vonmises.interval(probability, kappa)[1]))


# --- means ----------------------------------------------------------------------------------------


def mean_axis(axes: np.ndarray) -> np.ndarray:
    """The mean of undirected axes: the principal eigenvector of the orientation tensor ``sum u u^T``.

    ``axes`` is ``(n, 3)`` (poles) or ``(n, 2)`` (2-D line directions), of any length and sign.
    The result is a unit vector whose last component is ``>= 0`` (3-D: lower hemisphere; 2-D: a
    line angle in [0, 180)). Unlike the resultant vector, it is right for a set of steep joints
    whose poles straddle the primitive and for a set of gentle ones straddling the vertical.
    """
    u = np.asarray(axes, dtype=float)
    if u.ndim != 2 or u.shape[0] == 0:
        raise ValueError(f"axes must be a non-empty (n, 2) or (n, 3) array, got shape {u.shape}")
    u = u / np.linalg.norm(u, axis=1, keepdims=True)
    principal = np.linalg.eigh(u.T @ u)[1][:, -1]
    return -principal if principal[-1] < 0.0 else principal


def mean_plane(dip: np.ndarray, dip_direction: np.ndarray) -> tuple[float, float]:
    """The mean plane ``(dip, dip direction)`` of planes given in degrees, their poles taken as axes."""
    dip, dip_direction = plane_of_axes(mean_axis(pole_axes(np.ravel(dip), np.ravel(dip_direction))))
    return float(dip), float(dip_direction)


# --- 2-D rose ---------------------------------------------------------------------------------------


def rose_xy(
    angle: float | np.ndarray, radius: float | np.ndarray = 1.0
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """The point of a 2-D line direction (degrees from the section's +x) on the half-circle rose."""
    scalar = np.ndim(angle) == 0 and np.ndim(radius) == 0
    a = np.radians(np.asarray(angle, dtype=float))
    return _scalar_or_array(radius * np.cos(a), scalar), _scalar_or_array(radius * np.sin(a), scalar)


def rose_angle(x: float | np.ndarray, y: float | np.ndarray) -> float | np.ndarray:
    """The line angle in [0, 180) through the centre and the net point ``(x, y)``; inverse of ``rose_xy``.

    A point below the diameter gives the same line as its opposite point; the centre gives 0.
    """
    scalar = np.ndim(x) == 0 and np.ndim(y) == 0
    angle = np.mod(np.degrees(np.arctan2(y, x)), 180.0)
    return _scalar_or_array(np.where(angle >= 180.0, 0.0, angle), scalar)


def rose_counts(angles: np.ndarray, bin_width: float = 10.0) -> np.ndarray:
    """How many line angles (degrees, any value; taken modulo 180) fall in each bin; bin ``k`` is
    centred on ``k * bin_width`` (from half a bin below it to half a bin above), so a joint at
    exactly 0° or 90° is counted in the bin drawn either side of its angle. Bin 0 holds the lines
    near 0°, which are the lines near 180°."""
    bins = round(180.0 / bin_width)
    index = np.floor(np.mod(np.ravel(angles) + bin_width / 2.0, 180.0) / bin_width).astype(int)
    return np.bincount(np.minimum(index, bins - 1), minlength=bins)


# --- what a project shows -------------------------------------------------------------------------


@dataclass(frozen=True)
class StereonetSet:
    """One joint set on the net.

    ``index`` is its position in ``project.joint_sets``. ``orientation`` is the set's mean as the
    project gives it: ``(dip, dip_direction)`` in 3-D, ``(angle,)`` in 2-D. ``kappa`` is its
    Fisher (3-D) or von Mises (2-D) concentration, ``None`` when unscattered. ``sample_mean`` is
    the mean of the set's joints as axes (``mean_plane``, or the principal line direction in
    2-D), in the same form, ``None`` when it has none; ``joint_count`` their number.
    """

    index: int
    name: str
    colour: str
    orientation: tuple[float, ...]
    kappa: float | None
    joint_count: int
    sample_mean: tuple[float, ...] | None


@dataclass(frozen=True, eq=False)
class StereonetContent:
    """Everything the stereonet draws for a project.

    ``sets[i].index == i``. ``joint_orientations`` is ``(n, 2)`` (dip, dip direction) in 3-D or
    ``(n, 1)`` (angle) in 2-D, one row per joint of ``project.joints``; ``joint_sets[i]`` is that
    joint's set index (``-1``: none; an index past ``sets`` is a group named only by explicit
    joints' ``set``); ``joint_colours[i]`` its colour: its set's, a palette colour for such a
    group (as a set in that position would get), ``NEUTRAL_COLOUR`` without a set.
    """

    dimension: int
    sets: tuple[StereonetSet, ...]
    joint_orientations: np.ndarray
    joint_sets: np.ndarray
    joint_colours: tuple[str, ...]

    @classmethod
    def empty(cls, dimension: int = 3) -> StereonetContent:
        """A net with no sets and no joints."""
        width = 2 if dimension == 3 else 1
        return cls(dimension, (), np.zeros((0, width)), np.zeros(0, dtype=int), ())


def _orientation_keys(dimension: int) -> tuple[str, ...]:
    return ("dip", "dip_direction") if dimension == 3 else ("angle",)


def _sample_mean(orientations: np.ndarray) -> tuple[float, ...] | None:
    if orientations.shape[0] == 0:
        return None
    if orientations.shape[1] == 2:
        return mean_plane(orientations[:, 0], orientations[:, 1])
    a = np.radians(orientations[:, 0])
    direction = mean_axis(np.column_stack([np.cos(a), np.sin(a)]))
    return (float(rose_angle(direction[0], direction[1])),)


class ProjectJoints(Protocol):
    """What ``stereonet_content`` reads of a project (``files.project.Project`` is one)."""

    dimension: int
    joints: Sequence[Joint]
    joint_sets: Sequence[JointSet]


def set_colour(joint_sets: Sequence[JointSet], index: int) -> str:
    """The colour of set ``index``: a generated set's own, a set of explicit joints' from the
    palette (its index's), grey for a joint in no set (-1)."""
    if index < 0:
        return NEUTRAL_COLOUR
    return joint_sets[index].colour if index < len(joint_sets) else PALETTE[index % len(PALETTE)]


def stereonet_content(project: ProjectJoints) -> StereonetContent:
    """The sets (mean orientation, colour, kappa) and every joint's orientation of a project."""
    keys = _orientation_keys(project.dimension)
    orientations = np.array(
        [[joint.orientation[key] for key in keys] for joint in project.joints], dtype=float
    ).reshape(-1, len(keys))
    set_of = np.array([-1 if j.joint_set is None else j.joint_set for j in project.joints], dtype=int)
    known = project.joint_sets
    sets = tuple(
        StereonetSet(
            index=joint_set.index,
            name=joint_set.name,
            colour=joint_set.colour,
            orientation=tuple(float(joint_set.orientation[key]) for key in keys),
            kappa=joint_set.kappa,
            joint_count=int(np.count_nonzero(set_of == joint_set.index)),
            sample_mean=_sample_mean(orientations[set_of == joint_set.index]),
        )
        for joint_set in known
    )
    return StereonetContent(
        project.dimension, sets, orientations, set_of, tuple(set_colour(known, int(i)) for i in set_of)
    )
