"""The registry of models: name -> evaluator, and each model's variants.

A leaf module: :mod:`granflow.api` (which evaluates) and :mod:`granflow.domain` (which validates the
``variant=`` of a model) both read it, so neither imports the other.
"""

from __future__ import annotations

import importlib
from typing import Callable

__all__ = ["MODELS", "GAS_MODELS", "register", "evaluator", "model_variants"]

#: name -> "module:function" of its evaluator, imported lazily so that
#: ``import granflow`` stays light (the MCT solver may compile on import).
MODELS: dict[str, str] = {
    "dilute_elastic": "granflow.kinetic.dilute_elastic:evaluate",
    "sheared_enskog": "granflow.kinetic.sheared_enskog:evaluate",
    "maxwell": "granflow.kinetic.maxwell:evaluate",
    "bgk": "granflow.kinetic.bgk:evaluate",
    "mct": "granflow.mct.model:evaluate",
    "gitt": "granflow.gitt.rheology:evaluate",
}

#: The closed-form gas models of the paper's section II (the kinetic models above), in plotting order.
GAS_MODELS: tuple[str, ...] = tuple(m for m, target in MODELS.items() if target.startswith("granflow.kinetic."))


def register(name: str, target: str) -> None:
    """Register an evaluator ``"package.module:function"`` under ``name``."""
    MODELS[name] = target


def evaluator(model: str) -> Callable:
    """The evaluator function of ``model`` (ValueError naming the known models if there is none)."""
    try:
        target = MODELS[model]
    except KeyError:
        raise ValueError(f"unknown model {model!r}; choose one of {sorted(MODELS)}") from None
    module, func = target.split(":")
    return getattr(importlib.import_module(module), func)


def model_variants(model: str) -> tuple[str, ...]:
    """The ``variant=`` choices of a model, default first (empty if it has none)."""
    module = importlib.import_module(MODELS[model].split(":")[0])
    return tuple(getattr(module, "VARIANTS", ()))
