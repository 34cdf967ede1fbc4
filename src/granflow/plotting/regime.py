"""Regime figures: the liquid-gas transition (maxima of the GITT Bagnold mu, from
``results/analysis/transitions_liquid_gas.nc``), the synthesis of the models and the regime map with
both transition lines (the gas minima from ``results/kinetic/transitions.nc``)."""

from __future__ import annotations

import logging

import numpy as np

from ..analysis.liquid_gas import INTERIOR, RISING
from ..pipeline.scenes import Curve
from .base import (EFFECT_LABELS, INELASTICITY_LABEL, MODEL_LABELS, PHI_LABEL, VARIABLE_LABELS, SceneData,
                   bagnold_points, curve_data, eps_text, legend_outside, mark_failed, new_figure, wrap)
from .gas import minimum_branches, transition_points
from .grains import draw_grain_transitions, draw_grains

__all__ = ["liquid_gas_rows", "draw_liquid_gas", "draw_recap", "draw_regime_map"]

_DEFAULT_VARIANTS = {"dilute_elastic": "full", "sheared_enskog": "total", "maxwell": "bare", "bgk": "bare"}
_EDGE_TEXT = {RISING: "still rising at the largest phi", 3: "largest at the smallest phi"}


def liquid_gas_rows(data: SceneData) -> list[dict]:
    """The liquid-gas transition of each eps of the scene (its own GITT dataset's row), as dicts with
    ``eps``, ``phi_max``, ``mu_max``, ``status``, ``interior``, ``phi_hi``."""
    lg, scene = data.liquid_gas, data.scene
    out = []
    for eps in scene.eps:
        row = lg.sel(dataset=scene.gitt.dataset_stem("full", eps))
        status = int(row.status)
        out.append({"eps": eps, "phi_max": float(row.phi_max), "mu_max": float(row.mu_max), "status": status,
                    "interior": status == INTERIOR, "phi_hi": float(row.phi_hi), "phi_lo": float(row.phi_lo)})
    return out


def draw_liquid_gas(data: SceneData):
    """Left: Bagnold mu(phi) per eps with its maximum; right: phi of the maximum against 1 - eps.

    The maxima are those of the liquid-gas transitions dataset; a maximum at the end of the phi grid
    (no interior maximum) is an open triangle at that end, said in the legend.
    """
    scene = data.scene
    log = logging.getLogger(f"figure.{scene.name}")
    fig = new_figure((12.0, 4.6))
    left, right = fig.subplots(1, 2)
    rows = liquid_gas_rows(data)
    for k, (eps, row) in enumerate(zip(scene.eps, rows)):
        phi, mu, conv = bagnold_points(data, "full", eps, "mu")
        color = f"C{k}"
        left.plot(phi[conv], mu[conv], "o-", ms=3, color=color, lw=1.4, label=rf"$\varepsilon$ = {eps:g}")
        mark_failed(left, phi, conv, None)
        log.info("eps=%g: max of mu at phi=%.4f (mu=%.4f), status %d", eps, row["phi_max"], row["mu_max"], row["status"])
        left.plot([row["phi_max"]], [row["mu_max"]], "*" if row["interior"] else "^", ms=11, color=color,
                  mfc=color if row["interior"] else "none")
        draw_grains(left, eps, "mu", color=color, label=rf"simulated grains, $\varepsilon$ = {eps:g}")
    left.plot([], [], "k*", ms=9, label="interior maximum")
    left.plot([], [], "k^", ms=8, mfc="none", label="largest at the grid edge")
    left.set_xlabel(PHI_LABEL)
    left.set_ylabel(VARIABLE_LABELS["mu_bagnold"])
    left.set_title(r"GITT Bagnold friction $\mu(\varphi)$ and its maximum", fontsize=9)
    left.grid(alpha=0.3)
    legend_outside(left)
    one_minus = 1.0 - np.array(scene.eps)
    pm = np.array([r["phi_max"] for r in rows])
    inner = np.array([r["interior"] for r in rows], bool)
    right.plot(one_minus[inner], pm[inner], "o-", color="k", label="interior maximum (parabolic refinement)")
    right.plot(one_minus[~inner], pm[~inner], "^", ms=10, color="tab:red", mfc="none", mew=1.8,
               label=rf"no interior maximum: $\mu$ largest at $\varphi$ = {float(scene.phi.max()):g}")
    for x, r in zip(one_minus, rows):
        if r["interior"]:
            right.annotate(f"{r['phi_max']:.3f}", (x, r["phi_max"]), textcoords="offset points", xytext=(5, 6),
                           fontsize=8)
    lo, hi = float(scene.phi.min()), float(scene.phi.max())
    draw_grain_transitions(right, kinds=("maximum",))
    right.axhspan(lo, hi, color="0.92", zorder=0, label=r"$\varphi$ range computed")
    right.set_ylim(lo - 0.03, hi + 0.03)
    right.set_xscale("log")
    right.margins(x=0.12)
    right.set_xlabel(INELASTICITY_LABEL)
    right.set_ylabel(r"$\varphi$ of the maximum of $\mu(\varphi)$")
    right.set_title(r"liquid-gas transition $\varphi_{LG}(\varepsilon)$", fontsize=9)
    right.grid(alpha=0.3, which="both")
    legend_outside(right)
    fig.suptitle(scene.title, fontsize=11)
    return fig


