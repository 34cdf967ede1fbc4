"""Glass transition of (granular) MCT: non-ergodicity parameter, phi_c(eps), exponent parameter lambda.

* Non-ergodicity parameter (physics.md §4.1): ``f_q / (1 - f_q) = m_q[f]``, the long-time limit of the
  normalised correlator; independent of nu_q and Omega_q.  Iterating ``f <- m[f] / (1 + m[f])`` from
  ``f = 1`` decreases monotonically to the largest solution (Goetze; mct-solvers.md §1.7).
* Critical point: the glass (f > 0) exists for phi >= phi_c; phi_c is bracketed by bisection on
  "the iteration from f = 1 converges to a non-zero f" (type-B, discontinuous transition).
* Exponent parameter (Goetze, J. Phys.: Condens. Matter 2, 8485 (1990); Franosch et al., PRE 55,
  7153 (1997)): with the stability matrix ``C_qk = (1 - f_q)^2 dm_q/df_k`` at ``f_c``, its right and left
  eigenvectors ``e``, ``e_hat`` for the critical eigenvalue 1,

      lambda = sum_q e_hat_q (1 - f_q)^2 (1/2) d^2 m_q[e, e]  /  sum_q e_hat_q e_q^2 / (1 - f_q),

  which follows from expanding ``f/(1-f) = m[f]`` to second order around ``f_c`` (independent of the
  normalisation of e and e_hat).  Checks: F2 (lambda = 1/2), F12 on its critical line (lambda = 1 - f_c).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import statics
from .kernels import GranularMCTKernel

__all__ = ["NEPResult", "nonergodicity_parameter", "is_glass", "critical_point", "exponent_parameter",
           "glass_transition", "GLASS_THRESHOLD"]

log = logging.getLogger(__name__)

#: a converged f with max_q f_q above this counts as a glass (MCT hard-sphere f_c ~ 0.85 at the S(q) peak).
GLASS_THRESHOLD = 0.05


@dataclass
class NEPResult:
    """Non-ergodicity parameter ``f`` with its iteration count and final change; ``converged`` is False at max_iterations."""

    f: np.ndarray
    iterations: int
    change: float
    converged: bool


def nonergodicity_parameter(kernel, size: int | None = None, tol: float = 1e-12,
                            max_iterations: int = 200_000, liquid_below: float | None = None) -> NEPResult:
    """Largest solution of ``f/(1-f) = m[f]`` by monotone iteration from f = 1 (physics.md §4.1).

    Parameters
    ----------
    kernel : callable ``m(phi, t)``
    size : int, optional
        Number of components (default: ``kernel.q.size``).
    tol : float
        Stop when ``max |f^(n+1) - f^(n)| <= tol``.
    max_iterations : int
        Upper bound on iterations (the count diverges as phi -> phi_c).
    liquid_below : float, optional
        Stop early once ``max f < liquid_below`` (the iterates only decrease, so the limit is then
        below it too; used to classify the liquid quickly).

    Returns
    -------
    NEPResult
    """
    size = kernel.q.size if size is None else size
    f = np.ones(size)
    change = np.inf
    for it in range(1, max_iterations + 1):
        m = kernel(f, 0.0)
        new = m / (1.0 + m)
        change = float(np.max(np.abs(new - f)))
        f = new
        if not np.isfinite(change):
            return NEPResult(f, it, change, False)
        if change <= tol or (liquid_below is not None and f.max() < liquid_below):
            return NEPResult(f, it, change, True)
    log.warning("non-ergodicity parameter not converged after %d iterations (change %.3g)", max_iterations, change)
    return NEPResult(f, max_iterations, change, False)


def is_glass(kernel, size: int | None = None, tol: float = 1e-12, max_iterations: int = 200_000) -> tuple[bool, NEPResult]:
    """Whether the iteration from f = 1 ends in a non-zero solution (``max f > GLASS_THRESHOLD``)."""
    res = nonergodicity_parameter(kernel, size, tol, max_iterations, liquid_below=GLASS_THRESHOLD)
    if not res.converged:
        raise RuntimeError(f"NEP iteration did not converge ({res.iterations} iterations, change {res.change:.3g})")
    return bool(res.f.max() > GLASS_THRESHOLD), res


def critical_point(make_kernel: Callable[[float], object], lo: float, hi: float, size: int | None = None,
                   xtol: float = 1e-8, tol: float = 1e-12, max_iterations: int = 200_000) -> dict:
    """Bisect the control parameter x (phi, or a schematic coupling) between liquid ``lo`` and glass ``hi``.

    Returns
    -------
    dict
        ``x_c`` (midpoint of the final bracket), ``lo``, ``hi``, ``f_c`` (NEP at ``hi``, within
        O(sqrt(hi - x_c)) of the critical one), ``iterations`` (NEP iterations at ``hi``), ``bisections``,
        ``resolved`` (False if the NEP iteration ran out of iterations before the bracket reached xtol).
    """
    glass_lo, _ = is_glass(make_kernel(lo), size, tol, max_iterations)
    glass_hi, res_hi = is_glass(make_kernel(hi), size, tol, max_iterations)
    if glass_lo or not glass_hi:
        raise ValueError(f"[{lo}, {hi}] does not bracket the transition (glass at lo: {glass_lo}, at hi: {glass_hi})")
    steps, resolved = 0, True
    while hi - lo > xtol:
        mid = 0.5 * (lo + hi)
        try:
            glass, res = is_glass(make_kernel(mid), size, tol, max_iterations)
        except RuntimeError as err:   # too close to x_c for the iteration budget: keep the bracket
            log.warning("bisection stopped at bracket [%.10g, %.10g]: %s", lo, hi, err)
            resolved = False
            break
        if glass:
            hi, res_hi = mid, res
        else:
            lo = mid
        steps += 1
    return {"x_c": 0.5 * (lo + hi), "lo": lo, "hi": hi, "f_c": res_hi.f, "iterations": res_hi.iterations,
            "bisections": steps, "resolved": resolved}


def _second_variation(kernel, f: np.ndarray, e: np.ndarray, h: float = 1e-2) -> np.ndarray:
    """``(1/2) d^2 m[f][e, e]`` by a central second difference (exact for kernels quadratic in f)."""
    return (kernel(f + h * e, 0.0) - 2.0 * kernel(f, 0.0) + kernel(f - h * e, 0.0)) / (2.0 * h * h)


def _jacobian(kernel, f: np.ndarray, h: float = 1e-3) -> np.ndarray:
    """``dm_q/df_k``: the kernel's own ``jacobian`` if it has one, else central differences (exact for quadratics)."""
    if hasattr(kernel, "jacobian"):
        return np.asarray(kernel.jacobian(f))
    cols = []
    for k in range(f.size):
        step = np.zeros(f.size)
        step[k] = h
        cols.append((kernel(f + step, 0.0) - kernel(f - step, 0.0)) / (2 * h))
    return np.stack(cols, axis=1)


