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

The pieces: the equation and its kernel (:mod:`.memory_equation`), the implicit step of one point and its
iteration, Anderson and Newton (:mod:`.iteration`), the stencil rows (:mod:`.stencils`), the result
(:mod:`.solution`); this module holds the settings, the short-time start and the time-doubling loop.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass

import numpy as np

from ..presets import MCT_QUIESCENT
from . import iteration
from .memory_equation import Kernel, MemoryEquation, MemoryHistory  # noqa: F401 (re-exported)
from .solution import STATUSES, Solution, SolveReport, shared_times  # noqa: F401 (re-exported)
from .stencils import Stencils

__all__ = ["Kernel", "MemoryEquation", "MemoryHistory", "SolverSettings", "SolveReport", "Solution", "solve",
           "STATUSES", "shared_times"]

log = logging.getLogger(__name__)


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
        """Trapezoid moments of the cell ending at point i (:func:`iteration.cell_moments`)."""
        iteration.cell_moments(self.phi, self.m, self.dphi, self.dm, i)

    def decimate(self) -> None:
        """Halve the grid (h -> 2h): points 2j -> j, moments averaged exactly (docs/physics.md §6 step 6)."""
        half = self.phi.shape[0] // 2
        self.phi[:half] = self.phi[0:2 * half:2]
        self.m[:half] = self.m[0:2 * half:2]
        self.dphi[1:half] = 0.5 * (self.dphi[1:2 * half - 1:2] + self.dphi[2:2 * half:2])
        self.dm[1:half] = 0.5 * (self.dm[1:2 * half - 1:2] + self.dm[2:2 * half:2])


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
            it, change, ok = iteration._solve_point(eq, block, i, t, c, w, settings, history)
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
