"""GITT figures (paper section III): correlators at fixed Pe, Bagnold-point curves, switch settings."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps

from .grains import draw_grains
from .base import (EFFECT_LABELS, PHI_LABEL, PHI_TOL, VARIABLE_LABELS, SceneData, bagnold_points, eps_text,
                   legend_outside, mark_failed, near, new_figure, wrap)

__all__ = ["draw_correlators", "draw_bagnold", "draw_switch"]

_LINESTYLES = ("-", ":", "--", "-.")
_EFFECT_STYLES = {"full": ("o", "-"), "kernel": ("s", "--"), "enskog": (None, ":")}
_GAS_OUTPUT_LABELS = {"pe_max_1": r"sheared Enskog $\mathrm{Pe}^{(1)} = \frac{4}{5} a^*$",
                      "pe_max_2": r"sheared Enskog $\mathrm{Pe}^{(2)} = \Gamma_d / \bar\tau$"}


def _switch(ds, name: str, default):
    return type(default)(ds.attrs.get(f"switch_{name}", default))


def _enskog_curve(data: SceneData, eps: float):
    """The closed-form Enskog-only Bagnold point with the kappa and chi of the scene's GITT datasets."""
    scene = data.scene
    solved = scene.gitt.solved_effects
    ds0 = data.gitt(solved[0], eps) if solved else None
    kappa = _switch(ds0, "kappa", 1.0) if ds0 is not None else float(scene.gitt.switches.get("kappa", 1.0))
    chi = _switch(ds0, "chi", "clisby_mccoy") if ds0 is not None else scene.gitt.switches.get("chi", "clisby_mccoy")
    from ..gitt.bagnold import enskog_bagnold  # here, not at the top: it loads the GITT solver (numba), ~0.4 s per figure job

    return enskog_bagnold(data.datasets["sheared_enskog"], eps, convention=scene.conventions[0], kappa=kappa, chi=chi)


def draw_bagnold(data: SceneData):
    """Bagnold-point variables (``outputs``: mu or pe_max) against phi for every effect and eps.

    Solved effects are markers joined by lines (points without a result: red crosses on the phi axis,
    left out of the lines); the Enskog-only effect is the closed form :func:`granflow.gitt.bagnold.enskog_bagnold`;
    ``gas_outputs`` add sheared Enskog variables (e.g. Pe(1), Pe(2)) on the scene's phi range.
    """
    scene = data.scene
    fig = new_figure((7.6, 4.6))
    ax = fig.subplots()
    variable = scene.outputs[0]
    lo, hi = float(scene.phi.min()), float(scene.phi.max())
    failed_label = "Bagnold search failed (no value)"
    for k, eps in enumerate(scene.eps):
        color = f"C{k}"
        eps_label = rf", $\varepsilon$ = {eps:g}" if len(scene.eps) > 1 else ""
        for effect in scene.gitt.effects:
            marker, ls = _EFFECT_STYLES[effect]
            label = EFFECT_LABELS[effect] + eps_label
            if effect == "enskog" and scene.gitt.run == "bagnold":
                en = _enskog_curve(data, eps).sel(phi=slice(lo - 1e-9, hi + 1e-9))
                ax.plot(en["phi"], en[variable], ls=ls, color=color if len(scene.eps) > 1 else "C2", lw=1.8,
                        label=label + " (closed form)")
                continue
            phi, values, conv = bagnold_points(data, effect, eps, variable)
            c = color if len(scene.eps) > 1 else {"full": "C0", "kernel": "C1"}[effect]
            ax.plot(phi[conv], values[conv], ls=ls, marker=marker, ms=4, color=c, lw=1.6, label=label)
            failed_label = mark_failed(ax, phi, conv, failed_label)
        for j, name in enumerate(scene.gas_outputs):
            see = data.datasets["sheared_enskog"]
            da = near(see[name].sel(convention=scene.conventions[0]), "eps", eps).sel(phi=slice(lo - 1e-9, hi + 1e-9))
            ax.plot(da["phi"], da, color="k", ls=("--", "-.", ":")[j % 3], lw=1.4,
                    label=_GAS_OUTPUT_LABELS.get(name, da.attrs.get("long_name", name)))
        if scene.gitt.run == "bagnold" and variable in ("mu", "pe_max"):
            draw_grains(ax, eps, variable, color="k" if len(scene.eps) == 1 else color, phi_range=(lo, hi))
    if variable == "pe_max":
        ax.set_yscale("log")
    ax.set_xlabel(PHI_LABEL)
    ax.set_ylabel(scene.ylabel or VARIABLE_LABELS.get("mu_bagnold" if variable == "mu" else variable, variable))
    pad = 0.02 * (hi - lo)
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_title(wrap(scene.title, 60) + (f"\n{eps_text(scene.eps[0])}" if len(scene.eps) == 1 else ""), fontsize=10)
    ax.grid(alpha=0.3, which="both")
    legend_outside(ax)
    return fig


