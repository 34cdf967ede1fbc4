"""Percus-Yevick statics of hard spheres on midpoint wavenumber grids (docs/physics.md §3).

Units: diameter ``sigma = 1``; wavenumbers in ``1/sigma``; ``c(q)`` in ``sigma^3``;
number density ``n = 6 phi / pi``.

The direct correlation function of the Percus-Yevick closure (Wertheim 1963, Thiele 1963) is,
inside the core, ``c(r) = a + b r + d r^3`` (``r < 1``, zero outside) with

    a = -(1 + 2 phi)^2 / (1 - phi)^4,   b = 6 phi (1 + phi/2)^2 / (1 - phi)^4,   d = phi a / 2,

and its Fourier transform ``c(q) = 4 pi int_0^1 r^2 c(r) sin(q r)/(q r) dr`` has the closed form
quoted in docs/physics.md §3 (coefficients A, B, D there are a, b, d here).  The closed form cancels
catastrophically as q -> 0; below :data:`SERIES_BELOW` the exact power series

    c(q) = 4 pi sum_n (-1)^n q^(2n) / (2n+1)! [a/(2n+3) + b/(2n+4) + d/(2n+6)]

is used instead (term-by-term transform of the polynomial c(r)).
"""

from __future__ import annotations

from functools import lru_cache
from math import factorial

import numpy as np

try:  # numba is optional: the numpy expressions compute the same statics (both are tested)
    from numba import njit
except ImportError:  # pragma: no cover - exercised only without numba
    njit = None

from ..grids import STANDARD_GRID, Grid, grid_from_name, midpoint_grid  # noqa: F401 (the wavenumber grids of the statics)

__all__ = [
    "number_density", "py_coefficients", "direct_correlation", "direct_correlation_derivative",
    "structure_factor", "structure_factor_derivative", "midpoint_grid", "Grid", "STANDARD_GRID",
    "grid_from_name", "SERIES_BELOW",
]

#: below this q the closed forms are replaced by their Taylor series (relative error < 1e-15 either way).
SERIES_BELOW = 0.3
_N_SERIES = 12


def number_density(phi: float) -> float:
    """Number density ``n = 6 phi / (pi sigma^3)`` (docs/physics.md §2), units ``sigma^-3``."""
    return 6.0 * phi / np.pi


def py_coefficients(phi: float) -> tuple[float, float, float]:
    """Coefficients ``(a, b, d)`` of the PY direct correlation ``c(r) = a + b r + d r^3`` for r < 1.

    docs/physics.md §3 (A, B, D); Wertheim, PRL 10, 321 (1963).  Dimensionless (sigma = 1).
    """
    denom = (1.0 - phi) ** 4
    a = -((1.0 + 2.0 * phi) ** 2) / denom
    b = 6.0 * phi * (1.0 + 0.5 * phi) ** 2 / denom
    d = -phi * (1.0 + 2.0 * phi) ** 2 / (2.0 * denom)
    return a, b, d


_SERIES_N = np.arange(_N_SERIES)
_SERIES_FACTORIALS = np.array([float(factorial(2 * k + 1)) for k in _SERIES_N])


@lru_cache(maxsize=256)
def _series_coefficients(phi: float) -> np.ndarray:
    """Taylor coefficients of ``c(q)`` in powers of ``q^2`` (exact transform of the polynomial c(r))."""
    a, b, d = py_coefficients(phi)
    n = _SERIES_N
    return 4.0 * np.pi * (-1.0) ** n / _SERIES_FACTORIALS * (a / (2 * n + 3) + b / (2 * n + 4) + d / (2 * n + 6))


@lru_cache(maxsize=256)
def _series_derivative_coefficients(phi: float) -> np.ndarray:
    """Coefficients of ``(dc/dq)/q`` in powers of ``q^2``: ``2 (n+1) c_(n+1)``."""
    return 2.0 * np.arange(1, _N_SERIES) * _series_coefficients(phi)[1:]


def _closed_form(q: np.ndarray, phi: float, derivative: bool = True):
    """Closed forms of c(q) and (if ``derivative``) dc/dq (docs/physics.md §3), valid away from q = 0."""
    a, b, d = py_coefficients(phi)
    cos, sin = np.cos(q), np.sin(q)
    q2 = q * q
    # c(q) = 4 pi g(q) / q^6
    g = (24 * d - 2 * b * q2
         - (24 * d - 2 * (b + 6 * d) * q2 + (a + b + d) * q2 * q2) * cos
         + q * (-24 * d + (a + 2 * b + 4 * d) * q2) * sin)
    if not derivative:
        return 4 * np.pi * g / q2 ** 3, None
    # dg/dq, differentiated term by term
    poly_cos = 24 * d - 2 * (b + 6 * d) * q2 + (a + b + d) * q2 * q2
    dpoly_cos = -4 * (b + 6 * d) * q + 4 * (a + b + d) * q2 * q
    poly_sin = -24 * d * q + (a + 2 * b + 4 * d) * q2 * q
    dpoly_sin = -24 * d + 3 * (a + 2 * b + 4 * d) * q2
    dg = (-4 * b * q - dpoly_cos * cos + poly_cos * sin + dpoly_sin * sin + poly_sin * cos)
    c = 4 * np.pi * g / q2 ** 3
    dc = 4 * np.pi * (dg / q2 ** 3 - 6 * g / (q2 ** 3 * q))
    return c, dc


