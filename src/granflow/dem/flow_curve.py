"""Simulated flow curves below the Bagnold point: driven states at ``Pe = ratio Pe_max`` and their assembly.

Each state of a flow curve (docs/dem.md §13) is a driven LAMMPS run at ``Pe = ratio Pe_max`` set up by
:mod:`granflow.dem.driven_run`; this module holds their analysis only, which a run does not hash: an edit
here reruns the assemblies, not the simulations (workflow/rules/dem.smk).

The assembled flow curves (:func:`flow_curve_dataset`) carry the names of the GITT flow curves
(``pe``, ``mu``, ``tau``, ``pressure``, ``power_fluidisation``, dims ``phi``, ``ratio``) plus the
temperature, the standard errors and the steady and homogeneous flags, so that the master-curve
analysis runs on both unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from .steady_state import resummarise

__all__ = ["flow_curve_dataset", "interpolate_log", "FLOW_VARIABLES"]

#: state variables of a flow curve (each with its ``_err``), as in the GITT flow curves where they exist.
FLOW_VARIABLES = ("pe", "mu", "tau", "pressure", "power_fluidisation", "temperature", "tau_kinetic",
                  "tau_contact", "pressure_kinetic", "pressure_contact", "power_balance", "power_balance_dashpot")
_FLAGS = ("steady", "homogeneous", "n_particles", "sampled_strain", "relaxation_strain", "wall_time", "gammadot")


def _current(state: xr.Dataset) -> xr.Dataset:
    """A driven state analysed again from its raw series when it carries them (:func:`resummarise`)."""
    return resummarise(state) if "series_temperature" in state else state


def flow_curve_dataset(states: Sequence[xr.Dataset], reference: xr.Dataset) -> xr.Dataset:
    """Driven state files of one eps -> a flow-curve Dataset with dims ``(phi, ratio)``.

    ``pe_max`` and ``mu_max`` are the simulated Bagnold values of ``reference`` (with errors);
    ``ratio_measured = pe / pe_max`` is the ratio the run reached (the driving's T_b is an estimate). States
    that carry their raw series are analysed again with the current analysis (no new simulation).
    """
    if not states:
        raise ValueError("no driven states")
    states = [_current(ds) for ds in states]
    eps = float(states[0].attrs["driven_eps"])
    phis = sorted({float(ds.attrs["driven_phi"]) for ds in states})
    ratios = sorted({float(ds.attrs["driven_ratio"]) for ds in states})
    shape = (len(phis), len(ratios))
    names = [*FLOW_VARIABLES, *(f"{v}_err" for v in FLOW_VARIABLES), *_FLAGS]
    data = {name: np.full(shape, False if name in ("steady", "homogeneous") else np.nan) for name in names}
    attrs = {}
    sampled = np.full(shape, np.nan)
    for ds in states:
        i, j = phis.index(float(ds.attrs["driven_phi"])), ratios.index(float(ds.attrs["driven_ratio"]))
        sampled[i, j] = float(ds.attrs.get("driven_sample_collisions", np.nan))
        for name in names:
            if name in ds:
                data[name][i, j] = ds[name].values.squeeze()
                attrs.setdefault(name, dict(ds[name].attrs))
    ref = reference.sel(eps=eps, method="nearest").sel(phi=phis, method="nearest")
    out = xr.Dataset(
        {name: (("phi", "ratio"), values, attrs.get(name, {})) for name, values in data.items()},
        coords={"phi": ("phi", phis, {"long_name": "packing fraction", "units": "1"}),
                "ratio": ("ratio", ratios, {"long_name": "nominal Pe / Pe_max", "units": "1",
                                            "description": "Pe_max of the simulated Bagnold reference"}),
                "eps": ((), eps, {"long_name": "restitution coefficient", "units": "1"})})
    out["pe"].attrs.update(long_name="Peclet number", description="gammadot/omega_c with omega_c = 24 phi chi_CS "
                           "sqrt(T/pi) from the measured T")
    for name, src, long in (("pe_max", "pe", "simulated Bagnold Peclet number"), ("mu_max", "mu", "mu at Pe_max")):
        out[name] = ("phi", ref[src].values, {"long_name": long, "units": "1", "description": "DEM reference"})
        out[f"{name}_err"] = ("phi", ref[f"{src}_err"].values, {"long_name": f"standard error of {name}", "units": "1"})
    box = "mu_production" if "mu_production" in ref else "mu"     # at the size study's eps mu is extrapolated
    out["mu_max_box"] = ("phi", ref[box].values, {"long_name": "mu at Pe_max in the production box", "units": "1",
                                                  "description": "DEM reference, the box of the driven states"})
    out["mu_max_box_err"] = ("phi", ref[box.replace("mu", "mu_err")].values,
                             {"long_name": "standard error of mu_max_box", "units": "1"})
    out["ratio_measured"] = (("phi", "ratio"), out["pe"].values / out["pe_max"].values[:, None],
                             {"long_name": "measured Pe / Pe_max", "units": "1"})
    out["sample_collisions"] = (("phi", "ratio"), sampled, {
        "long_name": "sampled collision times", "units": "1",
        "description": "omega_c t of the sampled part of the run (config dem.flow_curves: settings.sample_collisions, "
                       "or longer_sampling for a state whose mu error was above the target at that length)"})
    out.attrs = {"title": f"granflow DEM flow curves below the Bagnold point, eps = {eps:g}", "model": "dem",
                 **{k: v for k, v in states[0].attrs.items() if k.startswith(("protocol_kn", "driven_", "lammps_version"))
                    and k not in ("driven_phi", "driven_ratio", "driven_sample_collisions")}}
    return out


def interpolate_log(x, xs, ys, reach: float = 1.1):
    """``ln y`` linear in ``ln x`` through the points ``(xs, ys)`` (a local power law), extended from the end
    segments to a factor ``reach`` beyond the ends; NaN farther out or with fewer than two positive points."""
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    ok = np.isfinite(xs) & np.isfinite(ys) & (xs > 0) & (ys > 0)
    if ok.sum() < 2 or not np.isfinite(x) or x <= 0:
        return np.nan
    order = np.argsort(xs[ok])
    lx, ly = np.log(xs[ok][order]), np.log(ys[ok][order])
    t = np.log(x)
    if not lx[0] - np.log(reach) <= t <= lx[-1] + np.log(reach):
        return np.nan
    k = int(np.clip(np.searchsorted(lx, t) - 1, 0, lx.size - 2))
    slope = (ly[k + 1] - ly[k]) / (lx[k + 1] - lx[k])
    return float(np.exp(ly[k] + slope * (t - lx[k])))


def driving_check(curves: Sequence[xr.Dataset], checks: Sequence[xr.Dataset], nominal: float) -> xr.Dataset:
    """mu of the driving-check runs against the nominal flow curve at the same measured Pe/Pe_max.

    A check run reaches a slightly different ``Pe/Pe_max`` than the nominal one (the bath temperature is an
    estimate), so the nominal mu is interpolated to its measured ratio (``ln mu`` linear in ``ln ratio``, its
    error likewise). ``within_error``: ``|mu - mu_nominal| <= 2 x`` the combined standard error. At ratio 1 the
    limit of an infinite drag time is the undriven Bagnold state: ``mu_bagnold`` (the curves' ``mu_max``).

    Returns
    -------
    xarray.Dataset
        Dims ``(eps, phi, ratio, damping_collisions)`` (the nominal drag included, difference 0).
    """
    checks = [_current(ds) for ds in checks]
    by_eps = {float(c.eps): c for c in curves}
    eps = sorted({float(ds.attrs["driven_eps"]) for ds in checks})
    phis = sorted({float(ds.attrs["driven_phi"]) for ds in checks})
    ratios = sorted({float(ds.attrs["driven_ratio"]) for ds in checks})
    damping = sorted({float(ds.attrs["driven_damping_collisions"]) for ds in checks} | {float(nominal)})
    shape = (len(eps), len(phis), len(ratios), len(damping))
    names = ("mu", "mu_err", "ratio_measured", "mu_nominal", "mu_nominal_err", "power_fluidisation", "power_balance",
             "power_balance_err")
    out = {k: np.full(shape, np.nan) for k in names}
    k0 = damping.index(float(nominal))
    for a, e in enumerate(eps):
        for b, p in enumerate(phis):
            curve = by_eps[e].sel(phi=p)
            for c, r in enumerate(ratios):
                for name in ("mu", "mu_err", "ratio_measured", "power_fluidisation", "power_balance",
                             "power_balance_err"):
                    out[name][a, b, c, k0] = float(curve[name].sel(ratio=r))
    for ds in checks:
        a, b = eps.index(float(ds.attrs["driven_eps"])), phis.index(float(ds.attrs["driven_phi"]))
        c, k = ratios.index(float(ds.attrs["driven_ratio"])), damping.index(float(ds.attrs["driven_damping_collisions"]))
        for name in ("mu", "mu_err", "power_fluidisation", "power_balance", "power_balance_err"):
            out[name][a, b, c, k] = float(ds[name].squeeze())
        out["ratio_measured"][a, b, c, k] = float(ds["pe"].squeeze()) / float(by_eps[eps[a]]["pe_max"].sel(phi=phis[b]))
    for a, e in enumerate(eps):
        for b, p in enumerate(phis):
            curve = by_eps[e].sel(phi=p)
            for idx in np.ndindex(len(ratios), len(damping)):
                x = out["ratio_measured"][(a, b, *idx)]
                out["mu_nominal"][(a, b, *idx)] = interpolate_log(x, curve["ratio_measured"], curve["mu"])
                out["mu_nominal_err"][(a, b, *idx)] = interpolate_log(x, curve["ratio_measured"], curve["mu_err"])
    diff = out["mu"] - out["mu_nominal"]
    diff[..., k0] = 0.0
    combined = np.hypot(out["mu_err"], out["mu_nominal_err"])
    combined[..., k0] = out["mu_err"][..., k0]
    meta = {
        "mu": ("effective friction mu", "the run at this drag time"),
        "mu_err": ("standard error of mu", ""),
        "ratio_measured": ("measured Pe / Pe_max", "Pe_max of the DEM reference"),
        "mu_nominal": ("mu of the nominal flow curve at the same Pe/Pe_max", "ln mu interpolated in ln ratio"),
        "mu_nominal_err": ("standard error of mu_nominal", "interpolated like mu_nominal"),
        "power_fluidisation": ("fluidisation power P_D/(n T omega_c)", "the driving's own energy tally"),
        "power_balance": ("dissipation over power input", "exact energy balance (docs/dem.md)"),
        "power_balance_err": ("standard error of power_balance", ""),
    }
    dims = ("eps", "phi", "ratio", "damping_collisions")
    data = {name: (dims, values, {"long_name": meta[name][0], "units": "1", "description": meta[name][1]})
            for name, values in out.items()}
    data["mu_difference"] = (dims, diff, {"long_name": "mu - mu_nominal", "units": "1"})
    data["mu_difference_err"] = (dims, combined, {"long_name": "combined standard error of mu and mu_nominal",
                                                  "units": "1"})
    data["within_error"] = (dims, np.abs(diff) <= 2.0 * combined,
                            {"long_name": "|mu - mu_nominal| within 2 combined standard errors", "units": "1"})
    source = {"mu_max": "mu_max_box", "mu_max_err": "mu_max_box_err"}      # the box of the driven states
    bagnold = {name: np.array([[float(by_eps[e][box if box in by_eps[e] else name].sel(phi=p)) for p in phis]
                               for e in eps]) for name, box in source.items()}
    for name, values in bagnold.items():
        data[name.replace("mu_max", "mu_bagnold")] = (("eps", "phi"), values, {
            "long_name": ("undriven Bagnold mu" if name == "mu_max" else "standard error of mu_bagnold"), "units": "1",
            "description": "DEM reference in the production box: the limit of an infinite drag time at ratio 1"})
    fits = _drag_fits(out, damping, k0, ratios, bagnold)
    fit_meta = {
        "mu_infinite_drag": ("mu extrapolated to an infinite drag time", "weighted fit mu = mu_inf + a/c over the drag "
                             "times c (the undriven Bagnold state at c = infinity for ratio 1), each mu moved to the "
                             "nominal x along the nominal curve"),
        "drag_bias": ("relative bias of mu at the nominal drag time", "a / (c_nominal mu_inf) of the same fit"),
    }
    for name, (long, desc) in fit_meta.items():
        data[name] = (dims[:3], fits[name], {"long_name": long, "units": "1", "description": desc})
        data[f"{name}_err"] = (dims[:3], fits[f"{name}_err"], {"long_name": f"standard error of {name}", "units": "1"})
    return xr.Dataset(data, coords={
        "eps": ("eps", eps, {"long_name": "restitution coefficient", "units": "1"}),
        "phi": ("phi", phis, {"long_name": "packing fraction", "units": "1"}),
        "ratio": ("ratio", ratios, {"long_name": "nominal Pe / Pe_max", "units": "1"}),
        "damping_collisions": ("damping_collisions", damping,
                               {"long_name": "drag time of the driving", "units": "collision times 1/omega_c"})},
        attrs={"title": "granflow DEM driving check: mu against the drag time of the driving",
               "nominal_damping_collisions": float(nominal)})


def _drag_fits(out: dict, damping: Sequence[float], k0: int, ratios: Sequence[float], bagnold: dict) -> dict:
    """Per (eps, phi, ratio): the weighted straight line of mu against 1/c (see :func:`driving_check`).

    Each check mu is moved to the x of the nominal run along the nominal curve (ratio of the interpolated nominal
    mu at the two x), so that only the drag time differs between the points.
    """
    shape = out["mu"].shape[:3]
    fits = {k: np.full(shape, np.nan) for k in ("mu_infinite_drag", "mu_infinite_drag_err", "drag_bias",
                                                 "drag_bias_err")}
    inv = 1.0 / np.asarray(damping, dtype=float)
    for idx in np.ndindex(*shape):
        mu, err = out["mu"][idx].copy(), out["mu_err"][idx].copy()
        scale = out["mu_nominal"][idx][k0] / out["mu_nominal"][idx]
        mu, err = mu * scale, err * scale
        x, y, w = list(inv), list(mu), list(err)
        if np.isclose(ratios[idx[2]], 1.0):
            x.append(0.0)
            y.append(bagnold["mu_max"][idx[:2]])
            w.append(bagnold["mu_max_err"][idx[:2]])
        x, y, w = map(np.asarray, (x, y, w))
        ok = np.isfinite(y) & np.isfinite(w) & (w > 0)
        if ok.sum() < 3:
            continue
        (slope, intercept), cov = np.polyfit(x[ok], y[ok], 1, w=1.0 / w[ok], cov="unscaled")
        c0 = damping[k0]
        bias = slope / (c0 * intercept)
        jac = np.array([1.0 / (c0 * intercept), -slope / (c0 * intercept**2)])
        fits["mu_infinite_drag"][idx], fits["mu_infinite_drag_err"][idx] = intercept, np.sqrt(cov[1, 1])
        fits["drag_bias"][idx], fits["drag_bias_err"][idx] = bias, float(np.sqrt(jac @ cov @ jac))
    return fits


def flow_reference(curves: Sequence[xr.Dataset], check: xr.Dataset | None = None) -> xr.Dataset:
    """The versioned flow-curve file: the flow curves of every eps along ``eps``, and the driving check
    (its dims renamed ``check_eps``, ``check_phi``, its variables prefixed ``check_``)."""
    curves = sorted(curves, key=lambda c: float(c.eps))
    out = xr.concat([c.expand_dims("eps") for c in curves], dim="eps", join="outer", combine_attrs="drop_conflicts")
    out = out.drop_vars([v for v in ("gammadot",) if v in out])
    for flag in ("steady", "homogeneous"):          # a (phi, ratio) one eps has and another has not: False
        out[flag] = out[flag].fillna(False).astype(bool)
    out["valid"] = out["steady"] & out["homogeneous"]
    out["valid"].attrs = {"long_name": "steady and homogeneous driven state", "units": "1"}
    if check is not None:
        renamed = check.rename({"eps": "check_eps", "phi": "check_phi", "ratio": "check_ratio"})
        renamed = renamed.rename({v: f"check_{v}" for v in renamed.data_vars})
        out = xr.merge([out, renamed], combine_attrs="drop_conflicts")
    out.attrs["title"] = "granflow DEM flow curves below the Bagnold point (versioned reference)"
    return out
