"""The DEM ground truth against the models (docs/dem.md): mu(phi) and Pe_max(phi) at one eps.

Drawn from ``results/dem/bagnold_eps<eps>.nc`` (the simulated states, with error bars; runs flagged
inhomogeneous or not steady as open markers) and ``results/dem/comparison_eps<eps>.nc`` (the model
curves and the extrema/closest-model table, computed by :mod:`granflow.dem.comparison`).
"""

from __future__ import annotations

import numpy as np
from matplotlib import cm

from .base import PHI_LABEL, VARIABLE_LABELS, eps_text, legend_outside, new_figure

__all__ = ["draw_vs_models", "draw_size", "draw_accuracy"]

_STYLE = {"paper": ":", "consistent": "-"}
_GAS_COLOURS = {"dilute_elastic": "tab:blue", "sheared_enskog": "tab:red", "maxwell": "tab:brown"}


def _model_style(name: str, index: int, count: int) -> dict:
    """One colour per gas model (line style: normalisation); GITT: magenta squares for the reproduction,
    a sequential colour map for the reconstructions."""
    if name == "GITT (reproduction)":
        return {"ls": "-", "lw": 2.2, "marker": "s", "ms": 3, "color": "m"}
    if name.startswith("GITT (consistent"):
        return {"ls": "--", "lw": 2.2, "marker": "s", "ms": 3, "color": "darkorange"}
    if name.startswith("GITT"):
        return {"ls": "-", "lw": 1.0, "color": cm.viridis(index / max(count - 1, 1))}
    model, _, convention = name.partition(" (")
    return {"ls": _STYLE.get(convention.rstrip(")"), "--"), "lw": 1.4, "color": _GAS_COLOURS.get(model, "0.4")}


def draw_vs_models(datasets) -> "Figure":
    """Two panels, mu and Pe_max against phi: DEM points with error bars over every model's curve.

    ``datasets``: ``{"dem": bagnold_eps<eps>.nc, "comparison": comparison_eps<eps>.nc}``.
    """
    dem, comp = datasets["dem"].squeeze("eps"), datasets["comparison"]
    eps = float(dem["eps"])
    fig = new_figure((17, 5.2))
    axes = fig.subplots(1, 3, width_ratios=[1.0, 1.0, 0.75])
    good = (dem["homogeneous"].astype(bool) & dem["steady"].astype(bool)).values
    rows = dict(zip(comp["key"].values, comp["result"].values))
    values = dict(zip(comp["key"].values, comp["value"].values))
    names = [str(n) for n in comp["model"].values]
    reconstructions = [n for n in names if n.startswith("GITT (") and n != "GITT (reproduction)"
                       and not n.startswith("GITT (consistent")]
    for ax, var, label in ((axes[0], "mu", VARIABLE_LABELS["mu_bagnold"]), (axes[1], "pe", VARIABLE_LABELS["pe_max"])):
        for name in names:
            curve = comp[var].sel(model=name).dropna("phi")
            index = reconstructions.index(name) if name in reconstructions else 0
            if curve.size:
                ax.plot(curve["phi"], curve, label=name, **_model_style(name, index, len(reconstructions)))
        phi, y, err = dem["phi"].values, dem[var].values, dem[f"{var}_err"].values
        ax.errorbar(phi[good], y[good], yerr=err[good], fmt="o", color="k", ms=6, capsize=3, zorder=5,
                    label="DEM (LAMMPS), homogeneous steady runs")
        if (~good).any():
            ax.errorbar(phi[~good], y[~good], yerr=err[~good], fmt="o", mfc="none", color="k", ms=6, capsize=3,
                        zorder=5, label="DEM, flagged (inhomogeneous or not steady)")
        ax.set_xlabel(PHI_LABEL)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for kind, marker in (("maximum", "v"), ("minimum", "^")):
        key = f"dem_mu_{kind}"
        if key in rows and rows[key].startswith("interior"):
            phi_x = float(values[key])
            mu_x = float(dem["mu"].sel(phi=phi_x, method="nearest"))
            axes[0].annotate(f"DEM {kind} ({rows[key].split(', ')[1]})", (phi_x, mu_x), xytext=(0, 18 if kind == "maximum" else -24),
                             textcoords="offset points", ha="center", fontsize=8,
                             arrowprops={"arrowstyle": "->", "lw": 0.8})
    axes[1].set_yscale("log")
    axes[0].set_ylim(0.0, 0.8)
    axes[0].set_title(f"Effective friction at the Bagnold point, {eps_text(eps)}")
    axes[1].set_title(f"Bagnold Péclet number, {eps_text(eps)}")
    zoom = axes[2]
    phi, mu, err = dem["phi"].values, dem["mu"].values, dem["mu_err"].values
    zoom.errorbar(phi[good], mu[good], yerr=err[good], fmt="o-", color="k", ms=5, capsize=3)
    for name, ls in (("sheared_enskog (consistent)", "-"), ("dilute_elastic (consistent)", "--")):
        if name in names:
            curve = comp["mu"].sel(model=name).dropna("phi")
            zoom.plot(curve["phi"], curve, ls=ls, color=_GAS_COLOURS[name.split(" (")[0]], lw=1.2, label=name)
    zoom.set_xlim(float(phi.min()) - 0.02, float(phi.max()) + 0.02)
    zoom.set_ylim(float(np.nanmin(mu - err)) - 0.01, float(np.nanmax(mu + err)) + 0.01)
    zoom.set_xlabel(PHI_LABEL)
    zoom.set_title(r"The simulated $\mu(\varphi)$, zoomed")
    zoom.grid(alpha=0.3)
    zoom.legend(fontsize=7, loc="lower left")
    legend_outside(axes[1], fontsize=7)
    return fig


