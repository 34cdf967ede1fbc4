"""Resolution of a GITT solve per (phi, eps): points per block from the sound modes it must resolve, the
first step from the fastest rate, and the wavenumber spacing the dense liquid needs (docs/numerics.md §4.1).

**Points per block.**
The time-doubling solver (:mod:`granflow.mct.timedoubling`) doubles its step ``h`` every block, so a
solve with N points per block has ``h ~ 2 t / N`` at time ``t``.  The shortest-lived structure it must
resolve is the sound mode at the wavenumber cutoff: it oscillates at ``Omega_q`` (eqMCT,
``Omega_q^2 = q^2/S_q [(1+eps)/2 + (1-eps)/2 S_q]``) and is damped by the binary collisions at
``nu_q = (1+eps)/3 omega_c [1 - j0(q) + 2 j2(q)]`` (docs/physics.md §4.1).  Its amplitude lives until
``t ~ 2/nu``, where the step is ``h ~ 4/(nu N)``; the time points per oscillation period there are

    P = (2 pi / Omega) / h = (pi/2) N / Q,   Q = Omega_qmax / nu_qmax,

the quality factor of the cutoff mode.  ``Q ~ 3 q_max/((1+eps) omega_c)`` falls as 1/(phi chi): 89 at
phi = 0.05, 14 at 0.2, 3.4 at 0.4, 1.2 at 0.55 (eps = 0.85, cutoff 40).  The error of mu from the time
grid measured at fixed ``N/Q`` is nearly independent of phi for 0.1 <= phi <= 0.4 (about ``0.03 Q/N``,
docs/numerics.md §4.1), so a solve needs ``N`` proportional to ``Q``:

    N = min(N_max, max(N_min, 4 ceil(k Q / 4))),

with ``k`` = ``points_per_quality``, ``N_min`` = ``min_points_per_block`` (the liquid and the sheared glass,
where the decay of the correlators, not sound, sets the error: in the glass they fall from their plateau
within a strain of order one, so the error goes as N^-2; from ``fine_grid_phi`` on ``N_min`` is
``dense_min_points_per_block`` if given) and ``N_max`` = ``max_points_per_block`` (``points_per_block`` when None),
a bound on the cost in the dilute gas.  With the backward stencils the rule held there too: the kernel
stress is carried by the cutoff modes (its weight ``k^4 S'(k)^2`` grows with k), and at phi = 0.01
(Q = 445) its error was about ``0.1 Q/N``, so the bound left the gas unresolved.  The stencil fitted to
the free sound (:mod:`granflow.mct.stencils`, knob ``sound_fit_step``) removes that error (measured with
``benchmarks/resolution_scan.py sound-fit-step``: docs/numerics.md §1.5, §4.1).
``points_per_quality = None`` keeps ``N = points_per_block`` everywhere.

**First step.**  The first block must resolve the fastest rate of the equation, ``r = max_q max(Omega_q,
nu_q)`` (the cutoff sound mode, ~40; in the dense liquid the collisional damping, 81 at phi = 0.58):
``h0 <= first_step_fraction / r``.  With the fraction 0.04 a first step of 1e-3 holds up to phi ~ 0.5
and is cut to 5e-4 at 0.58, 3e-4 at 0.63.  ``first_step_fraction = None`` keeps the preset's ``h0``.

**Wavenumber grid.**  The grid error of mu is ~1e-4 at phi = 0.3 (5e-3 in the kernel-only dilute gas, docs/numerics.md §4.1) and grows steeply through the dense
liquid into the sheared glass (Delta q = 0.4 against 0.2 in the accuracy study, docs/numerics.md §4): the glass transition of the discretised kernel moves with Delta q, and above it the sheared
correlators depend on the distance to it.  From ``fine_grid_phi`` on, a solve uses the grid refined
twice at the same cutoff, ``(2M, Delta q / 2)``; ``fine_grid_phi = None`` keeps the preset's grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..mct import statics
from ..mct.dynamics import enskog_damping, sound_frequency_squared

__all__ = ["Resolution", "sound_quality", "fastest_rate", "refined"]


def sound_quality(phi: float, eps: float, q: float, chi: str = "clisby_mccoy") -> float:
    """Quality factor ``Q = Omega_q / nu_q`` of the sound mode at wavenumber ``q`` (dimensionless).

    ``Omega_q`` and ``nu_q`` of eqMCT (docs/physics.md §4.1): the oscillations the mode completes in its
    collisional damping time, times 2 pi.  Diverges as ``1/phi`` in the dilute gas (``omega_c ~ phi``).
    """
    qq = np.array([float(q)])
    s = statics.structure_factor(qq, phi)
    omega = np.sqrt(sound_frequency_squared(qq, s, eps))
    return float(omega[0] / enskog_damping(qq, phi, eps, chi)[0])


def fastest_rate(phi: float, eps: float, q: np.ndarray, chi: str = "clisby_mccoy") -> float:
    """``max_q max(Omega_q, nu_q)`` over the wavenumbers ``q``, units ``sqrt(T/m)/sigma`` (eqMCT, docs/physics.md §4.1)."""
    q = np.asarray(q, dtype=float)
    omega = np.sqrt(sound_frequency_squared(q, statics.structure_factor(q, phi), eps))
    return float(max(omega.max(), enskog_damping(q, phi, eps, chi).max()))


def refined(grid: statics.Grid) -> statics.Grid:
    """The grid refined twice at the same cutoff: ``(2M, Delta q / 2)``."""
    return statics.Grid(2 * grid.m, grid.dq / 2)


@dataclass(frozen=True)
class Resolution:
    """The rules ``N(phi, eps)`` and ``grid(phi)`` of the module docstring.

    Parameters
    ----------
    points_per_quality : float or None
        ``k``: points per block per unit quality factor of the cutoff sound mode; None: fixed N.
    min_points_per_block : int
        ``N_min`` (a multiple of 4, at least 16).
    max_points_per_block : int or None
        ``N_max`` (a multiple of 4, at least ``N_min``); None: the preset's ``points_per_block``.
    dense_min_points_per_block : int or None
        ``N_min`` from :attr:`fine_grid_phi` on (the dense liquid and the sheared glass); None: ``N_min``.
    fine_grid_phi : float or None
        Packing fraction from which the grid is refined twice; None: the preset's grid everywhere.
    first_step_fraction : float or None
        Largest ``h0 r`` (``r``: :func:`fastest_rate`); None: the preset's h0 everywhere.
    """

    points_per_quality: float | None = None
    min_points_per_block: int = 64
    max_points_per_block: int | None = None
    dense_min_points_per_block: int | None = None
    fine_grid_phi: float | None = None
    first_step_fraction: float | None = None

    def __post_init__(self):
        k, n, f = self.points_per_quality, self.min_points_per_block, self.fine_grid_phi
        h = self.first_step_fraction
        if h is not None and not (math.isfinite(h) and h > 0):
            raise ValueError(f"first_step_fraction must be positive or None, got {h!r}")
        if k is not None and not (math.isfinite(k) and k > 0):
            raise ValueError(f"points_per_quality must be positive or None, got {k!r}")
        if n < 16 or n % 4:
            raise ValueError(f"min_points_per_block must be a multiple of 4 and at least 16, got {n!r}")
        d = self.dense_min_points_per_block
        if d is not None and (d < 16 or d % 4):
            raise ValueError(f"dense_min_points_per_block must be a multiple of 4 and at least 16, got {d!r}")
        m = self.max_points_per_block
        if m is not None and (m < n or m % 4):
            raise ValueError(f"max_points_per_block must be a multiple of 4 and at least min_points_per_block, got {m!r}")
        if f is not None and not (math.isfinite(f) and f > 0):
            raise ValueError(f"fine_grid_phi must be positive or None, got {f!r}")

    @property
    def adaptive(self) -> bool:
        return self.points_per_quality is not None

    def points(self, n_fixed: int, phi: float, eps: float, q_max: float, chi: str = "clisby_mccoy") -> int:
        """Points per block for one solve at (phi, eps) on a grid with largest wavenumber ``q_max``: ``n_fixed``
        (the preset's ``points_per_block``) when not adaptive, else at most :attr:`max_points_per_block`
        (``n_fixed`` when None)."""
        if not self.adaptive:
            return int(n_fixed)
        n_max = n_fixed if self.max_points_per_block is None else self.max_points_per_block
        n_min = self.min_points_per_block
        if self.dense_min_points_per_block is not None and self.dense(phi):
            n_min = self.dense_min_points_per_block
        want = 4 * math.ceil(self.points_per_quality * sound_quality(phi, eps, q_max, chi) / 4)
        return int(min(n_max, max(n_min, want)))

    def first_step(self, h0: float, phi: float, eps: float, q: np.ndarray, chi: str = "clisby_mccoy") -> float:
        """The first time step of one solve: ``min(h0, first_step_fraction / r)`` on wavenumbers ``q``."""
        if self.first_step_fraction is None:
            return float(h0)
        return float(min(h0, self.first_step_fraction / fastest_rate(phi, eps, q, chi)))

    def apply(self, grid, settings, phi: float, eps: float, chi: str = "clisby_mccoy"):
        """``(grid, settings)`` of one solve at (phi, eps): the rules applied to a preset's grid and
        :class:`~granflow.mct.timedoubling.SolverSettings` (``settings`` itself when nothing changes)."""
        g = self.grid(grid, phi)
        if not self.adaptive and self.first_step_fraction is None:
            return g, settings
        n = self.points(settings.points_per_block, phi, eps, float(g.q[-1]), chi)
        h0 = self.first_step(settings.h0, phi, eps, g.q, chi)
        if (n, h0) == (settings.points_per_block, settings.h0):
            return g, settings
        return g, replace(settings, points_per_block=n, h0=h0)

    def dense(self, phi: float) -> bool:
        """Whether ``phi`` is in the dense liquid of these rules: at or above :attr:`fine_grid_phi` (never when None)."""
        return self.fine_grid_phi is not None and phi >= self.fine_grid_phi

    def grid(self, grid, phi: float) -> statics.Grid:
        """The wavenumber grid of one solve at ``phi``: ``grid`` refined twice from :attr:`fine_grid_phi` on."""
        g = statics.grid_from_name(grid)
        return refined(g) if self.dense(phi) else g
