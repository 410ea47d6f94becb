"""Statistical building blocks for generating joint sets: orientations, sizes and positions.

Every sampler takes a ``numpy.random.Generator``, so a project's ``seed`` reproduces its joints.
The frames are those of ``orientation``: 3-D x North, y East, z **down** (the pole of a plane is
its normal pointing down, as ``normal_from_dip`` returns it); 2-D x right, y up, a joint's
``angle`` in [0, 180) counter-clockwise from +x.

* Orientations: Fisher poles (3-D) and von Mises angles (2-D).
* Sizes (square side, disc radius, trace length...): fixed, lognormal, exponential and truncated
  power law, with the dispatcher ``sample_sizes`` for the project file's size specs.
* Positions: regularly spaced or Poisson (exponentially spaced) plane offsets along a set normal,
  Poisson joint centres in the domain box, and a point uniform on a plane's section of the box.
  ``expected_plane_count`` and ``expected_poisson_count`` let a caller refuse a huge request
  *before* sampling.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable, Mapping

import numpy as np

from ..geometry.orientation import orthonormal_frame, unit_vector

__all__ = [
    "SIZE_DISTRIBUTIONS",
    "as_box",
    "expected_plane_count",
    "expected_poisson_count",
    "exponential_offsets",
    "exponential_sizes",
    "fisher_kappa_estimate",
    "fisher_poles",
    "fixed_sizes",
    "lognormal_sizes",
    "offset_range",
    "poisson_centres",
    "power_law_sizes",
    "sample_sizes",
    "spacing_offsets",
    "uniform_point_in_shape",
    "von_mises_angles",
]


# --- argument checks ---------------------------------------------------------------------------


def _positive(key: str, value: float) -> float:
    """``value`` as a float, or ValueError naming ``key`` unless it is finite and > 0."""
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{key!r} must be a finite number > 0, got {value!r}")
    return float(value)


def _non_negative(key: str, value: float) -> float:
    """``value`` as a float, or ValueError naming ``key`` unless it is finite and >= 0."""
    if not (np.isfinite(value) and value >= 0):
        raise ValueError(f"{key!r} must be a finite number >= 0, got {value!r}")
    return float(value)


def _count(count: int) -> int:
    """A sample count: an integer >= 0."""
    if isinstance(count, bool) or not isinstance(count, numbers.Integral) or count < 0:
        raise ValueError(f"'count' must be an integer >= 0, got {count!r}")
    return int(count)


def _point(point: np.ndarray, dimension: int, key: str) -> np.ndarray:
    """``point`` as a float array; ValueError naming ``key`` unless it has ``dimension`` finite values."""
    p = np.asarray(point, dtype=float)
    if p.shape != (dimension,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{key!r} must be a finite point with {dimension} coordinates, got {point!r}")
    return p


# --- orientations ------------------------------------------------------------------------------


def fisher_poles(
    mean_pole: np.ndarray, kappa: float, count: int, rng: np.random.Generator, *, fold: bool = True
) -> np.ndarray:
    """``count`` unit poles from the Fisher distribution of mean ``mean_pole`` and concentration ``kappa``.

    Exact sampling (Fisher, Lewis & Embleton 1987): with ``U1, U2`` uniform on [0, 1) the cosine of
    the angle to the mean is ``W = 1 + ln(U1 + (1 - U1) e^(-2 kappa)) / kappa`` and the azimuth
    about the mean is ``phi = 2 pi U2``. Since ``U1`` and ``1 - U1`` have the same law, this is
    computed as ``1 - W = -log1p(U1 * expm1(-2 kappa)) / kappa``: no overflow or cancellation for
    any ``kappa`` from 1e-12 to 1e6 and beyond (``W -> 1`` as ``kappa`` grows), and
    ``sin(theta) = sqrt((1 - W)(1 + W))`` keeps its precision near the mean. The direction
    ``(sin theta cos phi, sin theta sin phi, W)`` is rotated onto the mean by ``orthonormal_frame``.

    With ``fold`` (the default) every pole with ``z < 0`` is reversed, giving the lower-hemisphere
    pole (``z >= 0``, z points down) of its plane, as ``normal_from_dip`` does. Pass
    ``fold=False`` for the directed samples, e.g. to check ``fisher_kappa_estimate``.
    Returns an array of shape ``(count, 3)``.
    """
    axis = unit_vector(mean_pole, 3, "mean_pole")
    kappa = _positive("kappa", kappa)
    count = _count(count)
    one_minus_w = np.clip(-np.log1p(rng.random(count) * np.expm1(-2.0 * kappa)) / kappa, 0.0, 2.0)
    sin_theta = np.sqrt(one_minus_w * (2.0 - one_minus_w))
    phi = 2.0 * np.pi * rng.random(count)
    local = np.column_stack([sin_theta * np.cos(phi), sin_theta * np.sin(phi), 1.0 - one_minus_w])
    poles = local @ orthonormal_frame(axis).T
    if fold:
        poles = np.where(poles[:, 2:] < 0.0, -poles, poles)
    return poles


def fisher_kappa_estimate(poles: np.ndarray, *, axial: bool = False) -> float:
    """The estimate ``kappa ~ (N - 1) / (N - R)`` of Fisher's concentration from ``N`` poles.

    ``R = |sum of the unit poles|`` is the resultant length; ``inf`` if all poles coincide.
    The estimator assumes **directed** (unfolded) samples. Poles folded to the lower hemisphere
    (``fisher_poles(fold=True)``, or any measured poles) of a set whose mean lies near the
    horizontal, i.e. steep joints with dip near 90 deg, are split between two antipodal clusters;
    their resultant nearly cancels and the estimate is far too low. ``axial=True`` treats the
    poles as axes: each is first turned to the side of the principal axis (the eigenvector of
    the largest eigenvalue of the orientation tensor ``T = sum p p^T``), which undoes such a fold
    for a concentrated set.
    """
    p = np.asarray(poles, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2:
        raise ValueError(f"'poles' must be an (N, 3) array with N >= 2, got shape {p.shape}")
    p = p / np.linalg.norm(p, axis=1, keepdims=True)
    if axial:
        principal = np.linalg.eigh(p.T @ p)[1][:, -1]
        p = np.where((p @ principal)[:, None] < 0.0, -p, p)
    n = p.shape[0]
    spread = n - np.linalg.norm(p.sum(axis=0))
    return float("inf") if spread <= 0.0 else float((n - 1) / spread)


def von_mises_angles(mean_angle_deg: float, kappa: float, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` 2-D joint angles (degrees, in [0, 180)) scattered about ``mean_angle_deg``.

    The 2-D analogue of ``fisher_poles``: the angle follows the von Mises distribution with pdf
    ``exp(kappa cos(theta - mu)) / (2 pi I0(kappa))`` (``rng.vonmises``), so its spread is about
    ``1 / sqrt(kappa)`` radians for large ``kappa``; it is then folded to [0, 180), since a line at
    ``theta`` and at ``theta + 180`` is the same joint.
    """
    kappa = _positive("kappa", kappa)
    angles = np.degrees(rng.vonmises(np.radians(mean_angle_deg), kappa, _count(count)))
    folded = np.mod(angles, 180.0)
    return np.where(folded >= 180.0, 0.0, folded)  # np.mod(-1e-15, 180.0) rounds up to 180.0


