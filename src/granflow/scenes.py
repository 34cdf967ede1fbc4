"""Scenes: the ``scenes:`` section of ``config.yaml`` turned into what to compute and plot.

A *scene* is one figure.  It declares the paper label it reproduces, the
models, variants, conventions, restitution coefficients ``eps``, the packing
fraction grid ``phi`` and the variables (``outputs``) it draws.  This module is
pure Python + numpy (cheap to import when Snakemake parses the workflow) and is
shared by the rules (which datasets a scene needs, which ``eps`` and ``phi`` a
model dataset must hold) and the figures (which curves to draw, with the ``draw:`` function).

GITT scenes (``models`` holding ``gitt``) add a ``gitt:`` request: a Bagnold grid
(``run: bagnold``, one point per (phi, eps, effect)) or a fixed-Pe grid
(``run: fixed_pe`` with ``pe`` values, optionally keeping the correlators) or friction curves below
the Bagnold point (``run: flow_curve`` with ``ratios`` = Pe/Pe_max, figMas99/85).  The
GITT datasets ``results/gitt/<run>/<effect>_eps<eps>[...].nc`` are derived from
the scenes: one per (run, effect, eps, Pe values, correlators, accuracy and
switches), holding the union of the phi of every scene asking for it, computed
in phi slabs (``gitt.slab_size`` values per job, :func:`gitt_datasets`).  The
``enskog`` effect of a Bagnold scene is closed form and is not a GITT dataset:
it is drawn from the sheared Enskog viscosity (the scene must list
``sheared_enskog``).  Quiescent MCT scenes (``models: [mct]``) read
``results/mct/quiescent_correlators.nc`` (:func:`mct_grid`).

Analyses of GITT datasets are result files of their own under ``results/analysis/``: a scene with
``analysis: master_curve`` reads ``results/analysis/master_curve/<scene>/<flow-curve dataset>.nc`` (one per
flow-curve dataset of the scene, restricted to the scene's phi, :func:`master_curve_path`), a scene with ``analysis: toy_model_fit`` reads
``results/analysis/<scene>.nc`` (:func:`analysis_path`), fitted from its flow curves and the
fixed-Pe correlators of the scene named by ``relaxation`` (the relaxation rate Gamma of Wi).
:func:`claims_inputs` maps the claims-table keys to result files (``claims:`` in the config).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from typing import Iterator, Mapping

import numpy as np

from .grids import DIGITS, grid_values, scale_grid
from .presets import DEFAULT_PRESET, config_accuracy, resolve
from .registry import GAS_MODELS

__all__ = [
    "GAS_MODELS",
    "Scene",
    "Curve",
    "grid_values",
    "load_scenes",
    "model_path",
    "transitions_path",
    "figure_path",
    "model_eps",
    "model_phi",
    "transition_eps",
    "scene_inputs",
    "GITT_EFFECTS",
    "SOLVED_EFFECTS",
    "GittRequest",
    "GittDataset",
    "gitt_settings",
    "pipeline_preset",
    "pipeline_knobs",
    "gitt_datasets",
    "scene_gitt_datasets",
    "scene_default_gitt_datasets",
    "mct_path",
    "mct_grid",
    "liquid_gas_path",
    "liquid_gas_inputs",
    "master_curve_path",
    "analysis_path",
    "scene_master_curves",
    "toy_fit_inputs",
    "claims_inputs",
    "check_scene",
    "ANALYSES",
]

#: Analyses a scene may request (``analysis:``).
ANALYSES = ("master_curve", "toy_model_fit")


#: GITT stress contributions (figMuSto); Bagnold ``enskog`` is closed form, the others need solves.
GITT_EFFECTS = ("full", "kernel", "enskog")
SOLVED_EFFECTS = ("full", "kernel")

#: The non-gas models a scene may list.
SOLVER_MODELS = ("gitt", "mct")



def model_path(model: str) -> str:
    """Path of the netCDF holding every convention and variant of ``model``."""
    return f"results/kinetic/{model}.nc"


def transitions_path() -> str:
    """Path of the regime-transition dataset."""
    return "results/kinetic/transitions.nc"


def figure_path(scene: str, ext: str = "png") -> str:
    """Path of a scene's figure (``png`` or ``pdf``)."""
    return f"results/figures/{scene}.{ext}"


