"""The Bagnold point of GITT: ``Pe_max`` solving the power balance with no fluidisation power.

eqPow2 with the switch kappa (docs/physics.md §4.6, items 9-10): ``g(Pe) = tau-bar(Pe) Pe - kappa Gamma_d = 0``,
``Gamma_d = (1 - eps^2)/3``.  ``tau-bar Pe`` grows monotonically with Pe (quadratically in the
Newtonian regime, linearly at a yield stress), so the root is found in ``x = log Pe`` on
``h(x) = log(tau-bar Pe) - log(kappa Gamma_d)``, nearly linear in x with slope between 1 and 2.

Root finder (docs/numerics.md §5): secant steps on h(x) from a predicted start, safeguarded by the
bracket of the signs seen so far (regula falsi, Illinois variant, when a secant step leaves it);
converged once the step is below ``rtol`` in log Pe, i.e. the last solve lies within ``rtol`` of the
root.  The outputs at the root are interpolated linearly in x between the two solves closest to it
(error of order the product of their distances to the root, far below ``rtol``), except the Enskog
stress, which is closed form; a search that converged after one solve reports that solve (its Pe is
within ``rtol`` of the root), so every output belongs to the returned Pe_max.  The start:

* alone: the Enskog closed form ``Pe_max^E = sqrt(4 kappa Gamma_d / (5 eta*_E))`` and the Newtonian
  slope 2;
* along a phi grid (:func:`bagnold_chain`): continuation.  With a predictor (cheap solves,
  :data:`PREDICTOR`, when the run's accuracy is at least 4 times dearer) a predictor search, itself
  continued along phi, shifted by the fine-minus-predictor offset of log Pe_max extrapolated from the
  converged neighbours, with the predictor's slope; otherwise the offset ``x - log Pe_max^E``
  extrapolated polynomially in phi from up to three converged neighbours and their secant slopes.

The search interval follows the scalings of Pe_max with ``Gamma_d`` (:func:`pe_bounds`: ``sqrt(Gamma_d)``
in a Newtonian liquid, ``Gamma_d`` at a yield stress), so near-elastic points (``1 - eps = 1e-9``) are
bracketed like any other.  The ``enskog``
effect is closed form and runs no solver.  A point that fails (``not_bracketed``, ``max_solves``,
``solver_failed``) returns NaN for ``pe_max`` and the stresses and keeps its status.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import xarray as xr

from .. import presets
from ..inelasticity import one_minus_eps2
from ..grids import grid_from_name
from ..variables import CONVERGED_STATUSES
from .rheology import Accuracy, point
from .stress import bare_pressure, enskog_viscosity, tau_enskog
from .switches import Switches

__all__ = ["bagnold_point", "bagnold_chain", "phi_chains", "PREDICTOR", "pe_max_enskog", "enskog_bagnold", "pe_bounds",
           "PE_BOUNDS_REDUCED", "FAILED_NAN"]

log = logging.getLogger(__name__)

#: search interval: ``Pe_max >= 1e-8 kappa Gamma_d`` and ``Pe_max <= 1e4 sqrt(kappa Gamma_d)``.  Pe_max
#: scales with ``sqrt(kappa Gamma_d)`` in a Newtonian liquid (``sqrt(kappa Gamma_d / eta)``) and with
#: ``kappa Gamma_d`` at a yield stress (``kappa Gamma_d / tau_y``, a sheared glass); the ends allow
#: eta up to 1e8/Gamma_d, tau_y up to 1e8, and the kernel-only Pe_max, which grows without bound as phi -> 0.
PE_BOUNDS_REDUCED = (1e-8, 1e4)

#: outputs that hold no result when the search fails (set to NaN; ``pressure_0`` is closed form and stays).
FAILED_NAN = ("pe_max", "mu", "tau", "pressure", "tau_kernel", "tau_enskog", "pressure_kernel")

#: outputs interpolated between the two solves closest to the root (tau_enskog is recomputed exactly).
_INTERPOLATED = ("tau_kernel", "pressure_kernel")

#: largest step in log Pe before a bracket is found (a factor e^3 = 20 in Pe).
_MAX_STEP = 3.0


def pe_max_enskog(phi, d, kappa: float = 1.0, viscosity=None):
    """Closed-form Enskog-only Bagnold point ``sqrt(4 kappa Gamma_d / (5 eta*_E))`` (docs/physics.md §4.6). Dimensionless.

    ``viscosity`` (eta*_E, e.g. the ``viscosity`` of a sheared Enskog dataset) replaces
    :func:`~granflow.gitt.stress.enskog_viscosity` of ``phi`` when given.
    """
    gamma_d = one_minus_eps2(d) / 3.0
    eta = enskog_viscosity(phi) if viscosity is None else viscosity
    return np.sqrt(4.0 * kappa * gamma_d / (5.0 * eta))


def enskog_bagnold(see: xr.Dataset, eps: float, *, convention: str = "paper", kappa: float = 1.0,
                   chi: str = "clisby_mccoy") -> xr.Dataset:
    """The Enskog-only Bagnold point on the phi grid of a sheared Enskog dataset (closed form, no solver).

    ``Pe_E`` of :func:`pe_max_enskog` with ``eta*_E`` the dataset's ``viscosity`` at (convention, eps),
    ``tau^E = (5/4) Pe_E eta*_E`` (:func:`~granflow.gitt.stress.tau_enskog` with that viscosity),
    ``P0 = 1 + 4 phi chi`` (eqP0) and ``mu^E = tau^E / P0``.  All dimensionless (GITT units).

    Returns
    -------
    xarray.Dataset
        ``pe_max``, ``tau``, ``pressure`` (= P0), ``mu`` along ``phi``.
    """
    visc = see["viscosity"].sel(convention=convention).sel(eps=eps, method="nearest")
    if abs(float(visc["eps"]) - eps) > 1e-6:
        raise KeyError(f"eps = {eps} not in the sheared Enskog dataset (nearest {float(visc['eps'])})")
    d = float(visc["d"]) if "d" in visc.coords else 1.0 - eps
    pe = pe_max_enskog(visc["phi"], d, kappa, viscosity=visc)
    tau = 1.25 * pe * visc
    p0 = xr.DataArray(bare_pressure(visc["phi"].values, chi), coords={"phi": visc["phi"]}, dims="phi")
    return xr.Dataset({"pe_max": pe, "tau": tau, "pressure": p0, "mu": tau / p0}).drop_vars(
        [c for c in ("eps", "d", "convention") if c in visc.coords], errors="ignore")


def pe_bounds(d: float, kappa: float = 1.0) -> tuple[float, float]:
    """Search interval of Pe_max (:data:`PE_BOUNDS_REDUCED`): ``(1e-8 kappa Gamma_d, 1e4 sqrt(kappa Gamma_d))``. Dimensionless."""
    power = kappa * float(one_minus_eps2(d)) / 3.0
    return PE_BOUNDS_REDUCED[0] * power, PE_BOUNDS_REDUCED[1] * math.sqrt(power)


def bagnold_point(phi: float, eps: float, effect: str = "full", switches: Switches | None = None,
                  accuracy: Accuracy | None = None, rtol: float | None = None, max_solves: int = 30,
                  guess: tuple[float, float] | None = None, d: float | None = None) -> dict:
    """Pe_max and the rheology there, for one (phi, eps, effect).

    Parameters
    ----------
    rtol : float, optional
        Relative tolerance on Pe_max (the last secant step in log Pe); default the ``pe_max_rtol`` of
        the accuracy (:attr:`Accuracy.pe_max_rtol`).
    max_solves : int
        Budget of GITT solves; beyond it the status says ``max_solves``.
    guess : (float, float), optional
        Predicted ``(log Pe_max, slope dh/dlog Pe)`` (continuation); default the Enskog point and 2.
    d : float, optional
        ``1 - eps`` given exactly (near-elastic work); default ``1 - eps``.

    Returns
    -------
    dict
        The :func:`~granflow.gitt.rheology.point` outputs at Pe_max plus ``pe_max``, ``n_solves``, ``slope``
        (last secant slope of h, for the next point), ``solve_pe`` (the Pe of every solve, in order) and
        ``wall_time`` for the whole search.  ``status`` is the point's: the outcome of the search
        (``converged``, ``closed_form``, ``not_bracketed``, ``max_solves``, ``solver_failed``; ``non_finite``
        or ``non_positive_pressure`` for a root whose outputs are not finite or whose pressure is <= 0, kept
        as computed); ``solver_status`` is that of the correlator solve the outputs come from (the one
        closest to the root, or the last one tried); ``converged`` is true exactly where the status is
        ``converged`` or ``closed_form`` (docs/pipeline.md §2, "Status and solver_status").  A failed search has NaN in
        :data:`FAILED_NAN`.
    """
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    rtol = accuracy.pe_max_rtol if rtol is None else rtol
    start = time.perf_counter()
    d = 1.0 - eps if d is None else float(d)
    target = math.log(switches.kappa * float(one_minus_eps2(d)) / 3.0)
    pe_e = float(pe_max_enskog(phi, d, switches.kappa))
    if effect == "enskog":
        res = point(phi, eps, pe_e, "enskog", switches, accuracy)
        res.update(pe_max=pe_e, n_solves=0, slope=math.nan, solve_pe=[], wall_time=time.perf_counter() - start)
        return _point_status(res, "closed_form")

    lo_b, hi_b = (math.log(b) for b in pe_bounds(d, switches.kappa))
    x, slope = (math.log(pe_e), 2.0) if guess is None else (float(guess[0]), float(guess[1]))
    if not (np.isfinite(x) and np.isfinite(slope) and slope > 0):
        x, slope = math.log(pe_e), 2.0
    x = float(np.clip(x, lo_b, hi_b))
    solves: list[tuple[float, float, dict]] = []      # (x, h, result) in order
    status, x_root = "converged", math.nan
    low = high = None                                 # bracket: (x, h) with h < 0 and h > 0
    moved = []                                        # which end each solve replaced (Illinois rule)
    while True:
        if len(solves) >= max_solves:
            status = "max_solves"
            break
        r = point(phi, eps, math.exp(x), effect, switches, accuracy)
        if not r["converged"] or not r["tau"] > 0:
            solves.append((x, math.nan, r))
            status = "solver_failed"
            break
        hx = math.log(r["tau"]) + x - target
        solves.append((x, hx, r))
        if hx == 0.0:
            x_root = x
            break
        if hx < 0:
            low = (x, hx)
        else:
            high = (x, hx)
        moved.append(hx < 0)
        if len(solves) >= 2:
            (xa, ha, _), (xb, hb, _) = solves[-2], solves[-1]
            secant = (hb - ha) / (xb - xa) if xb != xa else math.nan
            if np.isfinite(secant) and secant > 0:
                slope = secant
        slope = float(np.clip(slope, 0.25, 4.0))
        x_new = x - hx / slope
        if low is not None and high is not None:
            if not min(low[0], high[0]) < x_new < max(low[0], high[0]):
                # regula falsi inside the bracket; Illinois: the end kept twice in a row has its h halved
                if len(moved) >= 2 and moved[-1] == moved[-2]:
                    if moved[-1]:
                        high = (high[0], high[1] / 2)
                    else:
                        low = (low[0], low[1] / 2)
                (xl, hl), (xh, hh) = low, high
                x_new = xl - hl * (xh - xl) / (hh - hl)
        else:
            x_new = x + float(np.clip(x_new - x, -_MAX_STEP, _MAX_STEP))
            x_new = float(np.clip(x_new, lo_b, hi_b))
            if x_new == x:
                status = "not_bracketed"
                break
        if abs(x_new - x) <= rtol or (low is not None and high is not None and abs(high[0] - low[0]) <= rtol):
            x_root = x_new
            break
        x = x_new

    n = len(solves)
    if status == "converged" and len({s[0] for s in solves}) < 2:
        x_root = solves[-1][0]  # one solve: report it (within rtol of the root), no outputs taken at another Pe
    if status == "converged":
        res = _at_root(solves, x_root, phi, effect)
        pe_max = math.exp(x_root)
        if not all(math.isfinite(res[k]) for k in ("mu", "tau", "pressure")) or not math.isfinite(pe_max):
            status = "non_finite"
        elif not res["pressure"] > 0:
            status = "non_positive_pressure"
        if status != "converged":
            log.warning("bagnold phi=%g eps=%g effect=%s: root found but %s (P = %.4g, mu = %.4g): not converged",
                        phi, eps, effect, status, res["pressure"], res["mu"])
    else:
        res = dict(solves[-1][2]) if solves else point(phi, eps, math.exp(x), "enskog", switches, accuracy)
        res.update({k: math.nan for k in FAILED_NAN})
        pe_max = math.nan
        log.warning("bagnold phi=%g eps=%g effect=%s: %s after %d solves (Pe tried %s); mu, tau, pressure set to NaN",
                    phi, eps, effect, status, n, ", ".join(f"{math.exp(s[0]):.3g}" for s in solves))
    res.update(pe_max=pe_max, n_solves=n, slope=slope,
               solve_pe=[math.exp(s[0]) for s in solves], solve_h=[(s[0], s[1]) for s in solves], wall_time=time.perf_counter() - start)
    return _point_status(res, status)


def _point_status(res: dict, status: str) -> dict:
    """The search's outcome becomes the point's ``status`` and ``converged``; the solve's moves to ``solver_status``."""
    res["solver_status"] = res.pop("status")
    res["converged"] = status in CONVERGED_STATUSES and bool(res["converged"])
    res["status"] = status
    return res


