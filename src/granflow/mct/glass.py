"""Glass transition of (granular) MCT: non-ergodicity parameter, phi_c(eps), exponent parameter lambda.

* Non-ergodicity parameter (docs/physics.md §4.1): ``f_q / (1 - f_q) = m_q[f]``, the long-time limit of the
  normalised correlator; independent of nu_q and Omega_q.  Iterating ``f <- m[f] / (1 + m[f])`` from
  ``f = 1`` decreases monotonically to the largest solution (Goetze; docs/numerics.md §3).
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
import numbers
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import statics
from .kernels import GranularMCTKernel
from .iteration import Anderson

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
                            max_iterations: int = 200_000, liquid_below: float | None = None,
                            accelerate: bool = False) -> NEPResult:
    """Largest solution of ``f/(1-f) = m[f]`` by monotone iteration from f = 1 (docs/physics.md §4.1).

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
    accelerate : bool
        Try Anderson acceleration from the monotone iterate after 64, 128, 256, ... steps
        (:func:`_accelerated_glass`); a result is accepted only if it is a fixed point (change <= tol)
        below the current iterate (an upper bound of the largest solution), with ``max f`` above
        ``liquid_below`` (or :data:`GLASS_THRESHOLD`) and stability eigenvalue below 1.  Otherwise the
        monotone iteration goes on, so the liquid is still decided by it.  ``iterations`` then counts
        all kernel calls.

    Returns
    -------
    NEPResult
    """
    size = kernel.q.size if size is None else size
    f = np.ones(size)
    change = np.inf
    done, extra, next_try = 0, 0, 64
    floor = GLASS_THRESHOLD if liquid_below is None else liquid_below
    below = -np.inf if liquid_below is None else liquid_below
    while done < max_iterations:
        chunk = min(next_try if accelerate else max_iterations, max_iterations) - done
        f, steps, change = _plain_steps(kernel, f, chunk, tol, below)
        done += steps
        if not np.isfinite(change):
            return NEPResult(f, done + extra, change, False)
        if change <= tol or (liquid_below is not None and f.max() < liquid_below):
            return NEPResult(f, done + extra, change, True)
        if accelerate and done == next_try:
            next_try *= 2
            found, calls = _accelerated_glass(kernel, f, tol, floor)
            extra += calls
            if found is not None:
                return NEPResult(found[0], done + extra, found[1], True)
    log.warning("non-ergodicity parameter not converged after %d iterations (change %.3g)", max_iterations, change)
    return NEPResult(f, max_iterations + extra, change, False)


def _plain_steps(kernel, f: np.ndarray, n: int, tol: float, below: float) -> tuple[np.ndarray, int, float]:
    """Up to n steps ``f <- m/(1+m)``, stopping after a step with change NaN or <= tol, or ``max f < below``.

    Compiled for the granular kernel (``kernel._nep_iterations``), else a Python loop; returns (f, steps, change).
    """
    fast = getattr(kernel, "_nep_iterations", None)
    out = fast(f, n, tol, below) if callable(fast) else None
    if out is not None:
        return out
    change = np.inf
    for it in range(1, n + 1):
        m = kernel(f, 0.0)
        new = m / (1.0 + m)
        change = float(np.max(np.abs(new - f)))
        f = new
        if not np.isfinite(change) or change <= tol or new.max() < below:
            return f, it, change
    return f, n, change


def _accelerated_glass(kernel, upper: np.ndarray, tol: float, floor: float, budget: int = 40, depth: int = 5,
                       patience: int = 10):
    """Anderson-accelerated ``f <- m/(1+m)`` from the monotone iterate ``upper`` (>= the largest solution f*).

    Returns ``((f, change), kernel calls)``, with ``None`` instead of ``(f, change)`` unless the
    accelerated iterate is a fixed point (change <= tol), lies below ``upper`` (every fixed point is
    <= f* <= upper, so a non-zero one also proves the glass), has ``max f > floor``, and its stability
    matrix ``(1 - f)^2 dm/df`` has Perron eigenvalue below 1 (the unstable solution below f* has one
    above 1; :func:`_stable`).  Gives up after ``budget`` steps, or ``patience`` steps without a new smallest
    change (in the liquid the change stalls near the ghost of the glass solution).
    """
    acc = Anderson(depth)
    x = upper
    best, since = np.inf, 0
    for it in range(1, budget + 1):
        m = kernel(x, 0.0)
        g = m / (1.0 + m)
        change = float(np.max(np.abs(g - x)))
        if not np.isfinite(change):
            return None, it
        best, since = (change, 0) if change < best else (best, since + 1)
        if since >= patience:
            return None, it
        if change <= tol:
            if np.all(g <= upper + tol) and np.all(g >= -tol) and g.max() > floor:
                stable, calls = _stable(kernel, g)
                return ((g, change) if stable else None), it + calls
            return None, it
        x = np.clip(acc.step(x, g), 0.0, 1.0)
    return None, budget


def _stable(kernel, f: np.ndarray, iterations: int = 200, h: float = 1e-3) -> tuple[bool, int]:
    """Whether the stability matrix ``C = (1 - f)^2 dm/df`` has Perron eigenvalue E < 1 (Collatz-Wielandt bounds).

    Power iteration on ``C v`` from central differences of the kernel (exact for quadratic kernels); for
    ``v > 0``, ``min_q (Cv)_q / v_q <= E <= max_q (Cv)_q / v_q``, so the answer is certain once a bound
    passes 1.  Returns (stable, kernel calls); undecided after ``iterations`` counts as stable if the
    power estimate is below 1.
    """
    w = (1.0 - f) ** 2
    v = np.maximum(f, 1e-300)
    estimate = 0.0
    for it in range(1, iterations + 1):
        cv = w * (kernel(f + h * v, 0.0) - kernel(f - h * v, 0.0)) / (2 * h)
        positive = v > 1e-14 * v.max()
        ratio = cv[positive] / v[positive]
        if ratio.max() < 1.0:
            return True, 2 * it
        if ratio.min() > 1.0:
            return False, 2 * it
        estimate = float(np.dot(v, cv) / np.dot(v, v))
        v = np.maximum(cv / np.abs(cv).max(), 0.0)
    return estimate < 1.0, 2 * iterations


def is_glass(kernel, size: int | None = None, tol: float = 1e-12, max_iterations: int = 200_000,
             accelerate: bool = False) -> tuple[bool, NEPResult]:
    """Whether the iteration from f = 1 ends in a non-zero solution (``max f > GLASS_THRESHOLD``).

    ``accelerate``: see :func:`nonergodicity_parameter` (a glass is then proven by any accepted non-zero
    fixed point; the liquid still by the monotone iteration falling below the threshold).
    """
    res = nonergodicity_parameter(kernel, size, tol, max_iterations, liquid_below=GLASS_THRESHOLD,
                                  accelerate=accelerate)
    if not res.converged:
        raise RuntimeError(f"NEP iteration did not converge ({res.iterations} iterations, change {res.change:.3g})")
    return bool(res.f.max() > GLASS_THRESHOLD), res


def critical_point(make_kernel: Callable[[float], object], lo: float, hi: float, size: int | None = None,
                   xtol: float = 1e-8, tol: float = 1e-12, max_iterations: int = 200_000,
                   accelerate: bool = True) -> dict:
    """Bisect the control parameter x (phi, or a schematic coupling) between liquid ``lo`` and glass ``hi``.

    ``accelerate``: Anderson-accelerated NEP on the glass side (see :func:`nonergodicity_parameter`);
    False gives the plain monotone iteration everywhere.

    Returns
    -------
    dict
        ``x_c`` (midpoint of the final bracket), ``lo``, ``hi``, ``f_c`` (NEP at ``hi``, within
        O(sqrt(hi - x_c)) of the critical one), ``iterations`` (NEP iterations at ``hi``), ``bisections``,
        ``resolved`` (False if the NEP iteration ran out of iterations before the bracket reached xtol).
    """
    glass_lo, _ = is_glass(make_kernel(lo), size, tol, max_iterations, accelerate)
    glass_hi, res_hi = is_glass(make_kernel(hi), size, tol, max_iterations, accelerate)
    if glass_lo or not glass_hi:
        raise ValueError(f"[{lo}, {hi}] does not bracket the transition (glass at lo: {glass_lo}, at hi: {glass_hi})")
    steps, resolved = 0, True
    while hi - lo > xtol:
        mid = 0.5 * (lo + hi)
        try:
            glass, res = is_glass(make_kernel(mid), size, tol, max_iterations, accelerate)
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
    if isinstance(eps, (bool, np.bool_, str, bytes)) or not isinstance(eps, numbers.Real) \
            or not 0.0 <= float(eps) <= 1.0:
        raise ValueError(f"restitution coefficient eps = {eps!r} outside 0 <= eps <= 1 (one number; the "
                         "quiescent glass transition exists at the elastic point too)")
    eps = float(eps)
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
