"""Time-doubling solver against exact solutions derived independently (Laplace transforms, Bessel functions)."""

import numpy as np
import pytest
from scipy.special import ive

from granflow.mct.kernels import ExponentialKernel, F1Kernel, F2Kernel
from granflow.mct.timedoubling import MemoryEquation, solve


def exponential_kernel_exact(t, a, b, w, lam):
    """Exact Phi for A Phi'' + B Phi' + W Phi + int lam e^{-(t-s)} Phi'(s) ds = 0, Phi(0)=1, Phi'(0)=0.

    Laplace: Phi^(s) = [A s (s+1) + B (s+1) + lam] / [(A s^2 + B s + W)(s+1) + lam s]; sum of residues.
    """
    num = np.array([a, a + b, b + lam])
    den = np.polyadd(np.polymul([a, b, w], [1, 1]), [lam, 0])
    den = np.trim_zeros(den, "f")
    roots = np.roots(den)
    dden = np.polyder(den)
    out = sum(np.polyval(num, r) / np.polyval(dden, r) * np.exp(r * t) for r in roots)
    return out.real


def f1_critical_exact(t):
    """Brownian F1 model at v1 = 1 (Phi' + Phi + int Phi(t-s) Phi'(s) ds = 0): Phi = e^{-2t} [I0(2t) + I1(2t)]."""
    return ive(0, 2 * t) + ive(1, 2 * t)


def _errors(eq, exact, n, **kw):
    sol = solve(eq, points_per_block=n, **kw)
    assert sol.report.converged, sol.report.message
    err = np.abs(sol.phi[:, 0] - exact(sol.t))
    return err[sol.index % 2 == 0].max(), err[sol.index % 2 == 1].max()


