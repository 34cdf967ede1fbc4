"""Shared figure helpers: scene config + netCDF results -> matplotlib figures.

The figure scripts in ``workflow/scripts/fig_<scene>.py`` are one call to
:func:`run_scene` with one of the drawing functions below
(:func:`draw_curves`, :func:`draw_regimes`, :func:`draw_convention_audit`,
:func:`draw_regime_map`).  Drawing functions read only the datasets handed to
them (opened from ``results/``), never the models.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from .io import read_dataset  # noqa: E402
from .progress import configure_logging  # noqa: E402
from .scenes import Curve, Scene, load_scenes, model_path, transitions_path  # noqa: E402

__all__ = [
    "MODEL_LABELS",
    "SceneData",
    "axis_label",
    "curve_data",
    "curve_label",
    "plot_curves",
    "draw_curves",
    "draw_curves_marked",
    "mark_transitions",
    "draw_regimes",
    "draw_convention_audit",
    "draw_regime_map",
    "save_figure",
    "run_scene",
]

#: Legend names of the models (the paper's wording).
MODEL_LABELS = {
    "dilute_elastic": "dilute elastic",
    "sheared_enskog": "sheared Enskog",
    "maxwell": "IMM",
    "bgk": "BGK",
}

_EPS_TOL = 1e-9
_PHI_TOL = 1e-9
_LINESTYLES = ("-", ":", "--", "-.")


@dataclass
class SceneData:
    """A scene with the results it reads: ``datasets[model]`` and ``transitions`` (or None)."""

    scene: Scene
    datasets: Mapping[str, xr.Dataset] = field(default_factory=dict)
    transitions: xr.Dataset | None = None

    @classmethod
    def load(cls, scene: Scene, inputs) -> "SceneData":
        """Open the result files of ``inputs`` (paths as listed by :func:`granflow.scenes.scene_inputs`)."""
        paths = {str(Path(p)) for p in inputs}
        datasets = {m: read_dataset(model_path(m)) for m in scene.models if model_path(m) in paths}
        transitions = read_dataset(transitions_path()) if transitions_path() in paths else None
        return cls(scene, datasets, transitions)


def axis_label(attrs: Mapping, fallback: str = "") -> str:
    """``long_name [units]`` (units omitted when dimensionless, ``"1"``)."""
    name = attrs.get("long_name", fallback)
    units = attrs.get("units", "1")
    return name if units in ("1", "") else f"{name} [{units}]"


def _select(da: xr.DataArray, curve: Curve) -> xr.DataArray:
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
    da = _select(ds[curve.variable], curve)
    if phi is not None:
        da = da.sel(phi=np.asarray(phi), method="nearest", tolerance=_PHI_TOL)
    return da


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
        "variable": curve.variable,
        "variant": curve.variant or "",
        "convention": f"{curve.convention} convention",
        "eps": f"ε = {curve.eps:g}",
    }


def curve_label(curve: Curve, ds: xr.Dataset, varying) -> str:
    """Legend text naming only the ``varying`` parts (model, variable, variant, convention, eps)."""
    parts = _label_parts(curve, ds)
    parts["variable"] = ds[curve.variable].attrs.get("long_name", curve.variable)
    return ", ".join(parts[k] for k in ("model", "variable", "variant", "convention", "eps")
                     if k in varying and parts[k]) or parts["model"]


def _varying(data: SceneData, curves: list[Curve]):
    parts = [_label_parts(c, data.datasets[c.model]) for c in curves]
    keys = ("model", "variable", "variant", "convention", "eps")
    varying = {k for k in keys if len({p[k] for p in parts}) > 1}
    fixed = {k: parts[0][k] for k in keys if k not in varying and parts[0][k]}
    return varying, fixed


def _title(scene: Scene, fixed: Mapping[str, str]) -> str:
    extra = ", ".join(fixed[k] for k in ("model", "variant", "convention", "eps") if k in fixed)
    head = f"{scene.figure}: {scene.title}" if scene.title else scene.figure
    return f"{head}\n{extra}" if extra else head


def plot_curves(data: SceneData, ax=None):
    """Draw every curve of the scene against phi; returns ``(fig, ax, {curve: DataArray})``."""
    scene = data.scene
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(6.4, 4.6), layout="constrained")
    curves = _distinct_curves(data)
    varying, fixed = _varying(data, curves)
    styles = scene.linestyles or _LINESTYLES
    drawn = {}
    for i, curve in enumerate(curves):
        ds = data.datasets[curve.model]
        da = curve_data(ds, curve, scene.phi)
        ax.plot(da["phi"], da, ls=styles[i % len(styles)], color=f"C{i}", lw=1.8,
                label=curve_label(curve, ds, varying))
        drawn[curve] = da
    first = curves[0]
    ds0 = data.datasets[first.model]
    ax.set_xlabel(axis_label(ds0["phi"].attrs, "phi"))
    variables = {c.variable for c in curves}
    ax.set_ylabel(scene.ylabel or (axis_label(ds0[first.variable].attrs, first.variable) if len(variables) == 1
                                   else "; ".join(sorted(variables))))
    ax.set_xlim(0.0, float(scene.phi.max()))
    ax.set_title(_title(scene, fixed), fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    return fig, ax, drawn


def _transition_points(data: SceneData, curve: Curve) -> list[tuple[float, float]]:
    """(phi_min, mu_min) of every minimum of the curve's case in transitions.nc."""
    tr = data.transitions
    ds = data.datasets[curve.model]
    variant = curve.variant or str(ds["variant"].values[0])
    match = (tr["case_model"] == curve.model) & (tr["case_variant"] == variant)
    if not bool(match.any()):
        return []
    sel = tr.isel(case=int(np.flatnonzero(match.values)[0]))
    sel = _select(sel["phi_min"], curve), _select(sel["mu_min"], curve)
    return [(float(p), float(m)) for p, m in zip(*(np.atleast_1d(s.values) for s in sel)) if np.isfinite(p)]