# --- sizes -------------------------------------------------------------------------------------


def fixed_sizes(value: float, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` copies of ``value`` (> 0). ``rng`` is unused: every size sampler has this signature."""
    return np.full(_count(count), _positive("value", value))


def lognormal_sizes(mean: float, sd: float, count: int, rng: np.random.Generator) -> np.ndarray:
    """Lognormal sizes with the given arithmetic ``mean`` (> 0) and standard deviation ``sd`` (>= 0).

    Moment matching: ``sigma^2 = ln(1 + sd^2 / mean^2)`` and ``mu = ln(mean) - sigma^2 / 2`` for
    the underlying normal, so ``E[s] = exp(mu + sigma^2 / 2) = mean`` and
    ``Var[s] = (exp(sigma^2) - 1) mean^2 = sd^2``. ``sd = 0`` gives ``count`` copies of ``mean``.
    """
    mean = _positive("mean", mean)
    sd = _non_negative("sd", sd)
    count = _count(count)
    if sd == 0.0:
        return np.full(count, mean)
    sigma2 = np.log1p((sd / mean) ** 2)
    return rng.lognormal(np.log(mean) - sigma2 / 2.0, np.sqrt(sigma2), count)


def exponential_sizes(mean: float, count: int, rng: np.random.Generator) -> np.ndarray:
    """Exponential sizes of the given ``mean`` (> 0): pdf ``exp(-s / mean) / mean``, s > 0."""
    return rng.exponential(_positive("mean", mean), _count(count))


def power_law_sizes(
    exponent: float, minimum: float, maximum: float, count: int, rng: np.random.Generator
) -> np.ndarray:
    """Sizes from the power law with pdf ``~ s^(-exponent)`` truncated to [``minimum``, ``maximum``].

    Inverse-CDF sampling with ``U`` uniform on [0, 1), ``b = 1 - exponent``, ``r = ln(max / min)``:
    ``F(s) = (s^b - min^b) / (max^b - min^b)``, so ``ln(s / min) = log1p(U expm1(b r)) / b`` for
    ``b < 0`` and, written from the upper end, ``ln(s / max) = log1p((1 - U) expm1(-b r)) / b``
    for ``b > 0``; neither can overflow. ``exponent == 1`` is the log-uniform law
    ``ln(s / min) = U r``. Any finite exponent is accepted (negative ones favour large sizes).
    """
    if not np.isfinite(exponent):
        raise ValueError(f"'exponent' must be a finite number, got {exponent!r}")
    minimum = _positive("min", minimum)
    maximum = _positive("max", maximum)
    if not maximum > minimum:
        raise ValueError(f"'max' must be greater than 'min' ({minimum!r}), got {maximum!r}")
    u = rng.random(_count(count))
    b = 1.0 - float(exponent)
    r = np.log(maximum / minimum)
    if b == 0.0:
        log_size = u * r
    elif b < 0.0:
        log_size = np.log1p(u * np.expm1(b * r)) / b
    else:
        log_size = r + np.log1p((1.0 - u) * np.expm1(-b * r)) / b
    return np.clip(minimum * np.exp(log_size), minimum, maximum)


SIZE_DISTRIBUTIONS: dict[str, tuple[Callable[..., np.ndarray], tuple[str, ...]]] = {
    "fixed": (fixed_sizes, ("value",)),
    "lognormal": (lognormal_sizes, ("mean", "sd")),
    "exponential": (exponential_sizes, ("mean",)),
    "power-law": (power_law_sizes, ("exponent", "min", "max")),
}
"""Each size distribution's name in a spec, its sampler and the spec keys passed to it, in order."""


def _spec_number(spec: Mapping, key: str, name: str) -> float:
    """``spec[key]`` as a float; ValueError naming the key if it is missing or not a real number."""
    if key not in spec:
        raise ValueError(f"{name} size spec needs key {key!r}")
    value = spec[key]
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{key!r} must be a number, got {value!r}")
    return float(value)


def sample_sizes(spec: Mapping, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` sizes drawn as ``spec`` says; see ``SIZE_DISTRIBUTIONS`` for the keys.

    ``{"distribution": "fixed", "value": 5}``, ``{"distribution": "lognormal", "mean": 5, "sd": 1}``,
    ``{"distribution": "exponential", "mean": 5}`` or
    ``{"distribution": "power-law", "exponent": 2.5, "min": 1, "max": 20}``. A missing, unknown or
    invalid key raises ``ValueError`` naming the key and the offending value.
    """
    name = spec.get("distribution")
    if not isinstance(name, str) or name not in SIZE_DISTRIBUTIONS:
        raise ValueError(f"'distribution' must be one of {sorted(SIZE_DISTRIBUTIONS)}, got {name!r}")
    sampler, keys = SIZE_DISTRIBUTIONS[name]
    unexpected = sorted(set(spec) - {"distribution", *keys})
    if unexpected:
        raise ValueError(f"unexpected key {unexpected[0]!r} in {name} size spec (keys: {list(keys)})")
    return sampler(*(_spec_number(spec, key, name) for key in keys), count, rng)


# --- positions ---------------------------------------------------------------------------------


def as_box(lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``lower`` and ``upper`` as float arrays of an axis-aligned 2-D or 3-D box with lower < upper."""
    lo = np.asarray(lower, dtype=float)
    hi = np.asarray(upper, dtype=float)
    if lo.shape != hi.shape or lo.shape not in ((2,), (3,)):
        raise ValueError(f"box corners must both have 2 or 3 coordinates, got {lower!r} and {upper!r}")
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(hi > lo)):
        raise ValueError(f"box needs finite lower < upper on every axis, got {lower!r} and {upper!r}")
    return lo, hi


