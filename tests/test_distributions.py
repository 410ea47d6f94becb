"""The statistical building blocks of joint-set generation: orientations, sizes and positions."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import special, stats

from rockslice_gui.core.geometry.orientation import normal_from_angle, normal_from_dip, orthonormal_frame
from rockslice_gui.core.rockmass.distributions import (
    expected_plane_count,
    expected_poisson_count,
    exponential_offsets,
    exponential_sizes,
    fisher_kappa_estimate,
    fisher_poles,
    fixed_sizes,
    lognormal_sizes,
    poisson_centres,
    power_law_sizes,
    sample_sizes,
    spacing_offsets,
    von_mises_angles,
)

OBLIQUE = normal_from_dip(30.0, 120.0)
NORTH = normal_from_dip(90.0, 180.0)  # (1, 0, 6e-17): the pole of a vertical joint striking E-W


def rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


def angles_deg(poles: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Angle between each pole and ``axis``, in degrees, without arccos's loss near 0."""
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(poles, axis), axis=1), poles @ axis))


# --- Fisher ------------------------------------------------------------------------------------


@pytest.mark.parametrize("axis", [OBLIQUE, NORTH, np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])])
def test_orthonormal_frame_is_right_handed_with_axis_last(axis):
    frame = orthonormal_frame(axis)
    np.testing.assert_allclose(frame.T @ frame, np.eye(3), atol=1e-14)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    np.testing.assert_allclose(frame[:, 2], axis)


@pytest.mark.parametrize("kappa", [5.0, 50.0, 500.0, 5000.0])
def test_kappa_estimate_of_unfolded_samples_recovers_kappa(kappa):
    poles = fisher_poles(OBLIQUE, kappa, 20_000, rng(int(kappa)), fold=False)
    assert fisher_kappa_estimate(poles) == pytest.approx(kappa, rel=0.05)


def test_cosine_to_mean_and_azimuth_follow_fisher_law():
    kappa = 5.0
    poles = fisher_poles(OBLIQUE, kappa, 20_000, rng(1), fold=False)
    w = poles @ OBLIQUE
    cdf = lambda x: np.expm1(kappa * (x + 1.0)) / np.expm1(2.0 * kappa)  # noqa: E731
    assert stats.kstest(w, cdf).pvalue > 0.01
    e1, e2 = orthonormal_frame(OBLIQUE)[:, :2].T
    azimuth = np.arctan2(poles @ e2, poles @ e1) % (2.0 * np.pi)
    assert stats.kstest(azimuth, stats.uniform(0.0, 2.0 * np.pi).cdf).pvalue > 0.01


@pytest.mark.parametrize("mean", [OBLIQUE, NORTH, np.array([0.0, 0.0, 1.0]), normal_from_dip(90.0, 45.0)])
def test_resultant_of_samples_points_to_mean_pole(mean):
    poles = fisher_poles(mean, 50.0, 20_000, rng(2), fold=False)
    resultant = poles.sum(axis=0)
    assert angles_deg(resultant[None, :] / np.linalg.norm(resultant), mean)[0] < 0.2
    np.testing.assert_allclose(np.linalg.norm(poles, axis=1), 1.0, atol=1e-12)


def test_huge_kappa_is_finite_tight_and_still_scattered():
    kappa = 1e6
    poles = fisher_poles(OBLIQUE, kappa, 20_000, rng(3))
    assert np.all(np.isfinite(poles))
    theta = np.radians(angles_deg(poles, OBLIQUE))
    assert theta.max() < np.radians(0.5)
    # E[1 - cos theta] = 1 / kappa (up to e^-2kappa): the scatter is right, not collapsed to 0.
    assert np.mean(2.0 * np.sin(theta / 2.0) ** 2) == pytest.approx(1.0 / kappa, rel=0.05)


def test_tiny_kappa_is_uniform_on_the_sphere():
    # exp(-2e-20) rounds to 1: a formula without expm1 / log1p would give W = 1 for every pole.
    poles = fisher_poles(np.array([0.0, 0.0, 1.0]), 1e-20, 20_000, rng(4), fold=False)
    assert np.all(np.isfinite(poles))
    assert stats.kstest(poles[:, 2], stats.uniform(-1.0, 2.0).cdf).pvalue > 0.01