def draw_recap(data: SceneData):
    """figRecap: mu(phi) of the gas models and of GITT (Bagnold) at one eps on one axis, with the
    dilute/dense-gas transitions (transitions.nc) and the liquid-gas transition (the maximum of the
    GITT mu from the liquid-gas dataset, or "none in range") marked."""
    scene = data.scene
    eps = scene.eps[0]
    conv = scene.conventions[0]
    fig = new_figure((8.6, 5.0))
    ax = fig.subplots()
    hi = float(scene.phi.max())
    for k, model in enumerate(scene.gas_models):
        variant = scene.model_variants(model)[0] or _DEFAULT_VARIANTS.get(model)
        curve = Curve(model, variant, conv, eps, "mu")
        da = curve_data(data.datasets[model], curve).sel(phi=slice(0, hi + 1e-9))
        color = f"C{k}"
        name = MODEL_LABELS.get(model, model)
        ax.plot(da.phi, da, color=color, lw=1.8, label=f"{name} ({variant})")
        for phi_t, mu_t in transition_points(data, curve):
            ax.axvline(phi_t, color=color, ls="--", lw=1.0)
            ax.plot([phi_t], [mu_t], "o", color=color, ms=6, mec="k",
                    label=rf"dilute/dense gas ({name}): $\varphi$ = {phi_t:.3f}")
    phi, mu, conv_ok = bagnold_points(data, "full", eps, "mu")
    ax.plot(phi[conv_ok], mu[conv_ok], "D-", color="C3", ms=4, lw=1.6,
            label=EFFECT_LABELS["full"] + r" at $\mathrm{Pe}_{\max}$")
    mark_failed(ax, phi, conv_ok)
    draw_grains(ax, eps, "mu", phi_range=(0.0, hi))
    row = liquid_gas_rows(data)[0]
    if row["interior"]:
        ax.axvline(row["phi_max"], color="C3", ls=":", lw=1.4)
        ax.plot([row["phi_max"]], [row["mu_max"]], "*", color="C3", ms=14, mec="k",
                label=rf"liquid-gas (max of GITT $\mu$): $\varphi$ = {row['phi_max']:.3f}")
    else:
        ax.plot([], [], " ", label=rf"liquid-gas (max of GITT $\mu$): none for $\varphi \leq$ {row['phi_hi']:g}")
    ax.set_xlabel(PHI_LABEL)
    ax.set_ylabel(VARIABLE_LABELS["mu"])
    ax.set_xlim(0, hi * 1.03)
    ax.set_yscale("log")
    ax.set_title(wrap(scene.title, 60) + f"\n{eps_text(eps)}, {conv} convention", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    legend_outside(ax)
    return fig


def draw_regime_map(data: SceneData):
    """regime_map: the dilute/dense-gas transition (every branch of minima of mu, transitions.nc) of
    every gas model and the liquid-gas transition (maximum of the GITT Bagnold mu per eps) against 1 - eps."""
    scene, tr = data.scene, data.transitions
    conv = scene.conventions[0]
    fig = new_figure((9.6, 5.0))
    ax = fig.subplots()
    styles = ("-", "--", "-.", ":")
    for k, model in enumerate(scene.gas_models):
        variant = scene.model_variants(model)[0] or _DEFAULT_VARIANTS.get(model)
        if not ((tr["case_model"].values == model) & (tr["case_variant"].values == variant)).any():
            continue
        for b, (x, phi) in enumerate(minimum_branches(tr, model, variant, conv)):
            ax.plot(x, phi, ls=styles[k % 4], color=f"C{k}", lw=2.0 if b == 0 else 1.0,
                    marker="o" if x.size == 1 else None, ms=3,
                    label=f"dilute/dense gas: {MODEL_LABELS.get(model, model)} ({variant})" if b == 0 else None)
    rows = liquid_gas_rows(data)
    x = np.array([1.0 - r["eps"] for r in rows])
    pm = np.array([r["phi_max"] for r in rows])
    inner = np.array([r["interior"] for r in rows], bool)
    ax.plot(x[inner], pm[inner], "k*-", ms=12, label=r"liquid-gas: max of GITT $\mu$ (interior)")
    ax.plot(x[~inner], pm[~inner], "^", ms=10, color="k", mfc="none", mew=1.6,
            label=rf"liquid-gas: no interior maximum ($\mu$ largest at $\varphi$ = {float(scene.phi.max()):g})")
    draw_grain_transitions(ax)
    ax.axhspan(float(scene.phi.min()), float(scene.phi.max()), color="0.92", zorder=0,
               label=r"$\varphi$ range of the GITT grid")
    ax.set_xscale("log")
    ax.set_xlabel(INELASTICITY_LABEL)
    ax.set_ylabel(r"packing fraction $\varphi$ of the transition")
    ax.set_ylim(0, 0.62)
    ax.set_title(wrap(scene.title, 70) + f"\n{conv} convention", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    legend_outside(ax)
    return fig