def mct_path() -> str:
    """Path of the quiescent MCT correlators (one job, every MCT scene's (eps, phi))."""
    return "results/mct/quiescent_correlators.nc"


def liquid_gas_path() -> str:
    """Path of the liquid-gas transitions (maxima of every GITT Bagnold mu(phi) of the full equations)."""
    return "results/analysis/transitions_liquid_gas.nc"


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


@dataclass(frozen=True)
class GittRequest:
    """What a GITT scene computes: a Bagnold or fixed-Pe grid, its effects and settings.

    ``accuracy`` and ``switches`` are the config defaults (``gitt.accuracy``,
    ``gitt.switches``) with the scene's overrides applied; ``tag`` is empty when
    they equal the defaults, else a short hash naming the datasets apart.
    """

    run: str
    effects: tuple[str, ...]
    pe: tuple[float, ...] = ()
    correlators: bool = False
    accuracy: Mapping = field(default_factory=dict, compare=False)
    switches: Mapping = field(default_factory=dict, compare=False)
    tag: str = ""
    ratios: tuple[float, ...] = ()

    @property
    def solved_effects(self) -> tuple[str, ...]:
        """Effects that need GITT datasets (a Bagnold ``enskog`` is closed form)."""
        if self.run in ("bagnold", "flow_curve"):
            return tuple(e for e in self.effects if e in SOLVED_EFFECTS)
        return self.effects

    def dataset_stem(self, effect: str, eps: float) -> str:
        """``<run>/<effect>_eps<eps>[_pe<pe>][_x<ratios>][_corr][_<tag>]``: the dataset of one (effect, eps).

        Flow curves are named by their ratio grid ``_x<min>-<max>n<count>`` (plus a hash of the values
        when they are not log-spaced between the ends).
        """
        stem = f"{self.run}/{effect}_eps{eps:g}"
        if self.run == "fixed_pe":
            stem += "_pe" + "-".join(f"{p:g}" for p in self.pe)
        if self.run == "flow_curve":
            r = self.ratios
            stem += f"_x{r[0]:g}-{r[-1]:g}n{len(r)}"
            if not np.allclose(r, np.geomspace(r[0], r[-1], len(r)), rtol=1e-9):
                stem += "h" + hashlib.sha256(json.dumps(list(r)).encode()).hexdigest()[:6]
        if self.correlators:
            stem += "_corr"
        return stem + (f"_{self.tag}" if self.tag else "")

    def default_stem(self, effect: str, eps: float) -> str:
        """The stem of the same (effect, eps) with the config's default accuracy and switches."""
        return dataclasses.replace(self, tag="").dataset_stem(effect, eps)


@dataclass(frozen=True)
class GittDataset:
    """One GITT dataset ``results/gitt/<stem>.nc`` and its phi slabs (one Snakemake job each)."""

    stem: str
    run: str
    effect: str
    eps: float
    pe: tuple[float, ...]
    correlators: bool
    accuracy: Mapping = field(compare=False)
    switches: Mapping = field(compare=False)
    phi: tuple[float, ...] = ()
    slab_size: int = 5
    ratios: tuple[float, ...] = ()

    @property
    def path(self) -> str:
        return f"results/gitt/{self.stem}.nc"

    def slab_phi(self) -> list[list[float]]:
        """The phi values of each slab, in order."""
        n = max(1, int(self.slab_size))
        return [list(self.phi[i:i + n]) for i in range(0, len(self.phi), n)]

    def slab_path(self, index: int) -> str:
        return f"results/gitt/slabs/{self.stem}/slab{index:02d}.nc"

    def slab_paths(self) -> list[str]:
        return [self.slab_path(i) for i in range(len(self.slab_phi()))]

    def settings(self, slab: int | None = None) -> dict:
        """Everything that determines the dataset (or one slab): rule params and provenance."""
        out = {"stem": self.stem, "run": self.run, "effect": self.effect, "eps": self.eps,
               "pe": list(self.pe), "correlators": self.correlators,
               "accuracy": dict(self.accuracy), "switches": dict(self.switches)}
        if self.run == "flow_curve":
            out["ratios"] = list(self.ratios)
        if slab is None:
            out.update(phi=list(self.phi), slabs=self.slab_paths())
        else:
            out.update(phi=self.slab_phi()[slab], slab=slab)
        return out


