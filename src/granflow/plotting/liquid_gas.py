"""Figures of the liquid-gas study (docs/liquid_gas.md): ``mu_decomposition``, ``reconstruction_map`` and
``calibration_map``.

Drawn from ``results/gitt/mu_decomposition.nc`` (:mod:`granflow.studies.mechanism`),
``results/gitt/reconstructions.nc`` (:mod:`granflow.studies.reconstructions`) and the versioned calibration map
(:func:`granflow.studies.calibration.load`) with the DEM reference only.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib import rcParams

from .grains import draw_grains
from .base import PHI_LABEL, legend_outside, new_figure

__all__ = ["draw_mu_decomposition", "draw_reconstruction_map", "draw_calibration_map", "mu_decomposition_figure",
           "reconstruction_map_figure"]

_EPS_STYLE = ("-", "--", ":", "-.")
#: the paper's statement marked on the maps: the maximum near phi = 0.40 (band: +- 0.05, the claims tolerance)
_PAPER_BAND = (0.35, 0.45)


def _per_eps(ax, ds, name, label, color, marker="o"):
    for j, e in enumerate(ds.eps.values):
        sub = ds.sel(eps=e)
        ok = sub.converged.values.astype(bool)
        ax.plot(sub.phi.values[ok], sub[name].values[ok], _EPS_STYLE[j % 4], marker=marker, ms=3, color=color,
                label=f"{label}, ε = {e:g}")


def draw_mu_decomposition(datasets):
    """The ``mu_decomposition`` figure from ``{"data": mu_decomposition.nc}`` (:func:`mu_decomposition_figure`)."""
    return mu_decomposition_figure(datasets["data"])


def draw_reconstruction_map(datasets):
    """The ``reconstruction_map`` figure from ``{"data": reconstructions.nc}`` (:func:`reconstruction_map_figure`)."""
    return reconstruction_map_figure(datasets["data"])


def mu_decomposition_figure(ds: xr.Dataset):
    """Four panels against phi at the Bagnold point: mu and its Enskog/kernel parts; P^K1/P0, P^K2/P0;
    Wi = Pe_max omega_c t_Gamma and the strain of the 1/e decay; the 90 % accumulation strains of tau^K, P^K."""
    fig = new_figure((10, 7.5))
    axes = fig.subplots(2, 2, sharex=True)
    a, b, c, d = axes.ravel()
    _per_eps(a, ds, "mu", "μ", "k")
    _per_eps(a, ds, "mu_enskog", "τᴱ/P", "tab:blue", "s")
    _per_eps(a, ds, "mu_kernel", "τᴷ/P", "tab:red", "^")
    a.set_ylabel("friction and its parts")
    a.set_title("μ = τᴱ/P + τᴷ/P at Pe_max")
    _per_eps(b, ds, "p1_over_p0", "Pᴷ¹/P₀", "tab:green")
    _per_eps(b, ds, "p2_over_p0", "Pᴷ²/P₀", "tab:purple", "s")
    b.axhline(0, color="0.6", lw=0.8)
    b.set_ylabel("kernel pressure / P₀")
    b.set_title("kernel pressure terms")
    _per_eps(c, ds, "wi", "Wi = Pe_max ω_c t_Γ", "tab:orange")
    _per_eps(c, ds, "strain_decay", "strain of Φ decay (1/e) at Pe_max", "tab:brown", "s")
    c.set_yscale("log")
    c.set_ylabel("dimensionless")
    c.set_title(f"Weissenberg number (t_Γ: 1/e time of Φ at q = {ds.attrs.get('q_relax', 7.0):g}, Pe = {ds.attrs.get('pe_relax', 2e-7):g})",
                fontsize=9)
    _per_eps(d, ds, "strain90_tau", "τᴷ", "tab:red", "^")
    _per_eps(d, ds, "strain90_pressure", "Pᴷ = Pᴷ¹ + Pᴷ²", "tab:green")
    d.axhline(1, color="0.6", lw=0.8)
    d.set_yscale("log")
    d.set_ylabel("strain γ̇t")
    d.set_title(f"strain by which {ds.attrs.get('accumulated', 0.9):.0%} has accumulated")
    for ax in axes.ravel():
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel(PHI_LABEL)
    fig.suptitle("GITT Bagnold friction taken apart (docs/liquid_gas.md §1)")
    return fig


def reconstruction_map_figure(ds: xr.Dataset):
    """Bagnold mu(phi), one curve per reconstruction and one panel per eps, with the paper's statement marked
    (band: maximum near phi = 0.40) and mu = 1; interior maxima starred; unsupported probes dashed."""
    eps = ds.eps.values
    fig = new_figure((5.5 * eps.size + 2.0, 4.8))
    axes = fig.subplots(1, eps.size, squeeze=False, sharey=True)
    colors = rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, e in zip(axes[0], eps):
        ax.axvspan(*_PAPER_BAND, color="gold", alpha=0.25, label="paper: maximum near φ = 0.40")
        ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
        for i, name in enumerate(ds.reconstruction.values):
            sub = ds.sel(reconstruction=name, eps=e)
            ok = sub.converged.values.astype(bool)
            supported = bool(sub.supported) if "supported" in sub else True
            color = colors[i % len(colors)]
            ax.plot(sub.phi.values[ok], sub.mu.values[ok], "-" if supported else "--", marker="o", ms=3, color=color,
                    label=str(name) + ("" if supported else " (probe)"))
            bad = ~ok
            if bad.any():
                ax.plot(sub.phi.values[bad], np.ones(bad.sum()), "x", color="red", ms=5)
            if "interior_maximum" in sub and bool(sub.interior_maximum):
                ax.plot(float(sub.phi_max), float(sub.mu_max), "*", color=color, ms=12, mec="k")
        draw_grains(ax, float(e), "mu", phi_range=(float(ds.phi.min()), float(ds.phi.max())))
        ax.set_yscale("log")
        ax.set_xlabel(PHI_LABEL)
        ax.set_title(f"ε = {e:g}")
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_ylabel("Bagnold friction μ = τ/P")
    legend_outside(axes[0][-1], fontsize=7)
    fig.suptitle("GITT reconstructions: Bagnold μ(φ) (★ interior maximum; docs/liquid_gas.md §3)")
    return fig


_CAL_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def draw_calibration_map(datasets) -> "Figure":
    """The calibration map (docs/liquid_gas.md §4.5): one row per calibration parameter; left, chi^2 of the scan
    relative to the reproduction value against the parameter (best value and its scaled error marked); middle and
    right, the calibrated Bagnold mu(phi) and Pe_max(phi) (solid) and the reproduction's (dotted) against the grains
    (points with one standard error), one colour per eps.  ``datasets``: ``{"data": calibration}``, default the
    versioned file (:func:`granflow.studies.calibration.load`)."""
    from ..dem.reference import load as load_grains
    from ..studies.calibration import load

    ds = datasets.get("data") if datasets.get("data") is not None else load()
    ref = load_grains()
    names = ds.calibration.values
    fig = new_figure((13.0, 3.0 * names.size + 0.8))
    axes = fig.subplots(names.size, 3, squeeze=False)
    for row, name in enumerate(names):
        cal = ds.sel(calibration=name)
        values = cal.scan_value.values
        keep = np.isfinite(values)
        default = float(cal.default_value)
        ax_c, ax_m, ax_p = axes[row]
        for j, e in enumerate(cal.eps.values):
            colour = _CAL_COLOURS[j % len(_CAL_COLOURS)]
            one = cal.sel(eps=e)
            chi2 = one.chi2_scan.values[keep]
            ax_c.plot(values[keep], chi2 / float(one.chi2_default), "o-", ms=3, color=colour, label=f"ε = {e:g}")
            best, err = float(one.best), float(one.error_scaled)
            if np.isfinite(best):
                ax_c.errorbar([best], [float(one.chi2_best) / float(one.chi2_default)],
                              xerr=[[err], [err]] if np.isfinite(err) else None, fmt="*", ms=10, color=colour, capsize=3)
            used = one.used.values.astype(bool)
            phi = one.phi.values
            k_def = int(np.nanargmin(np.abs(values - default)))
            grains = ref.sel(eps=e)
            for ax, var, scan_var, dem_var in ((ax_m, "mu", "mu_scan", "mu"), (ax_p, "pe_max", "pe_scan", "pe")):
                ax.plot(phi[used], one[var].values[used], "-", marker="o", ms=3, color=colour, lw=1.4)
                ax.plot(phi[used], one[scan_var].isel(scan=k_def).values[used], ":", color=colour, lw=1.2)
                ax.errorbar(phi[used], grains[dem_var].values[used], yerr=grains[f"{dem_var}_err"].values[used], fmt="s",
                            ms=4, mfc="none", color=colour, capsize=2)
        units = str(cal.parameter_units.values)
        ax_c.axvline(default, color="grey", ls=":", lw=1)
        ax_c.set_xscale("log" if str(cal.scale.values) == "log" else "linear")
        ax_c.set_yscale("log")
        ax_c.set_xlabel(f"{cal.parameter_name.values}" + ("" if units == "1" else f" [{units}]"), fontsize=8)
        ax_c.set_ylabel(r"$\chi^2 / \chi^2_{\rm reproduction}$")
        ax_c.set_title(f"{name}", fontsize=9)
        for ax, label in ((ax_m, r"Bagnold $\mu$"), (ax_p, r"Bagnold Pe$_{\max}$")):
            ax.set_yscale("log")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3, which="both")
            ax.set_title(name, fontsize=9)
        ax_c.grid(alpha=0.3, which="both")
        if row == names.size - 1:
            ax_m.set_xlabel(PHI_LABEL)
            ax_p.set_xlabel(PHI_LABEL)
    handles, labels = axes[0][0].get_legend_handles_labels()
    axes[0][2].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    fig.suptitle("Calibration map of GITT against the simulated grains, one parameter at a time per eps (reported, never "
                 f"applied; model floor {float(ds.attrs.get('model_floor', np.nan)):g})\ncalibrated (solid), "
                 "reproduction (dotted), grains (squares, one standard error); stars: best value, error x Birge ratio",
                 fontsize=10)
    return fig
