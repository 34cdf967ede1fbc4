"""The implicit equation of one time point of the time-doubling solver, and how it is iterated.

At each new point ``t_i`` the discretised memory equation is ``Phi_i = (cm m[Phi_i] + rhs) / den``
(docs/physics.md §6 steps 3-4): the history sums that do not depend on ``Phi_i`` (:func:`_history_numpy`,
``_prepare_*``; compiled with numba when it is installed, :data:`USE_NUMBA`, else numpy: both compute the
same sums and both are tested), then fixed-point iteration with :class:`Anderson` acceleration, and Newton
steps after :data:`NEWTON_AFTER` iterations (:func:`_solve_point`).
"""

from __future__ import annotations

import numpy as np

try:  # numba is optional: the numpy functions below compute the same per-point sums (both are tested)
    from numba import njit
except ImportError:  # pragma: no cover - exercised only without numba
    njit = None

__all__ = ["Anderson", "USE_NUMBA", "NEWTON_AFTER", "cell_moments"]


def _history_numpy(phi, m, dphi, dm, i):
    """R_i: the memory integral at t_i without the terms in Phi_i and m_i (docs/physics.md §6 step 4), two einsums of O(i M)."""
    ib = i // 2
    r = m[i - ib] * phi[ib] - dphi[1] * m[i - 1] - dm[1] * phi[i - 1]
    if ib >= 2:   # k = 2..ib: (m_(i-k+1) - m_(i-k)) dPhi_k
        r += np.einsum("kq,kq->q", m[i - ib + 1:i][::-1] - m[i - ib:i - 1][::-1], dphi[2:ib + 1])
    j = i - ib
    if j >= 2:    # k = 2..i-ib: (Phi_(i-k+1) - Phi_(i-k)) dM_k
        r += np.einsum("kq,kq->q", phi[i - j + 1:i][::-1] - phi[i - j:i - 1][::-1], dm[2:j + 1])
    return r


def _prepare_numpy(phi, m, dphi, dm, i, c, w):
    """Everything of the implicit step for Phi_i that does not depend on Phi_i (docs/physics.md §6 steps 3-4).

    ``c`` (M, 4) holds the stencil rows of ``A Phi'' + B Phi'`` at ``t_i`` (:mod:`.stencils`).  The equation
    reads ``Phi_i = (cm m[Phi_i] + rhs) / den``.  Returns ``(rhs, den, cm, x)`` with the first iterate
    ``x = (cm m_pred + rhs) / den`` from the quadratic extrapolation ``m_pred`` of m (no kernel call: it is
    as close as one fixed-point step from the extrapolated Phi, and saves that kernel call).
    """
    den = c[:, 0] + w + dm[1]
    cm = phi[0] - dphi[1]
    rhs = -(c[:, 1] * phi[i - 1] + c[:, 2] * phi[i - 2] + c[:, 3] * phi[i - 3]) - _history_numpy(phi, m, dphi, dm, i)
    x = (cm * (3 * m[i - 1] - 3 * m[i - 2] + m[i - 3]) + rhs) / den
    return rhs, den, cm, x


def _update_numpy(cm, mx, rhs, den, x, atol, rtol):
    """One fixed-point step ``g = (cm m[x] + rhs) / den``: returns ``(g, max |g - x|, converged)``."""
    gx = (cm * mx + rhs) / den
    diff = np.abs(gx - x)
    return gx, float(diff.max()), bool(np.all(diff <= atol + rtol * np.abs(gx)))


def _prepare_loop(phi, m, dphi, dm, i, c, w):
    """:func:`_prepare_numpy` as loops (compiled by numba).

    The history sums run over the stored rows k in the outer loop and over q in the inner one, so that
    every row is read contiguously (the arrays are (N, M), row-major); each r_q still accumulates its
    terms in the order k = 2, 3, ..., so the result is bitwise that of a q-outer loop, 4-5 times faster at
    N = 512, M = 200 (``benchmarks/gitt_time_breakdown.py``).
    """
    size = phi.shape[1]
    ib = i // 2
    j = i - ib
    r = np.empty(size)
    for q in range(size):
        r[q] = m[i - ib, q] * phi[ib, q] - dphi[1, q] * m[i - 1, q] - dm[1, q] * phi[i - 1, q]
    for k in range(2, ib + 1):
        for q in range(size):
            r[q] += (m[i - k + 1, q] - m[i - k, q]) * dphi[k, q]
    for k in range(2, j + 1):
        for q in range(size):
            r[q] += (phi[i - k + 1, q] - phi[i - k, q]) * dm[k, q]
    rhs = np.empty(size)
    den = np.empty(size)
    cm = np.empty(size)
    x = np.empty(size)
    for q in range(size):
        den[q] = c[q, 0] + w[q] + dm[1, q]
        cm[q] = phi[0, q] - dphi[1, q]
        rhs[q] = -(c[q, 1] * phi[i - 1, q] + c[q, 2] * phi[i - 2, q] + c[q, 3] * phi[i - 3, q]) - r[q]
        x[q] = (cm[q] * (3 * m[i - 1, q] - 3 * m[i - 2, q] + m[i - 3, q]) + rhs[q]) / den[q]
    return rhs, den, cm, x


def _update_loop(cm, mx, rhs, den, x, atol, rtol):
    """:func:`_update_numpy` as a loop (compiled by numba)."""
    gx = np.empty(x.shape[0])
    change = 0.0
    ok = True
    for q in range(x.shape[0]):
        g = (cm[q] * mx[q] + rhs[q]) / den[q]
        gx[q] = g
        d = abs(g - x[q])
        if d > change or d != d:   # a NaN sticks
            change = d
        if not d <= atol + rtol * abs(g):
            ok = False
    return gx, change, ok


