"""One code path from a scene of the config to its figure files, for Snakemake and the command line.

A scene's ``draw:`` entry (``<module>.<name>``, validated against the schema's list) names the
drawing function ``draw_<name>`` of :mod:`granflow.plotting.<module>`; :func:`render_scene` loads the
scene's results, calls it and saves the png and pdf.  ``workflow/scripts/figure.py`` (every
``figure_<scene>`` rule) and ``python -m granflow figure`` both call :func:`render_scene`.
"""

from __future__ import annotations

import importlib
import time
from pathlib import Path
from typing import Callable, Mapping, Sequence

import xarray as xr

from ..progress import configure_logging
from ..pipeline.paths import figure_path
from ..pipeline.plan import Plan
from .base import SceneData, save_figure

__all__ = ["DRAW_MODULES", "DATASET_DRAW_MODULES", "resolve_draw", "render_scene", "render_datasets"]

#: The drawing modules of :mod:`granflow.plotting` (the ``<module>`` of a ``draw:`` name).
DRAW_MODULES = ("gas", "gitt", "mct", "analysis", "regime", "accuracy", "dem", "liquid_gas")

#: The modules whose figures are not scenes: drawn from named datasets by their own rules
#: (:func:`render_datasets`; the accuracy study, the DEM comparison and the liquid-gas study).
DATASET_DRAW_MODULES = ("accuracy", "dem", "liquid_gas")


def resolve_draw(name: str) -> Callable:
    """The drawing function of a ``draw:`` name ``<module>.<name>``: ``granflow.plotting.<module>.draw_<name>``."""
    module, _, func = name.partition(".")
    if module not in DRAW_MODULES or not func:
        raise ValueError(f"draw {name!r}: expected <module>.<name> with module one of {DRAW_MODULES}")
    try:
        return getattr(importlib.import_module(f"{__package__}.{module}"), f"draw_{func}")
    except AttributeError:
        raise ValueError(f"draw {name!r}: granflow.plotting.{module} has no function draw_{func}") from None


def render_scene(config: Mapping, name: str, inputs: Sequence[str] | None = None,
                 outputs: Sequence[str] | None = None, log_path: str | None = None) -> list[str]:
    """Draw scene ``name`` of a validated ``config`` from its results and save it.

    Parameters
    ----------
    config : mapping
        The workflow config (validated against ``workflow/schemas/config.schema.yaml``).
    inputs : sequence of str, optional
        The result files (default :meth:`granflow.pipeline.plan.Plan.scene_inputs`); all must exist.
    outputs : sequence of str, optional
        Figure paths (default ``results/figures/<scene>.png`` and ``.pdf``).
    log_path : str, optional
        Log file (default ``results/logs/figures/<scene>.log``).

    Returns
    -------
    list of str
        The written figure paths.
    """
    plan = Plan(config)
    scenes = plan.scenes
    if name not in scenes:
        raise ValueError(f"no scene {name!r} in the config (scenes: {', '.join(scenes)})")
    scene = scenes[name]
    inputs = list(inputs) if inputs is not None else plan.scene_inputs(name)
    missing = [p for p in inputs if not Path(p).exists()]
    if missing:
        raise ValueError(f"scene {name}: missing results {missing}; build them with snakemake first")
    outputs = list(outputs) if outputs is not None else [figure_path(name, "png"), figure_path(name, "pdf")]
    log = configure_logging(log_path or f"results/logs/figures/{name}.log", f"figure.{name}")
    start = time.perf_counter()
    draw = resolve_draw(scene.draw)
    data = SceneData.load(scene, inputs)
    log.info("loaded %d file(s) in %.2f s; drawing with %s", len(inputs), time.perf_counter() - start, scene.draw)
    save_figure(draw(data), outputs)
    log.info("wrote %s (%.2f s)", ", ".join(map(str, outputs)), time.perf_counter() - start)
    return [str(p) for p in outputs]


def render_datasets(draw: str, inputs: Mapping[str, str], outputs: Sequence[str], log_path: str) -> list[str]:
    """Draw a figure that is not a scene (the accuracy study) from named netCDF ``inputs`` and save it:
    ``draw`` is called with ``{name: Dataset}``."""
    log = configure_logging(log_path, f"figure.{draw}")
    start = time.perf_counter()
    datasets = {k: xr.load_dataset(p) for k, p in inputs.items()}
    log.info("loaded %d file(s) in %.2f s; drawing with %s", len(datasets), time.perf_counter() - start, draw)
    save_figure(resolve_draw(draw)(datasets), outputs)
    log.info("wrote %s (%.2f s)", ", ".join(map(str, outputs)), time.perf_counter() - start)
    return [str(p) for p in outputs]