def mark_transitions(data: SceneData, ax, drawn: Mapping[Curve, xr.DataArray]) -> None:
    """Black dashed lines (and dots) at the minima of mu(phi) found in transitions.nc."""
    first = True
    for curve in drawn:
        if curve.variable != "mu":
            continue
        for phi_min, mu_min in _transition_points(data, curve):
            ax.axvline(phi_min, color="k", ls="--", lw=1.0,
                       label="transition (min of μ)" if first else None)
            ax.plot([phi_min], [mu_min], "ko", ms=4)
            first = False
    ax.legend(fontsize=9)


def draw_curves(data: SceneData):
    """Every curve of the scene against phi (legend names what differs between curves)."""
    return plot_curves(data)[0]


def draw_regimes(data: SceneData):
    """Curves, with the dilute-gas / dense-gas regimes of the first curve (its minimum of mu) shaded."""
    fig, ax, drawn = plot_curves(data)
    first = dict(list(drawn.items())[:1])
    mark_transitions(data, ax, first)
    points = [p for c in first if c.variable == "mu" for p in _transition_points(data, c)]
    if points:
        phi_t = points[0][0]
        lo, hi = ax.get_xlim()
        ax.axvspan(lo, phi_t, color="tab:blue", alpha=0.07, lw=0)
        ax.axvspan(phi_t, hi, color="tab:orange", alpha=0.07, lw=0)
        ymax = ax.get_ylim()[1]
        ax.text((lo + phi_t) / 2, ymax, "dilute gas", ha="center", va="top", fontsize=10)
        ax.text((phi_t + hi) / 2, ymax, "dense gas", ha="center", va="top", fontsize=10)
    return fig


def draw_curves_marked(data: SceneData):
    """Curves with the transitions of transitions.nc marked."""
    fig, ax, drawn = plot_curves(data)
    mark_transitions(data, ax, drawn)
    return fig


def draw_convention_audit(data: SceneData):
    """Per model: the variable in both conventions (top) and their ratio consistent/paper (bottom)."""
    scene = data.scene
    models = [m for m in scene.models if m in data.datasets]
    fig, axes = plt.subplots(2, len(models), figsize=(3.6 * len(models), 6.4), sharex=True,
                             layout="constrained", squeeze=False)
    for j, model in enumerate(models):
        ds = data.datasets[model]
        top, bottom = axes[0, j], axes[1, j]
        for variant in scene.model_variants(model):
            for k, eps in enumerate(scene.eps):
                for variable in scene.outputs:
                    curves = {c: curve_data(ds, Curve(model, variant, c, eps, variable), scene.phi)
                              for c in ("paper", "consistent")}
                    label = f"ε = {eps:g}" + (f", {variant}" if variant else "")
                    for ls, (conv, da) in zip(("-", "--"), curves.items()):
                        top.plot(da["phi"], da, ls=ls, color=f"C{k}", label=f"{label}, {conv}")
                    ratio = curves["consistent"] / curves["paper"]
                    bottom.plot(ratio["phi"], ratio, color=f"C{k}", label=label)
        name = MODEL_LABELS.get(model, model)
        variant = scene.model_variants(model)[0] or str(ds["variant"].values[0])
        top.set_title(f"{name} ({variant})", fontsize=10)
        top.set_ylabel(axis_label(ds[scene.outputs[0]].attrs, scene.outputs[0]))
        bottom.axhline(1 / np.sqrt(2), color="k", lw=0.8, ls=":", label="1/√2")
        bottom.set_ylabel("ratio consistent / paper")
        bottom.set_xlabel(axis_label(ds["phi"].attrs, "phi"))
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle(f"{scene.figure}: {scene.title}", fontsize=11)
    return fig


