"""The claims table's second verdict: what the simulated grains say of each statement they can judge.

The DEM reference (:func:`granflow.dem.reference.load`; docs/dem.md) is the same physical system every
model describes. A statement about the rheology (where mu(phi) has its extrema, whether the liquid
branch falls, whether Pe_max decreases, what the Bagnold point is as phi -> 0, which normalisation of
the gas models is right) is judged on the valid simulated states (steady, homogeneous, size-converged):
columns ``dem_value``, ``dem_result`` (PASS, FAIL, or ``-`` where the grains cannot judge: a
statement comparing two models, or about a regime the simulation does not reach) and ``dem_detail``.

Significance: an extremum counts when it stands out by more than two combined standard errors from
the extreme points on either side (:func:`granflow.dem.comparison.extrema`); a rise or a fall counts
when it exceeds two combined standard errors.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

import numpy as np
import xarray as xr

from .dem.comparison import at_eps, extrema
from .gitt.bagnold import pe_max_enskog

__all__ = ["judge_with_grains", "GRAIN_CHECKS"]

_NOT_JUDGED = (np.nan, "-", "")


def _eps(ref: xr.Dataset, eps: float) -> xr.Dataset | None:
    """The valid states of one eps (exactly that eps), or None."""
    one = at_eps(ref, eps)
    return None if one is None else one.where(one["valid"].astype(bool), drop=True)


def _extrema(ref, eps):
    one = _eps(ref, eps)
    return None if one is None or one.sizes["phi"] < 3 else extrema(one)


def _top_set(one: xr.Dataset, phi_top: float) -> tuple[float, float]:
    """The phi range around the interior maximum at ``phi_top`` over which mu stays within two combined errors of
    the highest state there: where the maximum can be, given the errors (a flat top is located no better)."""
    phi, mu, err = one.phi.values, one.mu.values, one.mu_err.values
    near = int(np.argmin(np.abs(phi - phi_top)))
    left, right = max(near - 1, 0), min(near + 2, phi.size)
    top = left + int(np.argmax(mu[left:right]))                        # the highest grid state at the maximum
    lo = hi = top
    while lo > 0 and mu[top] - mu[lo - 1] <= 2.0 * np.hypot(err[top], err[lo - 1]):
        lo -= 1
    while hi < phi.size - 1 and mu[top] - mu[hi + 1] <= 2.0 * np.hypot(err[top], err[hi + 1]):
        hi += 1
    return float(phi[lo]), float(phi[hi])


def _maximum_near_040(eps_values):
    """Interior significant maximum within 0.05 of phi = 0.40, and mu falls above it, at every eps.

    Where the maximum is, is read from the top set (:func:`_top_set`): inside 0.35-0.45 it holds, outside it
    fails, and a top set that straddles an edge of the window gives no verdict."""
    def check(ref, row, models):
        parts, verdicts, first = [], [], np.nan
        for eps in eps_values:
            found, one = _extrema(ref, eps), _eps(ref, eps)
            if found is None:
                return _NOT_JUDGED
            top = found["maximum"]
            last = one.isel(phi=-1)
            lo, hi = _top_set(one, top["phi"])
            falls = bool(top["interior"] and (top["mu"] - float(last.mu)) > 2.0 * float(last.mu_err))
            shape = bool(top["interior"] and top["significant"] and falls)
            if not shape or hi < 0.35 - 1e-9 or lo > 0.45 + 1e-9:
                verdicts.append(False)
            else:
                verdicts.append(True if (lo >= 0.35 - 1e-9 and hi <= 0.45 + 1e-9) else "-")
            first = top["phi"] if np.isnan(first) else first
            parts.append(f"eps={eps:g}: maximum mu {top['mu']:.4f} at phi {top['phi']:.3f} (interior {top['interior']}, "
                         f"{top['margin']:.1f} errors; within 2 errors of it from phi {lo:g} to {hi:g}), "
                         f"mu {float(last.mu):.4f} at phi {float(last.phi):g}")
        ok = False if False in verdicts else ("-" if "-" in verdicts else True)
        text = "; ".join(parts) + ("; no verdict: the top of mu(phi) straddles an edge of 0.40 +- 0.05" if ok == "-" else "")
        return first, ok, text
    return check


def _minimum_near_020(ref, row, models):
    found = _extrema(ref, 0.85)
    if found is None:
        return _NOT_JUDGED
    low = found["minimum"]
    ok = bool(low["interior"] and low["significant"] and 0.15 < low["phi"] < 0.25)
    return low["phi"], ok, (f"simulated mu(phi) at eps = 0.85: minimum {low['mu']:.4f} at phi {low['phi']:.3f} "
                            f"(interior {low['interior']}, {low['margin']:.1f} errors from the highest points on either side)")


def _minima_close(ref, row, models):
    found = [_extrema(ref, e) for e in (0.85, 0.9)]
    if any(f is None for f in found):
        return _NOT_JUDGED
    a, b = (f["minimum"] for f in found)
    if not (a["interior"] and b["interior"]):
        return np.nan, False, f"no interior minimum of the simulated mu at eps = {'0.85' if not a['interior'] else '0.9'}"
    diff = abs(a["phi"] - b["phi"])
    return diff, bool(diff < 0.05), (f"phi of the simulated minimum: {a['phi']:.3f} (eps 0.85, {a['margin']:.1f} errors), "
                                     f"{b['phi']:.3f} (eps 0.9, {b['margin']:.1f} errors)")


def _liquid_branch_falls(ref, row, models):
    """The gas theory breaks down where the simulated mu turns down: mu falls above phi = 0.45 at every eps."""
    parts, ok = [], True
    for eps in ref["eps"].values:
        one = _eps(ref, float(eps))
        hi = one.where(one.phi >= 0.45 - 1e-9, drop=True)
        if hi.sizes["phi"] < 2:
            continue
        drop = float(hi.mu[0] - hi.mu[-1])
        err = float(np.hypot(hi.mu_err[0], hi.mu_err[-1]))
        ok &= drop > 2.0 * err
        parts.append(f"eps={float(eps):g}: mu {float(hi.mu[0]):.4f} at {float(hi.phi[0]):g} -> {float(hi.mu[-1]):.4f} "
                     f"at {float(hi.phi[-1]):g} ({drop / err:.1f} errors)")
    return (float(len(parts)), bool(ok and parts), "simulated liquid branch: " + "; ".join(parts)) if parts else _NOT_JUDGED


def _pe_decreasing(ref, row, models):
    fractions, parts = [], []
    for eps in ref["eps"].values:
        one = _eps(ref, float(eps))
        steps = one.pe.diff("phi")
        frac = float((steps < 0).mean())
        fractions.append(frac)
        parts.append(f"eps={float(eps):g}: {frac:.2f}")
    worst = min(fractions)
    return worst, worst == 1.0, "fraction of phi steps where the simulated Pe_max decreases: " + ", ".join(parts)


def _kappa(row: Mapping) -> float:
    found = re.search(r"kappa=([0-9.]+)", row.get("setting", ""))
    return float(found.group(1)) if found else 1.0


def _enskog_point_dilute(ref, row, models):
    """As phi -> 0 the Bagnold point is the Enskog one: the simulated Pe_max at the smallest phi against
    the Enskog-only ``sqrt(4 kappa Gamma_d/(5 eta*_E))`` with the row's kappa, at eps = 0.99."""
    one = _eps(ref, 0.99)
    if one is None or one.sizes["phi"] == 0:
        return _NOT_JUDGED
    first = one.isel(phi=0)
    kappa = _kappa(row)
    pe_e = float(pe_max_enskog(float(first.phi), 0.01, kappa))
    ratio = float(first.pe) / pe_e
    err = float(first.pe_err) / pe_e
    return ratio, bool(abs(ratio - 1.0) <= max(2.0 * err, 0.02)), (
        f"simulated Pe_max / Enskog-only Pe_max (kappa = {kappa:g}) at phi = {float(first.phi):g}, eps = 0.99: "
        f"{ratio:.3f} +- {err:.3f}")


