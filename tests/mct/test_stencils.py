"""Stencils of A Phi'' + B Phi': exactness of the backward and fitted rows, their switch, and the free sound they solve."""

import numpy as np
import pytest

from granflow.mct.stencils import FREE_SOUND_LIFETIME, Stencils, backward_stencil, fitted_stencil
from granflow.mct import timedoubling as td
from granflow.mct.timedoubling import MemoryEquation, SolverSettings, solve

A, B, W = np.array([1 / 1600.0, 1 / 900.0]), np.array([0.093 / 1600.0, 0.5 / 900.0]), np.array([1.0, 1.0])


def apply(c, f, h):
    """``sum_k c_k f(-k h)`` per component."""
    return sum(c[:, k] * f(-k * h) for k in range(4))


@pytest.mark.parametrize("deg", [0, 1, 2, 3])
def test_backward_rows_are_exact_on_polynomials(deg):
    h = 0.01
    c_a = backward_stencil(np.ones(1), np.zeros(1), h)        # Phi'': exact to degree 3
    c_b = backward_stencil(np.zeros(1), np.ones(1), h)        # Phi': exact to degree 2
    d2 = deg * (deg - 1) * 0.0 ** max(deg - 2, 0) if deg >= 2 else 0.0
    assert apply(c_a, lambda t: t ** deg, h)[0] == pytest.approx(d2, abs=1e-9)
    if deg <= 2:
        assert apply(c_b, lambda t: t ** deg, h)[0] == pytest.approx(1.0 if deg == 1 else 0.0, abs=1e-9)


@pytest.mark.parametrize("wh", [1e-3, 0.1, 1.0, 2.5, 3.0])
def test_fitted_rows_are_exact_on_constants_lines_and_the_free_sound(wh):
    wd = np.sqrt(W / A - 0.25 * (B / A) ** 2)
    h = wh / wd[0]
    c = fitted_stencil(A, B, W, h)
    lam = -0.5 * B / A + 1j * wd
    scale = A / h ** 2
    np.testing.assert_allclose(apply(c, lambda t: np.ones_like(A) * (t == t), h) / scale, 0.0, atol=1e-9)
    np.testing.assert_allclose(apply(c, lambda t: t * np.ones_like(A), h), B, rtol=1e-9)
    # A f'' + B f' + W f = 0 for f = exp(lambda t): the discrete operator gives -W f(0) = -W
    for part in (np.real, np.imag):
        got = apply(c, lambda t: part(np.exp(lam * t)), h)
        np.testing.assert_allclose(got / scale, part(-W + 0j) / scale, atol=1e-8)


def test_fitted_rows_tend_to_the_backward_ones():
    """As h -> 0: as (w h)^2 without damping; the damping row of the backward formulas differs at O(nu h)
    (it is exact to degree 2 only)."""
    wd = np.sqrt(W / A)[0]
    for b, order in ((np.zeros(2), 4.0), (B, 2.0)):
        diffs = [np.abs((fitted_stencil(A, b, W, wh / wd) - backward_stencil(A, b, wh / wd)) * (wh / wd) ** 2
                        / A[:, None]).max() for wh in (0.02, 0.01)]
        if order == 4.0:
            assert diffs[0] / diffs[1] == pytest.approx(4.0, rel=0.05)
        else:
            assert diffs[0] / diffs[1] > 0.95 * order
        assert diffs[1] < 1e-3