def _at_root(solves, x_root: float, phi: float, effect: str) -> dict:
    """The point outputs at ``x_root``: the closest solve, kernel terms interpolated linearly in x from the two closest."""
    ranked = sorted(solves, key=lambda s: abs(s[0] - x_root))
    res = dict(ranked[0][2])
    if len(ranked) >= 2 and ranked[1][0] != ranked[0][0]:
        (xa, _, ra), (xb, _, rb) = ranked[0], ranked[1]
        w = (x_root - xa) / (xb - xa)
        for key in _INTERPOLATED:
            res[key] = (1.0 - w) * ra[key] + w * rb[key]
    pe = math.exp(x_root)
    res["tau_enskog"] = float(tau_enskog(phi, pe))
    res["tau"] = res["tau_enskog"] * (effect != "kernel") + res["tau_kernel"]
    res["pressure"] = res["pressure_0"] + res["pressure_kernel"]
    res["mu"] = res["tau"] / res["pressure"]
    return res


#: the predictor's accuracy: the ``draft`` preset (standard grid, N = 64) with decay_threshold 1e-4, ~25 x
#: cheaper than N = 512 on the fine grid; its Pe_max is within a few per cent of the fine one, with the same
#: shape of h.
PREDICTOR = Accuracy.from_knobs(presets.resolve("draft", {"decay_threshold": 1e-4}), "draft")