def offset_range(normal: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> tuple[float, float]:
    """The least and greatest ``n . x`` over the box, ``n = normal / |normal|``.

    The extremes of a linear function lie at corners: ``sum_i min(n_i lower_i, n_i upper_i)`` and
    ``sum_i max(n_i lower_i, n_i upper_i)``.
    """
    lo, hi = as_box(lower, upper)
    n = unit_vector(normal, lo.size, "normal")
    return float(np.minimum(n * lo, n * hi).sum()), float(np.maximum(n * lo, n * hi).sum())


def expected_plane_count(normal: np.ndarray, spacing: float, lower: np.ndarray, upper: np.ndarray) -> float:
    """About how many planes of ``spacing`` (or mean spacing) along ``normal`` cut the box.

    ``(max n.x - min n.x) / spacing``: ``spacing_offsets`` returns this within 1,
    ``exponential_offsets`` this on average. Check it before sampling to refuse huge requests.
    """
    low, high = offset_range(normal, lower, upper)
    return (high - low) / _positive("spacing", spacing)


def spacing_offsets(
    normal: np.ndarray, spacing: float, origin: np.ndarray, lower: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """The offsets ``d = n . origin + k spacing`` (k integer) of the planes ``n . x = d`` cutting the box.

    ``n = normal / |normal|``, so the planes are ``spacing`` apart. Only planes through the open
    box count, ``min n.x < d < max n.x`` (``offset_range``): a plane that merely touches a face,
    edge or corner is left out. Sorted ascending; 2-D or 3-D.
    """
    low, high = offset_range(normal, lower, upper)
    spacing = _positive("spacing", spacing)
    n = unit_vector(normal, np.size(lower), "normal")
    start = float(n @ _point(origin, n.size, "origin"))
    k = np.arange(np.floor((low - start) / spacing), np.ceil((high - start) / spacing) + 1.0)
    offsets = start + k * spacing
    return offsets[(offsets > low) & (offsets < high)]


def exponential_offsets(
    normal: np.ndarray, mean_spacing: float, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """Offsets of planes ``n . x = d`` along ``n = normal / |normal|`` from a 1-D Poisson process.

    The process has rate ``1 / mean_spacing`` on the box's range ``(min n.x, max n.x)``: the first
    offset lies an exponential distance (mean ``mean_spacing``) above the minimum and successive
    gaps are independent exponentials of the same mean. It is sampled in the equivalent form
    ``N ~ Poisson(range / mean_spacing)`` offsets placed uniformly and sorted ascending.
    """
    low, high = offset_range(normal, lower, upper)
    mean_spacing = _positive("mean_spacing", mean_spacing)
    return np.sort(rng.uniform(low, high, rng.poisson((high - low) / mean_spacing)))


def expected_poisson_count(lower: np.ndarray, upper: np.ndarray, density: float) -> float:
    """``density * volume`` (area in 2-D): the mean count of ``poisson_centres(..., density=density)``."""
    lo, hi = as_box(lower, upper)
    return _non_negative("density", density) * float(np.prod(hi - lo))


def poisson_centres(
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
    density: float | None = None,
    count: int | None = None,
) -> np.ndarray:
    """Joint centres uniform in the box, shape ``(count, dimension)``.

    Give exactly one of ``count`` (that many points) or ``density`` (points per unit volume, or
    area in 2-D): a homogeneous Poisson point process, whose count is
    ``Poisson(expected_poisson_count(lower, upper, density))``.
    """
    lo, hi = as_box(lower, upper)
    if (density is None) == (count is None):
        raise ValueError("give exactly one of 'density' and 'count'")
    if density is not None:
        count = int(rng.poisson(expected_poisson_count(lo, hi, density)))
    return rng.uniform(lo, hi, size=(_count(count), lo.size))


def uniform_point_in_shape(shape: np.ndarray, rng: np.random.Generator, fallback: np.ndarray) -> np.ndarray:
    """A point uniform on a 2-D segment (its two ends) or in a convex 3-D polygon (ordered corners).

    Segment ``p q``: ``p + U (q - p)``. Polygon: the triangles ``(c_0, c_k, c_k+1)`` fanned out of
    the first corner are chosen in proportion to their areas with ``U1``, and a point uniform in
    the chosen one is ``c_0 + u (c_k - c_0) + v (c_k+1 - c_0)`` with ``(u, v) = (U2, U3)``, or
    ``(1 - U2, 1 - U3)`` when ``U2 + U3 > 1`` (the square folded onto the triangle). Exactly one
    (2-D) or three (3-D) numbers are drawn, whatever the shape, so the stream stays in step;
    ``fallback`` is returned for a shape without length or area.
    """
    shape = np.asarray(shape, dtype=float)
    if shape.shape[1] == 2:
        t = rng.random()
        return shape[0] + t * (shape[1] - shape[0]) if len(shape) == 2 else np.asarray(fallback)
    pick, u, v = rng.random(3)
    if len(shape) < 3:
        return np.asarray(fallback)
    first, second, third = shape[0], shape[1:-1], shape[2:]
    areas = 0.5 * np.linalg.norm(np.cross(second - first, third - first), axis=1)
    total = float(areas.sum())
    if not total > 0.0:
        return np.asarray(fallback)
    k = min(int(np.searchsorted(np.cumsum(areas) / total, pick, side="right")), len(areas) - 1)
    if u + v > 1.0:
        u, v = 1.0 - u, 1.0 - v
    return first + u * (second[k] - first) + v * (third[k] - first)
