"""The accuracy study (docs/numerics.md §4): what each numerical knob buys in accuracy and costs in time.

Starting from a reference preset (:mod:`granflow.presets`), one knob at a time is set to a few
values; at every hard point (phi, eps) the GITT model is evaluated in the Bagnold state
(:func:`granflow.gitt.bagnold.bagnold_point`: ``Pe_max``, mu and P-bar there) and at a low Peclet
number (:func:`granflow.gitt.rheology.point`), and the relative errors of mu, P-bar and Pe_max
against the reference, the wall time and the peak memory are recorded.

* :func:`study` -> Dataset with dims ``(knob, setting, regime, phi, eps)``; :data:`STUDY` is the full
  configuration, :data:`CHEAP_STUDY` a tiny one for tests.  A configuration is a plain dict (a
  Snakemake rule can pass one from ``config.yaml``).
* :func:`evaluate_settings` -> the same measurements for named complete settings (the presets
  themselves, candidate presets) against a reference taken from a study dataset.
* :func:`pareto_front` (arrays) and :func:`pareto` (a study dataset): the non-dominated (error, time)
  settings for each observable.
* :func:`gas_scan_study`: how the phi scan density ``n_scan`` of
  :func:`granflow.transitions.gas_transitions` moves the located minima of mu(phi), against cost.

Knob values
-----------
A knob is any :data:`granflow.presets.KNOBS` entry, set to the value given, except
``grid_m`` (M at the *fixed cutoff* ``M dq`` of the reference: ``dq = cutoff / M``), ``q_cutoff``
(the cutoff ``M dq`` at the reference's fixed dq: ``M = round(cutoff / dq)``) and ``rtol`` (with
``atol`` scaled along, keeping the reference's ratio atol/rtol).  ``pe_max_rtol`` changes only the
Bagnold root finder, so the low-Pe results of the reference are reused for it.

Measurements
------------
``wall_time`` is ``time.perf_counter`` around each evaluation, the median over ``repeats`` (a
machine shared with other work: expect ~30 % noise).  ``peak_memory`` is the ``tracemalloc`` peak of
Python/numpy allocations during one extra low-Pe solve at the last hard point (the longest solve),
run separately so that tracing does not distort the wall times; it is not the process RSS.
The errors are ``|x / x_ref - 1|``; the reference setting itself reuses the reference run (error 0).

Run the full study: ``python -m granflow.accuracy study --out results/accuracy/study.nc``
(``--knobs a,b`` for a part, ``--reference ref.nc`` to reuse a reference run; see ``--help``).
"""

from __future__ import annotations

import argparse
import copy
import logging
import math
import statistics
import time
import tracemalloc
from typing import Mapping, Sequence

import numpy as np
import xarray as xr

from .gitt.bagnold import bagnold_point
from .gitt.rheology import Accuracy, point
from .presets import KNOBS, PRESETS, q_cutoff, resolve  # noqa: F401 (resolve re-exported for scripts)
from .grids import grid_values
from .transitions import gas_transitions
from .variables import Variable

__all__ = ["STUDY", "CHEAP_STUDY", "GAS_STUDY", "REGIMES", "OBSERVABLES", "knob_setting", "study",
           "reference_run", "named_settings", "evaluate_settings", "combine", "pareto_front", "pareto", "summary_table",
           "gas_scan_study", "presets_dataset"]

log = logging.getLogger(__name__)

REGIMES = ("bagnold", "low_pe")
#: observables of the Pareto fronts: error variable -> long name
OBSERVABLES = {"mu": "effective friction mu", "pressure": "pressure P-bar", "pe_max": "Bagnold Peclet number Pe_max"}

#: the full study (20-40 min on one core): hard points in the dilute gas (the dilutest phi of the scenes,
#: 0.01, and 0.05), and the densest phi of every scene (0.3, 0.4, 0.55, 0.58; 0.4 is near the transition).
STUDY: dict = {
    "phi": [0.01, 0.05, 0.30, 0.40, 0.55, 0.58],
    "eps": [0.85, 0.99],
    "low_pe": 1e-5,
    "effect": "full",
    "reference": "reference",
    "repeats": 1,
    "memory": True,
    "knobs": {
        "points_per_block": [64, 128, 256],
        "grid_m": [50, 100],
        "q_cutoff": [48.0],
        "h0": [1e-3, 1e-4, 1e-5, 1e-6],
        "rtol": [1e-6],
        "decay_threshold": [1e-3, 1e-5],
        "pe_max_rtol": [1e-2, 1e-4],
    },
}