def _normalisation(ref, row, models):
    """The gas models' normalisation: sheared Enskog mu in the row's convention against the simulated mu
    at the smallest valid phi and the most elastic eps."""
    convention = row.get("convention", "-")
    if convention in ("-", "") or "sheared_enskog" not in models:
        return _NOT_JUDGED
    eps = float(ref["eps"].max())
    one = _eps(ref, eps)
    first = one.isel(phi=0)
    see = models["sheared_enskog"].sel(convention=convention, variant="total")
    model = float(see.mu.sel(eps=eps, method="nearest").interp(phi=float(first.phi)))
    ratio = model / float(first.mu)
    err = float(first.mu_err) / float(first.mu)
    return ratio, bool(abs(ratio - 1.0) <= max(2.0 * err, 0.02)), (
        f"sheared Enskog mu ({convention}) / simulated mu at phi = {float(first.phi):g}, eps = {eps:g}: "
        f"{ratio:.3f} (simulated relative error {err:.3f})")


def _master(models, eps: float):
    """The master-curve analysis of the simulated flow curves at eps (``models["grain_master"][eps]``), or None."""
    return models.get("grain_master", {}).get(eps)


def _collapsed(mc) -> np.ndarray:
    """Per phi: collapse metric within the threshold combined in quadrature with the metric of the statistical
    errors alone (a curve at the threshold, seen through independent noise, shows that metric)."""
    thr = float(mc.attrs.get("threshold", 0.05))
    return mc.collapse_metric.values <= np.hypot(thr, mc.collapse_noise.values)


