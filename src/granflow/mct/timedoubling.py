"""Fuchs et al. (1991) time-doubling solver for damped second-order memory equations.

Solves, for every wavenumber component ``q`` at once (docs/physics.md §6, docs/numerics.md §1),

    A_q(t) Phi_q''(t) + B_q(t) Phi_q'(t) + W_q(t) Phi_q(t) + int_0^t m_q(t - t') Phi_q'(t') dt' = 0,
    Phi_q(0) = phi0_q,  Phi_q'(0) = 0,

with the memory kernel a functional ``m(t) = kernel(Phi(t), t)``.  Time is dimensionless in whatever
unit the coefficients carry (for granular MCT, ``A = 1/Omega_q^2``, ``B = nu_q/Omega_q^2``, ``W = 1``).

Algorithm (Fuchs, Goetze, Hofacker, Latz, J. Phys.: Condens. Matter 3, 5047 (1991)):

* blocks of ``N`` equidistant points ``t_i = i h``; each block solves ``i = N/2 .. N-1`` and then halves
  the grid (decimation), doubling ``h``;
* memory integral split at ``floor(i/2)``: integration by parts on ``[0, t_ibar]`` and cell moments
  ``dPhi_k = (1/h) int_{t_(k-1)}^{t_k} Phi``, ``dM_k`` likewise (docs/physics.md §6 step 2);
* second-order backward stencils for ``Phi'`` and ``Phi''`` (step 3), or, with
  ``SolverSettings.sound_fit_step``, rows fitted to the free sound of underdamped components
  (:mod:`.stencils`, docs/numerics.md §1.5);
* the implicit equation for ``Phi_i`` (step 4) solved by fixed-point iteration with Anderson
  acceleration (Newton after :data:`NEWTON_AFTER` iterations), starting from one fixed-point step on
  the quadratic extrapolation of the memory kernel;
* decimation moves the moments exactly: ``dPhi_j <- (dPhi_(2j-1) + dPhi_(2j)) / 2`` (step 6);
* the first points come from the short-time solution (step 5; exact for the free equation).

The error of the scheme decreases as ``N^-2`` at fixed ``h0``.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass, field
from typing import Callable, Protocol

import numpy as np

from ..presets import MCT_QUIESCENT
from .stencils import Stencils

try:  # numba is optional: the numpy functions below compute the same per-point sums (both are tested)
    from numba import njit
except ImportError:  # pragma: no cover - exercised only without numba
    njit = None

__all__ = ["Kernel", "MemoryEquation", "MemoryHistory", "SolverSettings", "SolveReport", "Solution", "solve",
           "STATUSES", "shared_times"]

log = logging.getLogger(__name__)

#: possible values of :attr:`SolveReport.status`; the first two count as converged.
STATUSES = ("converged", "decayed", "max_iterations", "non_finite")


class Kernel(Protocol):
    """A memory kernel ``m = kernel(phi, t)``: a 1-d array of length M for the correlator ``phi`` at time ``t``.

    Time enters explicitly, so a sheared (advected) kernel plugs into the same solver.  A kernel may also
    offer ``at_time(t)``, returning ``phi -> kernel(phi, t)`` with its time-dependent parts evaluated once;
    the solver then uses it for the 1-3 iterations at each t (:meth:`GranularMCTKernel.at_time`).
    """

    def __call__(self, phi: np.ndarray, t: float) -> np.ndarray: ...


Coefficients = Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass
class MemoryEquation:
    """``A Phi'' + B Phi' + W Phi + int_0^t m(t-t') Phi'(t') dt' = 0`` (docs/physics.md §6).

    Parameters
    ----------
    A, B, W : array_like, shape (M,) or scalar
        Constant coefficients (``A = 0`` gives first-order, Brownian-type dynamics; then ``B > 0``).
    kernel : Kernel
        Memory functional ``m(phi, t)``.
    phi0 : array_like, optional
        Initial value ``Phi(0)`` (default 1); ``Phi'(0) = 0``.
    coefficients : callable, optional
        ``coefficients(t) -> (A, B, W)`` for time-dependent coefficients; overrides A, B, W at t > 0
        (A, B, W still give the t = 0 values for the short-time start).
    decay_components : callable, optional
        ``decay_components(t) -> bool mask`` of the components whose decay below
        ``SolverSettings.decay_threshold`` at a block end (time t) stops the solve early; default: all.
        For a caller that reads only some components after time t (the sheared stress integrals read the
        correlators at advected wavenumbers, :func:`granflow.gitt.correlators.read_by_stress`).
    """

    A: np.ndarray
    B: np.ndarray
    W: np.ndarray
    kernel: Kernel
    phi0: np.ndarray | float = 1.0
    coefficients: Coefficients | None = None
    decay_components: Callable[[float], np.ndarray] | None = None

    def decayed(self, phi: np.ndarray, t: float, threshold: float) -> bool:
        """Whether every component of ``phi`` (at time t) that :attr:`decay_components` selects is below ``threshold``."""
        mask = slice(None) if self.decay_components is None else self.decay_components(t)
        return bool(np.all(np.abs(phi[mask]) < threshold))

    def __post_init__(self):
        a, b, w, p0 = np.broadcast_arrays(*(np.atleast_1d(np.asarray(x, dtype=float))
                                            for x in (self.A, self.B, self.W, self.phi0)))
        self.A, self.B, self.W, self.phi0 = (np.array(x) for x in (a, b, w, p0))
        if np.any(self.A < 0) or np.any(self.B < 0) or np.any((self.A == 0) & (self.B == 0)):
            raise ValueError("need A >= 0, B >= 0 and A + B > 0 for every component")

    @property
    def size(self) -> int:
        return self.A.size

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The coefficients (A, B, W) at time t."""
        if self.coefficients is None:
            return self.A, self.B, self.W
        a, b, w = self.coefficients(t)
        return tuple(np.broadcast_to(np.asarray(x, dtype=float), self.A.shape) for x in (a, b, w))