def cell_moments(phi, m, dphi, dm, i):
    """Trapezoid moments of the cell ending at point i: ``dPhi_i = (Phi_(i-1) + Phi_i)/2``, ``dM_i`` likewise
    (docs/physics.md §6), in place; a loop compiled by numba when it is installed (the same operations)."""
    for q in range(phi.shape[1]):
        dphi[i, q] = 0.5 * (phi[i - 1, q] + phi[i, q])
        dm[i, q] = 0.5 * (m[i - 1, q] + m[i, q])


if njit is not None:
    _prepare_loop = njit(cache=True, nogil=True)(_prepare_loop)
    _update_loop = njit(cache=True, nogil=True)(_update_loop)
    cell_moments = njit(cache=True, nogil=True)(cell_moments)

#: use the numba per-point functions (False: the numpy ones; both give the same solution to rounding).
USE_NUMBA = njit is not None

#: plain + Anderson iterations at one point before the Newton fallback takes over (``max_iterations`` still bounds all).
NEWTON_AFTER = 50


def _frozen_kernel(kernel, t):
    """``x -> kernel(x, t)`` at fixed t: the kernel's own ``at_time(t)`` when it has one (outer weight once per t)."""
    at_time = getattr(kernel, "at_time", None)
    return at_time(t) if callable(at_time) else (lambda x: kernel(x, t))


def _kernel_jacobian(kern, x, step=1e-3):
    """``dm_q/dx_k`` of the frozen kernel by central differences: 2M kernel calls, exact for quadratic kernels."""
    cols = np.empty((x.size, x.size))
    for k in range(x.size):
        e = np.zeros(x.size)
        e[k] = step * max(1.0, abs(x[k]))
        cols[:, k] = (kern(x + e) - kern(x - e)) / (2 * e[k])
    return cols


def _newton_step(kern, x, gx, cm, den):
    """Newton step for ``F(x) = x - (cm m[x] + rhs)/den = 0``: ``x - (I - diag(cm/den) dm/dx)^-1 (x - g(x))``."""
    jac = np.eye(x.size) - (cm / den)[:, None] * _kernel_jacobian(kern, x)
    try:
        new = x - np.linalg.solve(jac, x - gx)
    except np.linalg.LinAlgError:
        return gx
    return new if np.all(np.isfinite(new)) else gx


class Anderson:
    """Anderson acceleration (type II) of a fixed-point map x -> g(x) (Walker & Ni, SIAM JNA 49, 1715 (2011))."""

    def __init__(self, depth: int):
        self.depth = depth
        self.dx: list[np.ndarray] = []
        self.df: list[np.ndarray] = []
        self.x_prev = None
        self.f_prev = None

    def step(self, x: np.ndarray, gx: np.ndarray) -> np.ndarray:
        f = gx - x
        if self.depth == 0:
            return gx
        if self.x_prev is not None:
            self.dx.append(x - self.x_prev)
            self.df.append(f - self.f_prev)
            if len(self.dx) > self.depth:
                self.dx.pop(0)
                self.df.pop(0)
        self.x_prev, self.f_prev = x, f
        if not self.dx:
            return gx
        dF = np.stack(self.df, axis=1)
        gamma = np.linalg.lstsq(dF, f, rcond=None)[0]
        new = gx - (np.stack(self.dx, axis=1) + dF) @ gamma
        if not np.all(np.isfinite(new)):
            self.dx.clear()
            self.df.clear()
            return gx
        return new


def _solve_point(eq, block, i, t, c, w, settings, history=None):
    """Solve the implicit equation for Phi_i (docs/physics.md §6 step 4). Returns (iterations, change, ok).

    ``c`` (M, 4): the stencil rows of ``A Phi'' + B Phi'`` at t (:mod:`.stencils`), ``w``: W at t.

    With a ``history`` (:class:`~.memory_equation.MemoryHistory`) its ``prepare`` replaces the convolution sums and the
    frozen kernel; the iteration is the same.

    Plain fixed-point iteration for ``plain_iterations`` steps, then Anderson acceleration; a point still
    not converged after :data:`NEWTON_AFTER` iterations continues with Newton steps (Jacobian of the
    kernel by central differences, O(M) kernel calls and an O(M^3) solve per step, so only as a fallback).
    """
    prepare, update = (_prepare_loop, _update_loop) if USE_NUMBA else (_prepare_numpy, _update_numpy)
    if history is None:
        rhs, den, cm, x = prepare(block.phi, block.m, block.dphi, block.dm, i, c, w)
        kern = _frozen_kernel(eq.kernel, t)
    else:
        rhs, den, cm, x, kern = history.prepare(block, i, t, c, w)
    acc = None   # created at the first accelerated step: most points converge before it
    atol, rtol = float(settings.atol), float(settings.rtol)
    change = np.inf
    for it in range(1, settings.max_iterations + 1):
        mx = kern(x)
        gx, change, converged = update(cm, mx, rhs, den, x, atol, rtol)
        if not np.isfinite(change):
            return it, change, "non_finite"
        if converged:
            # m is kept from the last iterate x (within tolerance of gx): saves a kernel call per point
            block.phi[i] = gx
            block.m[i] = mx
            return it, change, "ok"
        if it >= NEWTON_AFTER:
            x = _newton_step(kern, x, gx, cm, den)
        elif it > settings.plain_iterations:
            acc = acc or Anderson(settings.anderson_depth)
            x = acc.step(x, gx)
        else:
            x = gx
    block.phi[i] = x
    block.m[i] = kern(x)
    return settings.max_iterations, change, "max_iterations"