def _unresolved(mc, mask) -> bool:
    """The statistical floor of the collapse metric exceeds the threshold on one of the curves: a collapse at the
    threshold's level cannot be resolved by these simulations (no verdict)."""
    return bool(np.any(mc.collapse_noise.values[mask] > float(mc.attrs.get("threshold", 0.05))))


def _metrics_text(mc, mask) -> str:
    return ", ".join(f"{float(p):.2f}: {float(m):.3f} (noise {float(n):.3f})" for p, m, n in
                     zip(mc.phi.values[mask], mc.collapse_metric.values[mask], mc.collapse_noise.values[mask]))


def _grain_collapse_085(ref, row, models):
    """The simulated curves collapse for phi in [0.10, 0.35] at eps = 0.85 (:func:`_collapsed`)."""
    mc = _master(models, 0.85)
    if mc is None:
        return _NOT_JUDGED
    inside = (mc.phi.values >= 0.10 - 1e-9) & (mc.phi.values <= 0.35 + 1e-9) & np.isfinite(mc.collapse_metric.values)
    if not inside.any():
        return _NOT_JUDGED
    ok = "-" if _unresolved(mc, inside) else bool(_collapsed(mc)[inside].all())
    return float(np.max(mc.collapse_metric.values[inside])), ok, (
        f"simulated collapse metric per phi in [0.10, 0.35] (threshold {float(mc.attrs.get('threshold', 0.05)):g} "
        f"combined with each curve's statistical floor): {_metrics_text(mc, inside)}; grains' x0 = "
        f"{float(mc.x0_global):.3g} +- {float(mc.x0_global_err):.2g}"
        + ("; no verdict: a statistical floor above the threshold" if ok == "-" else ""))


def _grain_collapse_099(ref, row, models):
    """At eps = 0.99 the simulated curves below phi = 0.40 collapse and the phi = 0.40 curve is worse than each."""
    mc = _master(models, 0.99)
    if mc is None:
        return _NOT_JUDGED
    phi, metric = mc.phi.values, mc.collapse_metric.values
    interior = (phi < 0.40 - 1e-9) & np.isfinite(metric)
    end = np.abs(phi - 0.40) < 1e-9
    if not interior.any() or not end.any():
        return _NOT_JUDGED
    ok = "-" if _unresolved(mc, interior | end) else bool(_collapsed(mc)[interior].all()
                                                         and metric[end][0] > metric[interior].max())
    return float(metric[interior].max()), ok, (
        f"simulated collapse metric below phi = 0.40: {_metrics_text(mc, interior)}; at 0.40: "
        f"{_metrics_text(mc, end)} (must be worse than every one below)"
        + ("; no verdict: a statistical floor above the threshold" if ok == "-" else ""))


