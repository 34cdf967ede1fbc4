"""The two-time memory kernel of the paper's eqmMCT, as printed, and its time-doubling scheme.

Equation (paper eqMCT with eqmMCT; docs/physics.md §4.1-4.3, factor 1/2 of item 7 restored)::

    Phi_q'' + nu Phi_q' + Omega^2 [Phi_q + int_0^t dtau m_q(t, tau) Phi_q'(tau)] = 0,

    m_q(t, tau) = A_{q(t)} S(q(t)) / (2 n q^2) int d^3k/(2 pi)^3 S(k(tau)) S(p(tau))
                  [q^.k nc(k(t)) + q^.p nc(p(t))] [q^.k nc(k(tau)) + q^.p nc(p(tau))]
                  Phi_{k(tau)}(t - tau) Phi_{p(tau)}(t - tau),

with the isotropic advection ``k(t) = k a(t)``, ``a(t) = sqrt(1 + (gammadot t)^2/3)``, the same for
every wavenumber; ``nu, Omega^2`` are taken at q or at q(t) by the ``coefficients`` switch (the
paper prints q(t)).  The first argument t is the absolute time of the equation (it sets the
prefactor ``A_{q(t)} S(q(t))`` and the first vertex), the second tau the time at which the pair
was created (the second vertex and the statics of the pair); the correlators run over the lag
``t - tau`` at the wavenumbers advected to tau.  In bipolar coordinates on the midpoint grid
(docs/physics.md §4.2; ``a_ = q^2 + k^2 - p^2``, ``b_ = q^2 - k^2 + p^2``)::

    m_i(t, tau) = pre_i(t) sum_{(j,l) in D(i)} dq^2 k_j p_l S(k_j a_tau) S(p_l a_tau)
                  [a_ c(k_j a_t) + b_ c(p_l a_t)] [a_ c(k_j a_tau) + b_ c(p_l a_tau)]
                  Phi_{k_j a_tau}(t - tau) Phi_{p_l a_tau}(t - tau),
    pre_i(t) = A(S(q_i a_t)) n S(q_i a_t) / (32 pi^2 q_i^5).

The projections ``q^.k = (q^2 + k^2 - p^2)/(2q)`` stay those of the unadvected triangle (isotropic
approximation, as in the one-time kernel of :mod:`.kernel`).  Writing ``u = k^2 - p^2`` the product of
the two vertices is ``q^4 (c^t_j + c^t_l)(c^tau_j + c^tau_l) + 2 q^2 u (c^t_j c^tau_j - c^t_l c^tau_l)
+ u^2 (c^t_j - c^t_l)(c^tau_j - c^tau_l)``, three i-independent matrices times powers of q_i, so one
evaluation costs O(M^2) by the Bengtzelius triangle-sum recursion (as :mod:`granflow.mct.kernels`).
``Phi`` at ``k a`` is the linear interpolation between midpoints, the last value up to the cutoff
``M dq`` and zero beyond it (the cell rule of the stress integrals, :mod:`.stress`); ``c(k a)``
follows the ``c_advected`` switch; ``S(k a)`` is the analytic PY S.

Limits (tested): tau = 0 gives the one-time ISHSM kernel of :mod:`.kernel` (with the prefactor at
q(t)); gammadot = 0 gives the quiescent kernel ``m(t - tau)`` of docs/physics.md §4.1.

Scheme (a generalisation of the Fuchs et al. 1991 memory sums, docs/physics.md §6; docs/two_time_kernel.md)
-----------------------------------------------------------------------------------------------------------
At the new point t_i of a block (step h) the integral ``I_i = int_0^{t_i} g(tau) Phi'(tau) dtau`` with
``g(tau) = m(t_i, tau)`` is split at ``t_ib``, ``ib = floor(i/2)``, as in the convolution scheme:

* ``[0, t_ib]`` (large lags), by parts with the exactly transferred cell moments ``dPhi_k`` of Phi:
  ``g(t_ib) Phi_ib - g(0) Phi_0 + sum_{k=1}^{ib} [g(t_(k-1)) - g(t_k)] dPhi_k``.  The node values
  ``g(t_k) = m(t_i, t_k)`` need Phi at the lags ``t_i - t_k = t_(i-k)``: points of the current block,
  so no interpolation in time is needed;
* ``[t_ib, t_i]`` (small lags s = t_i - tau): ``sum_{k=1}^{i-ib} (Phi_(i-k+1) - Phi_(i-k)) dM^(i)_k`` with
  ``dM^(i)_k`` the mean of ``m(t_i, t_i - s)`` over the lag cell k.  The lag cell of a late block holds
  the whole fast short-time decay of Phi, which the stored moments alone carry.  Let ``m0[Phi]`` be the
  kernel without advection (a fixed bilinear form) with exactly transferred moments ``dm0_k``.  With the
  absolute times frozen at the cell centre ``tau_k = t_i - (k - 1/2) h`` (kernel ``m_W``) and the
  covariance closure ``<Phi Phi>_k = dPhi_k dPhi_k + rho_k delta_k delta_k`` (``delta_k`` the node
  difference across the cell),

      dM^(i)_k = dm0_k + (m_W - m0)[dPhi_k] + rho_k (m_W - m0)[delta_k],
      rho_k = clip((dm0_k - m0[dPhi_k]) / m0[delta_k], 0, 1/4)   (per q; 0 where m0[delta_k] ~ 0).

  For a cell whose moments are trapezoids (first block), rho = 1/4 exactly and dM^(i)_k is the
  trapezoid of m_W; without advection ``m_W = m0`` and dM^(i)_k = dm0_k.

Only ``g(0) = m(t_i, 0)`` depends on the unknown Phi_i (lag t_i): the implicit equation is that of
the convolution scheme with ``m_i -> m(t_i, 0)``, ``dM_1 -> dM^(i)_1``, solved by the same iteration.
(A node ``m(t_i, t_j)`` with t_j close to t_i needs Phi at the small lag t_i - t_j, already known.)

Reduction: with gammadot = 0 every ``m(t_i, t_k)`` is ``m0[Phi_(i-k)]``, the moments are ``dm0``, and
the scheme *is* the convolution scheme (same arithmetic up to rounding); tested to 1e-8.

Cost: ``ib + 1`` node kernels and ``2 (i - ib)`` cell kernels per point, about ``3N/4`` to ``3N/2``
O(M^2) evaluations per solved point (one-time: 1-3); measured in benchmarks/gitt_two_time.py.

Literature (what could be checked: abstracts only).  Brader, Voigtmann, Cates & Fuchs, PRL 98,
058301 (2007): under time-dependent shear the transient density correlator obeys an equation with a
three-time memory function; Brader, Cates & Fuchs,
arXiv:1205.1890 (PRE 2012): the detailed derivation for homogeneous flows; Kranz, Frahsa, Zippelius,
Fuchs & Sperl, arXiv:1710.04475 ("Integration through transients for inelastic hard sphere fluids"):
the granular ITT that the paper's eqmMCT cites.  Not verified: the equations of these papers (no full
text was reachable), in particular whether their kernel carries S(k(tau)), Phi_{k(tau)}(t - tau) and
A_{q(t)} S(q(t)) as the paper prints them, and the one-time reduction of Fuchs & Cates, J. Rheol. 53,
957 (2009), which the default kernel follows; the placement of the advected arguments here is the
paper's eqmMCT as printed.
"""