#: a tiny study for the tests (~seconds): one point, a cheap reference, two knobs.
CHEAP_STUDY: dict = {
    "phi": [0.40],
    "eps": [0.85],
    "low_pe": 1e-5,
    "effect": "full",
    "reference": {"grid_m": 30, "grid_dq": 40.0 / 30, "points_per_block": 64, "h0": 1e-6, "decay_threshold": 1e-6,
                  "pe_max_rtol": 1e-6},
    "repeats": 1,
    "memory": True,
    "knobs": {"points_per_block": [16], "pe_max_rtol": [1e-2]},
}

#: the gas-model scan study: n_scan values (the last is the reference), eps values, cases (None: all).
GAS_STUDY: dict = {
    "n_scan": [40, 75, 150, 300, 600, 1200, 4800],
    "eps": {"start": 0.5, "stop": 0.9999, "num": 40, "spacing": "log_d"},
    "conventions": ["paper"],
    "cases": None,
    "phi_range": [1e-3, 0.6],
    "repeats": 3,
}

_SPECIAL = {"grid_m", "q_cutoff"}


def _config(config: Mapping | None, base: Mapping) -> dict:
    cfg = copy.deepcopy(dict(base))
    cfg.update(copy.deepcopy(dict(config or {})))
    return cfg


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
                ok = r["bagnold_status"] in ("converged", "closed_form") and r["converged"]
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


def reference_run(config: Mapping | None = None, table=None) -> xr.Dataset:
    """The reference setting of a study configuration evaluated at its hard points (dims regime, phi, eps)."""
    cfg = _config(config, STUDY)
    ref = _reference_knobs(cfg, table)
    _warm_up()
    log.info("accuracy: reference %s", ref)
    m = _measure(ref, cfg)
    return _measurements_dataset(m, cfg, ref)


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


def study(config: Mapping | None = None, knobs: Sequence[str] | None = None, reference: xr.Dataset | None = None,
          table=None) -> xr.Dataset:
    """One-knob-at-a-time accuracy study against the reference setting.

    Parameters
    ----------
    config : mapping, optional
        Keys of :data:`STUDY` to replace (``phi``, ``eps``, ``low_pe``, ``effect``, ``reference`` (a
        preset name or knob mapping), ``repeats``, ``memory``, ``knobs``: ``{knob: [values]}``).
    knobs : sequence of str, optional
        Only these knobs of the configuration (to split the study over jobs; :func:`combine` joins).
    reference : Dataset, optional
        A :func:`reference_run` of the same configuration, to reuse instead of evaluating it again.
    table : mapping, optional
        Preset table for the reference name (default :data:`granflow.presets.PRESETS`).

    Returns
    -------
    xarray.Dataset
        Dims ``(knob, setting, regime, phi, eps)``: ``mu``, ``pressure``, ``pe_max``, their
        ``error_*``, ``wall_time``, ``n_solves``, ``converged``, ``peak_memory`` and the summaries
        ``max_error_*`` and ``total_wall_time`` per (knob, setting); coordinates ``value`` (knob,
        setting; NaN padding), ``is_reference``; the reference results as ``*_ref``.  Each knob's
        settings are its values plus the reference value, sorted.
    """
    cfg = _config(config, STUDY)
    ref_knobs = _reference_knobs(cfg, table)
    if reference is None:
        reference = reference_run(cfg, table)
    names = list(knobs or cfg["knobs"])
    for k in names:
        if k not in cfg["knobs"]:
            raise ValueError(f"knob {k!r} is not in the study configuration (has: {sorted(cfg['knobs'])})")
    ref_m = {k: reference[k].values for k in ("mu", "pressure", "wall_time", "iterations", "blocks", "converged",
                                               "pe_max", "n_solves")}
    ref_m["peak_memory"] = float(reference.peak_memory)
    rows = []
    for knob in names:
        ref_value = _knob_value(ref_knobs, knob)
        values = sorted({float(v) for v in cfg["knobs"][knob]} | {ref_value})
        per = []
        for v in values:
            if math.isclose(v, ref_value, rel_tol=1e-12):
                per.append((v, True, ref_m))
                continue
            setting = knob_setting(ref_knobs, knob, v)
            log.info("accuracy: %s = %g", knob, v)
            start = time.perf_counter()
            low = knob != "pe_max_rtol"
            m = _measure(setting, cfg, bagnold=True, low_pe=low)
            if not low:   # the low-Pe solve does not depend on the root-finder tolerance
                for k in ("mu", "pressure", "wall_time", "iterations", "blocks", "converged"):
                    m[k][1] = ref_m[k][1]
                m["peak_memory"] = ref_m["peak_memory"]
            log.info("accuracy: %s = %g took %.1f s", knob, v, time.perf_counter() - start)
            per.append((v, False, m))
        rows.append((knob, per))
    return _study_dataset(rows, reference, cfg, ref_knobs)