def pipeline_preset(config: Mapping) -> str:
    """The accuracy preset the pipeline runs at: ``config["preset"]``, default
    :data:`granflow.presets.DEFAULT_PRESET` (the same default as the API and the command line)."""
    return str(config.get("preset") or DEFAULT_PRESET)


def pipeline_knobs(config: Mapping) -> dict:
    """The resolved knobs of :func:`pipeline_preset` (extra presets of ``config["presets"]`` allowed)."""
    return resolve(pipeline_preset(config), table=config.get("presets") or None)


def gitt_settings(config: Mapping, overrides: Mapping | None = None) -> tuple[dict, dict]:
    """(accuracy, switches): the pipeline preset with ``gitt.accuracy`` / ``gitt.switches`` and ``overrides`` applied.

    Keyword names are those of :func:`granflow.evaluate` for ``gitt`` (``preset``, ``grid`` and the
    SolverSettings fields; the Switches fields); ``pe_max_rtol`` sits in accuracy.  The preset is
    the top-level ``preset`` (:func:`pipeline_preset`), or a ``preset`` named in ``gitt.accuracy``; a
    scene that names a preset in its own ``accuracy`` starts from it (ignoring the global knob
    overrides).  The result holds the preset name and every knob, resolved.
    """
    base = config.get("gitt") or {}
    overrides = overrides or {}
    base_accuracy, own = dict(base.get("accuracy") or {}), dict(overrides.get("accuracy") or {})
    name = own.pop("preset", None)
    if name is not None:  # a scene naming a preset starts from it, not from the global knobs
        base_accuracy = {}
    name = name or base_accuracy.pop("preset", None) or pipeline_preset(config)
    base_accuracy.pop("preset", None)
    knobs = resolve(name, overrides={**base_accuracy, **own}, table=config.get("presets") or None)
    accuracy = {"preset": name, **config_accuracy(knobs)}
    switches = {**(base.get("switches") or {}), **(overrides.get("switches") or {})}
    return accuracy, switches


def _settings_tag(config: Mapping, raw: Mapping) -> str:
    accuracy, switches = gitt_settings(config, raw)
    if (accuracy, switches) == gitt_settings(config):
        return ""
    digest = hashlib.sha256(json.dumps([accuracy, switches], sort_keys=True).encode()).hexdigest()
    return "s" + digest[:8]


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


def _scaled(spec, density: float):
    if density == 1.0:
        return spec
    return scale_grid(spec, density)