from __future__ import annotations

import numpy as np

from ..mct import statics
from ..mct.kernels import granular_vertex_factor
from .kernel import ShearedGranularKernel, advection_factor

try:  # numba is optional: the plain-Python functions compute the same sums
    from numba import njit
except ImportError:  # pragma: no cover
    njit = None

__all__ = ["TwoTimeKernel", "TwoTimeHistory", "naive_two_time"]

#: closure coefficient bounds: 0 (no sub-cell variance) .. 1/4 (a step in the middle of the cell; trapezoid)
RHO_MAX = 0.25


def _pair_kernel(x, ct, ctau, stau, ks, q2, pre):
    """``m_i = pre_i sum_{D(i)} L_j L_l [q_i^4 T1 + q_i^2 T2 + T3]`` with ``L_j = dq k_j S^tau_j x_j`` (O(M^2)).

    ``T1 = (ct_j + ct_l)(ctau_j + ctau_l)``, ``T2 = 2u (ct_j ctau_j - ct_l ctau_l)``,
    ``T3 = u^2 (ct_j - ct_l)(ctau_j - ctau_l)``, ``u = q_j^2 - q_l^2``; Bengtzelius recursion
    ``T(0) = trace``, ``T(i) = T(i-1) + sum_{|j-l| = i} - sum_{j+l = i-1}`` (0-based midpoint grid).
    """
    m = x.shape[0]
    lv = np.empty(m)
    for j in range(m):
        lv[j] = ks[j] * stau[j] * x[j]
    out = np.empty(m)
    s1 = 0.0
    for j in range(m):
        s1 += 4.0 * lv[j] * lv[j] * ct[j] * ctau[j]
    s2 = 0.0
    s3 = 0.0
    out[0] = pre[0] * q2[0] * q2[0] * s1
    for i in range(1, m):
        for j in range(m - i):
            l = j + i
            w = 2.0 * lv[j] * lv[l]
            u = q2[j] - q2[l]
            s1 += w * (ct[j] + ct[l]) * (ctau[j] + ctau[l])
            s2 += w * 2.0 * u * (ct[j] * ctau[j] - ct[l] * ctau[l])
            s3 += w * u * u * (ct[j] - ct[l]) * (ctau[j] - ctau[l])
        for j in range(i):
            l = i - 1 - j
            w = lv[j] * lv[l]
            u = q2[j] - q2[l]
            s1 -= w * (ct[j] + ct[l]) * (ctau[j] + ctau[l])
            s2 -= w * 2.0 * u * (ct[j] * ctau[j] - ct[l] * ctau[l])
            s3 -= w * u * u * (ct[j] - ct[l]) * (ctau[j] - ctau[l])
        out[i] = pre[i] * (q2[i] * q2[i] * s1 + q2[i] * s2 + s3)
    return out