def draw_regime_map(data: SceneData):
    """phi of the minima of mu(phi) against 1 - eps: a row per convention, a column per model, a line per variant.

    The first minimum is drawn bold, further minima thin; crosses mark the threshold eps
    (``eps_threshold``, ``phi_threshold``) where a minimum appears or disappears.
    """
    tr, scene = data.transitions, data.scene
    conventions = [c for c in scene.conventions if c in tr["convention"].values]
    models = [m for m in scene.models if m in set(tr["case_model"].values.tolist())]
    fig, axes = plt.subplots(len(conventions), len(models), figsize=(3.5 * len(models), 3.2 * len(conventions)),
                             sharex=True, sharey=True, layout="constrained", squeeze=False)
    one_minus_eps = 1.0 - tr["eps"]
    for row, conv in enumerate(conventions):
        for col, model in enumerate(models):
            ax = axes[row, col]
            for k, variant in enumerate(case_variants(tr, model)):
                case = int(np.flatnonzero((tr["case_model"].values == model) & (tr["case_variant"].values == variant))[0])
                phi_min = tr["phi_min"].sel(convention=conv).isel(case=case)
                minima = phi_min.transpose("minimum", ...) if "minimum" in phi_min.dims else phi_min.expand_dims("minimum")
                for m in range(minima.sizes["minimum"]):
                    ax.plot(one_minus_eps, minima.isel(minimum=m), ls=_LINESTYLES[k % len(_LINESTYLES)],
                            color=f"C{k}", lw=1.8 if m == 0 else 0.8, label=variant if m == 0 else None)
                if "eps_threshold" in tr and "phi_threshold" in tr:
                    ax.plot(1.0 - tr["eps_threshold"].sel(convention=conv).isel(case=case),
                            tr["phi_threshold"].sel(convention=conv).isel(case=case), "x", color=f"C{k}", ms=7)
            ax.set_xscale("log")
            ax.grid(alpha=0.3, which="both")
            ax.set_title(f"{MODEL_LABELS.get(model, model)}, {conv}", fontsize=10)
            if row == len(conventions) - 1:
                ax.set_xlabel("inelasticity 1 - ε")
            if col == 0:
                ax.set_ylabel(axis_label(tr["phi_min"].attrs, "phi_min"))
            if row == 0:
                ax.legend(fontsize=8)
    fig.suptitle(f"{scene.figure}: {scene.title}", fontsize=11)
    return fig


def case_variants(tr: xr.Dataset, model: str) -> list[str]:
    """Variants of ``model`` among the cases of a transitions dataset, in stored order."""
    return [str(v) for m, v in zip(tr["case_model"].values, tr["case_variant"].values) if str(m) == model]


def save_figure(fig, paths) -> None:
    """Save ``fig`` to every path (format from the suffix) and close it."""
    for path in paths:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=150)
    plt.close(fig)


def run_scene(smk, draw: Callable[[SceneData], "matplotlib.figure.Figure"]) -> None:
    """Body of a figure script: load the scene's results, ``draw`` them, save png + pdf.

    Parameters
    ----------
    smk : snakemake.script.Snakemake
        The ``snakemake`` object of the script (``params.scene``, ``input``, ``output``, ``log``).
    draw : callable
        ``SceneData -> Figure``.
    """
    log = configure_logging(smk.log[0], f"figure.{smk.params.scene}")
    start = time.perf_counter()
    scene = load_scenes(smk.config)[smk.params.scene]
    data = SceneData.load(scene, smk.input)
    log.info("loaded %d dataset(s) in %.2f s", len(data.datasets) + (data.transitions is not None),
             time.perf_counter() - start)
    fig = draw(data)
    save_figure(fig, [smk.output.png, smk.output.pdf])
    log.info("wrote %s and %s", smk.output.png, smk.output.pdf)
