"""The accuracy study proper: the reference run, one knob at a time against it, named settings against it,
and the table of the presets (the package docstring)."""

from __future__ import annotations

import logging
import math
import time
from typing import Mapping, Sequence

import numpy as np
import xarray as xr

from ..presets import KNOBS, PRESETS, q_cutoff, resolve
from .measurement import (REGIMES, STUDY_KEYS, _attrs, _cfg_attrs, _config, _coords, _errors, _knob_value, _measure,
                          _measurements_dataset, _reference_knobs, _warm_up, knob_setting)

__all__ = ["reference_run", "study", "combine", "named_settings", "evaluate_settings", "presets_dataset"]

log = logging.getLogger("granflow.accuracy")


def reference_run(config: Mapping, table=None) -> xr.Dataset:
    """The reference setting of a study configuration evaluated at its hard points (dims regime, phi, eps)."""
    cfg = _config(config, STUDY_KEYS)
    ref = _reference_knobs(cfg, table)
    _warm_up()
    log.info("accuracy: reference %s", ref)
    m = _measure(ref, cfg)
    return _measurements_dataset(m, cfg, ref)


def study(config: Mapping, knobs: Sequence[str] | None = None, reference: xr.Dataset | None = None,
          table=None) -> xr.Dataset:
    """One-knob-at-a-time accuracy study against the reference setting.

    Parameters
    ----------
    config : mapping
        The study settings (``accuracy:`` of ``config.yaml``: ``phi``, ``eps``, ``low_pe``, ``effect``, ``reference`` (a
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
    cfg = _config(config, STUDY_KEYS)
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


def evaluate_settings(settings: Mapping[str, Mapping | str], reference: xr.Dataset, config: Mapping,
                      table=None) -> xr.Dataset:
    """Named complete settings (preset names or knob mappings) measured against a reference.

    ``reference`` is a :func:`reference_run` or a :func:`study` dataset (its ``*_ref`` variables).
    Returns dims ``(name, regime, phi, eps)`` with the study's variables and summaries.
    """
    cfg = _config(config, STUDY_KEYS)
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