def _gitt_request(config: Mapping, name: str, raw: Mapping | None, models, pe_density: float = 1.0) -> GittRequest | None:
    if "gitt" not in models:
        if raw:
            raise ValueError(f"scene {name}: a gitt: request needs 'gitt' in models")
        return None
    if not raw:
        raise ValueError(f"scene {name}: lists model gitt but has no gitt: request (run, effects)")
    run = raw.get("run", "bagnold")
    effects = tuple(raw.get("effects", ("full",)))
    bad = set(effects) - set(GITT_EFFECTS)
    if bad:
        raise ValueError(f"scene {name}: unknown GITT effects {sorted(bad)} (choose from {GITT_EFFECTS})")
    pe = tuple(float(p) for p in grid_values(_scaled(raw["pe"], pe_density))) if run == "fixed_pe" else ()
    if run == "fixed_pe" and not pe:
        raise ValueError(f"scene {name}: run fixed_pe needs pe values")
    if run == "fixed_pe":
        _check_values(name, "gitt.pe", "gitt", pe)
    ratios = tuple(float(r) for r in grid_values(_scaled(raw["ratios"], pe_density))) \
        if run == "flow_curve" and raw.get("ratios") else ()
    if run == "flow_curve" and (not ratios or ratios[-1] != 1.0 or ratios[0] <= 0 or not np.all(np.isfinite(ratios))):
        raise ValueError(f"scene {name}: run flow_curve needs ratios = Pe/Pe_max in (0, 1], ending at 1; "
                         f"got gitt.ratios = {list(ratios)}")
    if run == "flow_curve" and "enskog" in effects:
        raise ValueError(f"scene {name}: flow curves are solved for the full or kernel effect only")
    if run == "bagnold" and "enskog" in effects and "sheared_enskog" not in models:
        raise ValueError(f"scene {name}: the closed-form Bagnold enskog curve is drawn from the sheared Enskog "
                         "viscosity; add sheared_enskog to models")
    accuracy, switches = gitt_settings(config, raw)
    _check_switches(name, switches)
    return GittRequest(run=run, effects=effects, pe=pe, correlators=bool(raw.get("correlators", False)),
                       accuracy=accuracy, switches=switches, tag=_settings_tag(config, raw), ratios=ratios)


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
        eps = tuple(float(e) for e in grid_values(_scaled(raw["eps"], density["eps"])))
        if "mct" not in models and max(eps) >= 1.0:
            raise ValueError(f"scene {name}: eps = 1 is allowed for quiescent MCT scenes only")
        phi = grid_values(_scaled(_phi_spec(config, raw.get("phi", "paper")), density["phi"]))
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
            gitt=_gitt_request(config, name, raw.get("gitt"), models, density["pe"]),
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


def _scenes_using(config: Mapping, model: str) -> list[Scene]:
    return [s for s in load_scenes(config).values() if model in s.models and s.model_datasets]


def model_eps(config: Mapping, model: str) -> np.ndarray:
    """Restitution coefficients stored in ``model``'s dataset: every eps a scene of that model needs.

    ``models.<model>.eps`` in the config adds values no scene asks for.
    """
    extra = ((config.get("models") or {}).get(model) or {}).get("eps", [])
    values = [grid_values(extra)] if len(extra) else []
    values += [np.asarray(s.eps) for s in _scenes_using(config, model)]
    if not values:
        raise ValueError(f"no scene uses model {model!r} and models.{model}.eps is empty")
    return np.unique(np.concatenate(values))


def model_phi(config: Mapping, model: str) -> np.ndarray:
    """Packing fractions stored in ``model``'s dataset: the union of its scenes' phi grids.

    Without scenes the ``phi_grids.paper`` grid is used.
    """
    grids = [s.gas_phi for s in _scenes_using(config, model)]
    if not grids:
        grids = [grid_values(config["phi_grids"]["paper"])]
    return np.unique(np.concatenate(grids))


def transition_eps(config: Mapping) -> np.ndarray:
    """The transitions' eps grid: ``transitions.eps`` plus every eps of a scene drawing transition markers."""
    values = [grid_values(config["transitions"]["eps"])]
    values += [np.asarray(s.eps) for s in load_scenes(config).values() if s.gas_transitions]
    return np.unique(np.concatenate(values))


def gitt_datasets(config: Mapping) -> dict[str, GittDataset]:
    """Every GITT dataset the scenes need, by stem: one per (run, effect, eps, Pe, correlators,
    settings), holding the union of the phi values of the scenes asking for it."""
    phis: dict[str, set] = {}
    first: dict[str, tuple] = {}
    accuracy, switches = gitt_settings(config)
    for scene in load_scenes(config).values():
        req = scene.gitt
        if req is None:
            continue
        requests = [req]
        if scene_default_gitt_datasets(scene):  # the defaults drawn beside an override
            requests.append(dataclasses.replace(req, tag="", accuracy=accuracy, switches=switches))
        for r, effect, eps in itertools.product(requests, req.solved_effects, scene.eps):
            stem = r.dataset_stem(effect, eps)
            phis.setdefault(stem, set()).update(float(p) for p in scene.phi)
            first.setdefault(stem, (r, effect, eps))
    slab_size = int((config.get("gitt") or {}).get("slab_size", 5))
    out = {}
    for stem in sorted(phis):
        req, effect, eps = first[stem]
        out[stem] = GittDataset(stem=stem, run=req.run, effect=effect, eps=eps, pe=req.pe,
                                correlators=req.correlators, accuracy=dict(req.accuracy),
                                switches=dict(req.switches), phi=tuple(sorted(phis[stem])), slab_size=slab_size,
                                ratios=req.ratios)
    return out


