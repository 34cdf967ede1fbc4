"""Checks of the accuracy knobs and of bounded numbers: refusals that name the knob and its value.

A leaf (it imports only :mod:`granflow.errors` and :mod:`granflow.hard_spheres`), so that the solvers (:mod:`granflow.gitt.rheology`,
:mod:`granflow.mct.model`) and the domain checks (:mod:`granflow.domain`, which re-exports these names)
refuse the same settings with the same message (docs/domain.md, "Numerical knobs that do not describe a solve").
"""

from __future__ import annotations

import math
import numbers
from typing import Mapping

import numpy as np

from .errors import InputError
from .hard_spheres import PHI_RCP

__all__ = ["PE_MAX_RTOL_RANGE", "check_in_range", "check_knobs"]

#: Sane range of the relative tolerance of a Bagnold search (the outputs are interpolated between solves).
PE_MAX_RTOL_RANGE = (1e-12, 0.05)


def check_in_range(name: str, value, low: float, high: float, *, low_open: bool = False, high_open: bool = False,
                   why: str = "") -> float:
    """One finite number ``low <= value <= high`` (``<`` at an open end), else :class:`InputError` naming it."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InputError(f"{name} must be one number, got {value!r}")
    v = float(value)
    ok = math.isfinite(v) and (v > low if low_open else v >= low) and (v < high if high_open else v <= high)
    if not ok:
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        raise InputError(f"{name} = {value!r} outside {interval}" + (f": {why}" if why else ""))
    return v


def check_knobs(knobs: Mapping, where: str = "") -> None:
    """Refuse accuracy knobs (:data:`granflow.presets.KNOBS` names) that are each valid but do not describe
    a solve together, or a tolerance outside its sane range (module docstring).

    ``where`` prefixes the message (e.g. ``"mct.accuracy: "``); the message names the knob and its value.
    """
    def has(name):
        return knobs.get(name) is not None

    if has("h0") and has("t_max") and not float(knobs["h0"]) < float(knobs["t_max"]):
        raise InputError(f"{where}h0 = {float(knobs['h0']):g} must be below t_max = {float(knobs['t_max']):g} "
                         "(the first step of the time-doubling grid lies before its last time)")
    for name in ("points_per_block", "min_points_per_block", "dense_min_points_per_block", "max_points_per_block"):
        n = knobs.get(name)
        if n is not None and (int(n) < 16 or int(n) % 4):
            raise InputError(f"{where}{name} = {n!r} must be a multiple of 4 and at least 16 (the block layout "
                             "of the time-doubling solver, granflow.mct.timedoubling)")
    for low in ("min_points_per_block", "dense_min_points_per_block"):
        if has(low) and has("max_points_per_block") and int(knobs[low]) > int(knobs["max_points_per_block"]):
            raise InputError(f"{where}{low} = {knobs[low]!r} is above max_points_per_block = "
                             f"{knobs['max_points_per_block']!r}: the adaptive N is clipped to [N_min, N_max]")
    if has("pe_max_rtol"):
        check_in_range(f"{where}pe_max_rtol", knobs["pe_max_rtol"], *PE_MAX_RTOL_RANGE,
                       why="the Bagnold outputs are interpolated between solves at most this far apart in log Pe")
    for name in ("rtol", "atol"):
        if has(name):
            check_in_range(f"{where}{name}", knobs[name], 0.0, 0.1, why="a solver iteration stopped at a larger "
                           "change is no solution")
    if has("decay_threshold"):
        check_in_range(f"{where}decay_threshold", knobs["decay_threshold"], 0.0, 1.0, low_open=True, high_open=True,
                       why="the early stop fires once every |Phi_q| is below it, and Phi_q starts at 1")
    if has("fine_grid_phi"):
        check_in_range(f"{where}fine_grid_phi", knobs["fine_grid_phi"], 0.0, PHI_RCP, low_open=True, high_open=True,
                       why="the refined grid starts at a packing fraction of the domain")