def _cost(accuracy: Accuracy, phi: float, eps: float, chi: str) -> float:
    """Relative cost of a solve at (phi, eps), ``M^2 N`` (kernel calls ~ N per block, each O(M^2); M and N adaptive)."""
    return grid_from_name(accuracy.grid_at(phi)).m ** 2 * accuracy.solver_at(phi, eps, chi).points_per_block


def _extrapolate(done: list[tuple[float, float]], phi: float) -> float:
    """The polynomial through the last (up to three) ``(phi, value)`` pairs, at ``phi``."""
    near = done[-3:]
    coef = np.polyfit([p for p, _ in near], [v for _, v in near], len(near) - 1)
    return float(np.polyval(coef, phi))


def bagnold_chain(phis, eps: float, effect: str = "full", switches: Switches | None = None,
                  accuracy: Accuracy | None = None, rtol: float | None = None, max_solves: int = 30,
                  continuation: bool = True, d: float | None = None, predictor: Accuracy | str | None = "auto") -> list[dict]:
    """:func:`bagnold_point` along a phi grid, each point started from a prediction (continuation).

    The points are computed in increasing phi.  The start of each:

    * with a ``predictor`` accuracy (``"auto"``: :data:`PREDICTOR` at the points where it is at least 4
      times cheaper than ``accuracy``, else none): a Bagnold search with the cheap predictor solves, itself
      continued along phi, then shifted by the fine-minus-predictor offset of log Pe_max extrapolated
      from the converged neighbours, with the predictor's secant slope;
    * without: the offset ``log Pe_max - log Pe_max^E`` extrapolated from the converged neighbours
      (polynomial through up to three, in phi) and the last neighbour's secant slope.

    ``continuation=False`` starts every point alone from the Enskog point and uses no predictor.  Results
    come back in the order of ``phis``; each has ``n_predictor_solves`` (cheap solves, also counted in
    its ``wall_time``) besides ``n_solves``.
    """
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    rtol = accuracy.pe_max_rtol if rtol is None else rtol
    d = 1.0 - eps if d is None else float(d)
    auto = predictor == "auto"
    if not continuation:
        predictor, auto = None, False
    phis = [float(p) for p in phis]
    order = sorted(range(len(phis)), key=lambda i: phis[i])
    log_e = lambda p: math.log(float(pe_max_enskog(p, d, switches.kappa)))  # noqa: E731
    fine: list[tuple[float, float]] = []                 # (phi, log Pe_max - log Pe_max^E)
    slopes: list[tuple[float, float]] = []               # (phi, final secant slope)
    coarse: list[tuple[float, float]] = []               # predictor: (phi, log Pe_max^pred - log Pe_max^E)
    shift: list[tuple[float, float]] = []                # (phi, log Pe_max - log Pe_max^pred)
    out: list[dict | None] = [None] * len(phis)
    for i in order:
        phi = phis[i]
        guess, pred, start = None, None, time.perf_counter()
        if auto:
            cheap = _cost(PREDICTOR, phi, 1.0 - d, switches.chi) * 4 <= _cost(accuracy, phi, 1.0 - d, switches.chi)
            predictor = PREDICTOR if cheap else None
        if predictor is not None:
            cg = (log_e(phi) + _extrapolate(coarse, phi), 2.0) if coarse else None
            pred = bagnold_point(phi, eps, effect, switches, predictor, min(10 * rtol, 1e-3), max_solves, guess=cg, d=d)
            if pred["status"] == "converged":
                coarse.append((phi, math.log(pred["pe_max"]) - log_e(phi)))
                guess = (math.log(pred["pe_max"]) + (_extrapolate(shift, phi) if shift else 0.0), pred["slope"])
        if guess is None and continuation and fine:
            guess = (log_e(phi) + _extrapolate(fine, phi), _extrapolate(slopes, phi))
        res = bagnold_point(phi, eps, effect, switches, accuracy, rtol, max_solves, guess=guess, d=d)
        if res["status"] == "converged":
            fine.append((phi, math.log(res["pe_max"]) - log_e(phi)))
            slopes.append((phi, res["slope"]))
            if pred is not None and pred["status"] == "converged":
                shift.append((phi, math.log(res["pe_max"] / pred["pe_max"])))
        res["n_predictor_solves"] = 0 if pred is None else pred["n_solves"]
        res["wall_time"] = time.perf_counter() - start
        out[i] = res
    return out


def phi_chains(items: list, count: int) -> list[list]:
    """``(index, phi)`` pairs sorted by phi and cut into ``count`` contiguous chains of near-equal length (none empty)."""
    if isinstance(count, bool) or int(count) != count or count < 1:
        raise ValueError(f"chains must be a positive integer, got {count!r}")
    ordered = sorted(items, key=lambda it: it[1])
    cuts = np.array_split(np.arange(len(ordered)), min(int(count), max(len(ordered), 1)))
    return [[ordered[i] for i in cut] for cut in cuts if cut.size]