def exponent_parameter(kernel, f_c: np.ndarray) -> dict:
    """Critical eigenvalue E and exponent parameter lambda at ``f_c`` (module docstring formula).

    Returns
    -------
    dict
        ``lambda``, ``eigenvalue`` (largest eigenvalue of the stability matrix, -> 1 at phi_c),
        ``e`` and ``e_hat`` (right/left critical eigenvectors, ``e`` normalised to max 1, ``e_hat . e = 1``).
    """
    f_c = np.asarray(f_c, dtype=float)
    stability = (1.0 - f_c)[:, None] ** 2 * _jacobian(kernel, f_c)
    values, right = np.linalg.eig(stability)
    k = int(np.argmax(values.real))
    e = right[:, k].real
    e = e / e[np.argmax(np.abs(e))]
    values_l, left = np.linalg.eig(stability.T)
    e_hat = left[:, int(np.argmax(values_l.real))].real
    e_hat = e_hat / np.dot(e_hat, e)
    numerator = np.dot(e_hat, (1.0 - f_c) ** 2 * _second_variation(kernel, f_c, e))
    denominator = np.dot(e_hat, e * e / (1.0 - f_c))
    return {"lambda": float(numerator / denominator), "eigenvalue": float(values[k].real), "e": e, "e_hat": e_hat}


def glass_transition(eps: float = 1.0, grid="standard", lo: float = 0.40, hi: float = 0.70,
                     xtol: float = 1e-8) -> dict:
    """MCT glass transition of granular hard spheres (PY statics) at restitution ``eps``.

    Parameters
    ----------
    eps : float
        Restitution coefficient, ``0 <= eps <= 1`` (1: elastic hard spheres).
    grid : str, statics.Grid or (M, dq)
        Wavenumber grid (default the standard M = 100, dq = 0.4).
    lo, hi : float
        Initial bracket in phi (liquid at lo, glass at hi).
    xtol : float
        Width of the final bisection bracket.

    Returns
    -------
    dict
        JSON-serialisable: ``phi_c``, ``lambda``, ``eigenvalue`` (critical eigenvalue at the glass edge of the
        bracket), ``phi_c_lo``/``phi_c_hi`` (bracket), ``f_c_peak`` (f_c at the S(q) maximum), ``q_peak``,
        ``eps``, ``M``, ``dq``, ``q_max``, ``bisections``, ``resolved`` (bracket reached xtol).
    """
    eps = float(eps)
    if not 0.0 <= eps <= 1.0:
        raise ValueError("need 0 <= eps <= 1")
    g = statics.grid_from_name(grid)
    crit = critical_point(lambda phi: GranularMCTKernel(phi, eps, g), lo, hi, xtol=xtol)
    kern = GranularMCTKernel(crit["hi"], eps, g)
    exponent = exponent_parameter(kern, crit["f_c"])
    peak = int(np.argmax(kern.s))
    log.info("glass transition eps=%g grid M=%d dq=%g: phi_c=%.8f lambda=%.4f E=%.6f", eps, g.m, g.dq,
             crit["x_c"], exponent["lambda"], exponent["eigenvalue"])
    return {
        "phi_c": float(crit["x_c"]), "lambda": exponent["lambda"], "eigenvalue": exponent["eigenvalue"],
        "phi_c_lo": float(crit["lo"]), "phi_c_hi": float(crit["hi"]),
        "f_c_peak": float(crit["f_c"][peak]), "q_peak": float(kern.q[peak]),
        "eps": eps, "M": int(g.m), "dq": float(g.dq), "q_max": float(g.m * g.dq), "bisections": int(crit["bisections"]),
        "resolved": bool(crit["resolved"]),
    }
