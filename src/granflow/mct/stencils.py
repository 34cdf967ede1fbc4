"""Difference stencils of ``A Phi'' + B Phi'`` at the new point of a time-doubling step (docs/numerics.md §1.5).

The solver (:mod:`.timedoubling`) writes the inertial and damping terms of its equation at ``t_i`` as

    A Phi''(t_i) + B Phi'(t_i)  ~  c_0 Phi_i + c_1 Phi_(i-1) + c_2 Phi_(i-2) + c_3 Phi_(i-3),

one row ``(c_0, c_1, c_2, c_3)`` per component, in units of ``A/h^2``.

* **Backward** (Fuchs et al. 1991, docs/physics.md §6 step 3): the second-order backward formulas
  ``Phi'' ~ (2, -5, 4, -1)/h^2`` and ``Phi' ~ (3, -4, 1, 0)/(2h)``, exact for polynomials of degree 3
  (``Phi''``) and 2 (``Phi'``).  On a free sound mode ``A Phi'' + B Phi' + W Phi = 0`` with frequency ``w``
  the scheme damps by about ``(w h)^3`` per radian: the mode dies long before its collisional damping
  ``nu = B/A`` has acted when ``w h`` is of order one.  That is what the time-doubling grid reaches in the
  dilute gas, where the cutoff modes oscillate ``Q = Omega/nu ~ 400`` times before they decay
  (docs/numerics.md §4.1).
* **Fitted** to the free sound: the row that is exact for ``1``, ``t`` and the two free solutions
  ``exp(lambda_pm t)``, ``A lambda^2 + B lambda + W = 0``, of an underdamped component
  (``4 A W > B^2``).  As ``h -> 0`` it tends to the backward row, as ``(w h)^2`` without damping and as
  ``nu h`` with it (the backward damping row is exact to degree 2 only; ``tests/mct/test_stencils.py``).  Then the discrete free
  mode is the exact one at every step size, and only the memory term (``O(phi)`` in the gas) is left to
  the grid.

The fitted row is used where it holds (:class:`Stencils`): for underdamped components, while the
sampled sound is below the Nyquist limit (``w h <= omega_h_max``; at ``w h = 2 pi`` the free mode is
indistinguishable from a constant on the grid and the row is singular) and while the free sound is alive
(``nu t < FREE_SOUND_LIFETIME``).  Later on the structural relaxation is slow, and there the backward
row is the more accurate: the fitted row's error is ``O(h^2 W Phi'')`` against ``O(h^2 A Phi'''')``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["backward_stencil", "fitted_stencil", "Stencils", "FREE_SOUND_LIFETIME"]

#: ``nu t`` beyond which the free sound of a component has decayed (amplitude ``exp(-nu t/2) = 2e-9``) and
#: the backward row is used again.
FREE_SOUND_LIFETIME = 40.0


def backward_stencil(a: np.ndarray, b: np.ndarray, h: float) -> np.ndarray:
    """Rows ``(c_0..c_3)`` of the backward formulas for ``A Phi'' + B Phi'`` at step ``h`` (Fuchs et al. 1991).

    Returns shape ``(M, 4)``, units of ``A/h^2``.
    """
    a = np.asarray(a, dtype=float)[:, None]
    b = np.asarray(b, dtype=float)[:, None]
    return a * np.array([2.0, -5.0, 4.0, -1.0]) / h ** 2 + b * np.array([3.0, -4.0, 1.0, 0.0]) / (2 * h)


def _phi2(z: np.ndarray) -> np.ndarray:
    """``phi_2(z) = (exp(z) - 1 - z)/z^2`` for complex ``z``, by its series where ``|z| < 1/2`` (no cancellation)."""
    z = np.asarray(z, dtype=complex)
    small = np.abs(z) < 0.5
    zs = np.where(small, z, 0.0)
    series = np.zeros_like(z)
    term = np.full_like(z, 0.5)
    for n in range(18):   # |z| < 1/2: the terms fall below 1e-17 of the sum
        series += term
        term = term * zs / (n + 3)
    zl = np.where(small, 1.0, z)
    return np.where(small, series, (np.exp(zl) - 1.0 - zl) / (zl * zl))


def fitted_stencil(a: np.ndarray, b: np.ndarray, w: np.ndarray, h: float) -> np.ndarray:
    """Rows ``(c_0..c_3)`` for ``A Phi'' + B Phi'`` exact on ``1, t, exp(lambda_pm t)`` (underdamped components).

    ``lambda_pm = -nu/2 +- i w_d``, ``nu = B/A``, ``w_d = sqrt(W/A - nu^2/4) > 0``.  The conditions on the
    points ``t_k = -k h`` are ``sum c_k = 0``, ``sum c_k t_k = B`` and, on the divided differences of
    ``f_lambda(t) = (exp(lambda t) - 1 - lambda t)/lambda^2 = t^2 phi_2(lambda t)`` (for which
    ``A f'' + B f' = A`` at t = 0), ``sum c_k Re f = A`` and ``sum c_k Im f / w_d = 0``; solved scaled by
    ``h^2/A`` so that the system is of order one at every ``w_d h``.

    Parameters
    ----------
    a, b, w : ndarray (M,)
        Coefficients with ``a > 0`` and ``4 a w > b^2``.
    h : float
        Step.

    Returns
    -------
    ndarray (M, 4), units of ``A/h^2``.
    """
    a, b, w = (np.asarray(x, dtype=float) for x in (a, b, w))
    nu = b / a
    wd = np.sqrt(w / a - 0.25 * nu * nu)
    lam = -0.5 * nu + 1j * wd
    k = np.arange(4.0)
    p2 = _phi2(-lam[:, None] * h * k[None, :])            # phi_2(lambda t_k)
    mat = np.empty((a.size, 4, 4))
    mat[:, 0] = 1.0
    mat[:, 1] = -k
    mat[:, 2] = k * k * p2.real
    mat[:, 3] = k * k * p2.imag / (wd * h)[:, None]
    rhs = np.zeros((a.size, 4))
    rhs[:, 1] = nu * h
    rhs[:, 2] = 1.0
    return np.linalg.solve(mat, rhs[..., None])[..., 0] * (a / h ** 2)[:, None]


class Stencils:
    """The stencil rows of one block (step ``h``) and, per time point, which component takes which.

    Parameters
    ----------
    a, b, w : ndarray (M,)
        Coefficients of the block (constant in time; a solve with time-dependent coefficients builds one
        per point).
    h : float
    omega_h_max : float or None
        Largest ``w_d h`` of the fitted row; None: the backward row everywhere.
    """

    def __init__(self, a, b, w, h: float, omega_h_max: float | None):
        a, b, w = (np.asarray(x, dtype=float) for x in (a, b, w))
        self.backward = backward_stencil(a, b, h)
        self.fitted = None
        if omega_h_max is None:
            return
        under = (a > 0) & (4 * a * w > b * b)
        a_safe = np.where(under, a, 1.0)
        wd = np.sqrt(np.where(under, w / a_safe - 0.25 * (b / a_safe) ** 2, 0.0))
        fit = under & (wd * h <= omega_h_max)
        if not fit.any():
            return
        self.fitted = self.backward.copy()
        self.fitted[fit] = fitted_stencil(a[fit], b[fit], w[fit], h)
        #: time up to which each component keeps its fitted row, its free-sound lifetime (the rows of the
        #: components not fitted are the backward ones)
        self.until = np.where(fit & (b > 0), FREE_SOUND_LIFETIME * a_safe / np.where(b > 0, b, 1.0), np.inf)
        self._all_alive_before, self._none_alive_from = float(self.until.min()), float(self.until.max())

    def at(self, t: float) -> np.ndarray:
        """The rows ``(M, 4)`` at time ``t`` (C-contiguous)."""
        if self.fitted is None:
            return self.backward
        if t < self._all_alive_before:      # every component still on its fitted row (no array work per point)
            return self.fitted
        if t >= self._none_alive_from:      # every component back on the backward row
            return self.backward
        alive = t < self.until              # between the two: some of each
        return np.ascontiguousarray(np.where(alive[:, None], self.fitted, self.backward))
