"""The DEM ground truth against the models (docs/dem.md): mu(phi) and Pe_max(phi) at one eps, and the
validity map of every model at every simulated state.

Drawn from ``results/dem/bagnold_eps<eps>.nc`` (the simulated states, with error bars; runs flagged
inhomogeneous or not steady as open markers) and ``results/dem/comparison_eps<eps>.nc`` (the model
curves and the extrema/closest-model table, computed by :mod:`granflow.dem.comparison`); the validity
map from ``results/analysis/validity_map.nc`` (:mod:`granflow.dem.agreement`).
"""

from __future__ import annotations

import numpy as np
from matplotlib import cm
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.patches import Patch

from .base import PHI_LABEL, VARIABLE_LABELS, eps_text, legend_outside, new_figure

__all__ = ["draw_vs_models", "draw_size", "draw_accuracy", "draw_validity_map", "validity_grade", "draw_stress_split", "draw_gitt_vs_grains"]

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


#: grades of the validity map, lowest first: (label, colour).
_GRADES = (("no value", "white"), ("beyond 20 %", "0.82"), ("undecided at 20 % (DEM error)", "khaki"),
           ("within 20 %", "yellowgreen"), ("within 5 %", "darkgreen"))


def validity_grade(verdict_5, verdict_20) -> np.ndarray:
    """One grade per cell from the verdicts at 5 % and 20 % (:mod:`granflow.dem.agreement`): 4 within 5 %,
    3 within 20 %, 2 undecided at 20 %, 1 beyond 20 %, 0 no value (indices of ``_GRADES``)."""
    from ..dem.agreement import OUTSIDE, UNDECIDED, WITHIN

    v5, v20 = np.asarray(verdict_5), np.asarray(verdict_20)
    grade = np.zeros(v20.shape, dtype=int)
    grade[v20 == OUTSIDE] = 1
    grade[v20 == UNDECIDED] = 2
    grade[v20 == WITHIN] = 3
    grade[v5 == WITHIN] = 4
    return grade


def _deviation_text(delta: float) -> str:
    """A cell's deviation: percent within a factor 2, else the factor (x8, /3.1)."""
    if not np.isfinite(delta):
        return ""
    ratio = 1.0 + delta
    if 0.5 <= ratio <= 2.0:
        return f"{100 * delta:+.0f}"
    if ratio > 2.0:
        return f"×{ratio:.0f}" if ratio >= 10 else f"×{ratio:.1f}"
    return f"÷{1 / ratio:.0f}" if ratio <= 0.1 else f"÷{1 / ratio:.1f}"


def draw_validity_map(datasets) -> "Figure":
    """Which model holds where: one panel per quantity (mu, Pe_max) and eps, models against the simulated phi,
    each cell coloured by its grade (:func:`validity_grade`) and labelled with the deviation in percent (or the
    factor beyond a factor 2). ``datasets``: ``{"data": validity_map.nc}``."""
    ds = datasets["data"]
    models = [str(m) for m in ds["model"].values]
    eps, phi = ds["eps"].values, ds["phi"].values
    tol = list(np.round(ds["threshold"].values, 6))
    fig = new_figure((2.6 * eps.size + 3.2, 0.24 * len(models) * 2 + 2.0))
    axes = fig.subplots(2, eps.size, squeeze=False, sharex=True, sharey=True)
    cmap = ListedColormap([c for _, c in _GRADES])
    norm = BoundaryNorm(np.arange(len(_GRADES) + 1) - 0.5, cmap.N)
    for row, (var, label) in enumerate((("mu", r"$\mu$"), ("pe", r"$\mathrm{Pe}_{\max}$"))):
        for col, e in enumerate(eps):
            ax = axes[row][col]
            one = ds.sel(eps=e)
            verdicts = one[f"{var}_verdict"]
            grade = validity_grade(verdicts.sel(threshold=tol[0]).values, verdicts.sel(threshold=tol[-1]).values)
            ax.imshow(grade.T, cmap=cmap, norm=norm, aspect="auto", interpolation="nearest")
            deviation = one[f"{var}_deviation"].values
            for i in range(phi.size):
                for j in range(len(models)):
                    ax.text(i, j, _deviation_text(deviation[i, j]), ha="center", va="center", fontsize=5,
                            color="white" if grade[i, j] == 4 else "k")
            ax.set_title(f"{label}, {eps_text(float(e))}", fontsize=9)
            ax.set_xticks(range(phi.size), [f"{p:g}" for p in phi], rotation=90, fontsize=7)
            ax.set_yticks(range(len(models)), models, fontsize=7)
            if row == 1:
                ax.set_xlabel(PHI_LABEL)
    handles = [Patch(facecolor=c, edgecolor="0.5", label=name) for name, c in reversed(_GRADES)]
    axes[0][-1].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, frameon=False,
                       title="model vs grains\n(beyond 2 DEM errors)", title_fontsize=7)
    fig.suptitle("Which theory holds where: deviation of each model from the simulated grains "
                 "(cell text: percent, or the factor beyond a factor 2)", fontsize=10)
    return fig


def _frame_panel(ax, row: int, col: int, eps: float, label: str) -> None:
    """Grid, the eps as the title of the top row, phi under the bottom row and the quantity left of the first column
    (the panel grids of the figures against the grains)."""
    ax.grid(alpha=0.3, which="both")
    if row == 0:
        ax.set_title(eps_text(eps))
    else:
        ax.set_xlabel(PHI_LABEL)
    if col == 0:
        ax.set_ylabel(label)