def test_stencils_switch_between_rows():
    h = 2.0 / np.sqrt(W / A)[0]   # w h ~ 2 for the first component, 1.5 for the second
    over = np.array([1.0, 1.0]), np.array([10.0, 0.5]), np.array([1.0, 1.0])   # first overdamped
    assert Stencils(A, B, W, h, None).fitted is None
    st = Stencils(A, B, W, h, 2.5)
    np.testing.assert_array_equal(st.at(0.0), fitted_stencil(A, B, W, h))
    late = FREE_SOUND_LIFETIME * A / B
    np.testing.assert_array_equal(st.at(late[1] * 1.01)[1], backward_stencil(A, B, h)[1])   # second: sound gone
    np.testing.assert_array_equal(st.at(late[1] * 1.01)[0], fitted_stencil(A, B, W, h)[0])  # first: still alive
    np.testing.assert_array_equal(Stencils(A, B, W, h, 1.0).at(0.0)[0], backward_stencil(A, B, h)[0])  # beyond w h
    mixed = Stencils(*over, 0.1, 2.5).at(0.0)
    np.testing.assert_array_equal(mixed[0], backward_stencil(*over[:2], 0.1)[0])
    assert not np.array_equal(mixed[1], backward_stencil(*over[:2], 0.1)[1])


def free_sound(t, nu, w0):
    """Damped oscillator with Phi(0) = 1, Phi'(0) = 0 (independent of the solver)."""
    wd = np.sqrt(w0 ** 2 - nu ** 2 / 4)
    return np.exp(-nu * t / 2) * (np.cos(wd * t) + nu / (2 * wd) * np.sin(wd * t))


@pytest.mark.parametrize("fit", [None, 2.5])
def test_free_sound_is_exact_with_the_fitted_rows_and_damped_away_without(fit):
    """A lightly damped oscillator (Q = 80) on N = 128, up to t = 4 where w h reaches 2.5."""
    w0, nu = 40.0, 0.5
    eq = MemoryEquation(1 / w0 ** 2, nu / w0 ** 2, 1.0, lambda phi, t: np.zeros_like(phi))
    sol = solve(eq, SolverSettings(points_per_block=128, h0=1e-3, t_max=100.0, decay_threshold=None, sound_fit_step=fit))
    window = (sol.t > 0.5) & (sol.t < 4.0)
    err = np.abs(sol.phi[window, 0] - free_sound(sol.t[window], nu, w0)).max()
    if fit is None:
        assert err > 0.5            # the backward rows damp and shift the sound on this grid
    else:
        assert err < 1e-10
    beyond = (sol.t > 8.0) & (sol.t < 16.0)   # w h > 2.5: backward rows again, the sound is damped away
    assert np.abs(sol.phi[beyond, 0]).max() < 1e-3 * np.exp(-nu * 8.0 / 2)


def test_short_time_start_is_the_free_solution_and_its_taylor_series():
    a, b = np.array([1 / 1600.0, 1.0, 1 / 100.0]), np.array([0.1 / 1600.0, 10.0, 0.2])   # sound, overdamped, critical
    eq = MemoryEquation(a, b, 1.0, lambda phi, t: np.zeros_like(phi))
    t = np.array([0.0, 1e-4, 1e-3, 0.05])
    start = td._short_time(eq, t, np.zeros(3))
    np.testing.assert_allclose(start[:, 0], free_sound(t, 0.1, 40.0), rtol=0, atol=1e-14)
    lam = np.roots([1.0, 10.0, 1.0])   # overdamped: Phi = (l1 e^(l2 t) - l2 e^(l1 t))/(l1 - l2)
    over = (lam[0] * np.exp(lam[1] * t) - lam[1] * np.exp(lam[0] * t)) / (lam[0] - lam[1])
    np.testing.assert_allclose(start[:, 1], over, rtol=0, atol=1e-14)
    np.testing.assert_allclose(start[:, 2], (1 + 10 * t) * np.exp(-10 * t), rtol=0, atol=1e-14)   # critical
    taylor = 1 - t[:, None] ** 2 / (2 * a) + b * t[:, None] ** 3 / (6 * a * a)   # docs/physics.md §6 step 5
    np.testing.assert_allclose(start[:2], taylor[:2], rtol=0, atol=1e-6)


def test_sound_fit_step_is_checked():
    for bad in (0.0, -1.0, 3.2):
        with pytest.raises(ValueError, match="sound_fit_step"):
            SolverSettings(sound_fit_step=bad)
