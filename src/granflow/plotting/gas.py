"""Gas-model figures (paper section II): curves against phi, regimes, the pressure ratio, the
convention audit and the map of the dilute/dense-gas transition (minima of mu from transitions.nc)."""

from __future__ import annotations

from typing import Mapping

import numpy as np
import xarray as xr

from ..pipeline.scenes import Curve
from .base import (INELASTICITY_LABEL, MODEL_LABELS, PHI_LABEL, VARIABLE_LABELS, SceneData, axis_label, curve_data,
                   eps_text, legend_outside, new_figure, select, wrap)

__all__ = ["plot_curves", "mark_transitions", "transition_points", "minimum_branches", "case_variants",
           "draw_curves", "draw_curves_marked", "draw_regimes", "draw_pressure_ratio", "draw_convention_audit",
           "draw_regime_map"]

_LINESTYLES = ("-", ":", "--", "-.")

#: mathtext names of the variables of the gas-model datasets.
_SYMBOLS = {"mu": r"$\mu$", "tau": r"$\tau$", "pressure": r"$P$", "pressure_0": r"$P_0$", "a_star": r"$a^*$",
            "viscosity": r"$\eta^*_E$", "pe_max_1": r"$\mathrm{Pe}^{(1)}$", "pe_max_2": r"$\mathrm{Pe}^{(2)}$"}


def _distinct_curves(data: SceneData) -> list[Curve]:
    """Scene curves, dropping repeats of variant-independent variables."""
    seen, out = set(), []
    for curve in data.scene.curves():
        var = data.datasets[curve.model][curve.variable]
        variant = curve.variant if "variant" in var.dims else None
        unique = Curve(curve.model, variant, curve.convention, curve.eps, curve.variable)
        if unique not in seen:
            seen.add(unique)
            out.append(unique)
    return out


def _label_parts(curve: Curve, ds: xr.Dataset) -> dict[str, str]:
    return {
        "model": MODEL_LABELS.get(curve.model, curve.model),
        "variable": _SYMBOLS.get(curve.variable, ds[curve.variable].attrs.get("long_name", curve.variable)),
        "variant": curve.variant or "",
        "convention": f"{curve.convention} convention",
        "eps": rf"$\varepsilon$ = {curve.eps:g}",
    }


#: y-axis labels of the gas-model variables (mathtext; the datasets' long_name otherwise).
_YLABELS = {"mu": VARIABLE_LABELS["mu"], "tau": r"reduced shear stress $\tau_{xy}/(nT)$",
            "pressure": r"reduced pressure $P/(nT)$", "phi_min": r"$\varphi$ of the minimum of $\mu$"}

_KEYS = ("model", "variable", "variant", "convention", "eps")


def _varying(data: SceneData, curves: list[Curve]):
    parts = [_label_parts(c, data.datasets[c.model]) for c in curves]
    varying = {k for k in _KEYS if len({p[k] for p in parts}) > 1}
    fixed = {k: parts[0][k] for k in _KEYS if k not in varying and parts[0][k]}
    return varying, fixed


def _curve_label(curve: Curve, ds: xr.Dataset, varying) -> str:
    parts = _label_parts(curve, ds)
    return ", ".join(parts[k] for k in _KEYS if k in varying and parts[k]) or parts["model"]


def _title(data: SceneData, fixed: Mapping[str, str]) -> str:
    extra = ", ".join(fixed[k] for k in ("model", "variant", "convention", "eps") if k in fixed)
    head = wrap(data.scene.title or data.scene.figure, 60)
    return f"{head}\n{extra}" if extra else head


