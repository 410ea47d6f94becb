"""Stereonet math: known poles on both nets, inverses, circles, Fisher cones, density, means, the rose."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rockslice_gui.core.files.project import parse_project
from rockslice_gui.core.geometry.orientation import dip_from_normal, normal_from_dip
from rockslice_gui.core.rockmass.density import contour_segments, counting_area, pole_density
from rockslice_gui.core.rockmass.distributions import fisher_poles
from rockslice_gui.core.rockmass.stereonet import (
    NEUTRAL_COLOUR,
    StereonetContent,
    axes_xy,
    fisher_cone_angle,
    great_circle,
    mean_axis,
    mean_plane,
    plane_at,
    plane_of_axes,
    pole_axes,
    pole_xy,
    rose_angle,
    rose_counts,
    rose_xy,
    small_circle,
    stereonet_content,
    von_mises_half_width,
    xy_axes,
)

NETS = ("equal-area", "equal-angle")
DIPS = st.floats(0.0, 90.0)
DIP_DIRECTIONS = st.floats(0.0, 360.0, exclude_max=True)


def angle_between_axes(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle in degrees between undirected axes (rows)."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    cross = np.linalg.norm(np.cross(a, b), axis=-1)
    return np.degrees(np.arctan2(cross, np.abs(np.sum(a * b, axis=-1))))  # accurate for tiny angles too


def same_plane(dip_a, dir_a, dip_b, dir_b) -> float:
    return float(angle_between_axes(normal_from_dip(dip_a, dir_a), normal_from_dip(dip_b, dir_b)))


# --- known values -------------------------------------------------------------------------------


@pytest.mark.parametrize("net", NETS)
@pytest.mark.parametrize(
    ("dip", "dip_direction", "expected"),
    [
        (0, 0, (0, 0)),  # horizontal plane: pole at the centre
        (0, 217, (0, 0)),
        (90, 90, (-1, 0)),  # vertical, dipping East: pole at West on the primitive
        (90, 270, (1, 0)),
        (90, 0, (0, -1)),  # dipping North: pole at South
        (90, 180, (0, 1)),
    ],
)
def test_pole_xy_at_the_centre_and_on_the_primitive(net, dip, dip_direction, expected):
    x, y = pole_xy(dip, dip_direction, net)
    assert isinstance(x, float) and isinstance(y, float)
    assert (x, y) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(
    ("net", "radius"),
    [("equal-area", np.sqrt(2) * np.sin(np.radians(30))), ("equal-angle", np.tan(np.radians(30)))],
)
def test_pole_of_a_60_degree_plane_on_each_net(net, radius):
    # dip 60 towards 045: pole plunges 30 towards 225 (south-west), 60 from the vertical
    x, y = pole_xy(60, 45, net)
    assert np.hypot(x, y) == pytest.approx(radius, abs=1e-12)
    assert (x, y) == pytest.approx((-radius / np.sqrt(2), -radius / np.sqrt(2)), abs=1e-12)


def test_equal_area_net_keeps_area():
    """1 - cos(t) of the sphere's axes within t of the vertical fill r^2 of the unit Schmidt net."""
    for dip in (10.0, 45.0, 80.0):
        x, _ = pole_xy(dip, 270.0)
        assert x**2 == pytest.approx(1 - np.cos(np.radians(dip)), abs=1e-12)


def test_pole_xy_takes_arrays():
    dips, directions = np.array([0.0, 90.0, 30.0]), np.array([0.0, 90.0, 180.0])
    x, y = pole_xy(dips, directions, "equal-angle")
    assert isinstance(x, np.ndarray) and x.shape == (3,)
    for i in range(3):
        assert (x[i], y[i]) == pytest.approx(pole_xy(dips[i], directions[i], "equal-angle"))


def test_unknown_projection_is_refused():
    with pytest.raises(ValueError, match="projection"):
        pole_xy(10, 10, "mercator")


@given(DIPS, DIP_DIRECTIONS)
def test_pole_axes_and_plane_of_axes_agree_with_orientation(dip, dip_direction):
    np.testing.assert_allclose(pole_axes(dip, dip_direction), normal_from_dip(dip, dip_direction), atol=1e-12)
    got = plane_of_axes(normal_from_dip(dip, dip_direction))
    expected = dip_from_normal(normal_from_dip(dip, dip_direction))
    assert float(got[0]) == pytest.approx(expected[0], abs=1e-6)  # arccos there loses ~1e-8 rad near 0
    assert same_plane(float(got[0]), float(got[1]), *expected) < 1e-6


