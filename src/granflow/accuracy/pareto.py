"""Pareto fronts of the accuracy study (error against wall time) and its markdown summary table."""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import xarray as xr

from .measurement import OBSERVABLES

__all__ = ["pareto_front", "pareto", "summary_table"]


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
