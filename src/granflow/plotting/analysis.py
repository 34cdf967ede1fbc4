"""Figures of the analyses of GITT results: master curves below the Bagnold point and the fitted
time-scale laws (drawn from ``results/analysis/`` only)."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps

from ..analysis.fitting import is_constrained
from ..analysis.grain_master_curve import grain_master_curve
from ..analysis.master_curve import rescaled_law
from ..analysis.timescale import mu_of_i
from ..pipeline.paths import analysis_path
from ..pipeline.scenes import scene_master_curves
from .base import PHI_LABEL, PHI_TOL, SceneData, eps_text, legend_outside, new_figure, wrap
from .grains import GRAINS_LABEL

__all__ = ["draw_master_curve", "draw_toy_model_fit"]

#: Name of the collapse metric in the figures (``d`` is reserved for 1 - eps).
COLLAPSE = r"$\delta_c$"


def draw_master_curve(data: SceneData):
    """figMas99/85: the rescaled friction ``y = mu/mu(Pe_max)`` against ``x = Pe/Pe_max``, drawn as
    ``y/x`` (left): the master law ``y = (1 + x0)/(1 + x0/x)`` is then ``y/x = (1 + x0)/(x + x0)``, a
    plateau ``(1 + x0)/x0`` below ``x0`` falling to 1 at the Bagnold point, so the collapse (or not)
    of the curves and the crossover ``x0`` are visible instead of the trivial slope-1 tail of ``y``.
    Right: the collapse metric per phi with the threshold and the measured collapse range.
    The simulated grains (the driven DEM flow curves, :mod:`granflow.analysis.grain_master_curve`) are
    drawn at the scene's eps where they exist: diamonds with one standard error, their own master law,
    and on the right their collapse metric beside its statistical floor."""
    scene = data.scene
    grains = {float(eps): grain_master_curve(float(eps)) for eps in scene.eps}
    grains = {eps: mc for eps, mc in grains.items() if mc is not None}
    if grains:
        fig = new_figure((16.0, 4.8))
        left, zoom, right = fig.subplots(1, 3, width_ratios=(1.5, 1.1, 1))
    else:
        fig = new_figure((11.5, 4.8))
        left, right = fig.subplots(1, 2, width_ratios=(1.6, 1))
    cmap = colormaps["viridis"]
    lo_phi, hi_phi = min(scene.phi), max(scene.phi)

    def color(phi):
        return cmap(0.9 * (phi - lo_phi) / max(hi_phi - lo_phi, 1e-12))

    for (effect, eps), path in scene_master_curves(scene).items():
        mc = data.results[path].sel(phi=scene.phi, method="nearest", tolerance=PHI_TOL)
        thr = float(mc.attrs["threshold"])
        for phi in mc.phi.values:
            row = mc.sel(phi=phi)
            good = bool(row.in_collapse_range)
            left.plot(row.x, row.y / row.x, "o-" if good else "s--", ms=3.5, lw=1.3 if good else 0.9, color=color(phi),
                      label=rf"$\varphi$ = {phi:g}" + ("" if good else r" (outside the collapse)"))
        x = np.geomspace(float(np.nanmin(mc.x)), 1.0, 200)
        x0, x0e = float(mc.x0_global), float(mc.x0_global_err)
        left.plot(x, rescaled_law(x, x0) / x, "k-", lw=2.2, alpha=0.6, zorder=5,
                  label=rf"master law, $x_0$ = {x0:.3g} $\pm$ {x0e:.2g}")
        if float(np.nanmin(mc.x)) < x0 < 1.0:  # the crossover, where it lies inside the data
            left.axvline(x0, color="k", ls=":", lw=1.0)
        metric = mc.collapse_metric.values
        inside = mc.in_collapse_range.values.astype(bool)
        right.plot(mc.phi, metric, "-", color="0.6", lw=0.8, zorder=1)
        right.scatter(mc.phi.values, metric, c=[color(p) for p in mc.phi.values], s=36, zorder=3,
                      edgecolors=np.where(inside, "k", "r"), label="GITT")
        if "collapse_metric_empirical" in mc:
            right.plot(mc.phi, mc.collapse_metric_empirical, "^:", color="0.5", ms=4,
                       label=r"model-free twin (distance to the other curves)")
        right.axhline(thr, color="r", ls="--", lw=1.0, label=f"threshold {thr:g}")
        lo, hi = float(mc.attrs["collapse_phi_min"]), float(mc.attrs["collapse_phi_max"])
        if np.isfinite(lo):
            right.axvspan(lo, hi, color="tab:green", alpha=0.12, lw=0,
                          label=rf"measured collapse range $\varphi \in$ [{lo:.2f}, {hi:.2f}]")
        else:
            right.plot([], [], " ", label=f"no phi with {COLLAPSE} below {thr:g}")
    for eps, mc in grains.items():
        gitt = data.results[scene_master_curves(scene)[next(k for k in scene_master_curves(scene) if
                                                             abs(k[1] - eps) < 1e-9)]]
        _draw_grain_master_curve(left, zoom, right, mc, gitt, color)
    left.set_xscale("log")
    ratios = np.concatenate([line.get_ydata() for line in left.get_lines()])
    ratios = ratios[np.isfinite(ratios) & (ratios > 0)]
    if ratios.size and ratios.max() / ratios.min() > 10:  # a plateau well above 1: log axis
        left.set_yscale("log")
    # else linear: y/x stays near 1 (mu nearly proportional to Pe, x0 >> 1) and the spread is the signal
    left.set_xlabel(r"$x = \mathrm{Pe}/\mathrm{Pe}_{\max}$")
    left.set_ylabel(r"$y/x$ with $y = \mu/\mu(\mathrm{Pe}_{\max})$")
    left.grid(alpha=0.3, which="both")
    left.set_title(r"rescaled friction over $x$ (master law: plateau $(1+x_0)/x_0$ for $x \ll x_0$)", fontsize=9)
    legend_outside(left, fontsize=7)
    right.set_yscale("log")
    right.set_xlabel(PHI_LABEL)
    right.set_ylabel(f"collapse metric {COLLAPSE}" + r" (RMS of $\ln y/y_{\rm master}$)")
    right.set_title(r"distance of each curve to the master law", fontsize=9)
    right.grid(alpha=0.3, which="both")
    right.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    fig.suptitle(wrap(scene.title, 100) + f", {eps_text(scene.eps)}", fontsize=10)
    return fig


def _draw_grain_master_curve(left, zoom, right, mc, gitt, color) -> None:
    """The simulated flow curves ``mc`` (:func:`~granflow.analysis.grain_master_curve.grain_master_curve`) on the
    three panels: beside every GITT curve (left), zoomed on their x range with the GITT curves of the same phi
    (middle, linear), and their collapse metric beside its statistical floor (right)."""
    for phi in mc.phi.values:
        row = mc.sel(phi=phi)
        ok = np.isfinite(row.y.values)
        if not ok.any():
            continue
        x, yx, err = row.x.values[ok], (row.y / row.x).values[ok], (row.y_err / row.x).values[ok]
        style = dict(fmt="D:", ms=4.5, lw=0.8, capsize=2, color=color(phi), mec="k", mew=0.6, zorder=6)
        left.errorbar(x, yx, yerr=err, label=rf"{GRAINS_LABEL}, $\varphi$ = {phi:g}", **style)
        zoom.errorbar(x, yx, yerr=err, label=rf"grains $\varphi$ = {phi:g}", **style)
        near = np.abs(gitt.phi.values - phi) < PHI_TOL
        if near.any():
            g = gitt.isel(phi=int(np.flatnonzero(near)[0]))
            inside = g.x.values >= 0.8 * float(np.nanmin(mc.x))
            zoom.plot(g.x.values[inside], (g.y / g.x).values[inside], "-", color=color(phi), lw=1.6,
                      label=rf"GITT $\varphi$ = {phi:g}")
    x0, x0_err = float(mc.x0_global), float(mc.x0_global_err)
    if np.isfinite(x0):
        x = np.geomspace(float(np.nanmin(mc.x)), 1.0, 100)
        label = (rf"grains' master law, $x_0$ = {x0:.3g} $\pm$ {x0_err:.2g}" if is_constrained(x0, x0_err)
                 else r"grains' master law, $x_0$ not constrained (no thinning resolved)")
        for ax in (left, zoom):
            ax.plot(x, rescaled_law(x, x0) / x, "k--", lw=1.4, zorder=6, label=label)
    zoom.set_xlabel(r"$x = \mathrm{Pe}/\mathrm{Pe}_{\max}$")
    zoom.set_ylabel(r"$y/x$")
    zoom.set_title("simulated grains (diamonds, one standard error) beside GITT at the same phi", fontsize=9)
    zoom.grid(alpha=0.3)
    zoom.legend(fontsize=6.5, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    right.errorbar(mc.phi.values, mc.collapse_metric.values, fmt="kD", ms=5, mfc="w", zorder=4,
                   label=f"{GRAINS_LABEL}")
    right.plot(mc.phi.values, mc.collapse_noise.values, "_", color="k", ms=12, mew=1.5, zorder=4,
               label=r"grains: $\delta_c$ of their statistical errors alone")


def _fit_text(ds, prefix: str, names, symbols) -> str:
    """``name = value ± error`` per parameter; a parameter whose error exceeds its value is flagged."""
    parts = []
    for n in names:
        v, e = float(ds[f"{prefix}{n}"]), float(ds[f"{prefix}{n}_err"])
        flag = "" if is_constrained(v, e) else " (not constrained)"
        parts.append(f"{symbols.get(n, n)} = {v:.3g} $\\pm$ {e:.2g}{flag}")
    return ", ".join(parts)


_PADE_SYMBOLS = {"mu1": r"$\mu_1$", "mu2": r"$\mu_2$", "wi0": r"$\mathrm{Wi}_0$", "i0": r"$I_0$"}


def draw_toy_model_fit(data: SceneData):
    """toy_model_fit: left, GITT flow curves mu against I with the fitted Pade law eqMuGITT per phi;
    right, the liquid Bagnold branch mu(I) with the fitted eqMuI.  Parameters whose covariance error
    exceeds their value are marked "not constrained" (:func:`granflow.analysis.fitting.is_constrained`)."""
    scene = data.scene
    ds = data.results[analysis_path(scene.name)]
    fig = new_figure((12.5, 5.2))
    left, right = fig.subplots(1, 2)
    cmap = colormaps["plasma"]
    n = ds.sizes["phi"]
    for i, phi in enumerate(ds.phi.values):
        row = ds.sel(phi=phi)
        color = cmap(0.9 * i / max(1, n - 1))
        used = row.in_pade_fit.values.astype(bool)
        left.plot(row.inertial.values, row.mu.values, "o" if used.any() else "x", ms=3.5, color=color,
                  mfc=color if used.any() else "none",
                  label=rf"$\varphi$ = {phi:g}" + ("" if used.any() else " (not fitted)"))
        if "mu_pade" in ds and used.any():
            left.plot(row.inertial.values[used], row.mu_pade.values[used], "-", color=color, lw=1.2)
    pade_ok = bool(ds.attrs.get("pade_success", 0))
    left.plot([], [], "k-", label="Padé fit (eqMuGITT)" + ("" if pade_ok else " (not converged)"))
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel(r"inertial number $I$")
    left.set_ylabel(r"effective friction $\mu$")
    left.set_title(wrap(r"Padé $\mu(\mathrm{Wi}, I)$: " + _fit_text(ds, "pade_", ("mu1", "mu2", "wi0", "i0"), _PADE_SYMBOLS)
                        + f"; rms rel. residual {float(ds.attrs.get('pade_rms', np.nan)):.3g}", 80), fontsize=8)
    left.grid(alpha=0.3, which="both")
    legend_outside(left, fontsize=7)
    right.plot(ds.mui_inertial, ds.mui_mu_sample, "o", color="C0", label=r"GITT Bagnold points, liquid branch")
    for x, y, p in zip(ds.mui_inertial.values, ds.mui_mu_sample.values, ds.mui_phi.values):
        right.annotate(f"{p:g}", (x, y), textcoords="offset points", xytext=(4, -10), fontsize=7)
    i_grid = np.geomspace(float(ds.mui_inertial.min()) / 1.5, float(ds.mui_inertial.max()) * 1.5, 200)
    mu1, mu2, i0 = (float(ds[f"mui_{k}"]) for k in ("mu1", "mu2", "i0"))
    right.plot(i_grid, mu_of_i(i_grid, mu1, mu2, i0), "k-", label=r"$\mu(I)$ fit (eqMuI)")
    right.set_xscale("log")
    right.set_xlabel(r"inertial number $I$ at $\mathrm{Pe}_{\max}$")
    right.set_ylabel(r"effective friction $\mu$ at $\mathrm{Pe}_{\max}$")
    right.set_title(wrap(rf"$\mu(I)$ on $\varphi \geq$ {float(ds.attrs['liquid_phi_min']):g} (numbers: $\varphi$): "
                         + _fit_text(ds, "mui_", ("mu1", "mu2", "i0"), _PADE_SYMBOLS), 70), fontsize=8)
    right.grid(alpha=0.3, which="both")
    right.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), frameon=False)
    fig.suptitle(wrap(scene.title, 110) + rf"  ($\varepsilon$ = {float(ds.eps):g})", fontsize=10)
    return fig