# --- the inverse ------------------------------------------------------------------------------------


@pytest.mark.parametrize("net", NETS)
@given(dip=DIPS, dip_direction=DIP_DIRECTIONS)
def test_plane_at_inverts_pole_xy(net, dip, dip_direction):
    back_dip, back_direction = plane_at(*pole_xy(dip, dip_direction, net), net)
    assert isinstance(back_dip, float)
    assert back_dip == pytest.approx(dip, abs=1e-6)
    assert same_plane(back_dip, back_direction, dip, dip_direction) < 1e-6
    assert 0.0 <= back_direction < 360.0


@pytest.mark.parametrize("net", NETS)
@given(x=st.floats(-1.0, 1.0), y=st.floats(-1.0, 1.0))
def test_pole_xy_inverts_plane_at(net, x, y):
    if np.hypot(x, y) > 1.0:
        return
    assert pole_xy(*plane_at(x, y, net), net) == pytest.approx((x, y), abs=1e-9)


@pytest.mark.parametrize("net", NETS)
def test_points_outside_the_primitive_clamp_to_it(net):
    assert plane_at(3.0, 0.0, net) == pytest.approx((90.0, 270.0))
    dip, direction = plane_at(0.0, -2.0, net)  # beyond South: the pole of a vertical plane dipping North
    assert dip == pytest.approx(90.0) and same_plane(dip, direction, 90, 0) < 1e-9
    np.testing.assert_allclose(np.linalg.norm(xy_axes([5.0, -0.2], [5.0, 0.1], net), axis=-1), 1.0)


def test_axes_xy_folds_upper_hemisphere_axes():
    up = np.array([[0.3, -0.4, -0.5]])
    np.testing.assert_allclose(axes_xy(up), axes_xy(-up))


# --- great and small circles --------------------------------------------------------------------------


@pytest.mark.parametrize("net", NETS)
@pytest.mark.parametrize(("dip", "dip_direction"), [(0, 0), (30, 200), (60, 45), (89.5, 10), (90, 90)])
def test_great_circle_points_lie_90_degrees_from_the_pole(net, dip, dip_direction):
    trace = great_circle(dip, dip_direction, net)
    axes = xy_axes(trace[:, 0], trace[:, 1], net)
    pole = normal_from_dip(dip, dip_direction)
    np.testing.assert_allclose(angle_between_axes(axes, pole), 90.0, atol=1e-6)
    assert np.all(np.hypot(trace[:, 0], trace[:, 1]) <= 1.0 + 1e-12)
    assert np.hypot(*trace[0]) == pytest.approx(1.0) and np.hypot(*trace[-1]) == pytest.approx(1.0)


def test_great_circle_of_a_plane_dipping_east_passes_east_of_the_centre():
    trace = great_circle(40, 90)
    lowest = trace[np.argmin(np.hypot(trace[:, 0], trace[:, 1]))]
    assert lowest == pytest.approx(pole_xy(50, 270), abs=1e-3)  # the dip line plunges 40 East
    assert trace[0] == pytest.approx((0, 1), abs=1e-12)  # strike North (right-hand rule)


def largest_jump(polyline: np.ndarray) -> float:
    return float(np.max(np.linalg.norm(np.diff(polyline, axis=0), axis=1)))


@pytest.mark.parametrize("net", NETS)
@pytest.mark.parametrize(("dip", "dip_direction", "half_angle"), [(85, 90, 20), (70, 300, 30), (90, 0, 10)])
def test_small_circle_about_a_near_horizontal_axis_splits_at_the_primitive(
    net, dip, dip_direction, half_angle
):
    axis = normal_from_dip(dip, dip_direction)
    pieces = small_circle(axis, half_angle, net)
    assert len(pieces) == 2
    for piece in pieces:
        assert largest_jump(piece) < 0.05  # no chord across the net
        assert np.hypot(*piece[0]) == pytest.approx(1.0) and np.hypot(*piece[-1]) == pytest.approx(1.0)
        axes = xy_axes(piece[:, 0], piece[:, 1], net)
        np.testing.assert_allclose(angle_between_axes(axes, axis), half_angle, atol=1e-6)
    # the two arcs end at antipodal points of the primitive
    ends = {tuple(np.round(point, 9)) for piece in pieces for point in (piece[0], piece[-1])}
    assert all(tuple(np.round(-np.array(point), 9)) in ends for point in ends)