def scene_default_gitt_datasets(scene: Scene) -> dict[tuple[str, float], str]:
    """``{(effect, eps): dataset path}`` with the default settings, for a Bagnold scene with accuracy or
    switch overrides (its figure draws the defaults beside its own curve); empty for other scenes."""
    if scene.gitt is None or not scene.gitt.tag or scene.gitt.run != "bagnold":
        return {}
    return {(e, eps): f"results/gitt/{scene.gitt.default_stem(e, eps)}.nc"
            for e in scene.gitt.solved_effects for eps in scene.eps}


def liquid_gas_inputs(config: Mapping) -> dict[str, str]:
    """``{stem: path}`` of every GITT Bagnold dataset of the full equations: the inputs of
    :func:`liquid_gas_path` (every eps and every switch setting the scenes ask for)."""
    return {stem: d.path for stem, d in gitt_datasets(config).items() if d.run == "bagnold" and d.effect == "full"}


def scene_gitt_datasets(scene: Scene) -> dict[tuple[str, float], str]:
    """``{(effect, eps): dataset path}`` of a GITT scene (solved effects only)."""
    if scene.gitt is None:
        return {}
    return {(e, eps): f"results/gitt/{scene.gitt.dataset_stem(e, eps)}.nc"
            for e in scene.gitt.solved_effects for eps in scene.eps}


def mct_grid(config: Mapping) -> dict:
    """What ``results/mct/quiescent_correlators.nc`` holds: the union of the MCT scenes' phi and eps
    (eps = 1 stored as ``d = mct.elastic_d``) and the solver settings (``mct.accuracy``)."""
    mct = config.get("mct") or {}
    elastic_d = float(mct.get("elastic_d", 1e-9))
    scenes = [s for s in load_scenes(config).values() if "mct" in s.models]
    if not scenes:
        return {}
    phi = np.unique(np.concatenate([s.phi for s in scenes]))
    d = np.unique([max(1.0 - e, elastic_d) for s in scenes for e in s.eps])
    return {"phi": phi.tolist(), "d": [float(f"{x:.{DIGITS}g}") for x in d],
            "elastic_d": elastic_d, "accuracy": dict(mct.get("accuracy") or {})}


def scene_inputs(config: Mapping, name: str) -> list[str]:
    """The result files a scene reads: its gas models' datasets (unless ``model_datasets: false``),
    the transitions if it marks them, its GITT datasets and the MCT correlators."""
    scene = load_scenes(config)[name]
    paths = [model_path(m) for m in scene.gas_models] if scene.model_datasets else []
    if scene.gas_transitions:
        paths.append(transitions_path())
    paths += list(dict.fromkeys(scene_gitt_datasets(scene).values()))
    paths += list(dict.fromkeys(scene_default_gitt_datasets(scene).values()))
    if scene.liquid_gas_transitions:
        paths.append(liquid_gas_path())
    if "mct" in scene.models:
        paths.append(mct_path())
    if scene.analysis == "master_curve":
        paths += list(scene_master_curves(scene).values())
    elif scene.analysis == "toy_model_fit":
        paths.append(analysis_path(scene.name))
    return paths


# --- analyses and the claims table ---------------------------------------------------------------

def master_curve_path(scene: str, stem: str) -> str:
    """Master-curve analysis of the flow-curve dataset ``flow_curve/<name>`` on the phi of ``scene``:
    results/analysis/master_curve/<scene>/<name>.nc (a dataset may hold other scenes' phi too)."""
    return f"results/analysis/master_curve/{scene}/{stem.removeprefix('flow_curve/')}.nc"


