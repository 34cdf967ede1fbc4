"""Which theory holds where: every model against the simulated grains, state by state, at 5 % and 20 %.

For each usable simulated state (``valid`` in the DEM reference: steady, homogeneous, size-converged) and
each model curve of :func:`granflow.dem.comparison.model_curves`, the model is read at the state's phi
(:func:`granflow.dem.comparison.model_at_states`: linear in phi between its grid points, never outside its
grid) and compared with the measured ``q`` = mu and Pe_max through the relative deviation

    delta = q_model / q_DEM - 1,     sigma_delta = (q_model / q_DEM) * sigma_DEM / q_DEM,

``sigma_DEM`` the standard error of the reference (block averages; at the size study's eps the error of the
1/N extrapolation). ``sigma_delta`` is the first-order propagation of the DEM error alone: the model curves
are deterministic, and their own numerical error (closed forms for the gas models; about 1 % for GITT at the
``standard`` preset, README "Accuracy presets") is not in it. The verdict at a tolerance ``t``:

* ``within`` (1): ``|delta| + 2 sigma_delta <= t``: within ``t`` even when the grains move by two
  standard errors against the model;
* ``outside`` (-1): ``|delta| - 2 sigma_delta > t``;
* ``undecided`` (0): the two-standard-error band of the grains straddles ``t``;
* ``no value`` (-2): the state is not valid or the model has no finite value there.

Outputs are dimensionless (ratios of like quantities).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from .comparison import _good, at_eps, model_at_states

__all__ = ["TOLERANCES", "SIGMAS", "WITHIN", "UNDECIDED", "OUTSIDE", "NO_VALUE", "VARIABLES", "verdict", "agreement",
           "validity_map", "summary_lines"]

#: the tolerances of the map (relative deviation of the model from the grains).
TOLERANCES = (0.05, 0.20)
#: standard errors of the grains a verdict must survive.
SIGMAS = 2.0
WITHIN, UNDECIDED, OUTSIDE, NO_VALUE = 1, 0, -1, -2
#: the compared quantities: name in the reference and the model curves -> label.
VARIABLES = {"mu": "mu", "pe": "Pe_max"}

_FLAGS = {"flag_values": np.array([NO_VALUE, OUTSIDE, UNDECIDED, WITHIN], dtype=np.int8),
          "flag_meanings": "no_value outside undecided within"}


def verdict(deviation, error, tolerance: float, sigmas: float = SIGMAS) -> np.ndarray:
    """The verdict (module docstring) of relative deviations ``deviation`` with standard errors ``error``.

    Parameters
    ----------
    deviation, error : array_like
        ``delta = q_model/q_DEM - 1`` and its standard error (NaN: no value).
    tolerance : float
        Relative tolerance ``t`` (0.05 for 5 %).
    sigmas : float
        Standard errors the verdict must survive.

    Returns
    -------
    numpy.ndarray of int8
        ``WITHIN``, ``OUTSIDE``, ``UNDECIDED`` or ``NO_VALUE`` per element.
    """
    deviation, error = np.broadcast_arrays(np.asarray(deviation, float), np.asarray(error, float))
    out = np.full(deviation.shape, UNDECIDED, dtype=np.int8)
    size = np.abs(deviation)
    band = sigmas * np.where(np.isfinite(error), error, 0.0)
    with np.errstate(invalid="ignore"):
        out[size + band <= tolerance] = WITHIN
        out[size - band > tolerance] = OUTSIDE
    out[~np.isfinite(deviation)] = NO_VALUE
    return out


def agreement(dem: xr.Dataset, curves: Mapping[str, xr.Dataset]) -> xr.Dataset:
    """Deviations and verdicts of every model curve at the states of one eps: dims ``(phi, model)``
    (verdicts also ``threshold``: the tolerances), ``phi`` the reference's full grid (states not valid: no value)."""
    dem = dem.squeeze("eps", drop=True) if "eps" in dem.dims else dem
    phi = dem["phi"].values
    names = list(curves)
    data = {}
    for var, label in VARIABLES.items():
        model = np.full((phi.size, len(names)), np.nan)
        for j, name in enumerate(names):
            states = model_at_states(dem, curves[name], var)
            index = np.searchsorted(phi, states["phi"].values)
            model[index, j] = states["model"].values
        measured = dem[var].where(_good_mask(dem)).values[:, None]
        ratio = model / measured
        deviation = ratio - 1.0
        error = np.abs(ratio) * dem[f"{var}_err"].values[:, None] / measured
        data[f"{var}_model"] = (("phi", "model"), model, {"long_name": f"{label} of the model at the simulated phi",
                                                          "units": "1"})
        data[f"{var}_deviation"] = (("phi", "model"), deviation, {
            "long_name": f"relative deviation of the model {label} from the grains", "units": "1",
            "description": f"{label}_model/{label}_DEM - 1"})
        data[f"{var}_deviation_err"] = (("phi", "model"), error, {
            "long_name": f"standard error of the relative deviation of {label}", "units": "1",
            "description": f"(model/DEM) {label}_err/{label}_DEM: the DEM standard error alone"})
        codes = np.stack([verdict(deviation, error, t) for t in TOLERANCES])
        data[f"{var}_verdict"] = (("threshold", "phi", "model"), codes, {
            "long_name": f"model {label} within the tolerance of the grains", "units": "1",
            "description": f"1: |delta| + {SIGMAS:g} sigma <= tolerance, -1: |delta| - {SIGMAS:g} sigma > tolerance, "
                           "0: undecided within the DEM error, -2: no model value or state not valid "
                           "(granflow.dem.agreement)", **_FLAGS})
        data[f"{var}_dem"] = ("phi", dem[var].values, dict(dem[var].attrs))
        data[f"{var}_dem_err"] = ("phi", dem[f"{var}_err"].values, dict(dem[f"{var}_err"].attrs))
    data["valid"] = ("phi", _good_mask(dem).values, {"long_name": "state used in the verdicts", "units": "1"})
    return xr.Dataset(data, coords={"phi": phi, "model": names, "threshold": list(TOLERANCES)})