@pytest.mark.parametrize("net", NETS)
def test_small_circle_inside_the_net_is_one_closed_ring(net):
    axis = normal_from_dip(30, 120)
    (ring,) = small_circle(axis, 25, net)
    assert ring[0] == pytest.approx(ring[-1])
    assert largest_jump(ring) < 0.05
    axes = xy_axes(ring[:, 0], ring[:, 1], net)
    np.testing.assert_allclose(angle_between_axes(axes, axis), 25, atol=1e-6)
    assert small_circle(-axis, 25, net)[0] == pytest.approx(ring)  # an axis, not a direction


def test_fisher_cone_holds_the_stated_share_of_fisher_samples():
    rng = np.random.default_rng(3)
    mean = normal_from_dip(50, 10)
    for kappa in (5.0, 40.0, 400.0):
        for probability in (0.63, 0.95):
            poles = fisher_poles(mean, kappa, 20000, rng, fold=False)
            inside = np.degrees(np.arccos(np.clip(poles @ mean, -1, 1))) <= fisher_cone_angle(
                kappa, probability
            )
            assert inside.mean() == pytest.approx(probability, abs=0.01)


def test_fisher_cone_angle_known_values():
    # large kappa: cos h = 1 + ln(1 - P) / kappa, and h ~ 140 deg / sqrt(kappa) for P = 0.95
    assert fisher_cone_angle(100) == pytest.approx(np.degrees(np.arccos(1 + np.log(0.05) / 100)), rel=1e-9)
    assert fisher_cone_angle(1e6) == pytest.approx(140.0 / np.sqrt(1e6), rel=0.01)
    assert fisher_cone_angle(1.0) > 90.0  # too dispersed for a cone on a hemisphere
    with pytest.raises(ValueError, match="kappa"):
        fisher_cone_angle(0.0)


def test_von_mises_half_width_holds_the_stated_share():
    rng = np.random.default_rng(4)
    for kappa in (2.0, 50.0, 2000.0):
        spread = np.degrees(np.abs(rng.vonmises(0.0, kappa, 20000)))
        assert np.mean(spread <= von_mises_half_width(kappa)) == pytest.approx(0.95, abs=0.01)


# --- means --------------------------------------------------------------------------------------------


def test_mean_of_poles_straddling_the_primitive():
    """Steep joints dipping 85 E and 85 W (poles at both sides of the net) average to a vertical N-S plane."""
    dip, direction = mean_plane([85, 85, 87, 88], [90, 270, 92, 268])
    assert dip == pytest.approx(90.0, abs=0.6)
    assert same_plane(dip, direction, 90, 90) < 2.0
    resultant = pole_axes([85, 85], [90, 270]).sum(axis=0)
    assert plane_of_axes(resultant)[0] < 1.0  # what a directed mean gets wrong: a horizontal plane


def test_mean_of_poles_straddling_the_vertical():
    dip, _ = mean_plane([5, 5, 5, 5], [0, 90, 180, 270])
    assert dip == pytest.approx(0.0, abs=1e-9)
    dip, direction = mean_plane([6, 2], [90, 270])  # 6 E and 2 W: 2 degrees East
    assert dip == pytest.approx(2.0, abs=1e-3) and direction == pytest.approx(90.0, abs=1e-3)


def test_mean_axis_of_2d_directions_straddling_zero():
    a = np.radians([175.0, 5.0, 178.0, 2.0])
    direction = mean_axis(np.column_stack([np.cos(a), np.sin(a)]))
    assert float(rose_angle(*direction)) in (pytest.approx(0.0, abs=1e-9), pytest.approx(180.0, abs=1e-9))


def test_mean_axis_refuses_no_axes():
    with pytest.raises(ValueError, match="non-empty"):
        mean_axis(np.zeros((0, 3)))


# --- density ---------------------------------------------------------------------------------------


