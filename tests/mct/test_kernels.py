"""The O(M^2) granular MCT kernel against the naive O(M^3) triple sum, and the triangle sums."""

import numpy as np
import pytest

from granflow.mct.kernels import GranularMCTKernel, granular_vertex_factor, naive_kernel, triangle_sums
from granflow.grids import Grid


def test_triangle_sums_match_brute_force():
    rng = np.random.default_rng(1)
    z = rng.normal(size=(2, 13, 13))
    j, l = np.meshgrid(np.arange(13), np.arange(13), indexing="ij")
    expect = np.array([[z[n][(np.abs(j - l) <= i) & (j + l >= i)].sum() for i in range(13)] for n in range(2)])
    np.testing.assert_allclose(triangle_sums(z), expect, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("phi,eps,grid", [(0.515, 1.0, "standard"), (0.53, 0.5, "standard"), (0.4, 0.85, Grid(37, 0.7))])
def test_fast_kernel_equals_naive_triple_sum(phi, eps, grid):
    kern = GranularMCTKernel(phi, eps, grid)
    rng = np.random.default_rng(2)
    has_numba = kern.use_numba
    for f in (np.ones(kern.q.size), rng.uniform(0, 1, kern.q.size), np.exp(-((kern.q - 7) / 3) ** 2)):
        slow = naive_kernel(kern, f)
        for compiled in (True, False):   # numba loop and numpy bincount paths
            kern.use_numba = compiled and has_numba
            np.testing.assert_allclose(kern(f, 0.0), slow, rtol=1e-11, atol=1e-12 * np.abs(slow).max())


def test_naive_triple_sum_domain_is_the_triangle_condition():
    # direct loop over the bipolar domain |q-k| <= p <= q+k of docs/physics.md §4.2 on a tiny grid
    kern = GranularMCTKernel(0.5, 0.9, Grid(9, 1.1))
    q, s, c, dq = kern.q, kern.s, kern.c, kern.grid.dq
    f = np.linspace(1.0, 0.2, 9)
    expect = np.zeros(9)
    for i in range(9):
        for j in range(9):
            for l in range(9):
                if abs(q[i] - q[j]) - 1e-12 <= q[l] <= q[i] + q[j] + 1e-12:
                    v = (q[i] ** 2 + q[j] ** 2 - q[l] ** 2) * c[j] + (q[i] ** 2 - q[j] ** 2 + q[l] ** 2) * c[l]
                    expect[i] += dq ** 2 * q[j] * q[l] * s[j] * s[l] * v ** 2 * f[j] * f[l]
    expect *= kern.a_eps * kern.n * s / (32 * np.pi ** 2 * q ** 5)
    np.testing.assert_allclose(kern(f, 0.0), expect, rtol=1e-12)


def test_vertex_factor_limits():
    s = np.array([0.1, 1.0, 3.0])
    np.testing.assert_allclose(granular_vertex_factor(s, 1.0), 1.0)
    np.testing.assert_allclose(granular_vertex_factor(s, 0.0), 1.0 / (1.0 + s))
    elastic = GranularMCTKernel(0.5, 1.0)
    inelastic = GranularMCTKernel(0.5, 0.6)
    f = np.full(100, 0.7)
    np.testing.assert_allclose(inelastic(f), elastic(f) / (1 + 0.4 / 1.6 * elastic.s), rtol=1e-13)


def test_jacobian_matches_finite_difference():
    kern = GranularMCTKernel(0.52, 1.0, Grid(20, 2.0))
    f = np.linspace(0.9, 0.1, 20)
    jac = kern.jacobian(f)
    h = 1e-3  # central differences are exact for a quadratic functional
    for k in (0, 7, 19):
        e = np.zeros(20); e[k] = h
        np.testing.assert_allclose(jac[:, k], (kern(f + e) - kern(f - e)) / (2 * h), rtol=1e-8, atol=1e-10)


class _TimeWeighted(GranularMCTKernel):
    """A GITT-like subclass: the outer weight changes with t (c at stretched wavenumbers)."""

    def outer_weight(self, t):
        from granflow.mct import statics
        return statics.direct_correlation(self.q * np.sqrt(1.0 + t * t / 3.0), self.phi)


def _weighted_naive(kern, w, f):
    """``m_i = pre_i sum_D dq^2 k p S_k S_p [a w_k + b w_p][a c_k + b c_p] f_k f_p`` directly (O(M^3))."""
    q, s, c, dq = kern.q, kern.s, kern.c, kern.grid.dq
    i, j, l = np.meshgrid(*(np.arange(q.size),) * 3, indexing="ij")
    inside = (l >= np.abs(i - j)) & (l <= i + j)
    a, b = q[i] ** 2 + q[j] ** 2 - q[l] ** 2, q[i] ** 2 - q[j] ** 2 + q[l] ** 2
    terms = dq ** 2 * q[j] * q[l] * s[j] * s[l] * (a * w[j] + b * w[l]) * (a * c[j] + b * c[l]) * inside
    return kern.prefactor * np.einsum("ijl,j,l->i", terms, f, f)


@pytest.mark.parametrize("compiled", [True, False])
def test_outer_weight_enters_both_paths_and_at_time(compiled):
    kern = _TimeWeighted(0.52, 0.9, Grid(30, 1.3))
    kern.use_numba = compiled and kern.use_numba
    f = np.random.default_rng(3).uniform(0, 1, 30)
    for t in (0.0, 0.7, 3.0):
        expect = _weighted_naive(kern, kern.outer_weight(t), f)
        np.testing.assert_allclose(kern(f, t), expect, rtol=1e-11, atol=1e-13 * np.abs(expect).max())
        frozen = kern.at_time(t)
        np.testing.assert_array_equal(frozen(f), kern(f, t))
        np.testing.assert_array_equal(frozen(0.5 * f), kern(0.5 * f, t))


def test_at_time_respects_an_overridden_call():
    class Doubled(GranularMCTKernel):
        def __call__(self, phi, t=0.0):
            return 2.0 * super().__call__(phi, t)

    kern = Doubled(0.5, 1.0, Grid(12, 2.0))
    f = np.linspace(1.0, 0.1, 12)
    np.testing.assert_array_equal(kern.at_time(0.3)(f), kern(f, 0.3))
