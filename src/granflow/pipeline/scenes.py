"""Scenes: the ``scenes:`` section of ``config.yaml`` turned into what to compute and plot.

A *scene* is one figure.  It declares the paper label it reproduces, the models, variants,
conventions, restitution coefficients ``eps``, the packing fraction grid ``phi`` and the variables
(``outputs``) it draws, and how it is drawn (``draw:``).  :func:`load_scenes` builds every scene of a
validated config (with the checks of :mod:`.checks`); what the scenes need computed is derived from
them by :class:`granflow.pipeline.plan.Plan`.

GITT scenes (``models`` holding ``gitt``) add a ``gitt:`` request (:mod:`.gitt_jobs`); quiescent MCT
scenes (``models: [mct]``) read ``results/mct/quiescent_correlators.nc``.  Analyses of GITT datasets
are result files of their own under ``results/analysis/``: a scene with ``analysis: master_curve``
reads one master-curve analysis per flow-curve dataset, restricted to the scene's phi
(:func:`scene_master_curves`), a scene with ``analysis: toy_model_fit`` reads ``results/analysis/<scene>.nc``,
fitted from its flow curves and the fixed-Pe correlators of the scene named by ``relaxation``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Iterator, Mapping

import numpy as np

from ..grids import grid_values, scale_grid
from ..presets import resolve
from ..registry import GAS_MODELS
from .checks import check_scene
from .gitt_jobs import GittRequest, gitt_request
from .paths import master_curve_path

__all__ = ["ANALYSES", "SOLVER_MODELS", "Curve", "Scene", "scene_densities", "load_scenes", "scene_master_curves"]

#: Analyses a scene may request (``analysis:``).
ANALYSES = ("master_curve", "toy_model_fit")

#: The non-gas models a scene may list.
SOLVER_MODELS = ("gitt", "mct")


@dataclass(frozen=True)
class Curve:
    """One line of a scene: a variable of one model at one (variant, convention, eps)."""

    model: str
    variant: str | None
    convention: str
    eps: float
    variable: str


@dataclass(frozen=True)
class Scene:
    """A figure: what it shows and which results it reads.

    Attributes mirror the config keys (``workflow/schemas/config.schema.yaml``).
    ``variants`` maps a model to its variants; a model without an entry uses
    its default variant (``None`` here, resolved against the dataset).
    """

    name: str
    figure: str
    title: str
    models: tuple[str, ...]
    variants: Mapping[str, tuple[str, ...]]
    conventions: tuple[str, ...]
    eps: tuple[float, ...]
    phi: np.ndarray = field(repr=False, compare=False)
    outputs: tuple[str, ...]
    transitions: bool = False
    ylabel: str | None = None
    linestyles: tuple[str, ...] | None = None
    draw: str = "gas.curves"
    model_datasets: bool = True
    gitt: "GittRequest | None" = None
    q: float | None = None
    gas_phi: np.ndarray | None = field(default=None, repr=False, compare=False)
    gas_outputs: tuple[str, ...] = ()
    analysis: str | None = None
    relaxation: str | None = None
    fit: Mapping = field(default_factory=dict, compare=False)

    @property
    def gas_models(self) -> tuple[str, ...]:
        """The closed-form gas models among ``models``."""
        return tuple(m for m in self.models if m in GAS_MODELS)

    @property
    def category(self) -> str:
        """Report category: ``GITT``, ``MCT`` or ``Gas models``."""
        return "GITT" if "gitt" in self.models else "MCT" if "mct" in self.models else "Gas models"

    def model_variants(self, model: str) -> tuple[str | None, ...]:
        """Variants of ``model`` shown in this scene (``(None,)``: the default variant)."""
        return tuple(self.variants.get(model, ())) or (None,)

    def curves(self) -> Iterator[Curve]:
        """Every (model, variant, convention, eps, variable) combination, in plotting order."""
        for model in self.gas_models:
            for variable, variant, convention, eps in itertools.product(
                self.outputs, self.model_variants(model), self.conventions, self.eps
            ):
                yield Curve(model, variant, convention, eps, variable)

    @property
    def gas_transitions(self) -> bool:
        """Whether the figure reads the gas minima (``transitions: true`` and gas models listed)."""
        return self.transitions and bool(self.gas_models)

    @property
    def liquid_gas_transitions(self) -> bool:
        """Whether the figure reads the liquid-gas maxima (``transitions: true`` in a GITT Bagnold scene)."""
        return self.transitions and self.gitt is not None and self.gitt.run == "bagnold"


def _phi_spec(config: Mapping, spec):
    if isinstance(spec, str):
        try:
            return config["phi_grids"][spec]
        except KeyError:
            raise ValueError(f"unknown phi grid {spec!r}; define it under phi_grids:") from None
    return spec


def scene_densities(config: Mapping, scene_raw: Mapping) -> dict:
    """Grid densities of a scene that names an accuracy preset (``gitt: {accuracy: {preset: ...}}``).

    ``{"phi": .., "pe": .., "eps": ..}``: the preset's ``phi_density``, ``pe_density``, ``eps_density``
    (:mod:`granflow.presets`), multipliers of the ``num`` of the scene's ``{start, stop, num}`` grids
    (:func:`granflow.grids.scale_grid`; explicit lists are kept).  All 1 for a scene that names no
    preset: the global ``gitt.accuracy`` preset sets the numerics only, never the written grids.
    """
    preset = (((scene_raw or {}).get("gitt") or {}).get("accuracy") or {}).get("preset")
    if preset is None:
        return {"phi": 1.0, "pe": 1.0, "eps": 1.0}
    r = resolve(preset, table=config.get("presets") or None)
    return {"phi": float(r["phi_density"]), "pe": float(r["pe_density"]), "eps": float(r["eps_density"])}


def _draw(name: str, raw: Mapping) -> str:
    """The scene's ``draw:`` entry (``<module>.<name>``, the schema lists the valid ones)."""
    if "draw" not in raw:
        raise ValueError(f"scene {name}: no draw: entry (the drawing function <module>.<name>, "
                         "granflow.plotting.<module>.draw_<name>)")
    return str(raw["draw"])


