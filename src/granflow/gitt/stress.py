"""GITT shear stress and pressure (paper eqTauGITT and the pressure equation after it; docs/physics.md §4.4-4.5).

In reduced form (``tau-bar = tau/(nT)``, strain ``gamma = gammadot t``, sigma = m = T = 1):

* kernel stress (sign fixed, item 8):
  ``tau-bar^K = (1+eps) gammadot/(120 pi^2 n) int dt  I1(t) / sqrt(1 + gamma^2/3)``,
  ``I1(t) = int dk k^4 S'(k) S'(k(t)) / S(k)^2 Phi^2_{k(t)}(t)``;
* Enskog stress (item 15): ``tau-bar^E = a* eta*_E = (5/4) Pe [1 + (16/5) phi chi + (64/25)(1 + 12/pi)(phi chi)^2]``
  (chi Carnahan-Starling, as in the sheared Enskog expansion it is matched to);
* pressure: ``P-bar = P0 + (1+eps) gammadot/(72 pi^2 n) int dt gamma I1/sqrt(1 + gamma^2/3)
  +- (1+eps) gammadot/(24 pi^2 n) int dt gamma I2/sqrt(1 + gamma^2/3)``,
  ``I2(t) = int dk k^3 S'(k(t)) (S(k)^2 - S(k))/S(k)^2 Phi^2_{k(t)}(t)``, ``P0 = 1 + 4 phi chi``.

Integrals: midpoint sum over the wavenumber grid, trapezoid over the stored time points of the
time-doubling solve (docs/physics.md §5 "Stress integral"); ``S'(k(t))`` analytic at every t.
"""

from __future__ import annotations

import numpy as np

try:  # numba is optional: without it the interpolation loop below runs as plain Python (the same values)
    from numba import njit
except ImportError:  # pragma: no cover - exercised only without numba
    njit = None

from ..hard_spheres import chi as contact_value
from ..kinetic.sheared_enskog import coefficients
from ..mct import statics
from .correlators import ShearedSolve
from .kernel import advection_factor
from . import stress_angles
from .switches import Switches

__all__ = ["enskog_viscosity", "tau_enskog", "bare_pressure", "kernel_integrals", "kernel_integrands", "KERNEL_TERMS",
           "PRESSURE_TRACE_FACTOR"]


def enskog_viscosity(phi):
    """``eta*_E = tau^{k,(1)} + tau^{c,(1)}`` of the sheared Enskog expansion (docs/physics.md §4.4; CS chi). Dimensionless.

    Taken from :func:`granflow.kinetic.sheared_enskog.coefficients`, the one place the formula lives
    (``1 + (16/5) phi chi + (64/25)(1 + 12/pi)(phi chi)^2``, tested there against Chapman-Cowling).
    """
    return coefficients(np.asarray(phi, dtype=float)).tau1


def tau_enskog(phi, pe):
    """Enskog stress ``tau-bar^E = (5/4) Pe eta*_E(phi)`` (docs/physics.md item 15). Dimensionless."""
    return 1.25 * np.asarray(pe, dtype=float) * enskog_viscosity(phi)


def bare_pressure(phi, chi: str = "clisby_mccoy"):
    """``P0^GITT/(nT) = 1 + 4 phi chi`` (docs/physics.md item 16). Dimensionless."""
    return 1.0 + 4.0 * np.asarray(phi, dtype=float) * contact_value(phi, chi)


