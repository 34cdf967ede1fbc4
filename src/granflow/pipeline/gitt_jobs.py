"""GITT jobs: what the GITT scenes compute, as datasets and their phi slabs (docs/pipeline.md §5).

A GITT scene's ``gitt:`` entry becomes a :class:`GittRequest` (run, effects, Pe values or flow-curve
ratios, and its settings: the pipeline preset with ``gitt.accuracy`` / ``gitt.switches`` and the scene's
overrides, :func:`gitt_settings`).  The datasets ``results/gitt/<run>/<effect>_eps<eps>[...].nc`` are
derived from the scenes (:func:`gitt_datasets`): one per (run, effect, eps, Pe values, correlators,
settings), holding the union of the phi of every scene asking for it, computed in phi slabs of at most
``gitt.slab_size`` values (one job each, :class:`GittDataset`; a dataset of one slab is written by its job
directly).  The ``enskog`` effect of a Bagnold scene is closed form and is no dataset.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..grids import grid_values, scale_grid
from ..presets import DEFAULT_PRESET, config_accuracy, resolve
from .checks import check_switches, check_values
from .paths import gitt_path, gitt_slab_path

__all__ = ["GITT_EFFECTS", "SOLVED_EFFECTS", "GittRequest", "GittDataset", "pipeline_preset", "pipeline_knobs",
           "gitt_settings", "gitt_request", "gitt_datasets", "scene_gitt_datasets", "scene_default_gitt_datasets",
           "liquid_gas_inputs"]

#: GITT stress contributions (figMuSto); Bagnold ``enskog`` is closed form, the others need solves.
GITT_EFFECTS = ("full", "kernel", "enskog")
SOLVED_EFFECTS = ("full", "kernel")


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
        return gitt_path(self.stem)

    def slab_phi(self) -> list[list[float]]:
        """The phi values of each slab, in order: the fewest slabs of at most ``slab_size`` values, their
        sizes differing by one at most (no short tail slab of one or two points)."""
        n = len(self.phi)
        count = max(1, -(-n // max(1, int(self.slab_size))))
        bounds = [-(-i * n // count) for i in range(count + 1)]  # the longer slabs first
        return [list(self.phi[a:b]) for a, b in zip(bounds, bounds[1:])]

    @property
    def assembled(self) -> bool:
        """Whether the dataset is assembled from several slab files (rule ``gitt_assemble``); a dataset of one
        slab is written by its job directly."""
        return len(self.slab_phi()) > 1

    def slab_path(self, index: int) -> str:
        return gitt_slab_path(self.stem, index)

    def slab_paths(self) -> list[str]:
        """The slab files ``gitt_assemble`` joins (none for a dataset of one slab)."""
        return [self.slab_path(i) for i in range(len(self.slab_phi()))] if self.assembled else []

    def job_paths(self) -> list[str]:
        """The file each computing job writes, by slab: the slab files, or the dataset itself (one slab)."""
        return self.slab_paths() or [self.path]

    def settings(self, slab: int | None = None) -> dict:
        """Everything that determines the dataset (``slab`` None) or one slab of it: rule params and
        provenance.  A dataset of one slab is its own job: it has no ``slab`` and no ``slabs``."""
        out = {"stem": self.stem, "run": self.run, "effect": self.effect, "eps": self.eps,
               "pe": list(self.pe), "correlators": self.correlators,
               "accuracy": dict(self.accuracy), "switches": dict(self.switches)}
        if self.run == "flow_curve":
            out["ratios"] = list(self.ratios)
        if slab is None or not self.assembled:
            out["phi"] = list(self.phi)
            if self.assembled:
                out["slabs"] = self.slab_paths()
        else:
            out.update(phi=self.slab_phi()[slab], slab=slab)
        return out

    def jobs(self) -> dict[str, dict]:
        """``{path a computing job writes: its rule params}`` (:meth:`job_paths`, :meth:`settings`)."""
        return {path: self.settings(i if self.assembled else None) for i, path in enumerate(self.job_paths())}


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


def gitt_request(config: Mapping, name: str, raw: Mapping | None, models, pe_density: float = 1.0) -> GittRequest | None:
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
    if run == "fixed_pe" and raw.get("pe") is None:
        raise ValueError(f"scene {name}: gitt.run fixed_pe needs gitt.pe (the Peclet numbers), none given")
    pe = tuple(float(p) for p in grid_values(scale_grid(raw["pe"], pe_density))) if run == "fixed_pe" else ()
    if run == "fixed_pe" and not pe:
        raise ValueError(f"scene {name}: run fixed_pe needs pe values")
    if run == "fixed_pe":
        check_values(name, "gitt.pe", "gitt", pe)
    ratios = tuple(float(r) for r in grid_values(scale_grid(raw["ratios"], pe_density))) \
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
    check_switches(name, switches)
    return GittRequest(run=run, effects=effects, pe=pe, correlators=bool(raw.get("correlators", False)),
                       accuracy=accuracy, switches=switches, tag=_settings_tag(config, raw), ratios=ratios)


def gitt_datasets(config: Mapping, scenes: Mapping[str, Scene]) -> dict[str, GittDataset]:
    """Every GITT dataset the ``scenes`` of ``config`` need, by stem: one per (run, effect, eps, Pe,
    correlators, settings), holding the union of the phi values of the scenes asking for it."""
    phis: dict[str, set] = {}
    first: dict[str, tuple] = {}
    accuracy, switches = gitt_settings(config)
    for scene in scenes.values():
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
    return {(e, eps): gitt_path(scene.gitt.default_stem(e, eps))
            for e in scene.gitt.solved_effects for eps in scene.eps}


def liquid_gas_inputs(datasets: Mapping[str, GittDataset]) -> dict[str, str]:
    """``{stem: path}`` of every GITT Bagnold dataset of the full equations among ``datasets``: the inputs
    of the liquid-gas transition (every eps and every switch setting the scenes ask for)."""
    return {stem: d.path for stem, d in datasets.items() if d.run == "bagnold" and d.effect == "full"}


def scene_gitt_datasets(scene: Scene) -> dict[tuple[str, float], str]:
    """``{(effect, eps): dataset path}`` of a GITT scene (solved effects only)."""
    if scene.gitt is None:
        return {}
    return {(e, eps): gitt_path(scene.gitt.dataset_stem(e, eps))
            for e in scene.gitt.solved_effects for eps in scene.eps}
