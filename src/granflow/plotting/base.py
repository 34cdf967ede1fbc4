"""What every drawing function shares: the scene's data, figure creation and saving, labels.

Figures are :class:`matplotlib.figure.Figure` objects created without pyplot, so no backend is
chosen or changed here (saving to png/pdf uses the Agg/PDF canvases by file suffix).
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from ..io import read_dataset
from ..pipeline.gitt_jobs import scene_default_gitt_datasets, scene_gitt_datasets
from ..pipeline.paths import liquid_gas_path, mct_path, model_path, transitions_path
from ..pipeline.scenes import Curve, Scene

__all__ = [
    "MODEL_LABELS", "EFFECT_LABELS", "VARIABLE_LABELS", "PHI_LABEL", "INELASTICITY_LABEL", "PHI_TOL",
    "SceneData", "new_figure", "save_figure", "axis_label", "select", "curve_data", "near", "wrap",
    "legend_outside", "eps_text", "bagnold_points", "mark_failed",
]

#: Legend names of the gas models (the paper's wording).
MODEL_LABELS = {
    "dilute_elastic": "dilute elastic",
    "sheared_enskog": "sheared Enskog",
    "maxwell": "IMM",
    "bgk": "BGK",
}

#: Legend names of the GITT stress contributions.
EFFECT_LABELS = {"full": "GITT (kernel + Enskog)", "kernel": "kernel term only", "enskog": "Enskog term only"}

#: Axis labels (mathtext) of the variables drawn most.
VARIABLE_LABELS = {
    "mu": r"effective friction $\mu = \tau / P$",
    "mu_bagnold": r"effective friction $\mu = \tau/P$ at $\mathrm{Pe}_{\max}$",
    "pe_max": r"Bagnold Péclet number $\mathrm{Pe}_{\max} = \dot\gamma_{\max}/\omega_c$",
    "tau": r"reduced shear stress $\tau$",
    "pressure": r"reduced pressure $P$",
    "phi_q": r"density correlator $\Phi_q(t)$",
}
PHI_LABEL = r"packing fraction $\varphi$"
INELASTICITY_LABEL = r"inelasticity $1 - \varepsilon$"

PHI_TOL = 1e-9
_EPS_TOL = 1e-9


@dataclass
class SceneData:
    """A scene with the results it reads: ``datasets[model]`` (gas models), ``transitions`` (gas minima,
    or None), ``liquid_gas`` (maxima of the GITT Bagnold mu, or None) and ``results[path]`` (GITT, MCT and
    analysis datasets)."""

    scene: Scene
    datasets: Mapping[str, xr.Dataset] = field(default_factory=dict)
    transitions: xr.Dataset | None = None
    results: Mapping[str, xr.Dataset] = field(default_factory=dict)
    liquid_gas: xr.Dataset | None = None

    @classmethod
    def load(cls, scene: Scene, inputs) -> "SceneData":
        """Open the result files of ``inputs`` (paths as listed by :meth:`granflow.pipeline.plan.Plan.scene_inputs`)."""
        paths = {str(Path(p)) for p in inputs}
        datasets = {m: read_dataset(model_path(m)) for m in scene.models if model_path(m) in paths}
        transitions = read_dataset(transitions_path()) if transitions_path() in paths else None
        liquid_gas = read_dataset(liquid_gas_path()) if liquid_gas_path() in paths else None
        results = {p: read_dataset(p) for p in sorted(paths)
                   if (p.startswith(("results/gitt/", "results/analysis/")) and p != liquid_gas_path())
                   or p == mct_path()}
        return cls(scene, datasets, transitions, results, liquid_gas)

    def gitt(self, effect: str, eps: float) -> xr.Dataset:
        """The GITT dataset of one (effect, eps) of the scene."""
        return self.results[scene_gitt_datasets(self.scene)[(effect, eps)]]

    def default_gitt(self, effect: str, eps: float) -> xr.Dataset:
        """The GITT dataset of one (effect, eps) with the config's default settings (scenes with overrides)."""
        return self.results[scene_default_gitt_datasets(self.scene)[(effect, eps)]]