def _study_dataset(rows, reference: xr.Dataset, cfg, ref_knobs) -> xr.Dataset:
    n_set = max(len(per) for _, per in rows)
    nk, nr, npz, ne = len(rows), len(REGIMES), len(cfg["phi"]), len(cfg["eps"])
    full = {k: np.full((nk, n_set, nr, npz, ne), np.nan) for k in ("mu", "pressure", "wall_time", "iterations", "blocks",
                                                                   "error_mu", "error_pressure")}
    conv = np.zeros((nk, n_set, nr, npz, ne), dtype=bool)
    pt = {k: np.full((nk, n_set, npz, ne), np.nan) for k in ("pe_max", "n_solves", "error_pe_max")}
    value = np.full((nk, n_set), np.nan)
    is_ref = np.zeros((nk, n_set), dtype=bool)
    mem = np.full((nk, n_set), np.nan)
    for a, (knob, per) in enumerate(rows):
        for b, (v, ref_flag, m) in enumerate(per):
            value[a, b], is_ref[a, b], mem[a, b] = v, ref_flag, m["peak_memory"]
            err = _errors(m, reference)
            for k in ("mu", "pressure", "wall_time", "iterations", "blocks"):
                full[k][a, b] = m[k]
            full["error_mu"][a, b], full["error_pressure"][a, b] = err["error_mu"], err["error_pressure"]
            conv[a, b] = m["converged"]
            pt["pe_max"][a, b], pt["n_solves"][a, b], pt["error_pe_max"][a, b] = m["pe_max"], m["n_solves"], err["error_pe_max"]
    d5 = ("knob", "setting", "regime", "phi", "eps")
    data = {k: (d5, v, _attrs(k)) for k, v in full.items()}
    data["converged"] = (d5, conv, _attrs("converged"))
    data.update({k: (("knob", "setting", "phi", "eps"), v, _attrs(k)) for k, v in pt.items()})
    data["peak_memory"] = (("knob", "setting"), mem, _attrs("peak_memory"))
    for k in ("mu", "pressure", "wall_time"):
        data[f"{k}_ref"] = (("regime", "phi", "eps"), reference[k].values, _attrs(k, ref=True))
    data["pe_max_ref"] = (("phi", "eps"), reference.pe_max.values, _attrs("pe_max", ref=True))
    ds = xr.Dataset(data, coords={
        "knob": ("knob", [k for k, _ in rows], {"long_name": "varied knob",
                                                "description": "grid_m at fixed cutoff, q_cutoff at fixed dq, rtol with atol scaled"}),
        "setting": ("setting", np.arange(n_set), {"long_name": "setting index", "description": "values sorted; NaN padding"}),
        "value": (("knob", "setting"), value, {"long_name": "knob value", "units": "1",
                                               "description": "value of the varied knob (units of the knob, granflow.presets.KNOBS); NaN padding"}),
        "is_reference": (("knob", "setting"), is_ref, {"long_name": "setting is the reference", "units": "1"}),
        **_coords(cfg)}, attrs={"title": "granflow accuracy study (one knob at a time against the reference)",
                                "reference_settings": repr(dict(ref_knobs)), **_cfg_attrs(cfg)})
    return _with_summaries(ds)


