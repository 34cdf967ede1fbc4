"""The plan of one workflow: everything the rules need from the validated config, derived once.

:class:`Plan` builds the scenes once (:func:`granflow.pipeline.scenes.load_scenes`) and derives from them
what the model datasets hold, the GITT datasets and their slabs, the MCT grid, the inputs of each figure,
analysis and of the claims table.  ``workflow/rules/common.smk`` builds one ``PLAN`` per parse of the
Snakefile; code outside Snakemake (the figures, the command line) builds its own.
"""

from __future__ import annotations

import functools
from typing import Mapping

import numpy as np

from ..grids import DIGITS, grid_values
from ..registry import GAS_MODELS
from . import scenes as _scenes
from .gitt_jobs import GittDataset, gitt_datasets, liquid_gas_inputs, scene_default_gitt_datasets, scene_gitt_datasets
from .paths import analysis_path, liquid_gas_path, mct_path, model_path, transitions_path

__all__ = ["Plan"]


class Plan:
    """What a validated workflow ``config`` computes, derived from its scenes once.

    Attributes
    ----------
    config : Mapping
        The validated config.
    scenes : dict
        Every scene by name (:class:`granflow.pipeline.scenes.Scene`).
    gitt_datasets : dict
        Every GITT dataset the scenes need, by stem (:class:`granflow.pipeline.gitt_jobs.GittDataset`).
    """

    def __init__(self, config: Mapping):
        self.config = config
        self.scenes = _scenes.load_scenes(config)
        self.gitt_datasets: dict[str, GittDataset] = gitt_datasets(config, self.scenes)

    @functools.cached_property
    def gas_models(self) -> list[str]:
        """The gas models of the config (``models:``), in plotting order."""
        return [m for m in GAS_MODELS if m in self.config["models"]]

    def _scenes_using(self, model: str) -> list:
        return [s for s in self.scenes.values() if model in s.models and s.model_datasets]

    def model_eps(self, model: str) -> np.ndarray:
        """Restitution coefficients stored in ``model``'s dataset: every eps a scene of that model needs.

        ``models.<model>.eps`` in the config adds values no scene asks for.
        """
        extra = ((self.config.get("models") or {}).get(model) or {}).get("eps", [])
        values = [grid_values(extra)] if len(extra) else []
        values += [np.asarray(s.eps) for s in self._scenes_using(model)]
        if not values:
            raise ValueError(f"no scene uses model {model!r} and models.{model}.eps is empty")
        return np.unique(np.concatenate(values))

    def model_phi(self, model: str) -> np.ndarray:
        """Packing fractions stored in ``model``'s dataset: the union of its scenes' phi grids.

        Without scenes the ``phi_grids.paper`` grid is used.
        """
        grids = [s.gas_phi for s in self._scenes_using(model)]
        if not grids:
            grids = [grid_values(self.config["phi_grids"]["paper"])]
        return np.unique(np.concatenate(grids))

    def transition_eps(self) -> np.ndarray:
        """The transitions' eps grid: ``transitions.eps`` plus every eps of a scene drawing transition markers."""
        values = [grid_values(self.config["transitions"]["eps"])]
        values += [np.asarray(s.eps) for s in self.scenes.values() if s.gas_transitions]
        return np.unique(np.concatenate(values))

    @functools.cached_property
    def liquid_gas_inputs(self) -> dict[str, str]:
        """``{stem: path}`` of every GITT Bagnold dataset of the full equations (the liquid-gas analysis)."""
        return liquid_gas_inputs(self.gitt_datasets)

    @functools.cached_property
    def mct_grid(self) -> dict:
        """What ``results/mct/quiescent_correlators.nc`` holds: the union of the MCT scenes' phi and eps
        (eps = 1 stored as ``d = mct.elastic_d``) and the solver settings (``mct.accuracy``)."""
        mct = self.config.get("mct") or {}
        elastic_d = float(mct.get("elastic_d", 1e-9))
        scenes = [s for s in self.scenes.values() if "mct" in s.models]
        if not scenes:
            return {}
        phi = np.unique(np.concatenate([s.phi for s in scenes]))
        d = np.unique([max(1.0 - e, elastic_d) for s in scenes for e in s.eps])
        return {"phi": phi.tolist(), "d": [float(f"{x:.{DIGITS}g}") for x in d],
                "elastic_d": elastic_d, "accuracy": dict(mct.get("accuracy") or {})}

    def scene_inputs(self, name: str) -> list[str]:
        """The result files a scene reads: its gas models' datasets (unless ``model_datasets: false``),
        the transitions if it marks them, its GITT datasets and the MCT correlators."""
        scene = self.scenes[name]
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
            paths += list(_scenes.scene_master_curves(scene).values())
        elif scene.analysis == "toy_model_fit":
            paths.append(analysis_path(scene.name))
        return paths

    def toy_fit_inputs(self, name: str) -> dict[str, str]:
        """Inputs of a ``toy_model_fit`` scene's analysis: its flow curves (``flow_curves``, first solved
        effect and eps) and the correlators of its ``relaxation`` scene (``correlators``)."""
        scene = self.scenes[name]
        relax = self.scenes[scene.relaxation]
        eps = scene.eps[0]
        flow = scene_gitt_datasets(scene)[(scene.gitt.solved_effects[0], eps)]
        corr = scene_gitt_datasets(relax)
        match = [p for (e, ep), p in corr.items() if abs(ep - eps) < 1e-12]
        if not match:
            raise ValueError(f"scene {name}: relaxation scene {scene.relaxation} has no eps = {eps:g}")
        return {"flow_curves": flow, "correlators": match[0]}

    @functools.cached_property
    def claims_inputs(self) -> dict[str, str]:
        """Claims-table key -> result file (``claims.inputs`` of the config plus the gas datasets).

        An entry ``{scene, effect, eps}`` names the GITT dataset of that scene (default: its first solved
        effect and first eps); ``analysis: true`` names the scene's master-curve analysis instead.
        ``claims.settings`` lists scenes with alternative GITT switches: key ``setting_<scene>``.
        """
        cfg = self.config.get("claims") or {}
        all_scenes = self.scenes
        paths = {m: model_path(m) for m in GAS_MODELS}
        paths["transitions"] = transitions_path()
        if self.liquid_gas_inputs:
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
            table = _scenes.scene_master_curves(scene) if entry.get("analysis") else scene_gitt_datasets(scene)
            try:
                return table[(effect, eps)]
            except KeyError:
                raise ValueError(f"claims input {key}: scene {scene.name} has no ({effect}, eps = {eps:g})") from None

        for key, entry in (cfg.get("inputs") or {}).items():
            paths[key] = resolve(key, entry)
        for name in cfg.get("settings") or ():
            paths[f"setting_{name}"] = resolve(name, {"scene": name})
        return paths
