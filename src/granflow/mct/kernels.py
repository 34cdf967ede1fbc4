"""Memory kernels ``m(phi, t)`` for :func:`granflow.mct.timedoubling.solve`.

* :class:`GranularMCTKernel` -- the quiescent granular MCT kernel of Kranz, Sperl & Zippelius
  (docs/physics.md §4.1 with the factor 1/2 restored, item 7), on the bipolar midpoint grid of §4.2,
  evaluated in O(M^2) per call by the Bengtzelius recursion over triangle sums;
* :func:`naive_kernel` -- the same kernel as a direct O(M^3) triple sum (reference for tests);
* schematic kernels F1, F2, F12 and an exponentially decaying kernel (docs/numerics.md §2.3).

Every kernel is a callable ``kernel(phi, t) -> m`` (1-d arrays of length M).

Shear-ready form
----------------
Writing ``a = q^2 + k^2 - p^2``, ``b = q^2 - k^2 + p^2`` and ``u = k^2 - p^2`` (so ``a = q^2 + u``,
``b = q^2 - u``), the k <-> p symmetry of the integrand gives (docs/physics.md §4.3)::

    m_i = 2 pre_i sum_{(j,l) in D(i)} w_j Phi_j X_ijl Phi_l,
    X_ijl = dq^2 k_j p_l S_j S_l a (a c_j + b c_l)
          = dq^2 k_j p_l S_j S_l [q_i^4 (c_j + c_l) + 2 q_i^2 u c_j + u^2 (c_j - c_l)],

with ``w_j = c_j`` for the quiescent kernel and ``pre_i = A_i n S_i / (32 pi^2 q_i^5)``.  X is a sum of
three terms, each a power of ``q_i`` times a matrix ``Y^(n)_jl`` that does not depend on ``i``, and the
domain ``D(i) = {|j - l| <= i, j + l >= i}`` (0-based midpoint indices, docs/physics.md §4.2) grows by two
diagonals and loses one anti-diagonal per step in ``i``.  So all M outputs cost O(M^2) (Bengtzelius,
Cichocki, Goetze 1984).  The sheared (GITT) kernel (:mod:`granflow.gitt.kernel`) replaces ``w_j`` by the advected
``c(k_j(t))`` through :meth:`GranularMCTKernel.outer_weight` -- no solver change.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from . import statics

try:  # numba is optional: the numpy path below computes the same sums (both are tested)
    from numba import njit
except ImportError:  # pragma: no cover - exercised only without numba
    njit = None

__all__ = [
    "granular_vertex_factor", "GranularMCTKernel", "naive_kernel", "triangle_sums",
    "F1Kernel", "F2Kernel", "F12Kernel", "ExponentialKernel",
]


def granular_vertex_factor(s: np.ndarray, eps: float) -> np.ndarray:
    """Granular vertex factor ``A_q(eps) = 1 / (1 + (1-eps)/(1+eps) S_q)`` (docs/physics.md §4.1, KSZ 2010). Dimensionless."""
    return 1.0 / (1.0 + (1.0 - eps) / (1.0 + eps) * np.asarray(s))


class _TriangleIndex:
    """Flat index maps for the diagonal (j - l) and anti-diagonal (j + l) sums of M x M matrices."""

    def __init__(self, m: int, stack: int):
        j, l = np.meshgrid(np.arange(m), np.arange(m), indexing="ij")
        offset = np.arange(stack)[:, None, None]
        self.m, self.stack = m, stack
        self.diag = ((j - l + m - 1)[None] + offset * (2 * m - 1)).ravel()
        self.anti = ((j + l)[None] + offset * (2 * m - 1)).ravel()

    def sums(self, z: np.ndarray) -> np.ndarray:
        """``T_n(i) = sum over D(i) of z[n]`` for all i, from the (anti-)diagonal sums; shape (stack, M)."""
        m, size = self.m, self.stack * (2 * self.m - 1)
        flat = z.ravel()
        d = np.bincount(self.diag, flat, size).reshape(self.stack, 2 * m - 1)
        e = np.bincount(self.anti, flat, size).reshape(self.stack, 2 * m - 1)
        gain = d[:, m - 1:].copy()                 # |j - l| = i: both off-diagonals
        gain[:, 1:] += d[:, m - 2::-1]
        loss = np.zeros((self.stack, m))
        loss[:, 1:] = e[:, :m - 1]                 # j + l = i - 1 leaves the domain at step i
        return np.cumsum(gain - loss, axis=1)


def _granular_kernel(weight, phi, ks, c, q2, scale):
    """``m_i = sum_n scale[n, i] sum_{(j,l) in D(i)} Y^(n)_jl w_j Phi_j Phi_l`` in O(M^2) from vectors only (loop form).

    ``Y^(n)`` of the module docstring are rank-structured: with ``L_j = w_j Phi_j k_j S_j dq`` and
    ``R_l = Phi_l p_l S_l dq``, ``Y1 = (c_j + c_l)``, ``Y2 = u c_j``, ``Y3 = u^2 (c_j - c_l)`` times
    ``L_j R_l`` with ``u = k_j^2 - p_l^2``; a pair (j, l), (l, j) on the diagonal ``|j - l| = i`` shares
    ``u`` up to sign.  Bengtzelius recursion: ``T(0) = trace``,
    ``T(i) = T(i-1) + sum_{|j-l| = i} - sum_{j+l = i-1}``, the three sums carried together.
    No matrix is read, so one call streams only O(M) data.
    """
    m = phi.shape[0]
    left = np.empty(m)
    right = np.empty(m)
    for j in range(m):
        right[j] = phi[j] * ks[j]
        left[j] = weight[j] * right[j]
    out = np.empty(m)
    t1 = 0.0
    for j in range(m):
        t1 += 2.0 * c[j] * left[j] * right[j]
    t2 = 0.0
    t3 = 0.0
    out[0] = scale[0, 0] * t1
    for i in range(1, m):
        a1 = 0.0
        a2 = 0.0
        a3 = 0.0
        for j in range(m - i):
            l = j + i
            p = left[j] * right[l]
            r = left[l] * right[j]
            cj = c[j]
            cl = c[l]
            u = q2[j] - q2[l]
            a1 += (cj + cl) * (p + r)
            a2 += u * (cj * p - cl * r)
            a3 += u * u * ((cj - cl) * (p - r))
        for j in range(i):
            l = i - 1 - j
            p = left[j] * right[l]
            cj = c[j]
            cl = c[l]
            u = q2[j] - q2[l]
            a1 -= (cj + cl) * p
            a2 -= u * cj * p
            a3 -= u * u * (cj - cl) * p
        t1 += a1
        t2 += a2
        t3 += a3
        out[i] = scale[0, i] * t1 + scale[1, i] * t2 + scale[2, i] * t3
    return out


def _granular_nep(f, weight, ks, c, q2, scale, n, tol, below):
    """Up to n steps ``f <- m[f] / (1 + m[f])`` (glass.nonergodicity_parameter's plain iteration, compiled).

    Stops after the step whose change ``max |f_new - f|`` is NaN or ``<= tol``, or whose ``max f_new < below``.
    Returns ``(f, steps, change)``.
    """
    change = np.inf
    for it in range(1, n + 1):
        m = _granular_kernel(weight, f, ks, c, q2, scale)
        new = np.empty_like(f)
        change = 0.0
        top = -np.inf
        for q in range(f.shape[0]):
            new[q] = m[q] / (1.0 + m[q])
            d = abs(new[q] - f[q])
            if d > change or d != d:
                change = d
            top = max(top, new[q])
        f = new
        if change != change or change <= tol or top < below:
            return f, it, change
    return f, n, change


if njit is not None:
    _granular_kernel = njit(cache=True, fastmath={"reassoc", "contract"}, nogil=True)(_granular_kernel)
    _granular_nep = njit(cache=True, nogil=True)(_granular_nep)


def triangle_sums(z: np.ndarray) -> np.ndarray:
    """Sums of ``z[..., j, l]`` over ``D(i) = {|j-l| <= i, j+l >= i}`` for ``i = 0..M-1`` in O(M^2).

    Bengtzelius recursion (docs/numerics.md §2.1, rewritten for 0-based midpoint indices):
    ``T(0) = trace``, ``T(i) = T(i-1) + sum_{|j-l|=i} z - sum_{j+l=i-1} z``.
    """
    z = np.asarray(z, dtype=float)
    stack = z.reshape(-1, *z.shape[-2:])
    return _TriangleIndex(z.shape[-1], stack.shape[0]).sums(stack).reshape(*z.shape[:-2], z.shape[-1])


class GranularMCTKernel:
    """Quiescent granular MCT memory kernel (docs/physics.md §4.1-4.2), O(M^2) per call.

    ``m_q = A_q(eps) n S_q / (2 q^4) int d^3k/(2pi)^3 S_k S_p [q.k c_k + q.p c_p]^2 Phi_k Phi_p``,
    discretised on the midpoint grid (bipolar coordinates, weight dq^2, p > q_max dropped).
    Dimensionless (it multiplies ``Omega_q^2`` in the correlator equation).

    Parameters
    ----------
    phi : float
        Packing fraction (PY statics, sigma = 1).
    eps : float
        Restitution coefficient (1 = elastic; A_q = 1).
    grid : statics.Grid, str or (M, dq)
    """

    def __init__(self, phi: float, eps: float = 1.0, grid="standard"):
        self.grid = statics.grid_from_name(grid)
        self.phi, self.eps = float(phi), float(eps)
        q = self.grid.q
        m, dq = self.grid.m, self.grid.dq
        self.q = q
        self.s = statics.structure_factor(q, phi)
        self.c = statics.direct_correlation(q, phi)
        self.n = statics.number_density(phi)
        self.a_eps = granular_vertex_factor(self.s, eps)
        self.prefactor = self.a_eps * self.n * self.s / (32 * np.pi ** 2 * q ** 5)
        ks = dq * q * self.s                           # dq k_j S_j  (and p_l S_l)
        u = (q ** 2)[:, None] - (q ** 2)[None, :]      # k_j^2 - p_l^2
        base = ks[:, None] * ks[None, :]
        cj, cl = self.c[:, None], self.c[None, :]
        # X_ijl / (w_j) with w_j = c_j factored out of the 2 q^2 u c_j term's partner: see module doc.
        # Store Y^(n) so that X_ijl = q_i^4 Y1 + 2 q_i^2 Y2 + Y3 with the outer weight w_j kept apart.
        self._y = np.stack([base * (cj + cl), base * u * cj, base * u ** 2 * (cj - cl)])
        self._powers = np.stack([q ** 4, 2 * q ** 2, np.ones(m)])
        self._index = _TriangleIndex(m, 3)
        # the numba path needs only vectors: dq k S, the static c, q^2 and the powers with the prefactor
        self._ks = np.ascontiguousarray(ks)
        self._q2 = np.ascontiguousarray(q ** 2)
        self._scale = np.ascontiguousarray(2.0 * self.prefactor * self._powers)
        self.use_numba = njit is not None

    def outer_weight(self, t: float) -> np.ndarray:
        """The advected vertex factor ``w_j(t)``; ``c(k_j)`` for the quiescent kernel (docs/physics.md §4.3)."""
        return self.c

    def __call__(self, phi: np.ndarray, t: float = 0.0) -> np.ndarray:
        """``m_q[Phi]`` at time t (O(M^2))."""
        return self._evaluate(phi, self.outer_weight(t))

    def at_time(self, t: float) -> Callable[[np.ndarray], np.ndarray]:
        """``phi -> self(phi, t)`` with the outer weight evaluated once (for many calls at one t).

        The time-doubling solver calls the kernel 1-3 times per time point at the same t; for the
        sheared kernel ``outer_weight(t)`` costs more than the O(M^2) sum.  A subclass that overrides
        ``__call__`` itself gets the plain ``self(phi, t)``.
        """
        if type(self).__call__ is not GranularMCTKernel.__call__:
            return lambda phi: self(phi, t)
        weight = np.ascontiguousarray(self.outer_weight(t), dtype=float)
        return lambda phi: self._evaluate(phi, weight)

    def _nep_iterations(self, f: np.ndarray, n: int, tol: float, below: float):
        """Compiled plain NEP steps at t = 0 (see :func:`_granular_nep`); None without numba or with an overridden ``__call__``."""
        if not self.use_numba or type(self).__call__ is not GranularMCTKernel.__call__:
            return None
        weight = np.ascontiguousarray(self.outer_weight(0.0), dtype=float)
        f, steps, change = _granular_nep(np.ascontiguousarray(f, dtype=float), weight, self._ks, self.c, self._q2,
                                         self._scale, int(n), float(tol), float(below))
        return f, int(steps), float(change)

    def _evaluate(self, phi: np.ndarray, weight: np.ndarray) -> np.ndarray:
        phi = np.ascontiguousarray(phi, dtype=float)
        if self.use_numba:
            return _granular_kernel(np.ascontiguousarray(weight, dtype=float), phi, self._ks, self.c,
                                    self._q2, self._scale)
        z = self._y * ((weight * phi)[:, None] * phi[None, :])[None]
        return 2.0 * self.prefactor * np.einsum("ni,ni->i", self._powers, self._index.sums(z))

    def vertex(self) -> np.ndarray:
        """Dense symmetric vertex ``V_ijl`` with ``m_i = sum_jl V_ijl Phi_j Phi_l`` (O(M^3) memory).

        Built directly from the squared vertex of docs/physics.md §4.2, independent of the factorisation.
        """
        q, dq = self.q, self.grid.dq
        m = q.size
        i, j, l = np.meshgrid(np.arange(m), np.arange(m), np.arange(m), indexing="ij")
        inside = (l >= np.abs(i - j)) & (l <= i + j)
        qi, kj, pl = q[i], q[j], q[l]
        v = (qi ** 2 + kj ** 2 - pl ** 2) * self.c[j] + (qi ** 2 - kj ** 2 + pl ** 2) * self.c[l]
        w = dq ** 2 * kj * pl * self.s[j] * self.s[l] * v ** 2 * inside
        return self.prefactor[:, None, None] * w

    def jacobian(self, phi: np.ndarray, vertex: np.ndarray | None = None) -> np.ndarray:
        """``dm_i / dPhi_k = 2 sum_l V_ikl Phi_l`` (dense, O(M^3)); for stability-matrix work in glass.py."""
        v = self.vertex() if vertex is None else vertex
        return 2.0 * np.einsum("ikl,l->ik", v, phi)


def naive_kernel(kernel: GranularMCTKernel, phi: np.ndarray) -> np.ndarray:
    """Reference O(M^3) triple sum ``m_i = sum_jl V_ijl Phi_j Phi_l`` of the quiescent kernel."""
    return np.einsum("ijl,j,l->i", kernel.vertex(), phi, phi)


class F1Kernel:
    """Schematic F1 kernel ``m = v1 Phi`` (Leutheusser/Goetze; transition at v1 = 1, f = 1 - 1/v1)."""

    def __init__(self, v1: float):
        self.v1 = float(v1)

    def __call__(self, phi, t=0.0):
        return self.v1 * phi

    def jacobian(self, phi):
        return np.diag(np.full(np.size(phi), self.v1))


class F2Kernel:
    """Schematic F2 kernel ``m = v2 Phi^2`` (critical v2 = 4, f_c = 1/2, lambda = 1/2)."""

    def __init__(self, v2: float):
        self.v2 = float(v2)

    def __call__(self, phi, t=0.0):
        return self.v2 * phi * phi

    def jacobian(self, phi):
        return np.diag(2 * self.v2 * np.asarray(phi, dtype=float))


class F12Kernel:
    """Schematic F12 kernel ``m = v1 Phi + v2 Phi^2`` (critical line v1 = (2 lam - 1)/lam^2, v2 = 1/lam^2)."""

    def __init__(self, v1: float, v2: float):
        self.v1, self.v2 = float(v1), float(v2)

    def __call__(self, phi, t=0.0):
        return self.v1 * phi + self.v2 * phi * phi

    def jacobian(self, phi):
        return np.diag(self.v1 + 2 * self.v2 * np.asarray(phi, dtype=float))


class ExponentialKernel:
    """Kernel independent of Phi: ``m(t) = amplitude exp(-rate t)`` (exactly solvable by Laplace transform)."""

    def __init__(self, amplitude: float, rate: float = 1.0):
        self.amplitude, self.rate = float(amplitude), float(rate)

    def __call__(self, phi, t=0.0):
        return np.full(np.shape(phi), self.amplitude * np.exp(-self.rate * t))
