"""Quiescent granular MCT figures: the correlators around the glass transition."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps

from ..pipeline.paths import mct_path
from .base import PHI_TOL, SceneData, near, new_figure, wrap

__all__ = ["draw_quiescent_correlators"]


def draw_quiescent_correlators(data: SceneData):
    """Quiescent MCT Phi_q(t) at the scene's q against t, a panel per eps, a line per phi.

    A line is labelled glass (dashed) when the non-ergodicity parameter f_q at that q is non-zero.
    """
    scene = data.scene
    ds = data.results[mct_path()]
    fig = new_figure((5.2 * len(scene.eps), 4.4))
    axes = fig.subplots(1, len(scene.eps), squeeze=False, sharey=True)
    cmap = colormaps["plasma"]
    q_used = None
    for ax, eps in zip(axes[0], sorted(scene.eps, reverse=True)):  # elastic first
        sub = near(ds, "eps", eps)
        for i, phi in enumerate(scene.phi):
            pt = near(sub, "phi", float(phi), tol=PHI_TOL)
            corr = pt["phi_q"].sel(q=scene.q or 7.0, method="nearest")
            ok = np.isfinite(corr.values) & (corr["t"].values > 0)
            f_q = float(pt["f_q"].sel(q=float(corr["q"]))) if "f_q" in pt else float("nan")
            state = "glass" if f_q > 1e-3 else "liquid"
            ax.plot(corr["t"].values[ok], corr.values[ok], color=cmap(0.85 * i / max(1, len(scene.phi) - 1)),
                    ls="--" if state == "glass" else "-", lw=1.6,
                    label=rf"$\varphi$ = {phi:g} ({state}, $f_q$ = {f_q:.2f})")
            q_used = float(corr["q"])
        d = float(sub["d"]) if "d" in sub.coords else 1.0 - eps
        ax.set_title(rf"$\varepsilon$ = {eps:g}" + (f" (computed at $1-\\varepsilon$ = {d:.0e})" if eps >= 1.0 else ""),
                     fontsize=10)
        ax.set_xscale("log")
        ax.set_xlabel(r"time $t$  [$\sigma\,(m/T)^{1/2}$]")
        ax.grid(alpha=0.3, which="both")
        # per panel (the states differ with eps); lower left is empty: every correlator starts at 1
        ax.legend(fontsize=8, loc="lower left", frameon=False)
    axes[0, 0].set_ylabel(rf"$\Phi_q(t)$ at $q\sigma$ = {q_used:.2f}")
    fig.suptitle(wrap(scene.title, 90), fontsize=11)
    return fig