def _with_summaries(ds: xr.Dataset) -> xr.Dataset:
    ds = ds.copy()
    pad = np.isnan(ds.value)
    for obs in ("mu", "pressure", "pe_max"):
        dims = [d for d in ds[f"error_{obs}"].dims if d not in ("knob", "setting")]
        err = ds[f"error_{obs}"].max(dims)
        ds[f"max_error_{obs}"] = err.where(~pad).assign_attrs(_attrs(f"max_error_{obs}"))
    tot = ds.wall_time.sum([d for d in ds.wall_time.dims if d not in ("knob", "setting")])
    ds["total_wall_time"] = tot.where(~pad).assign_attrs(_attrs("total_wall_time"))
    return ds


def combine(parts: Sequence[xr.Dataset]) -> xr.Dataset:
    """Join studies run for disjoint knobs (same configuration and reference) along ``knob``."""
    n_set = max(p.sizes["setting"] for p in parts)
    padded = [p.reindex(setting=np.arange(n_set)) for p in parts]
    for p in padded:
        p["is_reference"] = p.is_reference.fillna(False).astype(bool)
    ref_vars = [v for v in parts[0].data_vars if v.endswith("_ref")]
    out = xr.concat([p.drop_vars(ref_vars) for p in padded], dim="knob", data_vars="all", coords="different",
                    compat="equals", join="outer")
    for v in ref_vars:
        out[v] = parts[0][v]
    out["converged"] = out.converged.fillna(False).astype(bool)
    out.attrs = dict(parts[0].attrs)
    return out


def named_settings(entries: Sequence, table=None) -> dict:
    """``{label: setting}`` for :func:`evaluate_settings` from a config list (``accuracy.presets_compared``).

    An entry is a preset name (its own label), or ``{label: {"preset": name, knob: value, ...}}``: the
    preset with knobs overridden (e.g. a preset without one of its shortcuts, measured in the same run).
    """
    out = {}
    for entry in entries:
        if isinstance(entry, str):
            out[entry] = entry
            continue
        if not (isinstance(entry, Mapping) and len(entry) == 1):
            raise ValueError(f"a compared setting is a preset name or {{label: {{preset: ..., knob: value}}}}, got {entry!r}")
        (label, spec), = entry.items()
        spec = dict(spec)
        out[str(label)] = resolve(spec.pop("preset", None), spec, table=table)
    return out


def evaluate_settings(settings: Mapping[str, Mapping | str], reference: xr.Dataset, config: Mapping | None = None,
                      table=None) -> xr.Dataset:
    """Named complete settings (preset names or knob mappings) measured against a reference.

    ``reference`` is a :func:`reference_run` or a :func:`study` dataset (its ``*_ref`` variables).
    Returns dims ``(name, regime, phi, eps)`` with the study's variables and summaries.
    """
    cfg = _config(config, STUDY)
    if "mu_ref" in reference:
        reference = xr.Dataset({k: reference[f"{k}_ref"] for k in ("mu", "pressure", "pe_max", "wall_time")})
    names, parts = list(settings), []
    for name in names:
        spec = settings[name]
        resolved = resolve(spec, table=table)
        log.info("accuracy: settings %s = %s", name, resolved)
        m = _measure(resolved, cfg)
        ds = _measurements_dataset(m, cfg, resolved)
        for k, v in _errors(m, reference).items():
            ds[k] = (ds.mu.dims if k != "error_pe_max" else ds.pe_max.dims, v, _attrs(k))
        parts.append(ds.drop_attrs() if hasattr(ds, "drop_attrs") else ds)
    out = xr.concat(parts, dim=xr.DataArray(names, dims="name", name="name", attrs={"long_name": "setting name"}))
    for v in out.data_vars:
        out[v].attrs = parts[0][v].attrs
    out.attrs = {"title": "granflow accuracy of named settings against the reference", **_cfg_attrs(cfg),
                 "settings": repr({n: resolve(settings[n], table=table) for n in names})}
    for obs in ("mu", "pressure", "pe_max"):
        e = out[f"error_{obs}"]
        out[f"max_error_{obs}"] = e.max([d for d in e.dims if d != "name"]).assign_attrs(_attrs(f"max_error_{obs}"))
    out["total_wall_time"] = out.wall_time.sum([d for d in out.wall_time.dims if d != "name"]).assign_attrs(
        _attrs("total_wall_time"))
    return out


