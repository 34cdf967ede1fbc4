"""The simulated Bagnold state against every model: extrema of mu(phi) and which model comes closest.

* **Model curves** (:func:`model_curves`): mu(phi) and Pe_max(phi) of each model at the DEM's eps, read
  from the pipeline's datasets: dilute elastic (variant full), sheared Enskog (total), inelastic Maxwell
  and BGK (bare pressure), each in both normalisations (docs/physics.md §A), and GITT at its reproduction
  setting and, where present, at each reconstruction of docs/liquid_gas.md. Pe_max of the gas models:
  sheared Enskog ``Pe(1) = (4/5) a*``; IMM and BGK ``(4/5) gammadot/nu_0`` (the BGK model is matched to
  the IMM's Bagnold shear rate); dilute elastic
  ``sqrt(pi)/(24 phi chi_CS sqrt(T-bar))`` with ``T-bar = T/(sigma^2 gammadot^2)``.
* **Extrema** (:func:`extrema`): the interior local maximum and minimum of mu(phi) over the homogeneous,
  steady DEM runs, each *significant* when it stands out from the extreme points on both sides of it by
  more than twice the combined standard error.
* **Distance** (:func:`model_distance`): RMS of ``ln(mu_model/mu_DEM)`` (and of ``ln Pe``) over the
  homogeneous steady runs of each regime: gas ``phi < 0.2``, dense gas ``0.2 <= phi < 0.4``, liquid
  ``phi >= 0.4`` (the regimes of the paper's recap figure). Model curves are interpolated linearly in
  phi; a regime a model does not cover (or has no finite value in) is NaN.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr

from ..extrema import locate_maximum
from ..hard_spheres import chi_cs
from ..io import read_dataset

__all__ = ["REGIMES", "at_eps", "model_curves", "extrema", "model_at_states", "model_distance", "comparison_table"]

#: phi ranges [lo, hi) of the regimes compared.
REGIMES = {"gas": (0.0, 0.2), "dense_gas": (0.2, 0.4), "liquid": (0.4, 0.64)}

_GAS = {"dilute_elastic": "full", "sheared_enskog": "total", "maxwell": "bare", "bgk": "bare"}


def _gas_pe(model: str, ds: xr.Dataset) -> xr.DataArray:
    if model == "sheared_enskog":
        return ds["pe_max_1"]
    if model in ("maxwell", "bgk"):
        return 0.8 * ds["shear_rate"]
    phi = ds["phi"]
    return np.sqrt(np.pi) / (24.0 * phi * chi_cs(phi) * np.sqrt(ds["temperature"]))


def at_eps(ds: xr.Dataset, eps: float) -> xr.Dataset | None:
    """``ds`` at exactly this eps (to 1e-9), or None when the dataset does not hold it."""
    match = np.flatnonzero(np.abs(np.atleast_1d(ds["eps"].values) - eps) < 1e-9)
    return ds.isel(eps=int(match[0])) if match.size else None


#: reconstructions that are the same reading as a GITT curve of the scenes (docs/liquid_gas.md §2): merged into it.
_SAME_READING = {"printed": "GITT (reproduction)", "consistent": "GITT (consistent, kappa = 3/2)"}


def model_curves(paths: Mapping[str, str], eps: float) -> dict[str, xr.Dataset]:
    """``name -> Dataset(mu(phi), pe(phi))`` of every model whose file is in ``paths``.

    ``paths`` keys: the gas-model names, ``gitt`` (a Bagnold dataset, effect full), ``gitt_consistent`` (the
    same with the consistent power balance kappa = 3/2, docs/physics.md §4.6) and any number of keys starting with
    ``reconstructions`` (datasets with a ``reconstruction`` dimension holding ``mu`` and ``pe_max``, e.g. the
    study's and an extra set's). A reconstruction that is the same reading as a GITT curve (``printed``,
    ``consistent``) is merged into it on the union of the phi grids (the first file's value where both have one).
    A dataset that does not hold this eps (to 1e-9) is left out, never replaced by its nearest eps.
    """
    curves = {}
    for model, variant in _GAS.items():
        if model not in paths:
            continue
        ds = at_eps(read_dataset(paths[model]), eps)
        if ds is None:
            continue
        ds = ds.sel(variant=variant)
        for convention in ds.convention.values:
            one = ds.sel(convention=convention)
            curves[f"{model} ({convention})"] = xr.Dataset({"mu": one["mu"], "pe": _gas_pe(model, one)})
    for key, name in (("gitt", "GITT (reproduction)"), ("gitt_consistent", "GITT (consistent, kappa = 3/2)")):
        if key in paths and (ds := at_eps(read_dataset(paths[key]), eps)) is not None:
            ok = ds["converged"].astype(bool)
            curves[name] = xr.Dataset({"mu": ds["mu"].where(ok), "pe": ds["pe_max"].where(ok)})
    for key in sorted(k for k in paths if k.startswith("reconstructions")):
        if (ds := at_eps(read_dataset(paths[key]), eps)) is None:
            continue
        for rec in ds["reconstruction"].values:
            one = ds.sel(reconstruction=rec)
            ok = one["converged"].astype(bool) if "converged" in one else True
            curve = xr.Dataset({"mu": one["mu"].where(ok), "pe": one["pe_max"].where(ok)})
            curve = curve.drop_vars([c for c in curve.coords if c != "phi"])
            name = _SAME_READING.get(str(rec), f"GITT ({rec})")
            curves[name] = curves[name].drop_vars([c for c in curves[name].coords if c != "phi"]).combine_first(curve) \
                if name in curves else curve
    return {k: v.drop_vars([c for c in v.coords if c != "phi"]) for k, v in curves.items()}


def _good(dem: xr.Dataset) -> xr.Dataset:
    """The states a verdict uses: ``valid`` where the dataset has it (the reference: steady, homogeneous,
    size-converged), else homogeneous and steady; missing flags (NaN padding) count as not usable."""
    ok = dem["valid"].fillna(False).astype(bool) if "valid" in dem else \
        dem["homogeneous"].fillna(False).astype(bool) & dem["steady"].fillna(False).astype(bool)
    return dem.where(ok, drop=True)


def extrema(dem: xr.Dataset) -> dict[str, dict]:
    """Interior extrema of mu(phi) over the usable states (one eps; :func:`_good`).

    The maximum is the highest interior local maximum (:func:`granflow.analysis.liquid_gas.locate_maximum`,
    the finder of the GITT liquid-gas maximum, refined by a parabola), the minimum the lowest interior
    local minimum (the same finder on ``-mu``). An extremum is *significant* when it differs from the
    farthest-off point on each side of it (the lowest on each side of a maximum, the highest on each side
    of a minimum) by more than twice their combined standard error; ``margin`` is the smaller of the two
    distances in standard errors.
    """
    good = _good(dem.squeeze("eps", drop=True) if "eps" in dem.dims else dem)
    mu, err, phi = good["mu"].values, good["mu_err"].values, good["phi"].values
    out = {}
    for kind, sign in (("maximum", 1.0), ("minimum", -1.0)):
        found = locate_maximum(phi, sign * mu)
        entry = {"phi": float(found["phi_max"]), "mu": float(sign * found["mu_max"]), "interior": bool(found["interior"]),
                 "significant": False, "margin": 0.0}
        if found["interior"]:
            i = int(np.flatnonzero(phi == found["phi_max_grid"])[0])
            margins = []
            for side in (slice(0, i), slice(i + 1, None)):
                j = np.arange(phi.size)[side][int(np.argmin(sign * mu[side]))]
                margins.append(sign * (mu[i] - mu[j]) / np.hypot(err[i], err[j]))
            entry.update(margin=float(min(margins)), significant=bool(min(margins) > 2.0))
        out[kind] = entry
    return out


def model_at_states(dem: xr.Dataset, curve: xr.Dataset, variable: str = "mu") -> xr.Dataset:
    """The model's ``variable`` (``mu`` or ``pe``) at each usable DEM state (:func:`_good`) beside the measured
    value and its standard error: ``phi``, ``measured``, ``measured_err``, ``model`` (linear in phi between the
    model's grid points; NaN outside the model's range or where it has no finite value)."""
    good = _good(dem.squeeze("eps", drop=True) if "eps" in dem.dims else dem)
    phi = good["phi"].values
    model = curve[variable].dropna("phi")
    values = np.full(phi.size, np.nan)
    if model.sizes["phi"]:
        inside = (phi >= float(model.phi.min())) & (phi <= float(model.phi.max()))
        values[inside] = np.interp(phi[inside], model.phi.values, model.values)
    return xr.Dataset({"measured": ("phi", good[variable].values), "measured_err": ("phi", good[f"{variable}_err"].values),
                       "model": ("phi", values)}, coords={"phi": phi})


def model_distance(dem: xr.Dataset, curve: xr.Dataset, variable: str = "mu") -> dict[str, float]:
    """RMS of ``ln(model/DEM)`` of ``variable`` (``mu`` or ``pe``) per regime (module docstring)."""
    states = model_at_states(dem, curve, variable)
    phi, measured, values = states["phi"].values, states["measured"].values, states["model"].values
    out = {}
    for regime, (lo, hi) in REGIMES.items():
        inside = (phi >= lo) & (phi < hi) & np.isfinite(values)
        if not inside.any():
            out[regime] = float("nan")
            continue
        with np.errstate(invalid="ignore", divide="ignore"):
            out[regime] = float(np.sqrt(np.mean(np.log(values[inside] / measured[inside]) ** 2)))
    return out


def comparison_table(dem: xr.Dataset, curves: Mapping[str, xr.Dataset]) -> xr.Dataset:
    """Rows: the DEM extrema, then per regime the model closest in mu and in Pe_max (with its RMS)."""
    eps = float(np.atleast_1d(dem["eps"].values)[0])
    rows = []
    for kind, found in extrema(dem).items():
        rows.append((f"dem_mu_{kind}", f"an interior {kind} of the simulated Bagnold mu(phi) at eps = {eps:g}",
                     found["phi"], "interior, significant" if found["significant"] else
                     ("interior, within errors" if found["interior"] else "none inside the grid"),
                     f"mu = {found['mu']:.4f} at phi = {found['phi']:.3f} (parabola through the grid extremum); "
                     f"{found['margin']:.1f} standard errors from the extreme points on either side"))
    for variable, label in (("mu", "mu"), ("pe", "Pe_max")):
        distances = {name: model_distance(dem, curve, variable) for name, curve in curves.items()}
        for regime in REGIMES:
            ranked = sorted(((d[regime], name) for name, d in distances.items() if np.isfinite(d[regime])))
            if not ranked:
                continue
            best, name = ranked[0]
            detail = "; ".join(f"{n}: {v:.3f}" for v, n in ranked)
            rows.append((f"dem_closest_{variable}_{regime}", f"model closest to the DEM {label} in the {regime.replace('_', ' ')}",
                         best, name, f"RMS of ln({label}_model/{label}_DEM): {detail}"))
    names = ("key", "statement", "value", "result", "detail")
    cols = list(zip(*rows))
    return xr.Dataset({n: ("claim", np.array(c, dtype=float if n == "value" else str)) for n, c in zip(names, cols)},
                      attrs={"title": f"granflow DEM against the models, eps = {eps:g}",
                             "regimes": "; ".join(f"{k}: {lo} <= phi < {hi}" for k, (lo, hi) in REGIMES.items())})