def analysis_path(scene: str) -> str:
    """Per-scene analysis result (the toy-model fits): results/analysis/<scene>.nc."""
    return f"results/analysis/{scene}.nc"


def scene_master_curves(scene: Scene) -> dict[tuple[str, float], str]:
    """``{(effect, eps): master-curve analysis path}`` of a master-curve scene."""
    if scene.analysis != "master_curve":
        return {}
    return {(e, eps): master_curve_path(scene.name, scene.gitt.dataset_stem(e, eps))
            for e in scene.gitt.solved_effects for eps in scene.eps}


def toy_fit_inputs(config: Mapping, name: str) -> dict[str, str]:
    """Inputs of a ``toy_model_fit`` scene's analysis: its flow curves (``flow_curves``, first solved
    effect and eps) and the correlators of its ``relaxation`` scene (``correlators``)."""
    all_scenes = load_scenes(config)
    scene = all_scenes[name]
    relax = all_scenes[scene.relaxation]
    eps = scene.eps[0]
    flow = scene_gitt_datasets(scene)[(scene.gitt.solved_effects[0], eps)]
    corr = scene_gitt_datasets(relax)
    match = [p for (e, ep), p in corr.items() if abs(ep - eps) < 1e-12]
    if not match:
        raise ValueError(f"scene {name}: relaxation scene {scene.relaxation} has no eps = {eps:g}")
    return {"flow_curves": flow, "correlators": match[0]}


def claims_inputs(config: Mapping) -> dict[str, str]:
    """Claims-table key -> result file (``claims.inputs`` of the config plus the gas datasets).

    An entry ``{scene, effect, eps}`` names the GITT dataset of that scene (default: its first solved
    effect and first eps); ``analysis: true`` names the scene's master-curve analysis instead.
    ``claims.settings`` lists scenes with alternative GITT switches: key ``setting_<scene>``.
    """
    cfg = config.get("claims") or {}
    all_scenes = load_scenes(config)
    paths = {m: model_path(m) for m in GAS_MODELS}
    paths["transitions"] = transitions_path()
    if liquid_gas_inputs(config):
        paths["liquid_gas"] = liquid_gas_path()

    def resolve(key, entry):
        if entry["scene"] not in all_scenes:
            raise ValueError(f"claims input {key}: scene = {entry['scene']!r} is no scene of the config "
                             f"(scenes: {', '.join(sorted(all_scenes))})")
        scene = all_scenes[entry["scene"]]
        if scene.gitt is None:
            raise ValueError(f"claims input {key}: scene {scene.name} has no GITT request")
        effect = entry.get("effect", scene.gitt.solved_effects[0])
        eps = float(entry.get("eps", scene.eps[0]))
        table = scene_master_curves(scene) if entry.get("analysis") else scene_gitt_datasets(scene)
        try:
            return table[(effect, eps)]
        except KeyError:
            raise ValueError(f"claims input {key}: scene {scene.name} has no ({effect}, eps = {eps:g})") from None

    for key, entry in (cfg.get("inputs") or {}).items():
        paths[key] = resolve(key, entry)
    for name in cfg.get("settings") or ():
        paths[f"setting_{name}"] = resolve(name, {"scene": name})
    return paths


# --- checks at parse time (snakemake -n): what would fail only after the compute -----------------

def _check_values(scene: str, key: str, model: str, values) -> None:
    """``values`` of ``key`` (``phi``, ``gas_phi`` or ``gitt.pe``) inside ``model``'s domain (:mod:`granflow.domain`)."""
    from .domain import check_pe, check_phi

    try:
        if key.endswith("pe"):
            check_pe(model, np.asarray(values, dtype=float))
        else:
            check_phi(model, np.asarray(values, dtype=float))
    except ValueError as exc:
        raise ValueError(f"scene {scene}: {key}: {exc}") from None