def _good_mask(dem: xr.Dataset) -> xr.DataArray:
    """The usable states of one eps as a boolean array on the full phi grid (:func:`comparison._good`)."""
    kept = _good(dem)["phi"].values
    return xr.DataArray(np.isin(dem["phi"].values, kept), coords={"phi": dem["phi"].values}, dims="phi")


def validity_map(reference: xr.Dataset, curves_by_eps: Mapping[float, Mapping[str, xr.Dataset]]) -> xr.Dataset:
    """:func:`agreement` at every eps of ``curves_by_eps`` held by ``reference``: dims ``(eps, phi, model)``
    and ``threshold`` (the tolerances); a model absent at an eps has no value there. The model curves themselves
    are kept as ``mu_curve``, ``pe_curve`` on ``(eps, model, phi_curve)`` (the union of their grids)."""
    parts = []
    for eps, curves in curves_by_eps.items():
        dem = at_eps(reference, float(eps))
        if dem is None:
            continue
        part = agreement(dem, curves)
        if curves:
            stacked = xr.concat([c[list(VARIABLES)].expand_dims(model=[name]) for name, c in curves.items()], dim="model",
                                join="outer").rename({"phi": "phi_curve", **{v: f"{v}_curve" for v in VARIABLES}})
            part = part.merge(stacked, join="outer")
        parts.append(part.expand_dims(eps=[float(eps)]))
    out = xr.concat(parts, dim="eps", join="outer", fill_value={f"{v}_verdict": NO_VALUE for v in VARIABLES})
    for var, label in VARIABLES.items():
        if f"{var}_curve" in out:
            out[f"{var}_curve"].attrs = {"long_name": f"{label} of the model on its own phi grid", "units": "1",
                                         "description": "the curve the verdicts interpolate (granflow.dem.comparison.model_curves)"}
    if "phi_curve" in out.coords:
        out["phi_curve"].attrs = {"long_name": "packing fraction of the model curves", "units": "1"}
    for var in VARIABLES:
        out[f"{var}_verdict"] = out[f"{var}_verdict"].fillna(NO_VALUE).astype(np.int8)
        out[f"{var}_verdict"].attrs.update(parts[0][f"{var}_verdict"].attrs)
    out = out.transpose("threshold", "eps", "phi", "model", ...)
    out["valid"] = out["valid"].fillna(False).astype(bool)
    out["eps"].attrs = {"long_name": "coefficient of restitution", "units": "1"}
    out["phi"].attrs = {"long_name": "packing fraction", "units": "1"}
    out["model"].attrs = {"long_name": "model (granflow.dem.comparison.model_curves name)", "units": "1"}
    out["threshold"].attrs = {"long_name": "relative tolerance of the verdict", "units": "1"}
    out.attrs = {"title": "granflow validity map: which model is within 5 % and 20 % of the simulated grains",
                 "verdict_rule": f"within: |delta| + {SIGMAS:g} sigma_DEM <= t; outside: |delta| - {SIGMAS:g} sigma_DEM > t; "
                                 "else undecided (granflow.dem.agreement)"}
    return out


def summary_lines(ds: xr.Dataset, tolerance: float = 0.05) -> list[str]:
    """One line per model and quantity: at how many valid states (of how many with a model value) the model is
    within ``tolerance``, and at which phi per eps."""
    t = int(np.argmin(np.abs(ds["threshold"].values - tolerance)))
    lines = []
    for model in ds["model"].values:
        for var, label in VARIABLES.items():
            codes = ds[f"{var}_verdict"].isel(threshold=t).sel(model=model)
            have = int((codes != NO_VALUE).sum())
            hits = int((codes == WITHIN).sum())
            where = "; ".join(f"eps {float(e):g}: phi " + ", ".join(f"{float(p):g}" for p in codes.phi.values[row == WITHIN])
                              for e, row in zip(codes.eps.values, codes.values) if (row == WITHIN).any())
            lines.append(f"{model}, {label}: within {tolerance:.0%} at {hits} of {have} states" + (f" ({where})" if hits else ""))
    return lines
