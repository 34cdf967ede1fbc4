"""The gas-model scan study: how the phi scan density ``n_scan`` moves the located minima of mu(phi)
(:func:`granflow.transitions.gas_transitions`), against cost."""

from __future__ import annotations

import logging
from typing import Mapping

import numpy as np
import xarray as xr

from ..grids import grid_values
from ..transitions import gas_transitions
from .measurement import GAS_KEYS, _config, _timed

__all__ = ["gas_scan_study"]

log = logging.getLogger("granflow.accuracy")


def _match_minima(found: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, int]:
    """|phi_found - phi_ref| for each reference minimum (nearest found one; NaN if none) and the count missed."""
    ref = ref[np.isfinite(ref)]
    found = found[np.isfinite(found)]
    err = np.full(ref.size, np.nan)
    for k, r in enumerate(ref):
        if found.size:
            err[k] = np.min(np.abs(found - r))
    missed = int(ref.size - min(ref.size, found.size)) if found.size <= ref.size else 0
    return err, missed


def gas_scan_study(config: Mapping) -> xr.Dataset:
    """How the phi scan density moves the located minima of mu(phi) of the gas models, against cost.

    ``config`` (``accuracy.gas`` of ``config.yaml``, keys :data:`~.measurement.GAS_KEYS`): ``n_scan`` list, the largest is the reference;
    ``eps``; ``conventions``; ``cases``: list of [model, variant] or None for all; ``phi_range``;
    ``repeats``; ``eps`` is a grid specification as in ``config.yaml``).  Returns dims
    ``(n_scan, convention, case, eps, minimum)``: ``phi_min``, ``error_phi_min`` (for each minimum of
    the reference, the distance to the nearest one found; NaN padding), ``n_minima``,
    ``missed_minima``; ``(n_scan, convention, case, threshold)``: ``eps_threshold`` and its error; and
    per ``n_scan``: ``wall_time``, ``max_error_phi_min``, ``max_error_eps_threshold``, ``total_missed``.
    """
    cfg = _config(config, GAS_KEYS)
    cfg["eps"] = [float(e) for e in grid_values(cfg["eps"])]
    n_values = sorted(int(n) for n in cfg["n_scan"])
    cases = [tuple(c) for c in cfg["cases"]] if cfg.get("cases") else None
    runs, walls = {}, {}
    for n in n_values:
        ds, wall = _timed(lambda: gas_transitions(cases, cfg["eps"], cfg["conventions"], tuple(cfg["phi_range"]), n_scan=n),
                          cfg.get("repeats", 1))
        runs[n], walls[n] = ds, wall
        log.info("gas scan n_scan=%d: %.2f s", n, wall)
    ref = runs[n_values[-1]]
    n_min = max(r.sizes["minimum"] for r in runs.values())
    shape = (len(n_values),) + ref.phi_min.shape[:3] + (n_min,)
    phi_min = np.full(shape, np.nan)
    err = np.full(shape, np.nan)
    missed = np.zeros(shape[:4])
    nmin = np.zeros(shape[:4])
    for a, n in enumerate(n_values):
        r = runs[n]
        phi_min[a, ..., : r.sizes["minimum"]] = r.phi_min.values
        nmin[a] = r.n_minima.values
        for idx in np.ndindex(*shape[1:4]):
            e, miss = _match_minima(r.phi_min.values[idx], ref.phi_min.values[idx])
            err[(a,) + idx + (slice(0, e.size),)] = e
            missed[(a,) + idx] = miss + max(0, int(np.sum(np.isfinite(r.phi_min.values[idx]))) -
                                            int(np.sum(np.isfinite(ref.phi_min.values[idx]))))
    n_thr = max(r.sizes["threshold"] for r in runs.values())
    thr = np.full((len(n_values),) + ref.eps_threshold.shape[:2] + (n_thr,), np.nan)
    thr_err = np.full_like(thr, np.nan)
    for a, n in enumerate(n_values):
        r = runs[n]
        thr[a, ..., : r.sizes["threshold"]] = r.eps_threshold.values
        for idx in np.ndindex(*thr.shape[1:3]):
            e, _ = _match_minima(r.eps_threshold.values[idx], ref.eps_threshold.values[idx])
            thr_err[(a,) + idx + (slice(0, e.size),)] = e
    dims = ("n_scan", "convention", "case", "eps", "minimum")
    tdims = ("n_scan", "convention", "case", "threshold")
    out = xr.Dataset({
        "eps_threshold": (tdims, thr, {"units": "1", "long_name": "restitution coefficient where a minimum appears or disappears",
                                       "description": "gas_transitions eps_threshold at this n_scan; undefined (NaN) padding"}),
        "error_eps_threshold": (tdims, thr_err, {"units": "1", "long_name": "error of the threshold eps",
                                                 "description": "|eps* - eps*_ref| for each reference threshold, nearest found; "
                                                                "undefined (NaN) padding or none found"}),
        "phi_min": (dims, phi_min, {"units": "1", "long_name": "packing fraction of the minimum of mu",
                                    "description": "gas_transitions phi_min at this n_scan; undefined (NaN) beyond n_minima"}),
        "error_phi_min": (dims, err, {"units": "1", "long_name": "error of the located minimum",
                                      "description": "|phi_min - phi_min_ref| for each minimum of the reference (largest n_scan), "
                                                     "nearest minimum found; undefined (NaN) padding"}),
        "n_minima": (dims[:4], nmin, {"units": "1", "long_name": "number of interior minima", "description": "at this n_scan"}),
        "missed_minima": (dims[:4], missed, {"units": "1", "long_name": "minima missed or spurious",
                                             "description": "|count - reference count| of interior minima"}),
        "wall_time": (("n_scan",), np.array([walls[n] for n in n_values]),
                      {"units": "s", "long_name": "wall time of gas_transitions", "description": f"median of {cfg.get('repeats', 1)} runs"}),
    }, coords={"n_scan": ("n_scan", n_values, {"units": "1", "long_name": "phi scan points"}),
               "convention": ref.convention, "case": ref.case, "eps": ref.eps,
               "minimum": ("minimum", np.arange(n_min)), "threshold": ("threshold", np.arange(n_thr))},
        attrs={"title": "gas-model minima of mu(phi) against the phi scan density", "source": "granflow.accuracy",
               "reference_n_scan": n_values[-1], "phi_range": list(map(float, cfg["phi_range"]))})
    out["max_error_phi_min"] = out.error_phi_min.max(dims[1:]).fillna(0.0).assign_attrs(
        {"units": "1", "long_name": "largest error of the located minima", "description": "max over cases, eps, minima"})
    out["max_error_eps_threshold"] = out.error_eps_threshold.max(tdims[1:]).fillna(0.0).assign_attrs(
        {"units": "1", "long_name": "largest error of the threshold eps", "description": "max over cases and thresholds"})
    out["total_missed"] = out.missed_minima.sum(dims[1:4]).assign_attrs(
        {"units": "1", "long_name": "minima missed or spurious", "description": "sum over cases and eps"})
    return out