CASES = {
    # name: (equation, (A, B, W, lam), largest error allowed at N = 128)
    "exp-brownian": (dict(A=0.0, B=1.0, W=1.0, kernel=ExponentialKernel(1.0)), (0.0, 1.0, 1.0, 1.0), 2e-5),
    # underdamped: oscillates with period ~2 pi, so the N^-2 constant is larger
    "exp-damped-newtonian": (dict(A=1.0, B=0.5, W=1.0, kernel=ExponentialKernel(2.0)), (1.0, 0.5, 1.0, 2.0), 5e-4),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_exponential_kernel_second_order_both_parities(name):
    args, (a, b, w, lam), tol = CASES[name]
    eq = MemoryEquation(**args)
    exact = lambda t: exponential_kernel_exact(t, a, b, w, lam)
    errs = np.array([_errors(eq, exact, n, h0=1e-6, t_max=30.0, rtol=1e-12, atol=1e-14) for n in (32, 64, 128)])
    assert errs[-1].max() < tol
    ratios = errs[:-1] / errs[1:]          # rows: N -> 2N; columns: even / odd index
    order = np.log2(ratios)
    assert np.all((order > 1.8) & (order < 2.3)), order


def test_f1_critical_second_order_both_parities():
    eq = MemoryEquation(A=0.0, B=1.0, W=1.0, kernel=F1Kernel(1.0))
    errs = np.array([_errors(eq, f1_critical_exact, n, h0=1e-6, t_max=50.0, rtol=1e-12, atol=1e-14)
                     for n in (32, 64, 128)])
    assert errs[-1].max() < 1e-4
    order = np.log2(errs[:-1] / errs[1:])
    assert np.all((order > 1.8) & (order < 2.3)), order


def test_time_dependent_coefficients():
    # zero kernel, Phi' = -(1 + t) Phi: Phi = exp(-t - t^2/2)
    eq = MemoryEquation(A=0.0, B=1.0, W=1.0, kernel=ExponentialKernel(0.0),
                        coefficients=lambda t: (0.0, 1.0, 1.0 + t))
    errs = []
    for n in (64, 128):
        sol = solve(eq, points_per_block=n, h0=1e-6, t_max=4.0)
        errs.append(np.abs(sol.phi[:, 0] - np.exp(-sol.t - sol.t ** 2 / 2)).max())
    assert errs[1] < 3e-5 and 1.8 < np.log2(errs[0] / errs[1]) < 2.3


@pytest.mark.parametrize("v2,f_expect", [(4.04, (1 + np.sqrt(1 - 4 / 4.04)) / 2), (3.96, 0.0)])
def test_f2_long_time_limit(v2, f_expect):
    eq = MemoryEquation(A=1.0, B=1.0, W=1.0, kernel=F2Kernel(v2))
    sol = solve(eq, points_per_block=64, h0=1e-6, t_max=1e8)
    assert sol.report.converged and np.all(np.isfinite(sol.phi))
    assert sol.phi[-1, 0] == pytest.approx(f_expect, abs=2e-3)


def test_f2_critical_plateau_is_one_half_without_runaway_iterations():
    # at the critical coupling v2 = 4 Phi decays towards f_c = 1/2 from above, as t^-a (a = 0.395)
    eq = MemoryEquation(A=1.0, B=1.0, W=1.0, kernel=F2Kernel(4.0))
    sol = solve(eq, points_per_block=64, h0=1e-6, t_max=1e10, rtol=1e-10, atol=1e-12)
    assert sol.report.converged
    late = sol.phi[sol.t > 1e6, 0]
    assert np.all(late > 0.5) and late[-1] < 0.51 and np.all(np.diff(late) <= 1e-12)
    assert sol.report.max_iterations < 200


def test_max_iterations_stops_cleanly():
    eq = MemoryEquation(A=1.0, B=1.0, W=1.0, kernel=F2Kernel(4.0))
    sol = solve(eq, points_per_block=32, h0=1e-6, t_max=1e6, max_iterations=2, rtol=1e-14, atol=0.0)
    assert sol.report.status == "max_iterations" and not sol.report.converged
    assert np.all(np.isfinite(sol.phi)) and sol.t[-1] < 1e6


def test_non_finite_kernel_is_reported():
    eq = MemoryEquation(A=1.0, B=1.0, W=1.0, kernel=lambda phi, t: phi * (np.nan if t > 1e-3 else 1.0))
    sol = solve(eq, points_per_block=32, h0=1e-6, t_max=1.0)
    assert sol.report.status == "non_finite" and not sol.report.converged


def test_early_stop_after_decay():
    eq = MemoryEquation(A=0.0, B=1.0, W=1.0, kernel=ExponentialKernel(0.5))
    sol = solve(eq, points_per_block=32, h0=1e-6, t_max=1e10, decay_threshold=1e-8)
    assert sol.report.status == "decayed" and sol.report.converged
    assert 10 < sol.t[-1] < 1e3 and abs(sol.phi[-1, 0]) < 1e-8


def test_shared_times_is_the_longest_grid_and_refuses_other_settings():
    from granflow.mct.timedoubling import shared_times

    t = np.arange(10) * 0.5
    np.testing.assert_array_equal(shared_times([t[:4], t, t[:7]]), t)
    with pytest.raises(ValueError, match="time grids differ"):
        shared_times([t, 2 * t[:5]])


def test_early_stop_reads_only_the_selected_components():
    # no memory: Phi_q = exp(-W_q t / B); the slow component (rate 0.01) outlives the fast one (rate 1)
    eq_all = MemoryEquation(A=0.0, B=1.0, W=np.array([1.0, 0.01]), kernel=lambda phi, t: 0.0 * phi)
    eq_fast = MemoryEquation(A=0.0, B=1.0, W=np.array([1.0, 0.01]), kernel=lambda phi, t: 0.0 * phi,
                             decay_components=lambda t: np.array([True, False]))
    full = solve(eq_all, points_per_block=32, h0=1e-6, t_max=1e10, decay_threshold=1e-8)
    fast = solve(eq_fast, points_per_block=32, h0=1e-6, t_max=1e10, decay_threshold=1e-8)
    assert fast.report.status == full.report.status == "decayed"
    assert 10 < fast.t[-1] < 4 * np.log(1e8) and full.t[-1] > 100 * np.log(1e8)
    assert abs(fast.phi[-1, 0]) < 1e-8 < abs(fast.phi[-1, 1])
    np.testing.assert_array_equal(fast.phi, full.phi[: fast.t.size])  # the same solve, stopped earlier
