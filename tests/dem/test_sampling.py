"""Ratios of sums, the correlation time and the homogeneity criterion on synthetic data."""

import numpy as np
import pytest

from granflow.dem.sampling import homogeneity, ratio_of_sums


def test_homogeneity_thresholds():
    y = np.array([1.0, 3.0, 5.0, 7.0, 9.0])
    flat = homogeneity(np.full(5, 100.0), 0.5 * y, y, 0.5, 10.0)
    assert flat.homogeneous and flat.density_contrast == 0.0 and flat.velocity_deviation == 0.0
    banded = homogeneity(np.array([150.0, 100, 100, 100, 50]), 0.5 * y, y, 0.5, 10.0)
    assert not banded.homogeneous and banded.density_contrast == pytest.approx(0.5)
    plug = homogeneity(np.full(5, 100.0), np.array([0.5, 2.5, 2.5, 2.5, 4.5]), y, 0.5, 10.0)
    assert not plug.homogeneous and plug.velocity_deviation == pytest.approx(1.0 / 5.0)


def test_integrated_autocorrelation_of_an_ar1_series():
    """AR(1) x_t = a x_{t-1} + noise: tau_int = (1 + a) / (2 (1 - a)) exactly; independent samples: 1/2."""
    from granflow.dem.sampling import integrated_autocorrelation

    rng = np.random.default_rng(3)
    a = 0.8
    noise = rng.normal(size=200_000)
    x = np.empty_like(noise)
    x[0] = noise[0]
    for t in range(1, x.size):
        x[t] = a * x[t - 1] + noise[t]
    assert integrated_autocorrelation(x) == pytest.approx((1 + a) / (2 * (1 - a)), rel=0.08)
    assert integrated_autocorrelation(rng.normal(size=50_000)) == pytest.approx(0.5, abs=0.05)
    assert integrated_autocorrelation(np.ones(100)) == 0.5


def test_ratio_of_sums_is_unbiased_where_the_mean_of_ratios_is_not():
    """Energy dissipated D_i = r <W> in every block, supplied W_i fluctuating by 25 % (the energy absorbs the
    difference): sum D / sum W -> r, while the mean of D_i/W_i -> r <1/W> <W> = r (1 + 0.25^2 + ...) > r.
    Over 400 replicas of 10 blocks the jackknife error matches the spread of the estimates."""
    rng = np.random.default_rng(5)
    r, spread = 0.97, 0.25
    supplied = 1.0 + spread * rng.standard_normal((400, 10)).clip(-3, 3)
    dissipated = r * np.ones_like(supplied) + 0.01 * rng.standard_normal(supplied.shape)
    estimates = np.array([ratio_of_sums(d, w) for d, w in zip(dissipated, supplied)])
    assert abs(estimates[:, 0].mean() - r) < 3 * estimates[:, 0].std() / np.sqrt(400)
    assert (dissipated / supplied).mean() - r > 0.04                         # the bias the estimator avoids
    assert estimates[:, 1].mean() == pytest.approx(estimates[:, 0].std(), rel=0.2)
    assert ratio_of_sums([2.0, 4.0], [1.0, 2.0]) == (2.0, 0.0)               # exact proportion: no error
    with pytest.raises(ValueError):
        ratio_of_sums([1.0], [1.0])


def _ar1(rng, a: float, n: int, replicas: int) -> np.ndarray:
    """Stationary AR(1) series x_t = a x_{t-1} + noise (unit noise): tau_int = (1 + a) / (2 (1 - a))."""
    x = np.empty((replicas, n))
    x[:, 0] = rng.standard_normal(replicas) / np.sqrt(1.0 - a * a)
    noise = rng.standard_normal((replicas, n))
    for t in range(1, n):
        x[:, t] = a * x[:, t - 1] + noise[:, t]
    return x


def _ar1_standard_error(a: float, n: int) -> float:
    """Exact standard error of the mean of n samples of the AR(1) series: var = sigma^2/n [1 + 2 sum (1 - t/n) a^t]."""
    t = np.arange(1, n)
    return float(np.sqrt((1.0 + 2.0 * np.sum((1.0 - t / n) * a**t)) / (n * (1.0 - a * a))))


@pytest.mark.parametrize("a, bias, precise", [(0.3, 0.05, True), (0.8, 0.08, False)])
def test_correlated_error_of_an_ar1_series_where_ten_blocks_fail(a, bias, precise):
    """200 chunks, as a driven state; 1500 series (Monte-Carlo uncertainty of the rms about 1 %).

    a = 0.3 (tau_int = 0.93, like mu): the rms error is within 5 % of the exact standard error and below 0.7 of it
    in fewer than 5 % of the series; the standard error of 10 block means (the estimator before) is unbiased there
    but below 0.7 in 13 % of the series (its 24 % spread). a = 0.8 (tau_int = 4.5, like T): within 8 % (the window
    sum over a mean-subtracted series is a little low, ~6 %); 10 blocks of 20 samples are 13 % low."""
    from granflow.dem.sampling import correlated_error
    from granflow.dem.stationarity import block_average

    n = 200
    exact = _ar1_standard_error(a, n)
    series = _ar1(np.random.default_rng(11), a, n, 1500)

    def right(errors):
        errors = np.asarray(errors)
        unbiased = abs(np.sqrt(np.mean(errors**2)) / exact - 1.0) < bias
        return unbiased and (not precise or np.mean(errors < 0.7 * exact) < 0.05)

    assert right([correlated_error(x) for x in series])
    assert not right([block_average(x, 10)[1] for x in series])


def test_correlated_error_limits(monkeypatch, caplog):
    """Independent samples: s/sqrt(n - 1) (the usual error); a constant series: 0; when the autocorrelation window
    never closes (the series is too short for its correlation time) or the estimate is not positive (an alternating
    series), the block error of 10 blocks, and a warning."""
    from granflow.dem import sampling
    from granflow.dem.stationarity import block_average

    x = np.random.default_rng(2).standard_normal(400)
    assert sampling.correlated_error(x) == pytest.approx(x.std(ddof=1) / np.sqrt(x.size), rel=0.1)
    assert sampling.correlated_error(np.ones(50)) == 0.0
    alternating = np.resize([1.0, -1.0], 200) + 0.1 * x[:200]       # tau_int estimate <= 0: no square root of it
    assert sampling.integrated_autocorrelation(alternating) <= 0.0
    assert sampling.correlated_error(alternating) == block_average(alternating, 10)[1]
    monkeypatch.setattr(sampling, "integrated_autocorrelation", lambda series, window_factor: float("inf"))
    assert sampling.correlated_error(x) == block_average(x, 10)[1]
    assert "does not close" in caplog.text