def test_folding_reverses_exactly_the_upper_hemisphere_poles():
    folded = fisher_poles(OBLIQUE, 2.0, 5_000, rng(5))
    directed = fisher_poles(OBLIQUE, 2.0, 5_000, rng(5), fold=False)
    assert np.all(folded[:, 2] >= 0.0)
    assert np.any(directed[:, 2] < 0.0)
    np.testing.assert_array_equal(folded, np.where(directed[:, 2:] < 0.0, -directed, directed))


def test_horizontal_mean_pole_folds_to_both_ends_and_axial_estimate_undoes_it():
    mean = normal_from_dip(90.0, 45.0)  # a vertical joint: its pole is horizontal
    kappa = 200.0
    poles = fisher_poles(mean, kappa, 20_000, rng(6))
    assert np.all(poles[:, 2] >= 0.0)
    axial_angle = angles_deg(poles, mean)
    axial_angle = np.minimum(axial_angle, 180.0 - axial_angle)
    assert axial_angle.max() < 25.0  # P(theta > 25 deg) = exp(-kappa (1 - cos 25 deg)) ~ 1e-8
    assert 0.4 < np.mean(poles @ mean < 0.0) < 0.6  # about half were reversed by the fold
    assert fisher_kappa_estimate(poles) < 0.1 * kappa  # the documented bias of the directed estimate
    assert fisher_kappa_estimate(poles, axial=True) == pytest.approx(kappa, rel=0.05)


@pytest.mark.parametrize("kappa", [0.0, -1.0, float("nan"), float("inf")])
def test_non_positive_kappa_raises(kappa):
    with pytest.raises(ValueError, match="kappa"):
        fisher_poles(OBLIQUE, kappa, 10, rng())


def test_zero_mean_pole_raises():
    with pytest.raises(ValueError, match="mean_pole"):
        fisher_poles(np.zeros(3), 10.0, 10, rng())


def test_kappa_estimate_of_identical_poles_is_infinite():
    assert fisher_kappa_estimate(np.tile(OBLIQUE, (5, 1))) == float("inf")


# --- von Mises ---------------------------------------------------------------------------------


def test_von_mises_angles_wrap_around_180_with_the_right_spread():
    kappa = 10.0
    angles = von_mises_angles(175.0, kappa, 50_000, rng(7))
    assert np.all((angles >= 0.0) & (angles < 180.0))
    assert np.any(angles < 10.0) and np.any(angles > 170.0)
    deviation = np.radians((angles - 175.0 + 90.0) % 180.0 - 90.0)
    assert np.mean(deviation) == pytest.approx(0.0, abs=0.01)
    assert np.mean(np.cos(deviation)) == pytest.approx(special.i1(kappa) / special.i0(kappa), rel=0.01)


def test_von_mises_fold_never_returns_180():
    angles = von_mises_angles(0.0, 1e32, 10_000, rng(8))  # half are -1e-14 deg before folding
    assert np.all((angles >= 0.0) & (angles < 180.0))


def test_von_mises_non_positive_kappa_raises():
    with pytest.raises(ValueError, match="kappa"):
        von_mises_angles(30.0, 0.0, 10, rng())


# --- sizes -------------------------------------------------------------------------------------


def test_lognormal_matches_requested_mean_and_sd():
    sizes = lognormal_sizes(5.0, 1.0, 200_000, rng(9))
    assert np.all(sizes > 0.0)
    assert sizes.mean() == pytest.approx(5.0, rel=0.02)
    assert sizes.std() == pytest.approx(1.0, rel=0.02)


def test_lognormal_zero_sd_is_constant_and_negative_sd_raises():
    np.testing.assert_array_equal(lognormal_sizes(5.0, 0.0, 4, rng()), np.full(4, 5.0))
    with pytest.raises(ValueError, match=r"'sd'.*-1"):
        lognormal_sizes(5.0, -1.0, 4, rng())
    with pytest.raises(ValueError, match=r"'sd'.*-1"):
        sample_sizes({"distribution": "lognormal", "mean": 5, "sd": -1}, 4, rng())


def test_exponential_mean_and_law():
    sizes = exponential_sizes(5.0, 200_000, rng(10))
    assert np.all(sizes > 0.0)
    assert sizes.mean() == pytest.approx(5.0, rel=0.02)
    assert stats.kstest(sizes, stats.expon(scale=5.0).cdf).pvalue > 0.01


def power_law_cdf(exponent: float, minimum: float, maximum: float):
    b = 1.0 - exponent
    if b == 0.0:
        return lambda s: np.log(s / minimum) / np.log(maximum / minimum)
    return lambda s: (s**b - minimum**b) / (maximum**b - minimum**b)