def uniform_axes(count: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Planes whose poles are uniform on the sphere (as axes)."""
    v = rng.normal(size=(count, 3))
    return plane_of_axes(v)


def inside(grid) -> np.ndarray:
    xx, yy = np.meshgrid(grid.x, grid.y)
    return np.hypot(xx, yy) <= 1.0


def test_counting_areas():
    assert counting_area("kamb", 91) == pytest.approx(0.09)
    assert counting_area("1%", 5) == 0.01
    n, a = 300, counting_area("kamb", 300)
    assert n * a == pytest.approx(3 * np.sqrt(n * a * (1 - a)))  # expected count = 3 sigma
    with pytest.raises(ValueError, match="method"):
        counting_area("schmidt", 3)


@pytest.mark.parametrize("net", NETS)
@pytest.mark.parametrize(("method", "spread"), [("kamb", 1.0), ("1%", 0.25)])
def test_density_of_uniform_axes_is_the_expected_value_everywhere(net, method, spread):
    dip, direction = uniform_axes(2000, np.random.default_rng(5))
    grid = pole_density(dip, direction, method, net, resolution=61)
    values = grid.values[inside(grid)]
    assert values.mean() == pytest.approx(grid.expected, rel=0.03)
    # the count is binomial: its standard deviation is 1 sigma (Kamb), ~0.22 % (1 %, n A = 20)
    assert np.mean(np.abs(values - grid.expected) < 3.3 * spread) > 0.99


@pytest.mark.parametrize("net", NETS)
def test_density_of_a_tight_cluster_peaks_at_its_mean(net):
    mean = normal_from_dip(40, 300)
    dip, direction = plane_of_axes(fisher_poles(mean, 100.0, 200, np.random.default_rng(6)))
    grid = pole_density(dip, direction, "kamb", net, resolution=101)
    j, i = np.unravel_index(np.argmax(grid.values), grid.values.shape)
    peak = xy_axes(grid.x[i], grid.y[j], net)
    assert angle_between_axes(peak, mean) < 5.0
    assert grid.levels[0] == 2.0 or grid.levels[0] > 2.0
    assert grid.levels[-1] <= grid.values.max()
    assert len(grid.levels) <= 7 and grid.unit == "sigma"


@pytest.mark.parametrize("method", ["kamb", "1%"])
def test_density_of_a_set_straddling_the_primitive_is_undirected(method):
    """Poles of steep N-S joints lie at both East and West: each counts on both sides of the net."""
    poles = fisher_poles(normal_from_dip(90, 90), 60.0, 400, np.random.default_rng(7))
    assert 100 < np.count_nonzero(poles[:, 1] < 0) < 300  # really split between West and East
    dip, direction = plane_of_axes(poles)
    grid = pole_density(dip, direction, method, resolution=81)
    xx, yy = np.meshgrid(grid.x, grid.y)
    rim = np.hypot(xx, yy) >= 1.0
    np.testing.assert_allclose(grid.values[rim], grid.values[::-1, ::-1][rim])  # antipodes alike
    centre_row = grid.values[40]
    assert centre_row[0] == pytest.approx(centre_row[-1])
    assert centre_row[0] == pytest.approx(grid.values.max(), rel=0.15)  # the whole set, not half of it


def test_density_of_no_poles_is_empty():
    grid = pole_density(np.zeros(0), np.zeros(0), "kamb", resolution=11)
    assert grid.levels == () and grid.count == 0 and not grid.values.any()


def test_contour_segments_of_a_paraboloid_lie_on_a_circle():
    x = y = np.linspace(-1, 1, 41)
    xx, yy = np.meshgrid(x, y)
    segments = contour_segments(x, y, xx**2 + yy**2, 0.25)
    radii = np.hypot(segments[..., 0], segments[..., 1])
    np.testing.assert_allclose(radii, 0.5, atol=2e-3)
    assert segments.shape[0] > 50


def test_contour_segments_resolve_saddles():
    x = y = np.linspace(-1, 1, 4)  # no node on an axis, so the middle cell is a saddle
    xx, yy = np.meshgrid(x, y)
    segments = contour_segments(x, y, xx * yy + 0.01, 0.0)
    ends = segments.reshape(-1, 2)
    assert np.all(np.isclose(ends[:, 0], 0.0, atol=0.05) | np.isclose(ends[:, 1], 0.0, atol=0.05))
    middle = [s for s in segments if np.all(np.abs(s) < 1 / 3 + 1e-9)]
    assert len(middle) == 2


# --- 2-D rose ------------------------------------------------------------------------------------


@given(st.floats(0.0, 180.0, exclude_max=True), st.floats(0.05, 1.0))
def test_rose_round_trip(angle, radius):
    x, y = rose_xy(angle, radius)
    assert y >= -1e-12
    back, opposite = rose_angle(x, y), rose_angle(-x, -y)
    assert isinstance(back, float) and 0.0 <= back < 180.0
    for value in (back, opposite):  # a line: the opposite point gives the same angle
        assert min(abs(value - angle), 180 - abs(value - angle)) == pytest.approx(0.0, abs=1e-9)


def test_rose_known_directions():
    assert rose_xy(0.0) == pytest.approx((1.0, 0.0))
    assert rose_xy(90.0) == pytest.approx((0.0, 1.0))
    assert rose_angle(-1.0, 1.0) == pytest.approx(135.0)
    assert rose_angle(1.0, -1.0) == pytest.approx(135.0)  # the same line
    # bins centred on their angles: 0° holds [-5, 5), 10° holds [5, 15), 170° holds [165, 175)
    np.testing.assert_array_equal(rose_counts([1, 9, 11, 179.9, 181, 170], 10.0)[[0, 1, 17]], [3, 2, 1])
    np.testing.assert_array_equal(np.flatnonzero(rose_counts([0.0, 90.0])), [0, 9])


# --- from a project -----------------------------------------------------------------------------


def project_3d() -> dict:
    return {
        "format": "rockslice-project",
        "version": 1,
        "dimension": 3,
        "domain": {"min": [0, 0, 0], "max": [10, 10, 10]},
        "settings": {"seed": 1},
        "joint_sets": [
            {"name": "A", "colour": "#d62728", "dip": 88, "dip_direction": 90, "kappa": 80,
             "placement": {"method": "poisson", "count": 40}},
            {"name": "B", "dip": 20, "dip_direction": 200, "placement": {"method": "spacing", "spacing": 3}},
        ],
        "joints": [
            {"dip": 45, "dip_direction": 10, "point": [5, 5, 5]},
            {"dip": 30, "dip_direction": 30, "point": [5, 5, 5], "set": "A"},
            {"dip": 60, "dip_direction": 300, "point": [5, 5, 5], "set": "extra"},
        ],
    }  # fmt: skip


def test_stereonet_content_of_a_3d_project():
    project = parse_project(json.loads(json.dumps(project_3d())), "test")
    content = stereonet_content(project)
    assert content.dimension == 3
    a, b = content.sets
    assert (a.index, a.name, a.colour, a.orientation, a.kappa) == (0, "A", "#d62728", (88.0, 90.0), 80.0)
    assert (b.index, b.name, b.kappa, b.orientation) == (1, "B", None, (20.0, 200.0))
    assert b.colour == project.joint_sets[1].colour
    assert content.joint_orientations.shape == (len(project.joints), 2)
    assert list(content.joint_sets[:3]) == [-1, 0, 2]
    assert content.joint_colours[0] == NEUTRAL_COLOUR
    assert content.joint_colours[1] == "#d62728"
    assert content.joint_colours[2] not in (NEUTRAL_COLOUR, "#d62728")  # its own group's colour
    assert a.joint_count == 41 and a.joint_count == np.count_nonzero(content.joint_sets == 0)
    # set A straddles the primitive: its sample mean is still near 88/090 (or 88/270 alike)
    assert same_plane(*a.sample_mean, 88, 90) < 5.0
    assert b.sample_mean == pytest.approx((20.0, 200.0))
    for joint, row in zip(project.joints, content.joint_orientations, strict=True):
        assert tuple(row) == (joint.orientation["dip"], joint.orientation["dip_direction"])


def test_stereonet_content_of_a_2d_project():
    data = {
        "format": "rockslice-project",
        "version": 1,
        "dimension": 2,
        "domain": {"min": [0, 0], "max": [10, 10]},
        "joint_sets": [
            {"name": "steep", "angle": 175, "kappa": 200, "placement": {"method": "poisson", "count": 30}}
        ],
        "joints": [{"angle": 30, "point": [5, 5]}],
    }
    content = stereonet_content(parse_project(data, "test"))
    assert content.dimension == 2 and content.joint_orientations.shape == (31, 1)
    (steep,) = content.sets
    assert steep.orientation == (175.0,) and steep.joint_count == 30
    (mean,) = steep.sample_mean
    assert min(abs(mean - 175), 180 - abs(mean - 175)) < 3.0  # straddles 0/180 and still averages right


def test_empty_content():
    content = StereonetContent.empty(2)
    assert content.sets == () and content.joint_orientations.shape == (0, 1)
    assert StereonetContent.empty().joint_orientations.shape == (0, 2)
