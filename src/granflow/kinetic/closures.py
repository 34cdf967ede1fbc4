"""Pressure closures of the inelastic Maxwell and BGK-type models (paper subsection IMM).

The IMM of the paper replaces the true pressure of the sheared gas, which it does
not know, by one of three closures, all taken from the sheared Enskog expansion
of the same convention (docs/physics.md §K):

* ``bare``: ``P0 = 1 + 4 phi chi`` (figIMMMu1-3);
* ``eps_expanded``: the sEe pressure truncated at ``O((eps-1)^2)``, non-perturbative
  in phi (figIMMMue1-3, ``mu^eps_IMM``);
* ``virial``: the sEe pressure expanded to ``O(phi^4)``, non-perturbative in eps
  (figIMMMuv1-3).
"""

from __future__ import annotations

import numpy as np

from ..hard_spheres import chi_cs
from ..inelasticity import one_minus_eps2
from ..variables import grid_dataset
from . import sheared_enskog as see

__all__ = ["CLOSURES", "pressure", "DESCRIPTIONS", "closure_dataset"]

CLOSURES = ("bare", "eps_expanded", "virial")

DESCRIPTIONS = {
    "bare": "P0 = 1 + 4 phi chi (paper eq. P0 in the IMM subsection)",
    "eps_expanded": "sEe P^tot truncated at O((eps-1)^2): P0 + (sum/3)[2 a1^2 d + (8 a1 a3 - a1^2) d^2] (docs/physics.md §K)",
    "virial": "sEe P^tot expanded to O(phi^4) at fixed eps (exact Taylor coefficients, docs/physics.md §K)",
}


def pressure(phi, d, closure: str, convention: str = "paper"):
    """Closure pressure ``P/(nT)`` on the broadcast grid of ``phi`` and ``d = 1 - eps``."""
    phi = np.asarray(phi, dtype=float)
    d = np.asarray(d, dtype=float)
    if closure == "bare":
        return 1.0 + 4.0 * phi * chi_cs(phi) + 0.0 * d
    if closure == "eps_expanded":
        return see.pressure_eps_expanded(phi, d, convention)
    if closure == "virial":
        return see.pressure_virial(phi, one_minus_eps2(d), convention)
    raise ValueError(f"pressure closure must be one of {CLOSURES}, got {closure!r}")


def closure_dataset(values, metadata, model: str, phi, d, convention: str, variant: str):
    """Dataset on the grid ``(eps, phi)`` of a closure model's ``values(phi, d, convention, variant)``."""
    if variant not in CLOSURES:
        raise ValueError(f"{model} variant (pressure closure) must be one of {CLOSURES}, got {variant!r}")
    return grid_dataset(values, metadata, phi, d, convention, variant,
                        {"model": model, "closure": DESCRIPTIONS[variant], "chi": "carnahan_starling"})