def draw_switch(data: SceneData):
    """Bagnold mu(phi) with the scene's switch settings beside the reproduction defaults.

    The defaults are the untagged dataset of the same eps (its every converged point on the scene's
    phi range), the switched curve the scene's own dataset; the switches that differ are named.
    """
    scene = data.scene
    fig = new_figure((7.6, 4.6))
    ax = fig.subplots()
    lo, hi = float(scene.phi.min()), float(scene.phi.max())
    for k, eps in enumerate(scene.eps):
        default = data.default_gitt("full", eps)
        switched = data.gitt("full", eps)
        changed = ", ".join(f"{key[7:]} = {value}" for key, value in switched.attrs.items()
                            if key.startswith("switch_") and str(default.attrs.get(key)) != str(value))
        default = default.sel(eps=eps, method="nearest")
        default = default.sel(phi=slice(lo - 1e-9, hi + 1e-9))
        ok = default["converged"].values.astype(bool) & np.isfinite(default["mu"].values)
        ax.plot(default["phi"].values[ok], default["mu"].values[ok], "o-", color="0.35", ms=4, lw=1.6,
                label="reproduction defaults" + (rf", $\varepsilon$ = {eps:g}" if len(scene.eps) > 1 else ""))
        phi, mu, conv = bagnold_points(data, "full", eps, "mu")
        ax.plot(phi[conv], mu[conv], "D--", color=f"C{k + 3}", ms=5, lw=1.8,
                label="switched: " + (changed or "settings as the defaults"))
        mark_failed(ax, phi, conv)
        draw_grains(ax, eps, "mu", color="k" if len(scene.eps) == 1 else f"C{k + 3}", phi_range=(lo, hi))
    ax.set_xlabel(PHI_LABEL)
    ax.set_ylabel(VARIABLE_LABELS["mu_bagnold"])
    pad = 0.02 * (hi - lo)
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_title(wrap(scene.title, 60) + f"\n{eps_text(scene.eps)}", fontsize=10)
    ax.grid(alpha=0.3)
    legend_outside(ax)
    return fig


def draw_correlators(data: SceneData):
    """GITT Phi_q(t) at the scene's q (nearest grid value) against omega_c t, one line per phi.

    Dashed lines: points that did not converge (see the dataset's ``status``).
    """
    scene = data.scene
    fig = new_figure((7.6, 4.6))
    ax = fig.subplots()
    cmap = colormaps["viridis"]
    q_used = None
    lows = [-0.02]
    for eps in scene.eps:
        ds = data.gitt(scene.gitt.effects[0], eps)
        for j, pe in enumerate(scene.gitt.pe):
            sub = near(near(ds, "eps", eps), "pe", pe, tol=1e-12 + 1e-9 * pe)
            for i, phi in enumerate(scene.phi):
                pt = near(sub, "phi", float(phi), tol=PHI_TOL)
                corr = pt["phi_q"].sel(q=scene.q or 7.0, method="nearest")
                q_used = float(corr["q"])
                ok = np.isfinite(corr.values) & (corr["t"].values > 0)
                x = corr["t"].values[ok] * float(pt["omega_c"])
                conv = bool(pt["converged"])
                label = rf"$\varphi$ = {phi:g}" + ("" if conv else f" ({str(pt['status'].values)})")
                label += f", Pe = {pe:g}" if len(scene.gitt.pe) > 1 else ""
                ax.plot(x, corr.values[ok], color=cmap(i / max(1, len(scene.phi) - 1)),
                        ls=("-" if conv else "--") if len(scene.gitt.pe) == 1 else _LINESTYLES[j % 4], lw=1.6, label=label)
                if ok.any():
                    lows.append(float(np.nanmin(corr.values[ok])) - 0.02)
    ax.set_xscale("log")
    ax.set_xlabel(r"$\omega_c t$")
    ax.set_ylabel(rf"$\Phi_q(t)$ at $q\sigma$ = {q_used:.2f}" if q_used is not None else r"$\Phi_q(t)$")
    ax.set_ylim(min(lows), 1.02)  # the data's own range: underdamped gas correlators swing below zero
    pe_text = ", ".join(f"{p:g}" for p in scene.gitt.pe)
    ax.set_title(wrap(scene.title, 60) + f"\n{eps_text(scene.eps)}, Pe = {pe_text}", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    legend_outside(ax)
    return fig