@pytest.mark.parametrize("exponent", [2.5, 1.0, -1.0])
def test_power_law_stays_in_range_and_matches_analytic_cdf(exponent):
    sizes = power_law_sizes(exponent, 1.0, 20.0, 20_000, rng(11))
    assert np.all((sizes >= 1.0) & (sizes <= 20.0))
    assert stats.kstest(sizes, power_law_cdf(exponent, 1.0, 20.0)).statistic < 0.012
    wrong = exponent + 0.3  # the test has the power to tell a slightly different exponent apart
    assert stats.kstest(sizes, power_law_cdf(wrong, 1.0, 20.0)).statistic > 0.02


def test_power_law_exponent_next_to_one_is_log_uniform():
    near = power_law_sizes(1.0 + 1e-12, 1.0, 20.0, 1_000, rng(12))
    exact = power_law_sizes(1.0, 1.0, 20.0, 1_000, rng(12))
    np.testing.assert_allclose(near, exact, rtol=1e-9)


def test_power_law_extreme_exponent_does_not_overflow():
    sizes = power_law_sizes(-50.0, 1.0, 1e20, 10_000, rng(13))  # (max/min)^51 overflows a float
    assert np.all(np.isfinite(sizes)) and np.all((sizes >= 1.0) & (sizes <= 1e20))
    assert np.median(sizes) == pytest.approx(0.5 ** (1.0 / 51.0) * 1e20, rel=0.005)


def test_power_law_needs_min_below_max():
    with pytest.raises(ValueError, match="'max'"):
        power_law_sizes(2.0, 5.0, 5.0, 3, rng())
    with pytest.raises(ValueError, match="'min'"):
        sample_sizes({"distribution": "power-law", "exponent": 2, "min": 0, "max": 5}, 3, rng())


@pytest.mark.parametrize(
    ("spec", "direct"),
    [
        ({"distribution": "fixed", "value": 5}, lambda r: fixed_sizes(5.0, 50, r)),
        ({"distribution": "lognormal", "mean": 5, "sd": 1}, lambda r: lognormal_sizes(5.0, 1.0, 50, r)),
        ({"distribution": "exponential", "mean": 5}, lambda r: exponential_sizes(5.0, 50, r)),
        (
            {"distribution": "power-law", "exponent": 2.5, "min": 1, "max": 20},
            lambda r: power_law_sizes(2.5, 1.0, 20.0, 50, r),
        ),
    ],
)
def test_sample_sizes_dispatches_to_the_named_sampler(spec, direct):
    np.testing.assert_array_equal(sample_sizes(spec, 50, rng(14)), direct(rng(14)))


@pytest.mark.parametrize(
    ("spec", "pattern"),
    [
        ({"mean": 5}, r"'distribution'.*None"),
        ({"distribution": "gamma", "mean": 5}, r"'distribution'.*'gamma'"),
        ({"distribution": "lognormal", "mean": 5}, r"needs key 'sd'"),
        ({"distribution": "exponential", "mean": "5"}, r"'mean'.*'5'"),
        ({"distribution": "fixed", "value": True}, r"'value'.*True"),
        ({"distribution": "fixed", "value": -2}, r"'value'.*-2"),
        ({"distribution": "fixed", "value": 5, "sigma": 1}, r"unexpected key 'sigma'"),
    ],
)
def test_sample_sizes_names_the_offending_key_and_value(spec, pattern):
    with pytest.raises(ValueError, match=pattern):
        sample_sizes(spec, 3, rng())


def test_samplers_return_empty_arrays_for_zero_count_and_reject_negative():
    assert sample_sizes({"distribution": "exponential", "mean": 5}, 0, rng()).shape == (0,)
    assert fisher_poles(OBLIQUE, 5.0, 0, rng()).shape == (0, 3)
    with pytest.raises(ValueError, match="'count'"):
        lognormal_sizes(5.0, 1.0, -1, rng())


# --- positions ---------------------------------------------------------------------------------

BOX = (np.zeros(3), np.full(3, 10.0))


def test_unit_spacing_along_x_from_half_gives_ten_planes():
    offsets = spacing_offsets(np.array([1.0, 0.0, 0.0]), 1.0, np.array([0.5, 3.0, 7.0]), *BOX)
    np.testing.assert_allclose(offsets, np.arange(10) + 0.5)


def test_planes_on_the_box_faces_are_left_out():
    offsets = spacing_offsets(np.array([2.0, 0.0, 0.0]), 1.0, np.zeros(3), *BOX)  # normal is normalised
    np.testing.assert_allclose(offsets, np.arange(1, 10))


