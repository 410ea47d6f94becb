"""Pole density on the stereonet: Kamb and 1 % counting circles and their contour lines.

Poles are axes (``stereonet``): a counting circle near the primitive counts poles on both sides
of the net. Pure numpy/scipy, drawn by ``rockslice_gui.ui.stereonet.contours``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    pass

from .stereonet import _check_projection, pole_axes, xy_axes

DENSITY_METHODS = ("kamb", "1%")

__all__ = ["DENSITY_METHODS", "DensityGrid", "contour_segments", "counting_area", "pole_density"]


@dataclass(frozen=True, eq=False)
class DensityGrid:
    """Pole density on a square grid of the net.

    ``values[j, i]`` is the density at net point ``(x[i], y[j])``; nodes outside the primitive
    carry the value of the primitive's point in their direction, so contours reach the primitive
    and a drawing clips them to it. ``unit`` is ``"sigma"`` (Kamb: counts in standard deviations
    of the count expected for uniformly spread poles) or ``"%"`` (1 % circle: percent of the poles
    per 1 % of the net's area); ``expected`` is the value uniformly spread poles give (3 and 1).
    ``levels`` are the contour levels, ascending; ``count`` the number of poles.
    """

    method: str
    x: np.ndarray
    y: np.ndarray
    values: np.ndarray
    levels: tuple[float, ...]
    expected: float
    unit: str
    count: int


def counting_area(method: str, count: int) -> float:
    """The counting circle's share of the hemisphere (of the net's area on the equal-area net).

    ``"kamb"``: ``A = 9 / (n + 9)``, so that the count expected for ``n`` uniformly spread poles,
    ``n A``, is three standard deviations ``3 sqrt(n A (1 - A))`` of it (Kamb 1959).
    ``"1%"``: ``A = 0.01``, the classical 1 % counting circle (radius 0.1 on the unit Schmidt net).
    """
    if method == "kamb":
        return 9.0 / (count + 9.0)
    if method == "1%":
        return 0.01
    raise ValueError(f"method must be one of {DENSITY_METHODS}, got {method!r}")


def _levels(maximum: float, smallest_step: float, most: int = 7) -> tuple[float, ...]:
    """Contour levels ``step, 2 step, ...`` up to ``maximum``: the first ``step`` of
    ``smallest_step * (1, 2, 5, 10, 20, ...)`` that gives at most ``most`` of them."""
    step = smallest_step
    multipliers = (2.0, 2.5, 2.0)  # 1 -> 2 -> 5 -> 10 -> ...
    turn = 0
    while maximum / step > most:
        step *= multipliers[turn % 3]
        turn += 1
    return tuple(float(step * k) for k in range(1, int(np.floor(maximum / step + 1e-9)) + 1))


def pole_density(
    dip: np.ndarray,
    dip_direction: np.ndarray,
    method: str = "kamb",
    projection: str = "equal-area",
    resolution: int = 101,
) -> DensityGrid:
    """Pole density of planes (degrees) by counting circles, the poles counted as **undirected axes**.

    At each grid node (its axis ``u``, from ``xy_axes``), the count is the number of poles ``p``
    with ``|u . p| >= 1 - A``: a cone of ``A`` (``counting_area``) of the sphere's axes about ``u``.
    Because ``|u . p|`` is used, a pole near the primitive counts at the node beside it and at the
    antipodal node across the net, and the density at antipodal points of the primitive is the
    same. Kamb: ``values = count / sigma`` with ``sigma = sqrt(n A (1 - A))``, levels every 2 sigma
    (coarser when the peak is high), ``expected = 3``; 1 %: ``values = 100 count / n``, levels
    every 1 % (coarser when needed), ``expected = 1``.
    """
    _check_projection(projection)
    poles = pole_axes(np.ravel(dip), np.ravel(dip_direction))
    n = poles.shape[0]
    area = counting_area(method, n)
    x = y = np.linspace(-1.0, 1.0, resolution)
    nodes = xy_axes(*np.meshgrid(x, y), projection).reshape(-1, 3)
    if n == 0:
        counts = np.zeros(nodes.shape[0])
    else:
        from scipy.spatial import cKDTree  # only when contours are asked for

        tree = cKDTree(np.vstack([poles, -poles]))  # |u.p| >= c  <=>  |u -/+ p| <= sqrt(2 - 2c)
        counts = tree.query_ball_point(nodes, np.sqrt(2.0 * area), return_length=True).astype(float)
    counts = counts.reshape(resolution, resolution)
    if method == "kamb":
        sigma = np.sqrt(n * area * (1.0 - area))
        values, expected, unit, step = counts / sigma if n else counts, 3.0, "sigma", 2.0
    else:
        values, expected, unit, step = 100.0 * counts / max(n, 1), 1.0, "%", 1.0
    levels = _levels(float(values.max()), step) if n else ()
    return DensityGrid(method, x, y, values, levels, expected, unit, n)


def contour_segments(x: np.ndarray, y: np.ndarray, values: np.ndarray, level: float) -> np.ndarray:
    """The contour line ``values = level`` by marching squares: an ``(m, 2, 2)`` array of segments.

    ``values[j, i]`` is at ``(x[i], y[j])``. Each grid cell whose corners lie on both sides of
    the level gives one segment between the interpolated crossings of its edges, or two for a
    saddle (all four edges crossed), which the mean of the four corners resolves.
    """
    v, x, y = (np.asarray(a, dtype=float) for a in (values, x, y))
    x0, x1 = np.broadcast_to(x[:-1], v[:-1, :-1].shape), np.broadcast_to(x[1:], v[:-1, :-1].shape)
    y0, y1 = np.broadcast_to(y[:-1, None], x0.shape), np.broadcast_to(y[1:, None], x0.shape)
    corners = (v[:-1, :-1], v[:-1, 1:], v[1:, 1:], v[1:, :-1])  # (x0,y0) (x1,y0) (x1,y1) (x0,y1)
    ends = [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x0, y1), (x1, y1)), ((x0, y0), (x0, y1))]
    pairs = ((0, 1), (1, 2), (3, 2), (0, 3))  # the corners each edge joins, as ``ends``
    crossed, points = [], []
    for (first, second), ((ax, ay), (bx, by)) in zip(pairs, ends, strict=True):
        va, vb = corners[first], corners[second]
        crossed.append((va >= level) != (vb >= level))
        t = np.clip((level - va) / np.where(vb == va, 1.0, vb - va), 0.0, 1.0)
        points.append(np.stack([ax + t * (bx - ax), ay + t * (by - ay)], axis=-1))
    crossed_all, points_all = np.stack(crossed, axis=-1), np.stack(points, axis=-2)  # (..., 4), (..., 4, 2)
    number = crossed_all.sum(axis=-1)
    simple = number == 2
    edge_order = np.argsort(~crossed_all[simple], axis=-1, kind="stable")[:, :2]
    segments = [np.take_along_axis(points_all[simple], edge_order[:, :, None], axis=1)]
    saddle = number == 4
    if saddle.any():
        # the centre joins the corners on its side; the segments cut off the two others
        centre = sum(corner[saddle] for corner in corners) / 4.0
        joins_first = ((centre >= level) == (corners[0][saddle] >= level))[:, None, None]
        p = points_all[saddle]
        segments += [
            np.where(joins_first, p[:, [0, 1]], p[:, [0, 3]]),  # cut off corner 1, else corner 0
            np.where(joins_first, p[:, [3, 2]], p[:, [1, 2]]),  # cut off corner 3, else corner 2
        ]
    return np.concatenate(segments, axis=0)
