"""The accuracy study's settings and its measurement: one complete setting evaluated at every hard point
(the Bagnold state and a low Peclet number), timed, with its memory peak (the package docstring)."""

from __future__ import annotations

import copy
import logging
import math
import statistics
import time
import tracemalloc
from typing import Mapping

import numpy as np
import xarray as xr

from ..gitt.bagnold import bagnold_point
from ..gitt.rheology import Accuracy, point
from ..presets import KNOBS, resolve
from ..variables import Variable

__all__ = ["STUDY_KEYS", "GAS_KEYS", "REGIMES", "OBSERVABLES", "knob_setting"]

log = logging.getLogger("granflow.accuracy")

REGIMES = ("bagnold", "low_pe")
#: observables of the Pareto fronts: error variable -> long name
OBSERVABLES = {"mu": "effective friction mu", "pressure": "pressure P-bar", "pe_max": "Bagnold Peclet number Pe_max"}

#: the keys of a study configuration (the ``accuracy:`` section of ``config.yaml``, where the values are)
STUDY_KEYS = ("phi", "eps", "low_pe", "effect", "reference", "repeats", "memory", "knobs")
#: the keys of a gas-scan configuration (``accuracy.gas`` of ``config.yaml``)
GAS_KEYS = ("n_scan", "eps", "conventions", "cases", "phi_range", "repeats")

_SPECIAL = {"grid_m", "q_cutoff"}


def _config(config: Mapping, keys) -> dict:
    """A copy of a study configuration; ValueError naming the keys it lacks (the defaults are in
    ``config.yaml`` only)."""
    missing = [k for k in keys if k not in (config or {})]
    if missing:
        raise ValueError(f"accuracy study settings lack {missing} (see the accuracy: section of config.yaml)")
    return copy.deepcopy(dict(config))


def _reference_knobs(cfg: Mapping, table=None) -> dict:
    return resolve(cfg["reference"], table=table)


def knob_setting(reference: Mapping, knob: str, value) -> dict:
    """The reference knobs with one knob set (``grid_m`` at fixed cutoff, ``q_cutoff`` at fixed dq, ``rtol`` with atol,
    ``points_per_block`` as a fixed N: the reference's adaptive N in the gas would override it)."""
    ref = dict(reference)
    if knob == "points_per_block":
        return resolve(ref, {"points_per_block": value, "points_per_quality": None})
    if knob == "grid_m":
        m = int(value)
        return resolve(ref, {"grid_m": m, "grid_dq": ref["grid_m"] * ref["grid_dq"] / m})
    if knob == "q_cutoff":
        return resolve(ref, {"grid_m": int(round(float(value) / ref["grid_dq"]))})
    if knob == "rtol":
        return resolve(ref, {"rtol": value, "atol": float(value) * ref["atol"] / ref["rtol"]})
    if knob not in KNOBS:
        raise ValueError(f"unknown study knob {knob!r} (known: {', '.join(sorted(set(KNOBS) | _SPECIAL))})")
    return resolve(ref, {knob: value})


def _knob_value(resolved: Mapping, knob: str) -> float:
    """The study value of a knob; a knob that is off (None: no early stop, fixed N) counts as infinite,
    its limit (``points_per_quality -> inf`` gives N = points_per_block everywhere)."""
    if knob == "q_cutoff":
        return resolved["grid_m"] * resolved["grid_dq"]
    return math.inf if resolved[knob] is None else float(resolved[knob])


def _timed(fn, repeats: int):
    walls, out = [], None
    for _ in range(max(1, int(repeats))):
        start = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - start)
    return out, statistics.median(walls)


def _measure(resolved: Mapping, cfg: Mapping, bagnold: bool = True, low_pe: bool = True, switches=None) -> dict:
    """Measurements of one complete setting at every hard point: arrays (regime, phi, eps) and scalars."""
    acc = Accuracy.from_knobs(resolved)
    pe_rtol = acc.pe_max_rtol
    phis, epss = list(map(float, cfg["phi"])), list(map(float, cfg["eps"]))
    shape = (len(REGIMES), len(phis), len(epss))
    out = {k: np.full(shape, np.nan) for k in ("mu", "pressure", "wall_time", "iterations", "blocks")}
    out["converged"] = np.zeros(shape, dtype=bool)
    out["pe_max"] = np.full(shape[1:], np.nan)
    out["n_solves"] = np.full(shape[1:], np.nan)
    effect, repeats = cfg["effect"], cfg.get("repeats", 1)
    for i, phi in enumerate(phis):
        for j, eps in enumerate(epss):
            if bagnold:
                r, wall = _timed(lambda: bagnold_point(phi, eps, effect, switches, acc, pe_rtol), repeats)
                out["pe_max"][i, j], out["n_solves"][i, j] = r["pe_max"], r["n_solves"]
                ok = bool(r["converged"])
                _store(out, 0, i, j, r, wall, ok)
            if low_pe:
                r, wall = _timed(lambda: point(phi, eps, float(cfg["low_pe"]), effect, switches, acc), repeats)
                _store(out, 1, i, j, r, wall, bool(r["converged"]))
            log.info("  phi=%g eps=%g done (Pe_max %.6g, mu %.6g / %.6g)", phi, eps, out["pe_max"][i, j],
                     out["mu"][0, i, j], out["mu"][1, i, j])
    out["peak_memory"] = np.nan
    if cfg.get("memory", True) and low_pe:
        tracemalloc.start()
        try:
            tracemalloc.reset_peak()
            point(phis[-1], epss[-1], float(cfg["low_pe"]), effect, switches, acc)
            out["peak_memory"] = float(tracemalloc.get_traced_memory()[1])
        finally:
            tracemalloc.stop()
    return out


