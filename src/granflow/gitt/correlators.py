"""Sheared correlators: the granular MCT equation under isotropic shear (paper eqMCT, docs/physics.md §4.3).

    Phi_q'' + nu_q Phi_q' + Omega_q^2 [Phi_q + int_0^t m_q(t - t') Phi_q'(t') dt'] = 0,

with the sheared kernel of :mod:`.kernel`, ``nu_q = (1+eps)/3 omega_c [1 - j0(q) + 2 j2(q)]`` (the
binary-collision part m^(1), always present, docs/physics.md §4.1) and
``Omega_q^2 = q^2/S_q [(1+eps)/2 + (1-eps)/2 S_q]``.  With ``coefficients="advected"`` both are
taken at ``q(t)`` (the seed's eqMCT as printed, a time-dependent-coefficient equation).

Units: sigma = m = T = 1; ``gammadot = Pe omega_c``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .. import presets
from ..mct import statics
from ..mct.dynamics import collision_frequency, enskog_damping, sound_frequency_squared
from ..mct.timedoubling import MemoryEquation, Solution, SolverSettings, solve
from ..errors import InputError
from ..hard_spheres import PHI_RCP
from .kernel import GAMMA_C_ISOTROPIC, ShearedGranularKernel, advection_factor
from .resolution import Resolution
from .switches import Switches
from .two_time import TwoTimeHistory, TwoTimeKernel

__all__ = ["ShearedSolve", "solve_sheared", "read_by_stress"]

#: strain the solve may run to when ``t_max`` is shorter: a sheared glass decorrelates only after a
#: strain of ~100 (~150 for ``|Phi| < 1e-4`` at phi = 0.55), so at gammadot ~ 1e-9 (near-elastic Bagnold
#: points, Pe_max ~ 1 - eps) ``t_max = 1e10`` would cut the decay off.
STRAIN_HORIZON = 1e3


@dataclass
class ShearedSolve:
    """A sheared correlator solve and what the stress integrals need.

    Attributes
    ----------
    kernel : ShearedGranularKernel
        Holds the grid (``q``), ``s``, ``c`` and the density ``n``.
    solution : Solution
        Stored ``t`` and ``phi`` (T, M), with the solver report.
    gammadot, omega_c, pe : float
    switches : Switches
        Those of the solve (they decide which correlators the stress integrals read, :func:`read_by_stress`).
    """

    kernel: ShearedGranularKernel
    solution: Solution
    gammadot: float
    omega_c: float
    pe: float
    switches: Switches = Switches()

    def phi_end(self) -> float:
        """Largest ``|Phi_q|`` at the last solved time among the correlators the stress integrals read then (1);
        0 once the strain has advected every wavenumber off the grid (the integrals read nothing more)."""
        t = float(self.solution.t[-1])
        read = read_by_stress(self.kernel.q, self.kernel.grid.dq, self.gammadot, t, self.switches)
        return float(np.max(np.abs(self.solution.phi[-1][read]), initial=0.0))


def read_by_stress(q: np.ndarray, dq: float, gammadot: float, t: float, switches: Switches) -> np.ndarray:
    """Mask of the grid correlators the stress and pressure integrands read at time ``t`` (docs/numerics.md §4.1).

    With ``stress_correlator = advected`` (isotropic angles) the integrands of :mod:`.stress` take
    ``Phi_{k a(t)}(t)`` for grid wavenumbers ``k >= q_0``, ``a(t) = sqrt(1 + (gammadot t/gamma_c)^2)``
    (``gamma_c = gamma_c_stress``), linear between midpoints: they read the grid points from the one
    below ``q_0 a(t)`` up.  Under shear the small wavenumbers drop out as the strain grows, so the solve
    may stop once the read ones have decayed (the long-lived small-q sound modes no longer enter).
    Unadvected correlators and gammadot = 0: all.

    The exact angular integral (``stress_angles = "exact"``) takes the same mask.  Its directions have
    ``a = |k(-t)|/k`` from about ``1/strain`` to ``strain``, so it reads the smaller wavenumbers too, but only
    through the compressional directions (a solid angle ~ 1/strain) and with ``S'(p) -> 0`` as ``p -> 0``:
    stopping the solve on the isotropic mask leaves out the late tail of the long-lived small-q sound modes,
    which changes the exact-angle Bagnold mu, P and Pe_max by at most 1.1e-6 (phi = 0.05-0.58, eps = 0.85, 0.99,
    ``standard`` preset; 1e-9 or less at phi = 0.4-0.55, 1.1e-7 at 0.58), far below the error of its angular rule,
    and saves a quarter of the solve in the gas (docs/numerics.md §4.2).
    """
    q = np.asarray(q, dtype=float)
    if gammadot <= 0 or switches.stress_correlator != "advected":
        return np.ones(q.size, dtype=bool)
    a = float(advection_factor(gammadot, np.array([t]), switches.gamma_c_stress)[0])
    return q >= q[0] * a - dq


def _coefficients_at(q, phi, eps, chi):
    """``(A, B, W) = (1/Omega^2, nu/Omega^2, 1)`` at wavenumbers ``q`` (any, e.g. advected)."""
    s = statics.structure_factor(q, phi)
    omega2 = sound_frequency_squared(q, s, eps)
    nu = enskog_damping(q, phi, eps, chi)
    return 1.0 / omega2, nu / omega2, np.ones_like(omega2)


def solve_sheared(phi: float, eps: float, pe: float, switches: Switches | None = None, grid=None,
                  settings: SolverSettings | None = None) -> ShearedSolve:
    """Solve the sheared granular MCT equation at one (phi, eps, Pe).

    Parameters
    ----------
    phi, eps : float
    pe : float
        Peclet number ``gammadot/omega_c`` (>= 0; 0 is the quiescent problem).
    switches : Switches
        ``coefficients``, ``c_advected``, ``chi``, ``memory_kernel``, ``gamma_c_kernel`` and ``phi_mct_scale``
        (both one-time kernel only) are used here.
    grid : str, Grid or (M, dq)
        Default: the grid of :data:`granflow.presets.DEFAULT_PRESET` at this phi (its resolution rules,
        :mod:`.resolution`).
    settings : SolverSettings
        Default: the solver knobs of :data:`granflow.presets.DEFAULT_PRESET` at this (phi, eps); ``t_max``
        is raised to the strain :data:`STRAIN_HORIZON` if shorter.
    """
    switches = switches or Switches()
    if grid is None or settings is None:  # the default preset only for what was not handed over
        default = presets.resolve()
        rules = Resolution(**presets.resolution_knobs(default))
        own_grid, own_settings = rules.apply((default["grid_m"], default["grid_dq"]),
                                             SolverSettings(**presets.solver_knobs(default)), phi, eps, switches.chi)
        grid = own_grid if grid is None else grid
        settings = settings or own_settings
    omega_c = collision_frequency(phi, switches.chi)
    gammadot = float(pe) * omega_c
    if gammadot > 0 and settings.t_max * gammadot < STRAIN_HORIZON:
        settings = replace(settings, t_max=STRAIN_HORIZON / gammadot)
    two_time = switches.memory_kernel == "two_time"
    if two_time and switches.gamma_c_kernel != GAMMA_C_ISOTROPIC:
        raise InputError("GITT switch gamma_c_kernel is implemented for the one-time kernel only "
                         f"(memory_kernel='two_time' needs gamma_c_kernel = sqrt(3), got {switches.gamma_c_kernel!r})")
    mapped = switches.phi_mct_scale != 1.0
    if two_time and mapped:
        raise InputError("GITT switch phi_mct_scale is implemented for the one-time kernel only "
                         f"(memory_kernel='two_time' needs phi_mct_scale = 1, got {switches.phi_mct_scale!r})")
    if mapped and not switches.phi_mct_scale * phi < PHI_RCP:
        raise InputError(f"GITT switch phi_mct_scale = {switches.phi_mct_scale!r} maps phi = {phi:g} to "
                         f"{switches.phi_mct_scale * phi:g}, at or beyond random close packing {PHI_RCP:g}")
    if two_time:
        kern = TwoTimeKernel(phi, eps, gammadot, grid, switches.c_advected)
    else:
        kern = ShearedGranularKernel(phi, eps, gammadot, grid, switches.c_advected, switches.gamma_c_kernel)
    # the MCT density mapping (switch phi_mct_scale): the memory kernel's statics at s phi; `kern` (true phi)
    # keeps the statics the coefficients and the stress integrals read
    memory = (ShearedGranularKernel(switches.phi_mct_scale * phi, eps, gammadot, grid, switches.c_advected,
                                    switches.gamma_c_kernel) if mapped else kern)
    a, b, w = _coefficients_at(kern.q, phi, eps, switches.chi)
    moving = None
    if switches.coefficients == "advected" and gammadot > 0:
        moving = lambda t: _coefficients_at(kern.q * advection_factor(gammadot, t, switches.gamma_c_kernel), phi, eps,
                                            switches.chi)
    read = lambda t: read_by_stress(kern.q, kern.grid.dq, gammadot, t, switches)  # noqa: E731
    if two_time:   # eqmMCT as printed: the memory sums of .two_time, the unadvected kernel for the start
        sol = solve(MemoryEquation(a, b, w, kern.reference, coefficients=moving, decay_components=read), settings,
                    history=TwoTimeHistory(kern))
    else:
        sol = solve(MemoryEquation(a, b, w, memory, coefficients=moving, decay_components=read), settings)
    return ShearedSolve(kernel=kern, solution=sol, gammadot=gammadot, omega_c=omega_c, pe=float(pe), switches=switches)