def draw_size(datasets) -> "Figure":
    """The size study: mu(phi) and Pe_max(phi) per box with the 1/N extrapolation (docs/dem.md §9).

    ``datasets``: ``{"size_study": size_eps<eps>.nc}``; boxes flagged inhomogeneous or not steady are open markers.
    """
    size = datasets["size_study"]
    fig = new_figure((12.5, 4.6))
    axes = fig.subplots(1, 2)
    for ax, name, label in zip(axes, ("mu", "pe"), (VARIABLE_LABELS["mu_bagnold"], VARIABLE_LABELS["pe_max"])):
        for k, box in enumerate(size["box"].values):
            one = size.sel(box=box)
            good = (one["homogeneous"].astype(bool) & one["steady"].astype(bool)).values
            shift = 0.004 * (k - 1)
            for mask, face, suffix in ((good, f"C{k}", ""), (~good, "none", ", flagged")):
                if mask.any():
                    ax.errorbar(one.phi.values[mask] + shift, one[name].values[mask], yerr=one[f"{name}_err"].values[mask],
                                fmt="o", ms=4, capsize=2, color=f"C{k}", mfc=face,
                                label=f"L = {box:g} sigma{suffix}")
        ax.errorbar(size.phi.values, size[f"{name}_inf"].values, yerr=size[f"{name}_inf_err"].values, fmt="k_", ms=12,
                    capsize=0, lw=2.0, label=r"extrapolated $N \to \infty$ (fit in $1/N$)")
        ax.set_xlabel(PHI_LABEL)
        ax.set_ylabel(label)
        if name == "pe":
            ax.set_yscale("log")
        ax.grid(alpha=0.3, which="both")
    legend_outside(axes[1])
    fig.suptitle(f"Simulated grains: finite-size study at {eps_text(float(size.eps))} "
                 f"(production box L = {size.attrs.get('production_box', 10):g})", fontsize=10)
    return fig


def draw_accuracy(datasets) -> "Figure":
    """What the simulation's accuracy costs: relative error of mu and Pe_max against wall time, one colour per
    knob, one marker per state (docs/dem.md §10); error bars are the combined standard errors.

    ``datasets``: ``{"knobs": knobs.nc}``.
    """
    ds = datasets["knobs"]
    fig = new_figure((12.5, 4.6))
    axes = fig.subplots(1, 2)
    knobs = list(dict.fromkeys(ds["knob"].values.tolist()))
    markers = ("o", "s", "D", "^")
    for ax, q in zip(axes, ("mu", "pe")):
        for i, knob in enumerate(knobs):
            rows = np.flatnonzero(ds["knob"].values == knob)
            for j, phi in enumerate(ds.phi.values):
                wall = ds["wall_time"].values[rows, j]
                x = wall if np.isfinite(wall).any() else ds["value"].values[rows]   # box: no wall time, its edge
                err = ds[f"{q}_error"].values[rows, j]
                ax.errorbar(x, np.maximum(err, 1e-5),
                            yerr=ds[f"{q}_error_err"].values[rows, j], fmt=markers[j % 4] + "-", color=f"C{i}", ms=5,
                            capsize=2, label=f"{knob}, phi = {phi:g}" if q == "mu" else None)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time of the run (s)")
        ax.set_ylabel(f"relative error of {'mu' if q == 'mu' else 'Pe_max'} (vs the converged setting)")
        ax.grid(alpha=0.3, which="both")
    legend_outside(axes[0], fontsize=7)
    fig.suptitle("Simulated grains: error against cost per protocol knob (box: values on the x axis are box edges)",
                 fontsize=10)
    return fig
