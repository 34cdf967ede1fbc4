"""Weighted least squares and ln-axis cell weights (granflow.analysis.fitting)."""

import numpy as np
import pytest

from granflow.analysis.fitting import log_spacing_weights, weighted_fit


def test_log_spacing_weights_uniform_and_cells():
    np.testing.assert_allclose(log_spacing_weights(np.logspace(-3, 1, 17)), 1.0, rtol=1e-12)
    x = np.array([1.0, 10.0, 100.0, 1e4])  # ln cells: 1, 1, 1.5, 2 (in units of ln 10)
    w = log_spacing_weights(x)
    np.testing.assert_allclose(w / w[0], [1.0, 1.0, 1.5, 2.0])
    perm = np.array([2, 0, 3, 1])
    np.testing.assert_allclose(log_spacing_weights(x[perm]), w[perm])
    with pytest.raises(ValueError):
        log_spacing_weights(np.array([1.0, -1.0]))


def test_weighted_fit_straight_line_matches_normal_equations():
    rng = np.random.default_rng(3)
    x = np.linspace(0, 1, 40)
    y = 2.0 - 0.5 * x + 0.1 * rng.standard_normal(x.size)
    w = rng.uniform(0.5, 2.0, x.size)
    res = weighted_fit(lambda p: p[0] + p[1] * x - y, (1.0, 0.0), ("a", "b"), weights=w)
    a = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(a.T @ (w[:, None] * a))
    beta = cov @ a.T @ (w * y)
    r = a @ beta - y
    s2 = np.sum(w * r * r) / (x.size - 2)
    np.testing.assert_allclose(res.values, beta, rtol=1e-9)
    np.testing.assert_allclose(res.stderr, np.sqrt(np.diag(cov) * s2), rtol=1e-6)
    assert res.dof == 38 and res.success


def test_log_parameter_error_is_propagated():
    x = np.linspace(1, 5, 30)
    y = 3.0 * np.exp(-x / 2.0) * (1 + 0.01 * np.sin(7 * x))
    res = weighted_fit(lambda p: np.log(p[0] * np.exp(-x / p[1])) - np.log(y), (1.0, 1.0), ("a", "s"),
                       log_params=("a", "s"))
    assert np.all(res.values > 0)
    np.testing.assert_allclose(res.stderr, res.values * res.stderr_log)