def _grain_mu_increasing(eps: float):
    """mu rises with Pe/Pe_max along every simulated flow curve: no step falls by more than two combined
    errors, and each curve rises from its first to its last point by more than two."""
    def check(ref, row, models):
        mc = _master(models, eps)
        if mc is None:
            return _NOT_JUDGED
        good, bad = 0, []
        for phi in mc.phi.values:
            one = mc.sel(phi=phi)
            ok = np.isfinite(one.mu.values)
            mu, err = one.mu.values[ok], one.mu_err.values[ok]
            if mu.size < 2:
                continue
            steps = np.diff(mu) / np.hypot(err[1:], err[:-1])
            rises = bool(steps.min() > -2.0 and (mu[-1] - mu[0]) > 2.0 * np.hypot(err[-1], err[0]))
            good += rises
            if not rises:
                bad.append(f"{float(phi):g}")
        total = good + len(bad)
        if not total:
            return _NOT_JUDGED
        return good / total, not bad, (f"fraction of simulated flow curves at eps = {eps:g} whose mu rises with "
                                       "Pe/Pe_max (no step down by 2 errors, overall rise above 2)"
                                       + (f"; not at phi = {', '.join(bad)}" if bad else ""))
    return check


#: claim key -> check(reference, table row, model datasets) -> (value, passed, detail).
GRAIN_CHECKS = {
    "lun_minimum": _minimum_near_020,
    "see_minima": _minima_close,
    "see_rises": _liquid_branch_falls,
    "dilute_limit": _normalisation,
    "gitt_mu_max_085": _maximum_near_040((0.85,)),
    "gitt_mu_max_099": _maximum_near_040((0.99,)),
    "gitt_mu_max_reconstructions": _maximum_near_040((0.85, 0.99)),
    "gitt_pe_decreasing": _pe_decreasing,
    "gitt_enskog_meets_full": _enskog_point_dilute,
    "master_collapse_085": _grain_collapse_085,
    "master_collapse_099": _grain_collapse_099,
    "mu_increasing_085": _grain_mu_increasing(0.85),
    "mu_increasing_099": _grain_mu_increasing(0.99),
    # the same statements under a calibration of GITT (granflow.claims.calibration_claims): the grains judge the
    # statement, not the model
    "calibration_mu_max": _maximum_near_040((0.85, 0.99)),
    "calibration_pe_decreasing": _pe_decreasing,
}


def _check_for(key: str):
    base = key.split("[")[0]
    if base.startswith("gitt_mu_max_085"):
        return GRAIN_CHECKS["gitt_mu_max_085"]
    return GRAIN_CHECKS.get(base)


def judge_with_grains(table: xr.Dataset, reference: xr.Dataset, models: Mapping[str, xr.Dataset]) -> xr.Dataset:
    """``table`` (:func:`granflow.claims.claims_table`) with the columns ``dem_value``, ``dem_result``, ``dem_detail``.

    ``models`` holds the model datasets a check compares with (``sheared_enskog``) and, under ``grain_master``,
    the master-curve analyses of the simulated flow curves by eps
    (:func:`granflow.analysis.grain_master_curve.grain_master_curve`)."""
    values, results, details = [], [], []
    names = [n for n in table.data_vars]
    for i in range(table.sizes["claim"]):
        row = {n: str(table[n].values[i]) for n in names}
        check = _check_for(row["key"])
        value, passed, detail = check(reference, row, models) if check else _NOT_JUDGED
        values.append(float(value))
        results.append(passed if isinstance(passed, str) else ("PASS" if passed else "FAIL"))
        details.append(detail)
    out = table.copy()
    out["dem_value"] = ("claim", np.array(values, dtype=float))
    out["dem_result"] = ("claim", np.array(results, dtype=str))
    out["dem_detail"] = ("claim", np.array(details, dtype=str))
    return out
