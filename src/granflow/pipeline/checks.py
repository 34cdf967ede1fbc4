"""Checks at parse time (``snakemake -n``): what would fail only after the compute.

A scene is refused, when the workflow is parsed, if its jobs could only fail or compute outside the
physics: phi or Pe outside a model's domain (:mod:`granflow.domain`), GITT switches of the wrong
type, variants a model does not have, outputs no dataset holds.  The variables and variants are read
from the models' sources (:func:`_module_names`): the models are not imported at parse time.
"""

from __future__ import annotations

from pathlib import Path

import functools
from typing import Mapping

import numpy as np

from ..registry import GAS_MODELS
from .hashes import model_module

__all__ = ["check_scene", "check_values", "check_switches"]


def check_values(scene: str, key: str, model: str, values) -> None:
    """``values`` of ``key`` (``phi``, ``gas_phi`` or ``gitt.pe``) inside ``model``'s domain (:mod:`granflow.domain`)."""
    from ..domain import check_pe, check_phi

    try:
        if key.endswith("pe"):
            check_pe(model, np.asarray(values, dtype=float))
        else:
            check_phi(model, np.asarray(values, dtype=float))
    except ValueError as exc:
        raise ValueError(f"scene {scene}: {key}: {exc}") from None


def check_switches(scene: str, switches: Mapping) -> None:
    """The GITT switches of a scene (``gitt.switches`` with its overrides), of the right type too."""
    from ..gitt.switches import Switches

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

    # the file from the package directory: find_spec of a submodule would import its parent packages
    root = Path(importlib.util.find_spec("granflow").origin).parent
    parts = module.split(".")[1:]
    path = root.joinpath(*parts).with_suffix(".py")
    if not path.exists():
        path = root.joinpath(*parts, "__init__.py")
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


def _dataset_variables(scene: Scene) -> set[str] | None:
    """Every variable of the result files ``scene`` reads, or None where they are not listed up front
    (the MCT correlators, the analyses, a metadata table that is not a literal)."""
    if "mct" in scene.models or scene.analysis:
        return None
    tables = [(model_module(m), "_META") for m in scene.gas_models]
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
        check_values(scene.name, key, model, scene.gas_phi if key == "gas_phi" else scene.phi)
    for model, variants in scene.variants.items():
        known = _module_names(model_module(model), "VARIANTS")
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