#: (variable, label, line style, marker) of each part in the stress split, per theory.
_SPLIT_DEM = (("", "total", "-", "s"), ("_kinetic", "kinetic", "--", "o"), ("_contact", "contact", ":", "^"))
_SPLIT_GITT = (("", "total", "-"), ("_enskog", "Enskog", ":"), ("_kernel", "kernel", "--"))
_SPLIT_GITT_P = (("", "total", "-"), ("_0", "P0", ":"), ("_kernel", "kernel", "--"))
_SPLIT_SEE = (("", "total", "-"), ("_kinetic", "kinetic", "--"), ("_collisional", "collisional", ":"))
_READING_COLOURS = ("m", "darkorange", "tab:cyan", "tab:olive")


def draw_stress_split(datasets) -> "Figure":
    """Where the excess stress comes from: tau/(nT) (top) and P/(nT) (bottom) against phi at the simulated
    states, one column per eps: the grains' kinetic and contact parts (black, one standard error), GITT's
    Enskog and kernel parts per reading (colours) and sheared Enskog's kinetic and collisional parts (red).
    ``datasets``: ``{"data": stress_split.nc}`` (:mod:`granflow.studies.stress_split`)."""
    ds = datasets["data"]
    eps = ds["eps"].values
    fig = new_figure((3.6 * eps.size + 3.0, 7.0))
    axes = fig.subplots(2, eps.size, squeeze=False, sharex=True)
    for row, (q, label) in enumerate((("tau", r"shear stress $\tau/(nT)$"), ("pressure", r"pressure $P/(nT)$"))):
        for col, e in enumerate(eps):
            ax = axes[row][col]
            one = ds.sel(eps=e)
            ok = one["valid"].values.astype(bool)
            phi = one["phi"].values[ok]
            for suffix, name, ls, marker in _SPLIT_DEM:
                var = f"dem_{q}{suffix}"
                ax.errorbar(phi, one[var].values[ok], yerr=one[f"{var}_err"].values[ok], ls=ls, marker=marker, ms=4,
                            color="k", mfc="k" if not suffix else "none", capsize=2, lw=1.2, zorder=5,
                            label=f"grains: {name}")
            parts = _SPLIT_GITT if q == "tau" else _SPLIT_GITT_P
            for k, reading in enumerate(ds["reading"].values):
                conv = one["gitt_converged"].sel(reading=reading).values.astype(bool) & ok
                for suffix, name, ls in parts:
                    if k and suffix in ("_enskog", "_0"):
                        continue                          # the same for every reading: drawn once
                    ax.plot(one["phi"].values[conv], one[f"gitt_{q}{suffix}"].sel(reading=reading).values[conv], ls=ls,
                            color=_READING_COLOURS[k % 4], lw=1.4,
                            label=f"GITT {reading}: {name}" if suffix in ("", "_kernel") else f"GITT: {name}")
            for suffix, name, ls in _SPLIT_SEE:
                ax.plot(phi, one[f"see_{q}{suffix}"].values[ok], ls=ls, color="tab:red", lw=1.2,
                        label=f"sheared Enskog: {name}")
            if q == "tau":
                ax.set_yscale("log")
            else:                                         # the exact-angle kernel pressure is negative in the gas
                ax.set_yscale("symlog", linthresh=0.1)
            _frame_panel(ax, row, col, float(e), label)
    legend_outside(axes[0][-1], fontsize=7)
    legend_outside(axes[1][-1], fontsize=7)
    fig.suptitle("Where the excess stress comes from: the parts of each theory at the simulated states (the grains' Pe)",
                 fontsize=10)
    return fig


#: the GITT readings of ``gitt_vs_grains`` (model_curves names) and their style.
_READINGS = {"GITT (reproduction)": ("printed (κ = 1)", "m", "-"),
             "GITT (consistent, kappa = 3/2)": ("consistent (κ = 3/2)", "darkorange", "--"),
             "GITT (exact_angles)": ("exact angles (κ = 1)", "tab:blue", "-"),
             "GITT (exact_angles_consistent)": ("exact angles, consistent (κ = 3/2)", "tab:cyan", "--")}


def draw_gitt_vs_grains(datasets) -> "Figure":
    """The GITT Bagnold mu(phi) (top) and Pe_max(phi) (bottom) of each reading against the grains, one column per
    simulated eps; readings that were not built are absent. ``datasets``: ``{"data": validity_map.nc}`` (its
    ``mu_curve``, ``pe_curve``)."""
    from .grains import draw_grains

    ds = datasets["data"]
    eps = ds["eps"].values
    fig = new_figure((3.6 * eps.size + 2.8, 6.6))
    axes = fig.subplots(2, eps.size, squeeze=False, sharex=True)
    for row, (var, grain_var, label) in enumerate((("mu", "mu", VARIABLE_LABELS["mu_bagnold"]),
                                                   ("pe", "pe_max", VARIABLE_LABELS["pe_max"]))):
        for col, e in enumerate(eps):
            ax = axes[row][col]
            for name, (text, colour, ls) in _READINGS.items():
                if name not in ds["model"].values:
                    continue
                curve = ds[f"{var}_curve"].sel(eps=e, model=name).dropna("phi_curve")
                if curve.size:
                    ax.plot(curve["phi_curve"], curve, ls=ls, marker="o", ms=2.5, color=colour, lw=1.4, label=text)
            draw_grains(ax, float(e), grain_var)
            ax.set_yscale("log")
            _frame_panel(ax, row, col, float(e), label)
    legend_outside(axes[0][-1], fontsize=7)
    fig.suptitle("GITT at the Bagnold point against the simulated grains: printed, consistent and exact-angle readings",
                 fontsize=10)
    return fig