def _advected(x, idx, frac):
    """``x`` at advected wavenumbers: linear interpolation (``idx``, ``frac``).

    The last value for ``idx >= M - 1``, 0 where ``idx < 0`` (beyond the cutoff).
    """
    m = x.shape[0]
    out = np.empty(m)
    for j in range(m):
        k = idx[j]
        if k < 0:
            out[j] = 0.0
        elif k >= m - 1:
            out[j] = x[m - 1]
        else:
            out[j] = x[k] * (1.0 - frac[j]) + x[k + 1] * frac[j]
    return out


def _history_sums(i, phi, dphi, dm, delta, k0dphi, k0delta, ctab, stab, pretab, idx, frac, ks, q2):
    """``(R_i, dM^(i)_1)``: the memory integral at t_i without its terms in Phi_i and m(t_i, 0) (module doc).

    Tables are on the half-step grid ``tau = n h/2`` (row n): ``c(q a)``, ``S(q a)``, ``pre(q a)`` and the
    interpolation of Phi at ``q a``.
    """
    ib = i // 2
    nj = i - ib
    m = phi.shape[1]
    ct = ctab[2 * i]
    pre = pretab[2 * i]
    # part 1: node values g_k = m(t_i, t_k), k = 1..ib (lag t_(i-k))
    g = np.zeros((ib + 1, m))
    for k in range(1, ib + 1):
        g[k] = _pair_kernel(_advected(phi[i - k], idx[2 * k], frac[2 * k]), ct, ctab[2 * k], stab[2 * k], ks, q2, pre)
    # part 2: cell means dM_k over the lag cells k = 1..i-ib, absolute times frozen at the cell centre
    dmk = np.empty((nj + 1, m))
    for k in range(1, nj + 1):
        n = 2 * i - 2 * k + 1
        kd = _pair_kernel(_advected(dphi[k], idx[n], frac[n]), ct, ctab[n], stab[n], ks, q2, pre)
        ke = _pair_kernel(_advected(delta[k], idx[n], frac[n]), ct, ctab[n], stab[n], ks, q2, pre)
        for q in range(m):
            rho = 0.0
            den = k0delta[k, q]
            if abs(den) > 1e-14 * (abs(dm[k, q]) + 1e-300):
                rho = (dm[k, q] - k0dphi[k, q]) / den
                rho = min(max(rho, 0.0), RHO_MAX)
            dmk[k, q] = dm[k, q] + (kd[q] - k0dphi[k, q]) + rho * (ke[q] - k0delta[k, q])
    r = np.empty(m)
    for q in range(m):
        s = g[ib, q] * phi[ib, q] - g[1, q] * dphi[1, q] - dmk[1, q] * phi[i - 1, q]
        for k in range(2, ib + 1):
            s += (g[k - 1, q] - g[k, q]) * dphi[k, q]
        for k in range(2, nj + 1):
            s += (phi[i - k + 1, q] - phi[i - k, q]) * dmk[k, q]
        r[q] = s
    return r, dmk[1].copy()