def _squared_at_advected(q, dq, phi_t, factor, advected: bool, square_first: bool = True):
    """``Phi^2_{k(t)}(t)`` on the midpoint grid from ``phi_t = Phi`` on it: ``Phi^2`` linear between midpoints,
    the cell rule at the end (docs/numerics.md §4.1); ``square_first=False``: the square of Phi interpolated
    (the rule before, kept for ``benchmarks/resolution_scan.py dilute-grid``).

    The square is interpolated, not Phi: in the gas the sound modes dephase along the grid,
    ``Phi_k(t) ~ exp(-nu t/2) cos(c k t)``, and two neighbours differ by ``c dq t`` in phase (over a radian
    at t > 2.5 on the standard grid, while the modes live to t ~ 2/nu ~ 20 at phi = 0.01).  The
    interpolated Phi then loses amplitude between the nodes and its square falls below the mean
    ``exp(-nu t)/2`` of the continuum; the interpolated square keeps that mean.  Where Phi is smooth in k
    both are the same to O(dq^2).  What each interpolation gives on the gas points against Delta q = 0.05
    (``benchmarks/resolution_scan.py dilute-grid``): docs/numerics.md §4.1, "The wavenumber grid in the dilute gas".

    The midpoint grid ``q_i = (i + 1/2) dq`` covers ``[0, M dq]``: the last point stands for the last
    cell, so ``Phi^2`` keeps its value at ``q_max`` up to the cutoff ``M dq`` and is zero only once
    ``k(t)`` leaves the grid (docs/physics.md §5).  A plain ``np.interp`` with
    ``right=0`` would drop the last point as soon as ``a(t) > 1``, at any strain however small, and
    bias tau-bar^K by ~1 % in the gas.
    """
    if not advected:
        return phi_t * phi_t
    values = np.ascontiguousarray(phi_t * phi_t if square_first else phi_t, dtype=float)
    out = np.empty_like(values)
    _interpolate_advected(np.ascontiguousarray(q, dtype=float), values, np.ascontiguousarray(factor, dtype=float),
                          float(q[-1] + 0.5 * dq), out)
    return out if square_first else out * out


def _interpolate_advected(q, values, factor, cutoff, out):
    """``out[i, j] = values[i]`` linearly interpolated at ``q_j factor_i`` (0 beyond ``cutoff``): the arithmetic of
    :func:`numpy.interp` (slope times offset plus the left value; the node value on a node or at the last
    node; the last value beyond it), walking the sorted ``q_j factor_i`` instead of a binary search per point.
    Compiled by numba when it is installed."""
    m = q.shape[0]
    for i in range(values.shape[0]):
        f = factor[i]
        j = 0
        for k in range(m):
            x = q[k] * f
            if not x <= cutoff:
                out[i, k] = 0.0
                continue
            while j < m - 1 and q[j + 1] <= x:
                j += 1
            if j == m - 1 or q[j] == x:
                out[i, k] = values[i, j]
            elif x < q[0]:
                out[i, k] = values[i, 0]
            else:
                slope = (values[i, j + 1] - values[i, j]) / (q[j + 1] - q[j])
                out[i, k] = slope * (x - q[j]) + values[i, j]


if njit is not None:
    _interpolate_advected = njit(cache=True, nogil=True)(_interpolate_advected)


#: the kernel terms of :func:`kernel_integrands` / :func:`kernel_integrals`.
KERNEL_TERMS = ("tau_kernel", "pressure_kernel_1", "pressure_kernel_2")

#: angular factor of the first pressure term per ``pressure_trace`` switch: ``P1 = (1+eps)/2 c/(pi^2 n) ...``
#: with c = 1/36 (``<k_x k_y(-t) k^2>/3 = gamma k^4/9``, as printed) or 1/90 (``<k_x k_y |k(-t)|^2>/3 =
#: 2 gamma k^4/45``); derivation in docs/liquid_gas.md §2.
PRESSURE_TRACE_FACTOR = {"shear_vertex": 1.0 / 36.0, "stress_vertex": 1.0 / 90.0}