def plot_curves(data: SceneData, ax=None):
    """Draw every curve of the scene against phi; returns ``(fig, ax, {curve: DataArray})``."""
    scene = data.scene
    if ax is None:
        fig = new_figure((7.4, 4.6))
        ax = fig.subplots()
    fig = ax.figure
    curves = _distinct_curves(data)
    varying, fixed = _varying(data, curves)
    styles = scene.linestyles or _LINESTYLES
    drawn = {}
    for i, curve in enumerate(curves):
        ds = data.datasets[curve.model]
        da = curve_data(ds, curve, scene.phi)
        ax.plot(da["phi"], da, ls=styles[i % len(styles)], color=f"C{i}", lw=1.8,
                label=_curve_label(curve, ds, varying))
        drawn[curve] = da
    first = curves[0]
    ds0 = data.datasets[first.model]
    ax.set_xlabel(PHI_LABEL)
    variables = {c.variable for c in curves}
    ax.set_ylabel(scene.ylabel or (_YLABELS.get(first.variable) or axis_label(ds0[first.variable].attrs, first.variable)
                                   if len(variables) == 1 else ", ".join(_SYMBOLS.get(v, v) for v in sorted(variables))))
    ax.set_xlim(float(scene.phi.min()), float(scene.phi.max()))
    ax.set_title(_title(data, fixed), fontsize=10)
    ax.grid(alpha=0.3)
    legend_outside(ax)
    return fig, ax, drawn


def transition_points(data: SceneData, curve: Curve) -> list[tuple[float, float]]:
    """(phi_min, mu_min) of every minimum of the curve's case in transitions.nc."""
    tr = data.transitions
    ds = data.datasets[curve.model]
    variant = curve.variant or str(ds["variant"].values[0])
    match = (tr["case_model"] == curve.model) & (tr["case_variant"] == variant)
    if not bool(match.any()):
        return []
    sel = tr.isel(case=int(np.flatnonzero(match.values)[0]))
    sel = select(sel["phi_min"], curve), select(sel["mu_min"], curve)
    return [(float(p), float(m)) for p, m in zip(*(np.atleast_1d(s.values) for s in sel)) if np.isfinite(p)]


def mark_transitions(data: SceneData, ax, drawn: Mapping[Curve, xr.DataArray]) -> None:
    """Dashed lines and dots, in the colour of their curve, at the minima of mu(phi) found in transitions.nc."""
    for i, curve in enumerate(drawn):
        if curve.variable != "mu":
            continue
        for phi_min, mu_min in transition_points(data, curve):
            ax.axvline(phi_min, color=f"C{i}", ls="--", lw=1.0)
            ax.plot([phi_min], [mu_min], "o", color=f"C{i}", mec="k", ms=6,
                    label=rf"minimum of $\mu$ ({MODEL_LABELS.get(curve.model, curve.model)}): $\varphi$ = {phi_min:.3f}")
    legend_outside(ax)


def draw_curves(data: SceneData):
    """Every curve of the scene against phi (legend names what differs between curves)."""
    return plot_curves(data)[0]


def draw_curves_marked(data: SceneData):
    """Curves with the dilute/dense-gas transitions of transitions.nc marked."""
    fig, ax, drawn = plot_curves(data)
    mark_transitions(data, ax, drawn)
    return fig


def draw_regimes(data: SceneData):
    """Curves, with the dilute-gas / dense-gas regimes of the first curve (its minimum of mu) shaded."""
    fig, ax, drawn = plot_curves(data)
    first = dict(list(drawn.items())[:1])
    mark_transitions(data, ax, first)
    points = [p for c in first if c.variable == "mu" for p in transition_points(data, c)]
    if points:
        phi_t = points[0][0]
        lo, hi = ax.get_xlim()
        ax.axvspan(lo, phi_t, color="tab:blue", alpha=0.07, lw=0)
        ax.axvspan(phi_t, hi, color="tab:orange", alpha=0.07, lw=0)
        ax.text((lo + phi_t) / 2, 0.97, "dilute gas", ha="center", va="top", fontsize=10, transform=ax.get_xaxis_transform())
        ax.text((phi_t + hi) / 2, 0.97, "dense gas", ha="center", va="top", fontsize=10, transform=ax.get_xaxis_transform())
    return fig


