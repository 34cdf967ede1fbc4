"""The master-curve analysis on simulated grains: the DEM flow curves below the Bagnold point.

The same analysis as the GITT flow curves (:func:`~granflow.analysis.master_curve.master_curve_dataset`:
``x0`` per phi, global ``x0``, collapse metric, collapse range) on the versioned DEM flow curves
(:func:`granflow.dem.reference.load_flow`), with ``Pe_max`` the simulated Bagnold value of the DEM
reference and ``mu(Pe_max)`` the driven state at ratio 1 (or the reference's, :func:`grain_master_curve`).
Only steady, homogeneous states enter (the others are NaN).

The simulated curves carry statistical errors, which the GITT curves do not: a curve that follows the
master law exactly still has a collapse metric of about its relative error. :func:`grain_master_curve`
stores that floor per phi (``collapse_noise``: the RMS over the curve of the relative error of
``y = mu/mu_max``), so that a metric above the threshold can be told apart from noise.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..dem.flow_curve import interpolate_log
from ..dem.reference import load_flow
from .master_curve import master_curve_dataset

__all__ = ["grain_flow_curves", "grain_master_curve", "NORMALISATIONS", "thinning"]


def grain_flow_curves(eps: float, flow: xr.Dataset | None = None) -> xr.Dataset | None:
    """The simulated flow curves at ``eps`` (exactly; None if not simulated), invalid states set to NaN."""
    flow = load_flow() if flow is None else flow
    if flow is None:
        return None
    match = np.flatnonzero(np.abs(flow["eps"].values - eps) < 1e-9)
    if not match.size:
        return None
    one = flow.isel(eps=int(match[0]))
    valid = one["valid"].astype(bool)
    out = one.copy()
    for name in ("pe", "mu", "mu_err", "tau", "pressure", "power_fluidisation"):
        out[name] = one[name].where(valid)
    return out


#: how mu(Pe_max) of the rescaled friction y = mu/mu(Pe_max) is taken (:func:`grain_master_curve`).
NORMALISATIONS = ("driven", "bagnold")


def grain_master_curve(eps: float, threshold: float = 0.05, flow: xr.Dataset | None = None,
                       normalise: str = "driven") -> xr.Dataset | None:
    """Master-curve analysis of the simulated flow curves at ``eps`` (module docstring), or None.

    ``normalise`` picks mu(Pe_max): ``"driven"`` (default) the driven state at ratio 1, the same driven fluid as
    the rest of its curve, so that the small bias of the driving's drag on mu (docs/dem.md §13, the driving
    check) cancels in y; ``"bagnold"`` the undriven Bagnold mu of the DEM reference. Pe_max is the reference's
    in both. A phi whose ratio-1 state is missing or flagged falls back to the reference.

    Adds ``collapse_noise`` (per phi, 1): ``sqrt(mean over the curve of (mu_err/mu)^2 + (mu_max_err/mu_max)^2)``,
    the collapse metric a curve lying exactly on the master law would show from the statistical errors alone.
    """
    if normalise not in NORMALISATIONS:
        raise ValueError(f"normalise must be one of {NORMALISATIONS}, got {normalise!r}")
    curves = grain_flow_curves(eps, flow)
    if curves is None:
        return None
    if normalise == "driven" and bool(np.any(np.isclose(curves["ratio"].values, 1.0))):
        top = curves.sel(ratio=1.0)
        ok = np.isfinite(top["mu"].values)
        curves["mu_max"] = ("phi", np.where(ok, top["mu"].values, curves["mu_max"].values))
        curves["mu_max_err"] = ("phi", np.where(ok, top["mu_err"].values, curves["mu_max_err"].values))
    out = master_curve_dataset(curves[["pe", "mu", "pe_max", "mu_max"]], threshold=threshold)
    rel = (curves["mu_err"] / curves["mu"]) ** 2 + (curves["mu_max_err"] / curves["mu_max"]) ** 2
    out["collapse_noise"] = ("phi", np.sqrt(rel.mean("ratio", skipna=True)).values,
                             {"units": "1", "long_name": "collapse metric of the statistical errors",
                              "description": "RMS over the curve of the relative standard error of mu/mu(Pe_max)"})
    out["mu_err"] = curves["mu_err"]
    out["y_err"] = (out["y"].dims, (out["y"] * np.sqrt(rel)).values,
                    {"units": "1", "long_name": "standard error of y", "description": "from mu_err and mu_max_err"})
    out = out.assign_coords(eps=float(curves["eps"]))
    out["mu_max"] = curves["mu_max"]
    out.attrs.update(title=f"granflow master-curve analysis of the simulated flow curves, eps = {eps:g}", model="dem",
                     normalise=normalise)
    return out


def thinning(grains: xr.Dataset, gitt: xr.Dataset, ratio: float = 0.3) -> xr.Dataset:
    """Shear thinning of the grains against GITT's below the Bagnold point: ``y/x`` at the same ``x``.

    On a Newtonian curve ``mu ~ Pe`` and ``y/x = 1``; the master law mu2/(1 + x0/x) (paper eqMupe) gives
    ``y/x = (1 + x0)/(x + x0) > 1`` for ``x < 1``, so ``y/x - 1`` measures how much a fluid has thinned between
    ``x`` and the Bagnold point. For every phi of ``grains`` (:func:`grain_master_curve`) that ``gitt``
    (a :func:`~granflow.analysis.master_curve.master_curve_dataset`) also holds, the grains' state at the
    nominal ``ratio`` gives ``x`` (measured) and ``y/x`` with its error, and GITT's ``y`` is interpolated
    in (ln x, ln y) to that ``x``.

    Returns
    -------
    xarray.Dataset
        Dims ``phi``: ``x``, ``y_over_x``, ``y_over_x_err`` (grains), ``y_over_x_gitt`` and ``excess_ratio`` =
        (y/x - 1)_grains / (y/x - 1)_GITT and its error (all 1).
    """
    phis = [float(p) for p in grains["phi"].values if np.any(np.isclose(gitt["phi"].values, p))]
    row = {name: [] for name in ("x", "y_over_x", "y_over_x_err", "y_over_x_gitt")}
    for phi in phis:
        one = grains.sel(phi=phi).sel(ratio=ratio, method="nearest")
        x, y, y_err = float(one["x"]), float(one["y"]), float(one["y_err"])
        g = gitt.sel(phi=phi, method="nearest")
        row["x"].append(x)
        row["y_over_x"].append(y / x)
        row["y_over_x_err"].append(y_err / x)
        row["y_over_x_gitt"].append(interpolate_log(x, g["x"].values, g["y"].values, reach=1.0) / x)
    attrs = {"x": ("x = Pe/Pe_max of the grains' state", "1"), "y_over_x": ("y/x of the grains", "1"),
             "y_over_x_err": ("standard error of y/x of the grains", "1"),
             "y_over_x_gitt": ("y/x of GITT at the grains' x (log-log interpolation)", "1")}
    out = xr.Dataset({k: ("phi", np.asarray(v), {"long_name": attrs[k][0], "units": attrs[k][1]})
                      for k, v in row.items()}, coords={"phi": phis})
    out["excess_ratio"] = ((out["y_over_x"] - 1) / (out["y_over_x_gitt"] - 1)).assign_attrs(
        long_name="thinning of the grains over GITT's", units="1", description="(y/x - 1) grains / (y/x - 1) GITT")
    out["excess_ratio_err"] = (out["y_over_x_err"] / np.abs(out["y_over_x_gitt"] - 1)).assign_attrs(
        long_name="standard error of excess_ratio", units="1", description="from the grains' error of y/x")
    out.attrs.update(ratio=float(ratio), description="shear thinning below the Bagnold point, grains against GITT "
                     "(granflow.analysis.grain_master_curve.thinning)")
    return out
