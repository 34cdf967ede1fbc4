"""The solver's numba and numpy per-point paths agree, and the Newton fallback converges to the same solution."""

import numpy as np
import pytest

from granflow.mct import iteration
from granflow.mct.dynamics import solver_coefficients
from granflow.mct.kernels import F2Kernel, GranularMCTKernel
from granflow.mct.statics import Grid, direct_correlation
from granflow.mct.stencils import backward_stencil
from granflow.mct.timedoubling import MemoryEquation, solve


class Sheared(GranularMCTKernel):
    """GITT-like kernel: outer weight c(k sqrt(1 + (g t)^2/3)), a new vector at every t."""

    def __init__(self, phi, eps, gammadot, grid):
        super().__init__(phi, eps, grid)
        self.gammadot = gammadot

    def outer_weight(self, t):
        return direct_correlation(self.q * np.sqrt(1.0 + (self.gammadot * t) ** 2 / 3.0), self.phi)


def sheared_equation(phi=0.53, eps=0.9, gammadot=0.05, grid=Grid(30, 1.3), moving=False):
    kern = Sheared(phi, eps, gammadot, grid)
    a, b, w = solver_coefficients(kern.q, kern.s, phi, eps)
    coefficients = (lambda t: (a / (1 + 1e-3 * t), b, w)) if moving else None
    return MemoryEquation(a, b, w, kern, coefficients=coefficients)


SETTINGS = dict(points_per_block=32, h0=1e-6, t_max=1e6, decay_threshold=1e-6)


@pytest.mark.skipif(iteration.njit is None, reason="numba not installed")
def test_prepare_and_update_loops_equal_numpy():
    rng = np.random.default_rng(4)
    n, size = 32, 17
    phi, m, dphi, dm = (rng.uniform(0, 1, (n, size)) for _ in range(4))
    a, b, w = rng.uniform(0, 1, size), rng.uniform(0.1, 1, size), np.ones(size)
    for i in (3, 4, 5, 16, 17, 31):
        c = backward_stencil(a, b, 0.01)
        fast = iteration._prepare_loop(phi, m, dphi, dm, i, c, w)
        slow = iteration._prepare_numpy(phi, m, dphi, dm, i, c, w)
        for x, y in zip(fast, slow):
            np.testing.assert_allclose(x, y, rtol=1e-12, atol=1e-12)
    rhs, den, cm, x = slow
    mx = rng.uniform(0, 1, size)
    for tol in (1e-3, 1.0):
        gf, cf, okf = iteration._update_loop(cm, mx, rhs, den, x, 0.0, tol)
        gs, cs, oks = iteration._update_numpy(cm, mx, rhs, den, x, 0.0, tol)
        np.testing.assert_allclose(gf, gs, rtol=1e-14)
        assert cf == pytest.approx(cs, rel=1e-14) and okf == oks
    _, change, ok = iteration._update_loop(cm, np.full(size, np.nan), rhs, den, x, 0.0, 1.0)
    assert np.isnan(change) and not ok


@pytest.mark.skipif(iteration.njit is None, reason="numba not installed")
@pytest.mark.parametrize("moving", [False, True])
def test_numba_and_numpy_solves_agree(monkeypatch, moving):
    eq = sheared_equation(moving=moving)
    fast = solve(eq, **SETTINGS)
    monkeypatch.setattr(iteration, "USE_NUMBA", False)
    eq.kernel.use_numba = False
    slow = solve(eq, **SETTINGS)
    assert fast.report.status == slow.report.status == "decayed"
    np.testing.assert_array_equal(fast.t, slow.t)
    np.testing.assert_allclose(fast.phi, slow.phi, rtol=0, atol=1e-10)
    np.testing.assert_allclose(fast.m, slow.m, rtol=0, atol=1e-9)
    assert abs(fast.report.iterations.sum() - slow.report.iterations.sum()) <= 0.01 * slow.report.iterations.sum()


def test_kernel_jacobian_by_differences_is_exact_for_the_quadratic_kernel():
    kern = GranularMCTKernel(0.52, 1.0, Grid(20, 2.0))
    f = np.linspace(0.9, 0.1, 20)
    np.testing.assert_allclose(iteration._kernel_jacobian(iteration._frozen_kernel(kern, 0.0), f), kern.jacobian(f),
                               rtol=1e-7, atol=1e-9 * np.abs(kern.jacobian(f)).max())


def _count_newton(monkeypatch):
    calls = {"n": 0}
    step = iteration._newton_step

    def counted(*args):
        calls["n"] += 1
        return step(*args)

    monkeypatch.setattr(iteration, "_newton_step", counted)
    return calls


def test_newton_fallback_when_plain_iteration_stalls(monkeypatch):
    # at the critical F2 coupling plain iteration (no Anderson) needs hundreds of steps on the plateau
    eq = MemoryEquation(A=1.0, B=1.0, W=1.0, kernel=F2Kernel(4.0))
    kw = dict(points_per_block=64, h0=1e-6, t_max=1e10, rtol=1e-10, atol=1e-12)
    reference = solve(eq, **kw)
    calls = _count_newton(monkeypatch)
    plain = solve(eq, anderson_depth=0, **kw)
    assert plain.report.converged and calls["n"] > 0
    assert plain.report.max_iterations <= iteration.NEWTON_AFTER + 5
    # both accept iterates within rtol = 1e-10; on the marginal critical plateau such differences add up to ~1e-7
    np.testing.assert_allclose(plain.phi, reference.phi, rtol=0, atol=1e-6)


def test_newton_fallback_on_the_vector_kernel(monkeypatch):
    eq = sheared_equation()
    reference = solve(eq, **SETTINGS)
    monkeypatch.setattr(iteration, "NEWTON_AFTER", 2)   # every point that needs a third iteration takes Newton steps
    calls = _count_newton(monkeypatch)
    sol = solve(eq, **SETTINGS)
    assert sol.report.status == "decayed" and calls["n"] > 10
    assert sol.report.max_iterations <= 4   # Newton on a quadratic kernel: converged within two steps
    n = min(sol.t.size, reference.t.size)
    np.testing.assert_allclose(sol.phi[:n], reference.phi[:n], rtol=0, atol=1e-8)
