"""Finite-size study of the simulated Bagnold state: mu and Pe_max against the box, extrapolated in 1/N.

For homogeneous simple shear the leading finite-size correction of a bulk average is of order 1/N
(fluctuation corrections to ensemble averages in periodic boxes; Lebowitz & Percus, Phys. Rev. 124,
1673 (1961)), so each quantity is fitted as ``q(N) = q_inf + b / N`` by weighted least squares over the
homogeneous, steady boxes of each phi (docs/dem.md §9). With two boxes the fit is exact and its error the
propagated one; with three or more the residuals give ``chi2`` per degree of freedom.

A phi is *size-converged* at the production box when ``|mu(L) - mu_inf|`` is within twice their
combined standard error (``mu_inf`` and ``mu(L)`` are correlated; the combined error used is the
larger of the two, a conservative choice). The verdict reads mu, the quantity the extrema and the claims
judge; the shifts of Pe_max, P and T (``<q>_size_shift``, in errors, and ``<q>_size_change``, relative) are
reported beside it: their errors are so small (1e-3 relative) that a 1 % finite-size change is several
errors, far below any difference between the models.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

__all__ = ["size_study", "extrapolate_inverse_n", "SIZE_QUANTITIES"]

#: quantities extrapolated in 1/N.
SIZE_QUANTITIES = ("mu", "pe", "pressure", "temperature")


def extrapolate_inverse_n(n, values, errors) -> tuple[float, float, float, float]:
    """Weighted fit ``q = q_inf + b/N``; returns ``(q_inf, q_inf_err, b, chi2_per_dof)``.

    Parameters
    ----------
    n, values, errors : array_like
        Particle counts, measured values and their standard errors (at least two points).

    Returns
    -------
    tuple of float
        ``chi2_per_dof`` is NaN for two points (an exact fit). All NaN with fewer than two points.
    """
    n, y, e = (np.asarray(a, dtype=float) for a in (n, values, errors))
    ok = np.isfinite(y) & np.isfinite(e) & (e > 0)
    n, y, e = n[ok], y[ok], e[ok]
    if n.size < 2:
        return (float("nan"),) * 4
    a = np.column_stack([np.ones_like(n), 1.0 / n]) / e[:, None]
    coef, *_ = np.linalg.lstsq(a, y / e, rcond=None)
    cov = np.linalg.inv(a.T @ a)
    dof = n.size - 2
    chi2 = float(np.sum(((y - coef[0] - coef[1] / n) / e) ** 2) / dof) if dof > 0 else float("nan")
    return float(coef[0]), float(np.sqrt(cov[0, 0])), float(coef[1]), chi2


def size_study(datasets: Sequence[xr.Dataset], production_box: float) -> xr.Dataset:
    """The per-box states of one eps (one assembled dataset per box) -> dims ``(box, phi)`` plus the fit.

    Returns
    -------
    xarray.Dataset
        Per box: ``mu``, ``pe``, ``pressure``, ``temperature`` (+ ``_err``), ``n_particles``,
        ``homogeneous``, ``steady``, ``power_balance``; per phi: ``<q>_inf`` (+ ``_err``),
        ``<q>_slope`` (the ``b`` of ``b/N``), ``<q>_chi2``, ``<q>_boxes_used``, ``<q>_size_shift`` (the
        production box's value minus ``q_inf``, in standard errors), ``<q>_size_change`` (relative) and
        ``size_converged`` (mu within 2 errors at the production box).
    """
    boxes = [float(ds.attrs["protocol_box"]) for ds in datasets]
    order = np.argsort(boxes)
    stacked = xr.concat([datasets[i].squeeze("eps") for i in order], dim="box", join="outer",
                        combine_attrs="drop_conflicts", coords="minimal", compat="override")
    stacked = stacked.assign_coords(box=("box", np.asarray(boxes)[order],
                                         {"long_name": "box edge L", "units": "sigma"}))
    keep = [*SIZE_QUANTITIES, *(f"{q}_err" for q in SIZE_QUANTITIES), "n_particles", "homogeneous", "steady",
            "power_balance", "power_balance_err", "density_contrast"]
    out = stacked[[k for k in keep if k in stacked]]
    good = (out["homogeneous"].fillna(False).astype(bool) & out["steady"].fillna(False).astype(bool))
    converged = np.ones(out.sizes["phi"], dtype=bool)
    production = int(np.argmin(np.abs(out["box"].values - production_box)))
    for q in SIZE_QUANTITIES:
        rows = []
        for k in range(out.sizes["phi"]):
            use = good.values[:, k]
            fit = extrapolate_inverse_n(out["n_particles"].values[use, k], out[q].values[use, k],
                                        out[f"{q}_err"].values[use, k])
            value, err = out[q].values[production, k], out[f"{q}_err"].values[production, k]
            shift = (value - fit[0]) / max(err, fit[1]) if np.isfinite(fit[0]) else np.nan
            rows.append((*fit, int(use.sum()), shift))
            change = (value / fit[0] - 1.0) if np.isfinite(fit[0]) else np.nan
            rows[-1] = (*rows[-1], change)
            if q == "mu":
                converged[k] &= bool(np.isfinite(shift) and abs(shift) <= 2.0 and use[production])
        cols = np.array(rows, dtype=float).T
        out[f"{q}_inf"] = ("phi", cols[0], {"long_name": f"{q} extrapolated to N -> infinity", "units": "1",
                                            "description": "weighted fit q = q_inf + b/N over the homogeneous steady boxes"})
        out[f"{q}_inf_err"] = ("phi", cols[1], {"long_name": f"standard error of {q}_inf", "units": "1"})
        out[f"{q}_slope"] = ("phi", cols[2], {"long_name": f"b of {q} = {q}_inf + b/N", "units": "1"})
        out[f"{q}_chi2"] = ("phi", cols[3], {"long_name": f"chi2 per degree of freedom of the {q} fit", "units": "1"})
        out[f"{q}_boxes_used"] = ("phi", cols[4].astype(np.int64), {"long_name": "homogeneous steady boxes fitted",
                                                                    "units": "1"})
        out[f"{q}_size_shift"] = ("phi", cols[5], {
            "long_name": f"{q} at the production box minus {q}_inf, in standard errors", "units": "1"})
        out[f"{q}_size_change"] = ("phi", cols[6], {
            "long_name": f"{q} at the production box over {q}_inf, minus 1", "units": "1"})
    out["size_studied"] = ("phi", out["mu_boxes_used"].values >= 2, {
        "long_name": "phi run in at least two homogeneous steady boxes", "units": "1"})
    out["size_converged"] = ("phi", converged, {
        "long_name": "production-box mu within 2 standard errors of the 1/N extrapolation", "units": "1",
        "description": "a phi without a homogeneous production box, or with fewer than two fitted boxes, is not converged"})
    out.attrs = {"title": f"granflow DEM size study, eps = {float(stacked.eps):g}", "production_box": float(production_box),
                 "finite_size_law": "q(N) = q_inf + b/N (docs/dem.md)",
                 **{k: v for k, v in datasets[0].attrs.items() if k.startswith("protocol_") and k not in
                    ("protocol_box", "protocol_sample_strain")}}
    return out