def kernel_integrands(run: ShearedSolve, eps: float, switches: Switches | None = None) -> dict[str, np.ndarray]:
    """Time-resolved integrands of ``tau-bar^K`` and of the two kernel pressure terms of one sheared solve.

    ``kernel_integrals`` is the trapezoid rule over ``t`` of each of them; their cumulative integrals
    give the strain by which a term has built up (:func:`granflow.studies.mechanism`).  Switches used:
    ``gamma_c_stress`` (``k(t)`` and the ``1/sqrt(1 + (gamma/gamma_c)^2)`` factor), ``stress_vertex``
    (``S'(k(t))`` or ``S'(k)``), ``stress_correlator``, ``pressure_trace`` and ``pressure_sign``.

    Returns
    -------
    dict
        ``t`` (sigma sqrt(m/T)), ``strain`` (``gammadot t``) and, per :data:`KERNEL_TERMS`, the integrand
        in units of ``nT`` per unit time, shape (T,).
    """
    switches = switches or Switches()
    if switches.stress_angles == "exact":
        return _exact_angle_integrands(run, eps, switches)
    kern, sol = run.kernel, run.solution
    q, dq, phi, n = kern.q, kern.grid.dq, kern.phi, kern.n
    t = sol.t
    factor = advection_factor(run.gammadot, t, switches.gamma_c_stress)      # (T,)
    strain = run.gammadot * t
    s = kern.s
    ds = statics.structure_factor_derivative(q, phi)
    if switches.stress_vertex == "advected":
        ds_t = statics.structure_factor_derivative(q[None, :] * factor[:, None], phi)   # S'(k(t)), (T, M)
    else:
        ds_t = np.broadcast_to(ds, (t.size, q.size))                                # S'(k): quiescent vertex
    phi2 = _squared_at_advected(q, dq, sol.phi, factor, switches.stress_correlator == "advected")
    i1 = dq * np.sum((q**4 * ds / s**2)[None, :] * ds_t * phi2, axis=1)
    i2 = dq * np.sum((q**3 * (s * s - s) / s**2)[None, :] * ds_t * phi2, axis=1)
    g = 1.0 / factor
    pre = (1.0 + eps) * run.gammadot / (np.pi**2 * n)
    p1 = 0.5 * PRESSURE_TRACE_FACTOR[switches.pressure_trace]
    return {
        "t": t, "strain": strain,
        "tau_kernel": pre / 120.0 * i1 * g,
        "pressure_kernel_1": pre * p1 * strain * i1 * g,
        "pressure_kernel_2": switches.pressure_sign * pre / 24.0 * strain * i2 * g,
    }


def _exact_angle_integrands(run: ShearedSolve, eps: float, switches: Switches,
                            angle_nodes: int | None = None) -> dict[str, np.ndarray]:
    """Integrands of :func:`kernel_integrands` with the exact angular integral (switch ``stress_angles``).

    With unit ``k = (x, y, z)``, ``a = |k(-t)|/k = sqrt(1 + 2 gamma x y + gamma^2 x^2)`` and
    ``F = S'(k a) Phi^2_{k a}(t) / a`` (Phi^2 interpolated on the grid at k a as in :func:`_squared_at_advected`):
    ``tau-bar^K`` takes ``15 <x^2 y (y + gamma x) F>`` and both pressure terms ``3 <x (y + gamma x) F>`` in
    place of the isotropic ``F(sqrt(1 + gamma^2/3))`` (for which these averages are exactly 1 and gamma);
    quadrature and compiled loop in :mod:`.stress_angles` (``angle_nodes`` per panel, default
    :data:`.stress_angles.DEFAULT_NODES` read at the call).
    """
    kern, sol = run.kernel, run.solution
    strain = run.gammadot * sol.t
    sums = stress_angles.angular_sums(kern.q, kern.grid.dq, kern.phi, kern.s, sol.phi * sol.phi, strain,
                                      angle_nodes or stress_angles.DEFAULT_NODES)
    pre = (1.0 + eps) * run.gammadot / (np.pi**2 * kern.n)
    # the strain weight of the pressure terms is inside <x (y + gamma x) F>: no extra factor gamma here
    return {"t": sol.t, "strain": strain, "tau_kernel": pre / 120.0 * sums[:, 0],
            "pressure_kernel_1": pre / 72.0 * sums[:, 1],
            "pressure_kernel_2": switches.pressure_sign * pre / 24.0 * sums[:, 2]}


def kernel_integrals(run: ShearedSolve, eps: float, switches: Switches | None = None) -> dict[str, float]:
    """``tau-bar^K`` and the two kernel pressure terms of one sheared solve.

    Returns
    -------
    dict
        ``tau_kernel``, ``pressure_kernel_1`` (the 1/(36 pi^2) trace term, or 1/(90 pi^2) with
        ``pressure_trace="stress_vertex"``) and ``pressure_kernel_2`` (the 1/(12 pi^2) term, with the sign
        switch applied), all reduced by nT: the trapezoid rule over the stored times of
        :func:`kernel_integrands`.
    """
    terms = kernel_integrands(run, eps, switches)
    return {name: float(np.trapezoid(terms[name], terms["t"])) for name in KERNEL_TERMS}