def _check_switches(scene: str, switches: Mapping) -> None:
    """The GITT switches of a scene (``gitt.switches`` with its overrides), of the right type too."""
    from .gitt.switches import Switches

    try:
        Switches(**switches)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"scene {scene}: gitt.switches (or the scene's override): {exc}") from None


@functools.lru_cache(maxsize=None)
def _module_names(module: str, name: str) -> tuple[str, ...] | None:
    """The strings of the top-level tuple ``name`` (``VARIANTS``) or the keys of the dict ``name``
    (``_META``) of a granflow module, read from its source: the models are not imported when the
    workflow is parsed (no xarray or scipy).  ``a.B`` follows one module reference (``closures.CLOSURES``);
    None if the value is not a literal."""
    import ast
    import importlib.util

    path = importlib.util.find_spec(module).origin
    tree = ast.parse(open(path, encoding="utf-8").read())
    for node in tree.body:
        target = node.targets[0] if isinstance(node, ast.Assign) else getattr(node, "target", None)
        if not (isinstance(target, ast.Name) and target.id == name) or node.value is None:
            continue
        value = node.value
        if isinstance(value, ast.Attribute) and isinstance(value.value, ast.Name):
            return _module_names(f"{module.rsplit('.', 1)[0]}.{value.value.id}", value.attr)
        items = value.keys if isinstance(value, ast.Dict) else getattr(value, "elts", None)
        if items is not None and all(isinstance(k, ast.Constant) and isinstance(k.value, str) for k in items):
            return tuple(k.value for k in items)
        return None
    return None


def _model_module(model: str) -> str:
    return {"dilute_elastic": "granflow.kinetic.dilute_elastic", "sheared_enskog": "granflow.kinetic.sheared_enskog",
            "maxwell": "granflow.kinetic.maxwell", "bgk": "granflow.kinetic.bgk"}[model]


def _dataset_variables(scene: Scene) -> set[str] | None:
    """Every variable of the result files ``scene`` reads, or None where they are not listed up front
    (the MCT correlators, the analyses, a metadata table that is not a literal)."""
    if "mct" in scene.models or scene.analysis:
        return None
    tables = [(_model_module(m), "_META") for m in scene.gas_models]
    if scene.transitions:
        tables.append(("granflow.transitions", "_META"))
    extra: set[str] = set()
    if scene.gitt is not None:
        extra = {"status", "converged"}
        tables += {"bagnold": [("granflow.bagnold_state", "_META"), ("granflow.bagnold_state", "_GITT_EXTRA")],
                   "fixed_pe": [("granflow.gitt.rheology", "_META")]}.get(scene.gitt.run,
                                                                          [("granflow.gitt.flowcurve", "_META")])
        extra |= {"phi_q"} if scene.gitt.run == "fixed_pe" else set()
    names = [_module_names(*t) for t in tables]
    return None if any(n is None for n in names) else extra.union(*names)


def check_scene(scene: Scene) -> None:
    """Refuse, when the workflow is parsed, a scene whose jobs could only fail or compute outside the
    physics: phi outside a model's domain, variants a model does not have, outputs no dataset holds.

    Raises
    ------
    ValueError
        Naming the scene, the key and the value.
    """
    for model in scene.models:
        key = "gas_phi" if model in GAS_MODELS and scene.gas_phi is not scene.phi else "phi"
        _check_values(scene.name, key, model, scene.gas_phi if key == "gas_phi" else scene.phi)
    for model, variants in scene.variants.items():
        known = _module_names(_model_module(model), "VARIANTS")
        bad = [v for v in variants if known is not None and v not in known]
        if bad:
            raise ValueError(f"scene {scene.name}: variants.{model} = {bad} unknown; {model} has the variants "
                             f"{list(known)}")
    known = _dataset_variables(scene)
    if known is not None:
        for key, names in (("outputs", scene.outputs), ("gas_outputs", scene.gas_outputs)):
            bad = [v for v in names if v not in known]
            if bad:
                raise ValueError(f"scene {scene.name}: {key} = {bad}: no such variable in the results it reads "
                                 f"(they hold {sorted(known)})")