def draw_pressure_ratio(data: SceneData):
    """The pressure variants against phi (top) and divided by the bare pressure P0 (bottom), where the
    per-cent differences the paper discusses (P^k - P0 ~ 0, P^c slightly below) are visible."""
    scene = data.scene
    ds = data.datasets["sheared_enskog"]
    fig = new_figure((7.4, 6.2))
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(1, 1.2))
    conv, eps = scene.conventions[0], scene.eps[0]
    p0 = curve_data(ds, Curve("sheared_enskog", None, conv, eps, "pressure_0"), scene.phi)
    top.plot(p0["phi"], p0, color="k", lw=1.2, zorder=1, label=r"bare $P_0$")
    names = {"kinetic": r"kinetic $P^k$", "collisional": r"collisional $P^c$", "total": r"total $P^{tot}$"}
    for i, variant in enumerate(scene.model_variants("sheared_enskog")):
        p = curve_data(ds, Curve("sheared_enskog", variant, conv, eps, "pressure"), scene.phi)
        label = names.get(variant, variant or "P")
        top.plot(p["phi"], p, ls=_LINESTYLES[(i + 1) % 4], color=f"C{i}", lw=1.6, label=label)
        bottom.plot(p["phi"], p / p0, ls=_LINESTYLES[(i + 1) % 4], color=f"C{i}", lw=1.8, label=label)
    bottom.axhline(1.0, color="k", lw=1.0, zorder=1, label=r"$P_0$")
    top.set_yscale("log")
    top.set_ylabel(r"reduced pressure $P/(nT)$")
    bottom.set_ylabel(r"$P / P_0$")
    bottom.set_xlabel(PHI_LABEL)
    bottom.set_xlim(float(scene.phi.min()), float(scene.phi.max()))
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
        legend_outside(ax)
    top.set_title(wrap(scene.title, 60) + f"\n{MODEL_LABELS['sheared_enskog']}, {eps_text(eps)}, {conv} convention",
                  fontsize=10)
    return fig


def draw_convention_audit(data: SceneData):
    """Per model: the variable in both conventions (top) and their ratio consistent/paper (bottom)."""
    scene = data.scene
    models = [m for m in scene.models if m in data.datasets]
    fig = new_figure((3.4 * len(models) + 1.6, 6.4))
    axes = fig.subplots(2, len(models), sharex=True, squeeze=False)
    for j, model in enumerate(models):
        ds = data.datasets[model]
        top, bottom = axes[0, j], axes[1, j]
        for variant in scene.model_variants(model):
            for k, eps in enumerate(scene.eps):
                for variable in scene.outputs:
                    curves = {c: curve_data(ds, Curve(model, variant, c, eps, variable), scene.phi)
                              for c in ("paper", "consistent")}
                    label = rf"$\varepsilon$ = {eps:g}" + (f", {variant}" if variant else "")
                    for ls, (conv, da) in zip(("-", "--"), curves.items()):
                        top.plot(da["phi"], da, ls=ls, color=f"C{k}", label=f"{label}, {conv}")
                    ratio = curves["consistent"] / curves["paper"]
                    bottom.plot(ratio["phi"], ratio, color=f"C{k}", label=label)
        name = MODEL_LABELS.get(model, model)
        variant = scene.model_variants(model)[0] or str(ds["variant"].values[0])
        top.set_title(f"{name} ({variant})", fontsize=10)
        top.set_ylabel(_SYMBOLS.get(scene.outputs[0], scene.outputs[0]) if j == 0 else "")
        bottom.axhline(1 / np.sqrt(2), color="k", lw=0.8, ls=":", label=r"$1/\sqrt{2}$")
        bottom.set_ylabel(r"ratio consistent / paper" if j == 0 else "")
        bottom.set_xlabel(PHI_LABEL)
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
    legend_outside(axes[0, -1])
    legend_outside(axes[1, -1])
    fig.suptitle(scene.title, fontsize=11)
    return fig


def case_variants(tr: xr.Dataset, model: str) -> list[str]:
    """Variants of ``model`` among the cases of a transitions dataset, in stored order."""
    return [str(v) for m, v in zip(tr["case_model"].values, tr["case_variant"].values) if str(m) == model]