def load_scenes(config: Mapping) -> dict[str, Scene]:
    """All scenes of a (validated) workflow config, by name."""
    scenes = {}
    for name, raw in (config.get("scenes") or {}).items():
        models = tuple(raw.get("models", ()))
        unknown = set(raw.get("variants", {})) - set(models)
        if unknown:
            raise ValueError(f"scene {name}: variants given for models it does not use: {sorted(unknown)}")
        density = scene_densities(config, raw)
        eps = tuple(float(e) for e in grid_values(scale_grid(raw["eps"], density["eps"])))
        if "mct" not in models and max(eps) >= 1.0:
            raise ValueError(f"scene {name}: eps = 1 is allowed for quiescent MCT scenes only")
        phi = grid_values(scale_grid(_phi_spec(config, raw.get("phi", "paper")), density["phi"]))
        solver_scene = any(m in SOLVER_MODELS for m in models)
        gas_phi = grid_values(_phi_spec(config, raw.get("gas_phi", "paper"))) if solver_scene else phi
        analysis = raw.get("analysis")
        if analysis is not None and analysis not in ANALYSES:
            raise ValueError(f"scene {name}: unknown analysis {analysis!r} (choose from {ANALYSES})")
        gitt_raw = raw.get("gitt") or {}
        if analysis and gitt_raw.get("run") != "flow_curve":
            raise ValueError(f"scene {name}: analysis {analysis} needs a gitt flow_curve request")
        if analysis == "toy_model_fit" and not raw.get("relaxation"):
            raise ValueError(f"scene {name}: toy_model_fit needs relaxation: <scene with fixed-Pe correlators>")
        scenes[name] = Scene(
            name=name,
            figure=raw.get("figure", name),
            title=raw.get("title", ""),
            models=models,
            variants={m: tuple(v) for m, v in raw.get("variants", {}).items()},
            conventions=tuple(raw.get("conventions", ("paper",))),
            eps=eps,
            phi=phi,
            outputs=tuple(raw.get("outputs", ("mu",))),
            transitions=bool(raw.get("transitions", False)),
            ylabel=raw.get("ylabel"),
            linestyles=tuple(raw["linestyles"]) if raw.get("linestyles") else None,
            draw=_draw(name, raw),
            model_datasets=bool(raw.get("model_datasets", True)),
            gitt=gitt_request(config, name, raw.get("gitt"), models, density["pe"]),
            q=float(raw["q"]) if raw.get("q") is not None else None,
            gas_phi=gas_phi,
            gas_outputs=tuple(raw.get("gas_outputs", ())),
            analysis=analysis,
            relaxation=raw.get("relaxation"),
            fit=dict(raw.get("fit") or {}),
        )
    for name, scene in scenes.items():
        check_scene(scene)
        if scene.relaxation is not None:
            other = scenes.get(scene.relaxation)
            if other is None or other.gitt is None or other.gitt.run != "fixed_pe" or not other.gitt.correlators:
                raise ValueError(f"scene {name}: relaxation {scene.relaxation!r} must be a GITT fixed_pe scene "
                                 "with correlators")
    return scenes


def scene_master_curves(scene: Scene) -> dict[tuple[str, float], str]:
    """``{(effect, eps): master-curve analysis path}`` of a master-curve scene."""
    if scene.analysis != "master_curve":
        return {}
    return {(e, eps): master_curve_path(scene.name, scene.gitt.dataset_stem(e, eps))
            for e in scene.gitt.solved_effects for eps in scene.eps}