def new_figure(figsize=(6.4, 4.6)) -> Figure:
    """An empty figure with constrained layout (no pyplot: no global figure registry, no backend)."""
    return Figure(figsize=figsize, layout="constrained")


def save_figure(fig: Figure, paths) -> None:
    """Save ``fig`` to every path (format from the suffix).

    The constrained layout is solved once, in the first save, and then frozen: the later formats reuse the
    axes positions (figure coordinates, independent of the format) instead of solving the layout again
    (what that saves: benchmarks/figure_saves.py).
    """
    engine = fig.get_layout_engine()
    try:
        for path in paths:
            Path(path).parent.mkdir(parents=True, exist_ok=True)
            fig.savefig(path, dpi=150)
            fig.set_layout_engine("none")
    finally:
        fig.set_layout_engine(engine)


def axis_label(attrs: Mapping, fallback: str = "") -> str:
    """``long_name [units]`` (units omitted when dimensionless, ``"1"``)."""
    name = attrs.get("long_name", fallback)
    units = attrs.get("units", "1")
    return name if units in ("1", "") else f"{name} [{units}]"


def select(da: xr.DataArray, curve: Curve) -> xr.DataArray:
    """``da`` at the curve's convention, variant (default: the first stored) and eps (exact within 1e-9)."""
    if "convention" in da.dims:
        da = da.sel(convention=curve.convention)
    if "variant" in da.dims:
        da = da.sel(variant=curve.variant) if curve.variant is not None else da.isel(variant=0)
    if "eps" in da.dims:
        da = da.sel(eps=curve.eps, method="nearest")
        if abs(float(da["eps"]) - curve.eps) > _EPS_TOL:
            raise KeyError(f"eps = {curve.eps} not in the dataset (nearest {float(da['eps'])})")
    return da


def curve_data(ds: xr.Dataset, curve: Curve, phi=None) -> xr.DataArray:
    """The variable of ``curve`` as a function of phi, restricted to the scene's ``phi`` values."""
    da = select(ds[curve.variable], curve)
    if phi is not None:
        da = da.sel(phi=np.asarray(phi), method="nearest", tolerance=PHI_TOL)
    return da


def near(da, dim: str, value: float, tol: float = 1e-6):
    """``da`` at the ``dim`` value nearest ``value``; KeyError if it is further than ``tol``."""
    out = da.sel({dim: value}, method="nearest")
    if abs(float(out[dim]) - value) > tol:
        raise KeyError(f"{dim} = {value} not in the dataset (nearest {float(out[dim])})")
    return out


def wrap(text: str, width: int = 70) -> str:
    """``text`` broken into lines of at most ``width`` characters."""
    return "\n".join(textwrap.wrap(text, width))


def eps_text(eps) -> str:
    r"""``$\varepsilon = 0.85$`` (or ``$\varepsilon = 0.85, 0.99$``)."""
    return r"$\varepsilon$ = " + ", ".join(f"{e:g}" for e in np.atleast_1d(eps))


def legend_outside(ax, **kwargs) -> None:
    """The legend to the right of the axes, where it cannot cover data (constrained layout makes room)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                  **{"fontsize": 8, "frameon": False, **kwargs})


def bagnold_points(data: SceneData, effect: str, eps: float, variable: str):
    """(phi, values, ok) of a solved GITT effect at the scene's phi; ``ok``: converged with a finite value
    (a failed Bagnold search has NaN values)."""
    ds = data.gitt(effect, eps).sel(phi=data.scene.phi, method="nearest", tolerance=PHI_TOL)
    da = ds[variable].sel(eps=eps, method="nearest")
    conv = ds["converged"].sel(eps=eps, method="nearest")
    return ds["phi"].values, da.values, conv.values.astype(bool) & np.isfinite(da.values)


def mark_failed(ax, phi, ok, label: str | None = "Bagnold search failed (no value)"):
    """Red crosses on the phi axis at the points without a result (their values are NaN); returns the
    label if it was not used (for the next call), else None."""
    ok = np.asarray(ok, bool)
    if ok.all():
        return label
    ax.plot(np.asarray(phi)[~ok], np.full(int((~ok).sum()), 0.03), "x", color="red", ms=8, mew=2, clip_on=False,
            transform=ax.get_xaxis_transform(), label=label)
    return None