def minimum_branches(tr: xr.Dataset, model: str, variant: str, convention: str, max_jump: float = 0.05):
    """The minima of one case as continuous branches: ``[(one_minus_eps, phi_min), ...]``.

    The minima of transitions.nc are sorted by phi at each eps, so the index ``minimum`` is one
    branch only while the number of minima stays the same: a branch is cut where ``n_minima`` changes
    between neighbouring eps (a minimum appears or vanishes), and where phi_min moves by more than
    ``max_jump`` between neighbouring eps (one minimum vanished and another appeared in between), so
    that no line joins two different minima.
    """
    case = int(np.flatnonzero((tr["case_model"].values == model) & (tr["case_variant"].values == variant))[0])
    sel = tr.sel(convention=convention).isel(case=case)
    x = 1.0 - sel["eps"].values
    order = np.argsort(x)
    x = x[order]
    n = sel["n_minima"].values[order]
    phi = sel["phi_min"].transpose("eps", ...).values[order]
    phi = phi.reshape(len(x), -1)
    branches = []
    start = 0
    for k in range(1, len(x) + 1):
        if k == len(x) or n[k] != n[start]:
            for m in range(int(n[start])):
                seg_x, seg_phi = x[start:k], phi[start:k, m]
                cuts = np.flatnonzero(np.abs(np.diff(seg_phi)) > max_jump) + 1
                branches += [(a, b) for a, b in zip(np.split(seg_x, cuts), np.split(seg_phi, cuts))]
            start = k
    return branches


def draw_regime_map(data: SceneData):
    """phi of the minima of mu(phi) against 1 - eps: a row per convention, a column per model, a line per variant.

    Each branch of minima is a line of its own (:func:`minimum_branches`); crosses mark the threshold
    eps (``eps_threshold``, ``phi_threshold``) where a minimum appears or disappears.
    """
    tr, scene = data.transitions, data.scene
    conventions = [c for c in scene.conventions if c in tr["convention"].values]
    models = [m for m in scene.models if m in set(tr["case_model"].values.tolist())]
    fig = new_figure((3.3 * len(models) + 1.8, 3.0 * len(conventions) + 0.8))
    axes = fig.subplots(len(conventions), len(models), sharex=True, sharey=True, squeeze=False)
    for row, conv in enumerate(conventions):
        for col, model in enumerate(models):
            ax = axes[row, col]
            for k, variant in enumerate(case_variants(tr, model)):
                style = dict(ls=_LINESTYLES[k % len(_LINESTYLES)], color=f"C{k}")
                for b, (x, phi) in enumerate(minimum_branches(tr, model, variant, conv)):
                    ax.plot(x, phi, lw=1.6, label=variant if b == 0 else None, marker="o" if x.size == 1 else None,
                            ms=3, **style)  # a one-eps branch is a dot
                case = int(np.flatnonzero((tr["case_model"].values == model) & (tr["case_variant"].values == variant))[0])
                if "eps_threshold" in tr and "phi_threshold" in tr:
                    ax.plot(1.0 - tr["eps_threshold"].sel(convention=conv).isel(case=case),
                            tr["phi_threshold"].sel(convention=conv).isel(case=case), "x", color=f"C{k}", ms=7)
            ax.set_xscale("log")
            ax.grid(alpha=0.3, which="both")
            ax.set_title(f"{MODEL_LABELS.get(model, model)}, {conv} convention", fontsize=9)
            if row == len(conventions) - 1:
                ax.set_xlabel(INELASTICITY_LABEL)
            if col == 0:
                ax.set_ylabel(r"$\varphi$ of the minimum of $\mu(\varphi)$")
            if row == len(conventions) - 1:  # below the bottom row: a legend per model, off the data
                ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.22), frameon=False, ncol=2)
    fig.suptitle(scene.title + r"  ($\times$: a minimum appears or vanishes)", fontsize=11)
    return fig