def pareto_front(error, time_) -> np.ndarray:
    """Boolean mask of the non-dominated points of (error, time), both to be minimised.

    A point is dominated when another is no worse in both and better in one.  NaN points are never
    on the front.
    """
    e = np.asarray(error, dtype=float).ravel()
    t = np.asarray(time_, dtype=float).ravel()
    if e.shape != t.shape:
        raise ValueError("error and time must have the same size")
    ok = np.isfinite(e) & np.isfinite(t)
    front = np.zeros(e.size, dtype=bool)
    for i in np.flatnonzero(ok):
        others = ok.copy()
        others[i] = False
        dominated = np.any(others & (e <= e[i]) & (t <= t[i]) & ((e < e[i]) | (t < t[i])))
        front[i] = not dominated
    return front.reshape(np.shape(error))


def pareto(ds: xr.Dataset, observables: Sequence[str] = tuple(OBSERVABLES)) -> xr.Dataset:
    """Pareto fronts of a study (or :func:`evaluate_settings`) dataset: one flag per observable.

    The (knob, setting) pairs are stacked into ``candidate``; returns ``max_error_<obs>``,
    ``total_wall_time``, ``value`` and ``on_front_<obs>`` (non-dominated in (max error, total wall time)).
    """
    stack = ["knob", "setting"] if "knob" in ds.dims else ["name"]
    keep = [v for v in ds.data_vars if v.startswith("max_error_") or v == "total_wall_time"]
    flat = ds[keep].stack(candidate=stack)
    if "value" in ds.coords:
        flat = flat.assign_coords(value=ds.value.stack(candidate=stack))
        flat = flat.isel(candidate=np.flatnonzero(np.isfinite(flat.value.values)))
    for obs in observables:
        mask = pareto_front(flat[f"max_error_{obs}"].values, flat.total_wall_time.values)
        flat[f"on_front_{obs}"] = ("candidate", mask, {"units": "1", "long_name": f"on the Pareto front of {OBSERVABLES[obs]}",
                                                       "description": "not dominated in (max error, total wall time)"})
    return flat.reset_index("candidate")


def summary_table(ds: xr.Dataset) -> str:
    """Markdown table: knob, value, max errors of mu / P / Pe_max, total wall time, peak memory."""
    lines = ["| knob | value | err mu | err P | err Pe_max | time (s) | peak mem (MB) |", "|---|---|---|---|---|---|---|"]
    if "knob" in ds.dims:
        for knob in ds.knob.values:
            sub = ds.sel(knob=knob)
            for s in sub.setting.values:
                row = sub.sel(setting=s)
                if np.isnan(row.value):   # padding
                    continue
                mark = " (ref)" if bool(row.is_reference) else ""
                value = "none" if np.isinf(row.value) else f"{float(row.value):g}"
                lines.append(_row(str(knob), f"{value}{mark}", row))
    else:
        for name in ds.name.values:
            lines.append(_row(str(name), "", ds.sel(name=name)))
    return "\n".join(lines)


def _row(a, b, row):
    mem = float(row.peak_memory) / 1e6 if "peak_memory" in row else math.nan
    return (f"| {a} | {b} | {float(row.max_error_mu):.2e} | {float(row.max_error_pressure):.2e} | "
            f"{float(row.max_error_pe_max):.2e} | {float(row.total_wall_time):.1f} | {mem:.1f} |")


# --- gas models ---------------------------------------------------------------------------------------------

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


def gas_scan_study(config: Mapping | None = None) -> xr.Dataset:
    """How the phi scan density moves the located minima of mu(phi) of the gas models, against cost.

    ``config`` replaces keys of :data:`GAS_STUDY` (``n_scan`` list, the largest is the reference;
    ``eps``; ``conventions``; ``cases``: list of [model, variant] or None for all; ``phi_range``;
    ``repeats``; ``eps`` is a grid specification as in ``config.yaml``).  Returns dims
    ``(n_scan, convention, case, eps, minimum)``: ``phi_min``, ``error_phi_min`` (for each minimum of
    the reference, the distance to the nearest one found; NaN padding), ``n_minima``,
    ``missed_minima``; ``(n_scan, convention, case, threshold)``: ``eps_threshold`` and its error; and
    per ``n_scan``: ``wall_time``, ``max_error_phi_min``, ``max_error_eps_threshold``, ``total_missed``.
    """
    cfg = _config(config, GAS_STUDY)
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


