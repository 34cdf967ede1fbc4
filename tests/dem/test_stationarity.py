"""Steady-state detection and block averages on synthetic series."""

import numpy as np
import pytest

from granflow.dem.stationarity import block_average, mser_truncation


def test_mser_cuts_an_exponential_transient():
    rng = np.random.default_rng(1)
    t = np.arange(2000)
    series = 1.0 + 5.0 * np.exp(-t / 100.0) + 0.05 * rng.standard_normal(t.size)
    start, steady = mser_truncation(series)
    assert steady
    # the transient is below the noise (0.05 / sqrt(5) per batch) after about 100 ln(5 / 0.02) = 550 samples
    assert 300 < start < 800


def test_mser_flags_a_run_that_never_settles():
    rng = np.random.default_rng(3)
    series = np.linspace(0.0, 1.0, 1000) + 0.05 * rng.standard_normal(1000)    # a drift
    _, steady = mser_truncation(series)
    assert not steady


def test_mser_tolerates_a_small_relative_drift():
    rng = np.random.default_rng(5)
    series = 1.0 + np.linspace(0.0, 0.01, 1000) + 0.001 * rng.standard_normal(1000)    # 1 % drift, tiny noise
    assert mser_truncation(series)[1]
    assert not mser_truncation(series, drift_tolerance=0.001)[1]


def test_mser_accepts_correlated_stationary_noise():
    rng = np.random.default_rng(4)
    noise = np.convolve(rng.standard_normal(1200), np.ones(20) / 20, mode="valid")[:1000]
    start, steady = mser_truncation(1.0 + noise)
    assert steady and start <= 500


def test_block_average_error_of_independent_samples():
    rng = np.random.default_rng(2)
    errors = [block_average(rng.standard_normal(10000), 10)[1] for _ in range(200)]
    assert np.mean(errors) == pytest.approx(1.0 / np.sqrt(10000), rel=0.1)
