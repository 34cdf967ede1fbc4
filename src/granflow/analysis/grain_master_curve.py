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

from ..dem.reference import load_flow
from .master_curve import master_curve_dataset

__all__ = ["grain_flow_curves", "grain_master_curve", "NORMALISATIONS"]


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
