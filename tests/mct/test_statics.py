"""Percus-Yevick statics: spot values, limits, and the closed form against independent quadrature."""

import numpy as np
import pytest
from scipy.integrate import quad

from granflow.mct import statics as st


def test_spot_values_phi_05():
    # docs/physics.md §3 spot values
    s = st.structure_factor([0.2, 7.0, 39.8], 0.5)
    for value, expected, tol in zip(s, [0.01567, 3.240, 0.9841], [5e-6, 5e-4, 5e-5]):
        assert abs(value - expected) < tol


@pytest.mark.parametrize("phi", [0.1, 0.3, 0.5, 0.55])
def test_compressibility_limit(phi):
    # PY compressibility: S(0) = (1 - phi)^4 / (1 + 2 phi)^2
    assert st.structure_factor(1e-8, phi) == pytest.approx((1 - phi) ** 4 / (1 + 2 * phi) ** 2, rel=1e-12)


@pytest.mark.parametrize("phi", [0.2, 0.5])
@pytest.mark.parametrize("q", [0.05, 0.29, 0.31, 1.0, 7.0, 23.4])
def test_c_matches_quadrature_of_c_of_r(phi, q):
    # c(q) = 4 pi int_0^1 r^2 c(r) sin(q r)/(q r) dr with c(r) = a + b r + d r^3 (independent of the closed form)
    a, b, d = st.py_coefficients(phi)
    val, _ = quad(lambda r: r * r * (a + b * r + d * r ** 3) * np.sinc(q * r / np.pi), 0, 1, epsabs=1e-13, epsrel=1e-13)
    assert st.direct_correlation(q, phi) == pytest.approx(4 * np.pi * val, rel=1e-9, abs=1e-11)
    dval, _ = quad(lambda r: r * r * (a + b * r + d * r ** 3) * r * (np.cos(q * r) * q * r - np.sin(q * r)) / (q * r) ** 2,
                   0, 1, epsabs=1e-13, epsrel=1e-13)
    assert st.direct_correlation_derivative(q, phi) == pytest.approx(4 * np.pi * dval, rel=1e-8, abs=1e-10)


def test_series_and_closed_form_join_continuously():
    q = np.array([st.SERIES_BELOW * (1 - 1e-12), st.SERIES_BELOW * (1 + 1e-12)])
    c = st.direct_correlation(q, 0.5)
    dc = st.direct_correlation_derivative(q, 0.5)
    assert abs(c[1] - c[0]) < 1e-8 * abs(c[0])
    assert abs(dc[1] - dc[0]) < 1e-7 * abs(dc[0])


def test_structure_factor_derivative_matches_finite_difference():
    q = np.linspace(0.1, 30, 61)
    h = 1e-5
    fd = (st.structure_factor(q + h, 0.45) - st.structure_factor(q - h, 0.45)) / (2 * h)
    np.testing.assert_allclose(st.structure_factor_derivative(q, 0.45), fd, rtol=1e-6, atol=1e-8)


def test_standard_grid_is_midpoint():
    q = st.grid_from_name("standard").q
    assert q.size == 100
    assert q[0] == pytest.approx(0.2) and q[-1] == pytest.approx(39.8)
    np.testing.assert_allclose(np.diff(q), 0.4)
    assert st.number_density(0.5) == pytest.approx(3 / np.pi)


@pytest.mark.parametrize("phi", [0.05, 0.5])
def test_compiled_statics_match_the_numpy_expression(phi):
    # both sides of SERIES_BELOW, a 2-d array, with and without the derivative
    q = np.concatenate([np.linspace(1e-6, 0.35, 40), np.linspace(0.3, 120.0, 200)]).reshape(8, 30)
    c0, dc0 = st._c_and_dc_numpy(q, phi)
    c1, dc1 = st._c_and_dc(q, phi)
    assert c1.shape == q.shape and dc1.shape == q.shape
    np.testing.assert_allclose(c1, c0, rtol=1e-14, atol=1e-14 * np.abs(c0).max())
    np.testing.assert_allclose(dc1, dc0, rtol=1e-12, atol=1e-13 * np.abs(dc0).max())
    c2, none = st._c_and_dc(q, phi, derivative=False)
    assert none is None and np.array_equal(c2, c1)
