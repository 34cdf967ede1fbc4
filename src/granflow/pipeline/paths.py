"""Paths of the result files: where each rule writes and each figure reads (docs/pipeline.md §2)."""

from __future__ import annotations

__all__ = ["model_path", "transitions_path", "figure_path", "mct_path", "liquid_gas_path", "gitt_path",
           "gitt_slab_path", "master_curve_path", "analysis_path"]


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


def master_curve_path(scene: str, stem: str) -> str:
    """Master-curve analysis of the flow-curve dataset ``flow_curve/<name>`` on the phi of ``scene``:
    results/analysis/master_curve/<scene>/<name>.nc (a dataset may hold other scenes' phi too)."""
    return f"results/analysis/master_curve/{scene}/{stem.removeprefix('flow_curve/')}.nc"


def analysis_path(scene: str) -> str:
    """Per-scene analysis result (the toy-model fits): results/analysis/<scene>.nc."""
    return f"results/analysis/{scene}.nc"


def gitt_path(stem: str) -> str:
    """Path of the GITT dataset ``<run>/<stem>`` (:class:`granflow.pipeline.gitt_jobs.GittDataset`)."""
    return f"results/gitt/{stem}.nc"


def gitt_slab_path(stem: str, index: int) -> str:
    """Path of one phi slab (one job) of a GITT dataset."""
    return f"results/gitt/slabs/{stem}/slab{index:02d}.nc"
