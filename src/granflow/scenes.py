"""Scenes: the ``scenes:`` section of ``config.yaml`` turned into what to compute and plot.

A *scene* is one figure.  It declares the paper label it reproduces, the
models, variants, conventions, restitution coefficients ``eps``, the packing
fraction grid ``phi`` and the variables (``outputs``) it draws.  This module is
pure Python + numpy (cheap to import when Snakemake parses the workflow) and is
shared by the rules (which datasets a scene needs, which ``eps`` and ``phi`` a
model dataset must hold) and the figure scripts (which curves to draw).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Iterator, Mapping

import numpy as np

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
]

#: The closed-form gas models of the paper's section II, in plotting order.
GAS_MODELS = ("dilute_elastic", "sheared_enskog", "maxwell", "bgk")

_DIGITS = 12


def model_path(model: str) -> str:
    """Path of the netCDF holding every convention and variant of ``model``."""
    return f"results/kinetic/{model}.nc"


def transitions_path() -> str:
    """Path of the regime-transition dataset."""
    return "results/kinetic/transitions.nc"


def figure_path(scene: str, ext: str = "png") -> str:
    """Path of a scene's figure (``png`` or ``pdf``)."""
    return f"results/figures/{scene}.{ext}"


def grid_values(spec) -> np.ndarray:
    """Sorted unique grid values from a grid specification.

    Parameters
    ----------
    spec : list of float or mapping
        Either explicit values, ``{"values": [...]}``, or
        ``{"start", "stop", "num", "spacing"}`` with ``spacing`` ``linear``
        (default), ``log`` (geometric in the value) or ``log_d`` (geometric in
        ``1 - value``, dense towards 1: for ``eps`` grids reaching the elastic
        limit).

    Returns
    -------
    numpy.ndarray
        Values rounded to 12 significant digits so that grids built from the
        same decimals compare equal.
    """
    if isinstance(spec, Mapping) and "values" in spec:
        spec = spec["values"]
    if isinstance(spec, Mapping):
        start, stop, num = float(spec["start"]), float(spec["stop"]), int(spec["num"])
        spacing = spec.get("spacing", "linear")
        if spacing == "linear":
            values = np.linspace(start, stop, num)
        elif spacing == "log":
            values = np.geomspace(start, stop, num)
        elif spacing == "log_d":
            values = 1.0 - np.geomspace(1.0 - start, 1.0 - stop, num)
        else:
            raise ValueError(f"unknown grid spacing {spacing!r} (linear, log, log_d)")
    else:
        values = np.atleast_1d(np.asarray(spec, dtype=float))
    values = np.array([float(f"{v:.{_DIGITS}g}") for v in values])
    return np.unique(values)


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
    script: str | None = None
    model_datasets: bool = True

    def model_variants(self, model: str) -> tuple[str | None, ...]:
        """Variants of ``model`` shown in this scene (``(None,)``: the default variant)."""
        return tuple(self.variants.get(model, ())) or (None,)

    def curves(self) -> Iterator[Curve]:
        """Every (model, variant, convention, eps, variable) combination, in plotting order."""
        for model in self.models:
            for variable, variant, convention, eps in itertools.product(
                self.outputs, self.model_variants(model), self.conventions, self.eps
            ):
                yield Curve(model, variant, convention, eps, variable)

    @property
    def script_name(self) -> str:
        """The figure script under ``workflow/scripts/``."""
        return self.script or f"fig_{self.name}.py"


def _phi_spec(config: Mapping, spec):
    if isinstance(spec, str):
        try:
            return config["phi_grids"][spec]
        except KeyError:
            raise ValueError(f"unknown phi grid {spec!r}; define it under phi_grids:") from None
    return spec


def load_scenes(config: Mapping) -> dict[str, Scene]:
    """All scenes of a (validated) workflow config, by name."""
    scenes = {}
    for name, raw in (config.get("scenes") or {}).items():
        models = tuple(raw.get("models", ()))
        unknown = set(raw.get("variants", {})) - set(models)
        if unknown:
            raise ValueError(f"scene {name}: variants given for models it does not use: {sorted(unknown)}")
        scenes[name] = Scene(
            name=name,
            figure=raw.get("figure", name),
            title=raw.get("title", ""),
            models=models,
            variants={m: tuple(v) for m, v in raw.get("variants", {}).items()},
            conventions=tuple(raw.get("conventions", ("paper",))),
            eps=tuple(float(e) for e in grid_values(raw["eps"])),
            phi=grid_values(_phi_spec(config, raw.get("phi", "paper"))),
            outputs=tuple(raw.get("outputs", ("mu",))),
            transitions=bool(raw.get("transitions", False)),
            ylabel=raw.get("ylabel"),
            linestyles=tuple(raw["linestyles"]) if raw.get("linestyles") else None,
            script=raw.get("script"),
            model_datasets=bool(raw.get("model_datasets", True)),
        )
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
    grids = [s.phi for s in _scenes_using(config, model)]
    if not grids:
        grids = [grid_values(config["phi_grids"]["paper"])]
    return np.unique(np.concatenate(grids))


def transition_eps(config: Mapping) -> np.ndarray:
    """The transitions' eps grid: ``transitions.eps`` plus every eps of a scene drawing transition markers."""
    values = [grid_values(config["transitions"]["eps"])]
    values += [np.asarray(s.eps) for s in load_scenes(config).values() if s.transitions]
    return np.unique(np.concatenate(values))


def scene_inputs(config: Mapping, name: str) -> list[str]:
    """The result files a scene reads: its models' datasets (unless ``model_datasets: false``)
    and the transitions if it marks them."""
    scene = load_scenes(config)[name]
    paths = [model_path(m) for m in scene.models] if scene.model_datasets else []
    if scene.transitions:
        paths.append(transitions_path())
    return paths