def test_tilted_normal_counts_as_by_hand():
    # n = (3, 4, 0) / 5 on [0, 2] x [0, 1] x [0, 1]: n.x runs over [0, 2]. Spacing 0.3 from the
    # origin (1, 0.5, 0), where n.x = 1: offsets 1 + 0.3 k in (0, 2), so k = -3..3.
    lower, upper = np.zeros(3), np.array([2.0, 1.0, 1.0])
    normal = np.array([3.0, 4.0, 0.0])
    offsets = spacing_offsets(normal, 0.3, np.array([1.0, 0.5, 0.0]), lower, upper)
    np.testing.assert_allclose(offsets, 1.0 + 0.3 * np.arange(-3, 4))
    # From the origin itself, n.x = 0: k = 1..floor(2 / 0.3) = 6.
    assert spacing_offsets(normal, 0.3, np.zeros(3), lower, upper).size == 6
    assert expected_plane_count(normal, 0.3, lower, upper) == pytest.approx(2.0 / 0.3)


def test_two_dimensional_spacing():
    # n = normal_from_angle(30) = (-1/2, sqrt(3)/2) on [0, 4] x [0, 3]: n.x runs over
    # [-2, 3 sqrt(3)/2 = 2.598]; unit spacing from n.x = 0 gives -1, 0, 1, 2 (-2 touches a corner).
    offsets = spacing_offsets(normal_from_angle(30.0), 1.0, np.zeros(2), np.zeros(2), np.array([4.0, 3.0]))
    np.testing.assert_allclose(offsets, [-1.0, 0.0, 1.0, 2.0], atol=1e-12)


def test_spacing_rejects_bad_input():
    with pytest.raises(ValueError, match="'spacing'"):
        spacing_offsets(np.array([1.0, 0.0, 0.0]), 0.0, np.zeros(3), *BOX)
    with pytest.raises(ValueError, match="'normal'"):
        spacing_offsets(np.array([1.0, 0.0]), 1.0, np.zeros(3), *BOX)
    with pytest.raises(ValueError, match="box"):
        spacing_offsets(np.array([1.0, 0.0, 0.0]), 1.0, np.zeros(3), BOX[1], BOX[0])


def test_exponential_offsets_form_a_poisson_process():
    normal = np.array([1.0, 1.0, 0.0])
    lower, upper = np.zeros(3), np.array([10_000.0, 10_000.0, 1.0])  # n.x over [0, 14142]
    offsets = exponential_offsets(normal, 2.0, lower, upper, rng(15))
    assert np.all(np.diff(offsets) > 0.0)
    assert 0.0 < offsets[0] and offsets[-1] < 10_000.0 * np.sqrt(2.0)
    gaps = np.diff(np.concatenate([[0.0], offsets]))
    assert gaps.mean() == pytest.approx(2.0, rel=0.03)
    assert stats.kstest(gaps, stats.expon(scale=2.0).cdf).pvalue > 0.01  # not a regular spacing


def test_poisson_centres_count_is_poisson_and_points_uniform():
    lower, upper = np.array([-1.0, 0.0, 2.0]), np.array([4.0, 1.0, 3.0])
    assert expected_poisson_count(lower, upper, 5.0) == pytest.approx(25.0)
    generator = rng(16)
    counts = np.array([len(poisson_centres(lower, upper, generator, density=5.0)) for _ in range(400)])
    assert counts.mean() == pytest.approx(25.0, rel=0.05)
    assert counts.var() == pytest.approx(25.0, rel=0.2)  # Poisson: variance = mean
    points = poisson_centres(lower, upper, rng(17), count=5_000)
    assert points.shape == (5_000, 3)
    for axis in range(3):
        law = stats.uniform(lower[axis], upper[axis] - lower[axis])
        assert stats.kstest(points[:, axis], law.cdf).pvalue > 0.01


def test_poisson_centres_in_two_dimensions_and_argument_rules():
    points = poisson_centres(np.zeros(2), np.array([2.0, 3.0]), rng(18), count=7)
    assert points.shape == (7, 2)
    with pytest.raises(ValueError, match="exactly one"):
        poisson_centres(*BOX, rng())
    with pytest.raises(ValueError, match="exactly one"):
        poisson_centres(*BOX, rng(), density=1.0, count=3)
    with pytest.raises(ValueError, match="'density'"):
        expected_poisson_count(*BOX, -1.0)