if njit is not None:
    _pair_kernel = njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})(_pair_kernel)
    _advected = njit(cache=True, nogil=True)(_advected)
    _history_sums = njit(cache=True, nogil=True)(_history_sums)


class TwoTimeKernel(ShearedGranularKernel):
    """``m_q(t, tau)`` of eqmMCT as printed (module docstring), O(M^2) per evaluation. Dimensionless.

    A :class:`~granflow.gitt.kernel.ShearedGranularKernel` (its ``c(k(t))`` and grid) with the two-time
    evaluation :meth:`two_time`; calling it as a one-time kernel gives the ISHSM kernel.

    Parameters
    ----------
    phi, eps : float
    gammadot : float
        Shear rate, units ``sqrt(T/m)/sigma``.
    grid : str, Grid or (M, dq)
    c_advected : {"exact", "interpolated"}
        ``c(k a)`` from the analytic PY form, or by linear interpolation on the grid, 0 beyond it.
    """

    def __init__(self, phi: float, eps: float, gammadot: float, grid="standard", c_advected: str = "exact"):
        super().__init__(phi, eps, gammadot, grid, c_advected)
        self._kq = np.ascontiguousarray(self.grid.dq * self.q)
        self._q2c = np.ascontiguousarray(self.q ** 2)

    def tables(self, tau) -> dict[str, np.ndarray]:
        """Advected statics at times ``tau`` (rows): ``c``, ``s``, ``pre`` and the interpolation ``idx``, ``frac``."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        qa = self.q[None, :] * advection_factor(self.gammadot, tau)[:, None]
        s = statics.structure_factor(qa, self.phi)
        c = np.array([self.outer_weight(float(x)) for x in tau])
        pre = granular_vertex_factor(s, self.eps) * self.n * s / (32 * np.pi ** 2 * self.q ** 5)
        pos = (qa - self.q[0]) / self.grid.dq
        idx = np.floor(pos + 1e-9).astype(np.int64)
        frac = np.clip(pos - idx, 0.0, 1.0)
        idx[qa > self.q[-1] + 0.5 * self.grid.dq] = -1   # the cell rule of the stress integrals
        return {name: np.ascontiguousarray(v) for name, v in
                dict(c=c, s=s, pre=pre, idx=idx, frac=frac).items()}

    def pair(self, x, ct, ctau, stau, pre) -> np.ndarray:
        """The bilinear sum of :func:`_pair_kernel` for a correlator ``x`` already at the advected wavenumbers."""
        f = np.ascontiguousarray
        return _pair_kernel(f(x, dtype=float), f(ct), f(ctau), f(stau), self._kq, self._q2c, f(pre))

    def two_time(self, phi_lag: np.ndarray, t: float, tau: float) -> np.ndarray:
        """``m_q(t, tau)`` for the correlator at the lag, ``phi_lag = Phi_q(t - tau)`` on the grid."""
        tab = self.tables([t, tau])
        x = _advected(np.ascontiguousarray(phi_lag, dtype=float), tab["idx"][1], tab["frac"][1])
        return self.pair(x, tab["c"][0], tab["c"][1], tab["s"][1], tab["pre"][0])

    def reference(self, phi: np.ndarray, t: float = 0.0) -> np.ndarray:
        """``m0[Phi]``: the kernel without advection (the quiescent kernel, docs/physics.md §4.1)."""
        return self.pair(phi, self.c, self.c, self.s, self.prefactor)


def naive_two_time(kernel: TwoTimeKernel, phi_lag: np.ndarray, t: float, tau: float) -> np.ndarray:
    """Reference O(M^3) triple sum of ``m_q(t, tau)`` straight from the bipolar form of the module docstring."""
    q, dq, m = kernel.q, kernel.grid.dq, kernel.q.size
    at, atau = (float(advection_factor(kernel.gammadot, x)) for x in (t, tau))
    i, j, l = np.meshgrid(np.arange(m), np.arange(m), np.arange(m), indexing="ij")
    inside = (l >= np.abs(i - j)) & (l <= i + j)
    if kernel.c_advected == "exact":
        c_t, c_tau = (statics.direct_correlation(q * a, kernel.phi) for a in (at, atau))
    else:
        c_t, c_tau = (np.interp(q * a, q, kernel.c, right=0.0) for a in (at, atau))
    s_tau = statics.structure_factor(q * atau, kernel.phi)
    s_t = statics.structure_factor(q * at, kernel.phi)
    x = np.where(q * atau <= q[-1] + 0.5 * dq, np.interp(q * atau, q, phi_lag), 0.0)
    qi, kj, pl = q[i], q[j], q[l]
    a_, b_ = qi**2 + kj**2 - pl**2, qi**2 - kj**2 + pl**2
    v = (a_ * c_t[j] + b_ * c_t[l]) * (a_ * c_tau[j] + b_ * c_tau[l])
    w = dq**2 * kj * pl * s_tau[j] * s_tau[l] * v * inside * x[j] * x[l]
    pre = granular_vertex_factor(s_t, kernel.eps) * kernel.n * s_t / (32 * np.pi**2 * q**5)
    return pre * w.sum(axis=(1, 2))


class TwoTimeHistory:
    """The memory sums of the two-time kernel for :func:`granflow.mct.timedoubling.solve` (module docstring).

    Use with ``MemoryEquation(..., kernel=two.reference)``: the reference (unadvected) kernel gives the
    short-time start and the stored moments ``dm0``; this object adds the advection.
    """

    def __init__(self, kernel: TwoTimeKernel):
        self.kernel = kernel

    # --- per-block state ------------------------------------------------------------------------
    def _tables(self, h: float, n: int) -> None:
        self.tab = self.kernel.tables(0.5 * h * np.arange(2 * n))

    def _cell(self, block, k: int) -> None:
        """Cache of cell k: node difference ``delta_k`` and ``m0`` of ``dPhi_k`` and of ``delta_k``."""
        ref = self.kernel.reference
        self.delta[k] = block.phi[k - 1] - block.phi[k]
        self.k0dphi[k] = ref(block.dphi[k])
        self.k0delta[k] = ref(self.delta[k])

    def _implicit(self, i: int):
        """``x -> m(t_i, 0)[x]``: the kernel at lag t_i with tau = 0 (only this term holds Phi_i)."""
        kern, tab = self.kernel, self.tab
        ct, pre = tab["c"][2 * i], tab["pre"][2 * i]
        return lambda x: kern.pair(x, ct, kern.c, kern.s, pre)

    def start(self, block, h: float, n: int) -> None:
        size, m = block.phi.shape
        self.g0 = np.zeros((size, m))
        self.delta = np.zeros((size, m))
        self.k0dphi = np.zeros((size, m))
        self.k0delta = np.zeros((size, m))
        self._tables(h, size)
        for i in range(n):
            self.g0[i] = self._implicit(i)(block.phi[i])
            if i:
                self._cell(block, i)

    def prepare(self, block, i: int, t: float, c, w):
        tab = self.tab
        r, dm1 = _history_sums(i, block.phi, block.dphi, block.dm, self.delta, self.k0dphi, self.k0delta,
                               tab["c"], tab["s"], tab["pre"], tab["idx"], tab["frac"],
                               self.kernel._kq, self.kernel._q2c)
        phi = block.phi
        den = c[:, 0] + w + dm1
        cm = phi[0] - block.dphi[1]
        rhs = -(c[:, 1] * phi[i - 1] + c[:, 2] * phi[i - 2] + c[:, 3] * phi[i - 3]) - r
        g0 = self.g0
        x = (cm * (3 * g0[i - 1] - 3 * g0[i - 2] + g0[i - 3]) + rhs) / den
        return rhs, den, cm, x, self._implicit(i)

    def accept(self, block, i: int) -> None:
        self.g0[i] = block.m[i]
        block.m[i] = self.kernel.reference(block.phi[i])
        block.set_moments(i)
        self._cell(block, i)

    def decimate(self, block, h: float) -> None:
        half = block.phi.shape[0] // 2
        self.g0[:half] = self.g0[0:2 * half:2]
        self._tables(h, block.phi.shape[0])
        for k in range(1, half):
            self._cell(block, k)
