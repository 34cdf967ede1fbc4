"""The scenes and what they need computed, by config: the functions of the workflow before
:mod:`granflow.pipeline` (kept so that ``granflow.scenes`` imports keep working).

Each function of a config builds a :class:`granflow.pipeline.plan.Plan` (every scene) per call: the
workflow builds one ``PLAN`` per parse instead (``workflow/rules/common.smk``).  The types and the paths
are those of :mod:`granflow.pipeline.scenes`, :mod:`~granflow.pipeline.gitt_jobs` and
:mod:`~granflow.pipeline.paths`.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from .grids import grid_values  # noqa: F401 (re-exported)
from .pipeline.checks import check_scene  # noqa: F401
from .pipeline.gitt_jobs import (GITT_EFFECTS, SOLVED_EFFECTS, GittDataset, GittRequest, gitt_settings,  # noqa: F401
                                 pipeline_knobs, pipeline_preset, scene_default_gitt_datasets, scene_gitt_datasets)
from .pipeline.paths import (analysis_path, figure_path, liquid_gas_path, master_curve_path, mct_path,  # noqa: F401
                             model_path, transitions_path)
from .pipeline.plan import Plan
from .pipeline.scenes import ANALYSES, SOLVER_MODELS, Curve, Scene, load_scenes, scene_master_curves  # noqa: F401
from .registry import GAS_MODELS  # noqa: F401

__all__ = ["GAS_MODELS", "GITT_EFFECTS", "SOLVED_EFFECTS", "ANALYSES", "SOLVER_MODELS", "Curve", "Scene", "GittRequest",
           "GittDataset", "grid_values", "load_scenes", "check_scene", "gitt_settings", "pipeline_preset",
           "pipeline_knobs", "scene_gitt_datasets", "scene_default_gitt_datasets", "scene_master_curves", "model_path",
           "transitions_path", "figure_path", "mct_path", "liquid_gas_path", "master_curve_path", "analysis_path",
           "model_eps", "model_phi", "transition_eps", "gitt_datasets", "liquid_gas_inputs", "mct_grid", "scene_inputs",
           "toy_fit_inputs", "claims_inputs"]


def model_eps(config: Mapping, model: str) -> np.ndarray:
    """:meth:`Plan.model_eps`."""
    return Plan(config).model_eps(model)


def model_phi(config: Mapping, model: str) -> np.ndarray:
    """:meth:`Plan.model_phi`."""
    return Plan(config).model_phi(model)


def transition_eps(config: Mapping) -> np.ndarray:
    """:meth:`Plan.transition_eps`."""
    return Plan(config).transition_eps()


def gitt_datasets(config: Mapping) -> dict[str, GittDataset]:
    """:attr:`Plan.gitt_datasets`."""
    return Plan(config).gitt_datasets


def liquid_gas_inputs(config: Mapping) -> dict[str, str]:
    """:attr:`Plan.liquid_gas_inputs`."""
    return Plan(config).liquid_gas_inputs


def mct_grid(config: Mapping) -> dict:
    """:attr:`Plan.mct_grid`."""
    return Plan(config).mct_grid


def scene_inputs(config: Mapping, name: str) -> list[str]:
    """:meth:`Plan.scene_inputs`."""
    return Plan(config).scene_inputs(name)


def toy_fit_inputs(config: Mapping, name: str) -> dict[str, str]:
    """:meth:`Plan.toy_fit_inputs`."""
    return Plan(config).toy_fit_inputs(name)


def claims_inputs(config: Mapping) -> dict[str, str]:
    """:attr:`Plan.claims_inputs`."""
    return Plan(config).claims_inputs