@dataclass(frozen=True)
class SolverSettings:
    """Settings of :func:`solve`; the defaults are :data:`granflow.presets.MCT_QUIESCENT` (the quiescent MCT solver).

    Parameters
    ----------
    points_per_block : int
        N, points per block (a multiple of 4, at least 16); error ~ N^-2.
    h0 : float
        Initial time step.
    t_max : float
        Solve until t >= t_max.
    rtol, atol : float
        Point converged when ``|Phi^(k+1) - Phi^(k)| <= atol + rtol |Phi^(k+1)|`` for every component.
    max_iterations : int
        Iterations allowed per time point; beyond it the solve stops with status ``max_iterations``.
    decay_threshold : float or None
        Stop early (status ``decayed``) once ``|Phi_q| < decay_threshold`` for all q (those of
        ``MemoryEquation.decay_components``) at the end of a block.
    start_points : int
        Points of the first block filled from the short-time Taylor expansion (at least 4).
    anderson_depth : int
        History length of the Anderson acceleration (0: plain fixed-point iteration).
    plain_iterations : int
        Plain fixed-point iterations before Anderson acceleration starts (most points converge in 2-3).
    sound_fit_step : float or None
        Largest ``w_d h`` (damped sound frequency times step) at which a component's stencil is fitted to
        its free sound (:mod:`.stencils`, docs/numerics.md §1.5); None: the backward stencils of Fuchs
        et al. everywhere.  Below pi (the Nyquist limit).
    """

    points_per_block: int = MCT_QUIESCENT["points_per_block"]
    h0: float = MCT_QUIESCENT["h0"]
    t_max: float = MCT_QUIESCENT["t_max"]
    rtol: float = MCT_QUIESCENT["rtol"]
    atol: float = MCT_QUIESCENT["atol"]
    max_iterations: int = MCT_QUIESCENT["max_iterations"]
    decay_threshold: float | None = MCT_QUIESCENT["decay_threshold"]
    start_points: int = 8
    anderson_depth: int = 4
    plain_iterations: int = 2
    sound_fit_step: float | None = MCT_QUIESCENT["sound_fit_step"]

    def __post_init__(self):
        n = self.points_per_block
        if n < 16 or n % 4:
            raise ValueError("points_per_block must be a multiple of 4 and at least 16")
        if not (4 <= self.start_points <= n // 2):
            raise ValueError("start_points must lie in [4, points_per_block/2]")
        if not (self.h0 > 0 and self.t_max > self.h0):
            raise ValueError("need 0 < h0 < t_max")
        if self.max_iterations < 1 or self.rtol < 0 or self.atol < 0 or self.rtol + self.atol <= 0:
            raise ValueError("need max_iterations >= 1 and positive tolerances")
        f = self.sound_fit_step
        if f is not None and not 0 < f < np.pi:
            raise ValueError(f"sound_fit_step must lie in (0, pi) or be None, got {f!r}")

    def as_attrs(self) -> dict:
        """JSON/netCDF-friendly dict (None becomes 'none')."""
        return {k: ("none" if v is None else v) for k, v in asdict(self).items()}


@dataclass
class SolveReport:
    """How a solve went: iterations per point, last fixed-point change per point, status."""

    status: str
    iterations: np.ndarray
    residual: np.ndarray
    blocks: int
    elapsed: float
    message: str = ""

    @property
    def converged(self) -> bool:
        return self.status in ("converged", "decayed")

    @property
    def max_iterations(self) -> int:
        return int(self.iterations.max()) if self.iterations.size else 0

    @property
    def max_residual(self) -> float:
        return float(self.residual.max()) if self.residual.size else 0.0

    @property
    def mean_iterations(self) -> float:
        return float(self.iterations.mean()) if self.iterations.size else 0.0


@dataclass
class Solution:
    """Stored points of a solve: the whole first block, then the upper half of every later block.

    Attributes
    ----------
    t : ndarray (T,)
    phi, m : ndarray (T, M)
        Correlator and memory kernel.
    index : ndarray (T,)
        Index i of each point inside its block (its parity matters for the memory split).
    report : SolveReport
    """

    t: np.ndarray
    phi: np.ndarray
    m: np.ndarray
    index: np.ndarray
    report: SolveReport
    settings: SolverSettings = field(repr=False, default=None)


def _short_time(eq: MemoryEquation, t: np.ndarray, m0: np.ndarray) -> np.ndarray:
    """Phi at small t (docs/physics.md §6 step 5; docs/numerics.md §1.3).

    Second order (A > 0): the free solution ``Phi = phi0 exp(-nu t/2) [cosh(k t) + (nu/2) sinh(k t)/k]``,
    ``nu = B/A``, ``k^2 = nu^2/4 - W/A`` (imaginary for sound).  Its Taylor series is the expansion of
    §6, ``phi0 [1 - W t^2/(2A) + B W t^3/(6A^2)]``, to the t^3 term where the memory first enters (t^4);
    unlike the truncated series it has no error in the free sound (at the GITT first step, Omega t = 0.28
    at the last start point, the series misses (Omega t)^3/6 = 3.7e-3 of Phi'/Omega for the cutoff modes).
    First order (A = 0): ``Phi = phi0 [1 - (W/B) t + (W + m0) W t^2 / (2 B^2)]``.
    """
    a, b, w, p0 = eq.A, eq.B, eq.W, eq.phi0
    t = t[:, None]
    second = a > 0
    a_safe = np.where(second, a, 1.0)
    b_safe = np.where(b > 0, b, 1.0)
    nu = b / a_safe
    kt = np.sqrt((0.25 * nu * nu - w / a_safe).astype(complex)) * t
    small = np.abs(kt) < 1e-3
    kt_safe = np.where(small, 1.0, kt)
    sinhc = np.where(small, 1.0 + kt * kt / 6.0, np.sinh(kt_safe) / kt_safe)     # sinh(k t)/(k t)
    newton = np.exp(-0.5 * nu * t) * (np.cosh(kt) + 0.5 * nu * t * sinhc).real
    brown = 1.0 - (w / b_safe) * t + (w + m0) * w * t ** 2 / (2 * b_safe ** 2)
    return p0 * np.where(second, newton, brown)


class _Block:
    """Arrays of one block: Phi, m and their cell moments (index k = cell [t_(k-1), t_k])."""

    def __init__(self, n: int, size: int):
        self.phi = np.zeros((n, size))
        self.m = np.zeros((n, size))
        self.dphi = np.zeros((n, size))
        self.dm = np.zeros((n, size))

    def set_moments(self, i: int) -> None:
        """Trapezoid moments of the cell ending at point i."""
        self.dphi[i] = 0.5 * (self.phi[i - 1] + self.phi[i])
        self.dm[i] = 0.5 * (self.m[i - 1] + self.m[i])

    def decimate(self) -> None:
        """Halve the grid (h -> 2h): points 2j -> j, moments averaged exactly (docs/physics.md §6 step 6)."""
        half = self.phi.shape[0] // 2
        self.phi[:half] = self.phi[0:2 * half:2]
        self.m[:half] = self.m[0:2 * half:2]
        self.dphi[1:half] = 0.5 * (self.dphi[1:2 * half - 1:2] + self.dphi[2:2 * half:2])
        self.dm[1:half] = 0.5 * (self.dm[1:2 * half - 1:2] + self.dm[2:2 * half:2])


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


if njit is not None:
    _prepare_loop = njit(cache=True, nogil=True)(_prepare_loop)
    _update_loop = njit(cache=True, nogil=True)(_update_loop)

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


class _Anderson:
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

    With a ``history`` (:class:`MemoryHistory`) its ``prepare`` replaces the convolution sums and the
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
    acc = _Anderson(settings.anderson_depth)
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
        else:
            x = acc.step(x, gx) if it > settings.plain_iterations else gx
    block.phi[i] = x
    block.m[i] = kern(x)
    return settings.max_iterations, change, "max_iterations"


class MemoryHistory(Protocol):
    """A discretisation of the memory integral other than the convolution sums (e.g. a two-time kernel).

    The solver keeps its grid, start-up, iteration and decimation; a history is told about each step:

    * ``start(block, h, n)`` after the ``n`` short-time points are filled (``block.m`` holds ``eq.kernel``);
    * ``prepare(block, i, t, c, w) -> (rhs, den, cm, x, kern)``: the implicit equation
      ``Phi_i = (cm kern(Phi_i) + rhs) / den``, a first iterate ``x`` and the frozen kernel, for the
      stencil rows ``c`` (M, 4) of ``A Phi'' + B Phi'`` and W at t (:mod:`.stencils`);
    * ``accept(block, i)`` once ``Phi_i`` has converged (``block.m[i]`` holds ``kern(Phi_i)``); it must set
      the moments of cell i (the convolution solver calls ``block.set_moments(i)`` here);
    * ``decimate(block, h)`` after the grid was halved, with the new step h.
    """

    def start(self, block, h: float, n: int) -> None: ...

    def prepare(self, block, i: int, t: float, c: np.ndarray, w: np.ndarray): ...

    def accept(self, block, i: int) -> None: ...

    def decimate(self, block, h: float) -> None: ...


def solve(eq: MemoryEquation, settings: SolverSettings | None = None, history: MemoryHistory | None = None,
          **overrides) -> Solution:
    """Solve a memory equation by the Fuchs et al. (1991) time-doubling scheme (docs/physics.md §6).

    Parameters
    ----------
    eq : MemoryEquation
    settings : SolverSettings, optional
    history : MemoryHistory, optional
        Replaces the convolution memory sums (default: the Fuchs sums of a one-time kernel
        ``m(t - t')``); ``eq.kernel`` then only gives the short-time start values.
    **overrides
        Fields of :class:`SolverSettings` to replace.

    Returns
    -------
    Solution
        Never raises on non-convergence: the solve stops at the failing point and
        ``solution.report.status`` says why (``max_iterations``, ``non_finite``).
    """
    settings = settings or SolverSettings()
    if overrides:
        settings = SolverSettings(**{**asdict(settings), **overrides})
    n, size = settings.points_per_block, eq.size
    half = n // 2
    h = settings.h0
    block = _Block(n, size)
    start = time.perf_counter()

    t_start = np.arange(settings.start_points) * h
    m0 = eq.kernel(eq.phi0.copy(), 0.0)
    block.phi[:settings.start_points] = _short_time(eq, t_start, m0)
    for i in range(settings.start_points):
        block.m[i] = m0 if i == 0 else eq.kernel(block.phi[i].copy(), t_start[i])
        if i:
            block.set_moments(i)

    ts, phis, ms, idx, iters, resid = [], [], [], [], [], []
    for i in range(settings.start_points):
        ts.append(t_start[i]); phis.append(block.phi[i].copy()); ms.append(block.m[i].copy())
        idx.append(i); iters.append(0); resid.append(0.0)
    if history is not None:
        history.start(block, h, settings.start_points)

    status, message, blocks = "converged", "", 0
    first = settings.start_points
    prepare_times = getattr(eq.kernel, "prepare_times", None)   # optional kernel hook: the block's times at once
    while status == "converged":
        if prepare_times is not None:
            prepare_times(np.arange(first, n) * h)
        stencils = None if eq.coefficients is not None else Stencils(eq.A, eq.B, eq.W, h, settings.sound_fit_step)
        for i in range(first, n):
            t = i * h
            if t > settings.t_max:
                break
            if stencils is None:   # time-dependent coefficients: the rows at this t
                a, b, w = eq.at(t)
                c, w = Stencils(a, b, w, h, settings.sound_fit_step).at(t), np.ascontiguousarray(w, dtype=float)
            else:
                c, w = stencils.at(t), eq.W
            it, change, ok = _solve_point(eq, block, i, t, c, w, settings, history)
            if history is None:
                block.set_moments(i)
            else:
                history.accept(block, i)
            ts.append(t); phis.append(block.phi[i].copy()); ms.append(block.m[i].copy())
            idx.append(i); iters.append(it); resid.append(change)
            if ok != "ok":
                status = ok
                message = f"{ok} at t = {t:.6g} (block {blocks}, point {i}, last change {change:.3g})"
                break
        else:
            blocks += 1
            log.debug("block %d done: h = %.3g, t = %.3g, max iterations %d, elapsed %.3f s",
                      blocks, h, (n - 1) * h, max(iters[-(n - first):]), time.perf_counter() - start)
            if (n - 1) * h >= settings.t_max:
                break
            if settings.decay_threshold is not None and eq.decayed(block.phi[n - 1], (n - 1) * h, settings.decay_threshold):
                status, message = "decayed", f"all |Phi| < {settings.decay_threshold:g} at t = {(n - 1) * h:.6g}"
                break
            block.decimate()
            h *= 2
            if history is not None:
                history.decimate(block, h)
            first = half
            continue
        break
    if status in ("max_iterations", "non_finite"):
        log.warning("time-doubling solve stopped: %s", message)
    report = SolveReport(status=status, iterations=np.asarray(iters, dtype=np.int64),
                         residual=np.asarray(resid), blocks=blocks,
                         elapsed=time.perf_counter() - start, message=message)
    return Solution(t=np.asarray(ts), phi=np.asarray(phis), m=np.asarray(ms),
                    index=np.asarray(idx), report=report, settings=settings)


def shared_times(time_grids) -> np.ndarray:
    """The longest of several stored time grids, checking that every other one is a prefix of it.

    Solves with the same ``h0`` and ``points_per_block`` store the same times and differ only in where
    they stop (early decay, failure); results from several solves are stacked on this grid with NaN
    after each one's last time.

    Raises
    ------
    ValueError
        If a grid is not a prefix of the longest (different settings).
    """
    grids = [np.asarray(t, dtype=float) for t in time_grids]
    longest = max(grids, key=len)
    for t in grids:
        if not np.allclose(t, longest[: t.size], rtol=1e-12, atol=0):
            raise ValueError("time grids differ: the solves must share h0 and points_per_block")
    return longest