# --- command line -------------------------------------------------------------------------------------------

def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m granflow.accuracy", description="granflow accuracy study (docs/numerics.md §4)")
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("reference", help="evaluate the reference setting at the hard points")
    p.add_argument("--out", required=True)
    p.add_argument("--cheap", action="store_true", help="use CHEAP_STUDY")
    p = sub.add_parser("study", help="one knob at a time against the reference")
    p.add_argument("--out", required=True)
    p.add_argument("--knobs", default=None, help="comma-separated subset of the configured knobs")
    p.add_argument("--reference", default=None, help="netCDF of a `reference` run to reuse")
    p.add_argument("--cheap", action="store_true")
    p = sub.add_parser("combine", help="join study parts")
    p.add_argument("parts", nargs="+")
    p.add_argument("--out", required=True)
    p = sub.add_parser("settings", help="named presets / settings against a study's reference")
    p.add_argument("--reference", required=True, help="study or reference netCDF")
    p.add_argument("--names", default="standard,precise", help="comma-separated preset names")
    p.add_argument("--extra", default=None, help="JSON {name: {knob: value}} of candidate settings")
    p.add_argument("--out", required=True)
    p = sub.add_parser("gas", help="gas-model minima against n_scan")
    p.add_argument("--out", required=True)
    p = sub.add_parser("table", help="print the markdown table of a study or settings netCDF")
    p.add_argument("path")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    cfg = CHEAP_STUDY if getattr(args, "cheap", False) else STUDY
    if args.cmd == "reference":
        reference_run(cfg).to_netcdf(args.out)
    elif args.cmd == "study":
        ref = xr.load_dataset(args.reference) if args.reference else None
        knobs = args.knobs.split(",") if args.knobs else None
        ds = study(cfg, knobs, ref)
        ds.to_netcdf(args.out)
        print(summary_table(ds))
    elif args.cmd == "combine":
        ds = combine([xr.load_dataset(p) for p in args.parts])
        ds.to_netcdf(args.out)
        print(summary_table(ds))
    elif args.cmd == "settings":
        import json

        settings = {n: n for n in args.names.split(",") if n}
        if args.extra:
            settings.update(json.loads(args.extra))
        ds = evaluate_settings(settings, xr.load_dataset(args.reference), cfg)
        ds.attrs["settings"] = str(ds.attrs["settings"])
        ds.to_netcdf(args.out)
        print(summary_table(ds))
    elif args.cmd == "gas":
        ds = gas_scan_study()
        ds.to_netcdf(args.out)
        print(ds[["wall_time", "max_error_phi_min", "max_error_eps_threshold", "total_missed"]].to_dataframe().to_string())
    elif args.cmd == "table":
        print(summary_table(xr.load_dataset(args.path)))


if __name__ == "__main__":
    main()


def presets_dataset(table: Mapping | None = None) -> xr.Dataset:
    """Every knob of every preset (:data:`PRESETS` and extra ``table``) as a Dataset over ``preset`` (CF attrs)."""
    names = list({**PRESETS, **(table or {})})
    resolved = [resolve(n, table=table) for n in names]
    data = {}
    for knob, (kind, units, long_name, description) in KNOBS.items():
        values = np.array([np.nan if r[knob] is None else r[knob] for r in resolved], dtype=float)
        data[knob] = ("preset", values, {"units": units, "long_name": long_name, "description": description})
    data["q_cutoff"] = ("preset", np.array([q_cutoff(r) for r in resolved]),
                        {"units": "1/sigma", "long_name": "wavenumber cutoff M dq", "description": "grid_m * grid_dq"})
    return xr.Dataset(data, coords={"preset": ("preset", names, {"long_name": "accuracy preset"})},
                      attrs={"title": "granflow accuracy presets", "source": "granflow.presets"})