def _store(out, k, i, j, r, wall, ok):
    out["mu"][k, i, j], out["pressure"][k, i, j] = r["mu"], r["pressure"]
    out["wall_time"][k, i, j] = wall
    out["iterations"][k, i, j], out["blocks"][k, i, j] = r["iterations"], r["blocks"]
    out["converged"][k, i, j] = ok


_META = {
    "mu": Variable("effective friction mu", "1", "mu = tau-bar/P-bar (GITT) at Pe_max (regime bagnold) or at low_pe"),
    "pressure": Variable("pressure P-bar", "1", "P/(nT) (GITT) at Pe_max (regime bagnold) or at low_pe"),
    "pe_max": Variable("Bagnold Peclet number Pe_max", "1", "root of the power balance (granflow.gitt.bagnold)"),
    "error_mu": Variable("relative error of mu", "1", "|mu/mu_ref - 1| against the reference setting"),
    "error_pressure": Variable("relative error of P-bar", "1", "|P/P_ref - 1| against the reference setting"),
    "error_pe_max": Variable("relative error of Pe_max", "1", "|Pe_max/Pe_max_ref - 1| against the reference setting"),
    "wall_time": Variable("wall time", "s", "median wall-clock seconds of the evaluation (Bagnold search or one low-Pe point)"),
    "n_solves": Variable("correlator solves of the Bagnold search", "1", "bagnold_point n_solves"),
    "iterations": Variable("fixed-point iterations (kernel calls) of the last solve", "1", "rheology.point iterations"),
    "blocks": Variable("time-doubling blocks of the last solve", "1", "rheology.point blocks"),
    "converged": Variable("evaluation converged", "1", "solver (and Bagnold root finder) converged"),
    "peak_memory": Variable("peak traced memory of one low-Pe solve", "byte", "tracemalloc peak (Python and numpy allocations) of one low-Pe solve at the last hard point; not RSS"),
    "max_error_mu": Variable("largest relative error of mu", "1", "max over hard points and regimes of error_mu"),
    "max_error_pressure": Variable("largest relative error of P-bar", "1", "max over hard points and regimes of error_pressure"),
    "max_error_pe_max": Variable("largest relative error of Pe_max", "1", "max over hard points of error_pe_max"),
    "total_wall_time": Variable("total wall time", "s", "sum of wall_time over hard points and regimes"),
}


def _attrs(name: str, ref: bool = False) -> dict:
    var = _META[name]
    units, long_name, desc = var.units, var.long_name, var.description
    if ref:
        return {"units": units, "long_name": f"{long_name} (reference)", "description": f"{desc}; reference setting"}
    return {"units": units, "long_name": long_name, "description": desc}


def _warm_up() -> None:
    """One cheap solve so that numba's compile / cache load is not timed."""
    acc = Accuracy.from_knobs(resolve("draft", {"grid_m": 20, "grid_dq": 2.0, "points_per_block": 16}))
    point(0.3, 0.85, 0.05, accuracy=acc)


def _measurements_dataset(m: dict, cfg: Mapping, resolved: Mapping) -> xr.Dataset:
    dims = ("regime", "phi", "eps")
    data = {k: (dims, m[k], _attrs(k)) for k in ("mu", "pressure", "wall_time", "iterations", "blocks", "converged")}
    data.update({k: (dims[1:], m[k], _attrs(k)) for k in ("pe_max", "n_solves")})
    data["peak_memory"] = ((), m["peak_memory"], _attrs("peak_memory"))
    return xr.Dataset(data, coords=_coords(cfg), attrs={"settings": repr(dict(resolved)), **_cfg_attrs(cfg)})


def _coords(cfg):
    return {"regime": ("regime", list(REGIMES), {"long_name": "regime", "description": f"bagnold: at Pe_max; low_pe: at Pe = {cfg['low_pe']:g}"}),
            "phi": ("phi", np.asarray(cfg["phi"], dtype=float), {"units": "1", "long_name": "packing fraction"}),
            "eps": ("eps", np.asarray(cfg["eps"], dtype=float), {"units": "1", "long_name": "restitution coefficient"})}


def _cfg_attrs(cfg):
    return {"low_pe": float(cfg["low_pe"]), "effect": str(cfg["effect"]), "repeats": int(cfg.get("repeats", 1)),
            "source": "granflow.accuracy", "error_definition": "|x/x_ref - 1|",
            "memory_measure": "tracemalloc peak of one low-Pe solve at the last hard point (not RSS)"}


def _errors(m: Mapping, ref: xr.Dataset) -> dict:
    out = {"error_mu": np.abs(m["mu"] / ref.mu.values - 1.0),
           "error_pressure": np.abs(m["pressure"] / ref.pressure.values - 1.0),
           "error_pe_max": np.abs(m["pe_max"] / ref.pe_max.values - 1.0)}
    return out