def _series(q: np.ndarray, phi: float, derivative: bool = True):
    """Power series of c(q) and (if ``derivative``) dc/dq in q^2 (accurate for small q)."""
    coef = _series_coefficients(float(phi))
    q2 = q * q
    c = np.polynomial.polynomial.polyval(q2, coef)
    if not derivative:
        return c, None
    # d/dq sum c_n q^(2n) = sum 2 n c_n q^(2n-1) = q * sum 2 (n+1) c_(n+1) q^(2n)
    dcoef = _series_derivative_coefficients(float(phi))
    dc = q * np.polynomial.polynomial.polyval(q2, dcoef)
    return c, dc


def _c_and_dc_numpy(q, phi: float, derivative: bool = True):
    """c(q) and dc/dq: closed form, replaced by the series where |q| < SERIES_BELOW (evaluated there only)."""
    q = np.asarray(q, dtype=float)
    small = np.abs(q) < SERIES_BELOW
    if not small.any():
        return _closed_form(q, phi, derivative)
    c, dc = _closed_form(np.where(small, 1.0, q), phi, derivative)
    cs, dcs = _series(q[small], phi, derivative)
    c = np.array(c, copy=True)
    c[small] = cs
    if derivative:
        dc = np.array(dc, copy=True)
        dc[small] = dcs
    return c, dc


def _c_and_dc_loop(q, a, b, d, coef, dcoef, derivative, c, dc):
    """:func:`_c_and_dc_numpy` as one loop over the flat ``q`` (compiled by numba): the same closed form and
    series term by term, written into ``c`` and ``dc``, without the temporaries of the array expression.

    The series is Horner's rule in q^2, as :func:`numpy.polynomial.polynomial.polyval` evaluates it.
    """
    four_pi = 4 * np.pi
    for k in range(q.shape[0]):
        x = q[k]
        q2 = x * x
        if abs(x) < SERIES_BELOW:
            s = coef[coef.shape[0] - 1]
            for n in range(coef.shape[0] - 2, -1, -1):
                s = coef[n] + s * q2
            c[k] = s
            if derivative:
                s = dcoef[dcoef.shape[0] - 1]
                for n in range(dcoef.shape[0] - 2, -1, -1):
                    s = dcoef[n] + s * q2
                dc[k] = x * s
            continue
        cos, sin = np.cos(x), np.sin(x)
        poly_cos = 24 * d - 2 * (b + 6 * d) * q2 + (a + b + d) * q2 * q2
        g = 24 * d - 2 * b * q2 - poly_cos * cos + x * (-24 * d + (a + 2 * b + 4 * d) * q2) * sin
        q6 = q2 ** 3
        c[k] = four_pi * g / q6
        if derivative:
            dpoly_cos = -4 * (b + 6 * d) * x + 4 * (a + b + d) * q2 * x
            poly_sin = -24 * d * x + (a + 2 * b + 4 * d) * q2 * x
            dpoly_sin = -24 * d + 3 * (a + 2 * b + 4 * d) * q2
            dg = -4 * b * x - dpoly_cos * cos + poly_cos * sin + dpoly_sin * sin + poly_sin * cos
            dc[k] = four_pi * (dg / q6 - 6 * g / (q6 * x))


if njit is not None:
    _c_and_dc_loop = njit(cache=True, nogil=True)(_c_and_dc_loop)

#: evaluate c(q) and dc/dq with the compiled loop (False: the numpy expression; both are tested to agree).
USE_NUMBA = njit is not None


def _c_and_dc(q, phi: float, derivative: bool = True):
    """c(q) and dc/dq (docs/physics.md §3): the closed form, the series where |q| < SERIES_BELOW."""
    if not USE_NUMBA:
        return _c_and_dc_numpy(q, phi, derivative)
    q = np.asarray(q, dtype=float)
    flat = np.ascontiguousarray(q).reshape(-1)
    coef = _series_coefficients(float(phi))
    c = np.empty_like(flat)
    dc = np.empty_like(flat) if derivative else np.empty(0)
    _c_and_dc_loop(flat, *py_coefficients(phi), coef, _series_derivative_coefficients(float(phi)), derivative, c, dc)
    return c.reshape(q.shape), (dc.reshape(q.shape) if derivative else None)


def direct_correlation(q, phi: float) -> np.ndarray:
    """PY direct correlation function ``c(q)`` (docs/physics.md §3), units ``sigma^3``."""
    return _c_and_dc(q, phi, derivative=False)[0]


def direct_correlation_derivative(q, phi: float) -> np.ndarray:
    """``dc/dq`` of the PY direct correlation function (analytic), units ``sigma^4``."""
    return _c_and_dc(q, phi)[1]


def structure_factor(q, phi: float) -> np.ndarray:
    """Static structure factor ``S(q) = 1 / (1 - n c(q))`` (Ornstein-Zernike, docs/physics.md §3). Dimensionless."""
    return 1.0 / (1.0 - number_density(phi) * direct_correlation(q, phi))


def structure_factor_derivative(q, phi: float) -> np.ndarray:
    """``S'(q) = n c'(q) S(q)^2`` (docs/physics.md §3), units ``sigma``."""
    c, dc = _c_and_dc(q, phi)
    n = number_density(phi)
    s = 1.0 / (1.0 - n * c)
    return n * dc * s * s
