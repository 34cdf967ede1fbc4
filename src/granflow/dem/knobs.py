"""What the simulation's accuracy costs: mu and Pe_max against each protocol knob, with wall time.

For a gas, a dense-gas and a liquid state (config ``dem.knobs``) each knob is varied alone around the
production protocol (docs/dem.md §10):

* ``kn`` (stiffness; the soft-sphere bias is of order the overlap ``(T/kn)^(1/2)``),
* ``steps_per_contact`` (time step; the realised restitution converges at first order in ``dt``),
* ``box`` (finite size; from the size study),
* ``sampled_strain`` (statistics; the production run analysed on the first quarter and half of its
  steady sample, no new simulation).

The reference of each knob is its most converged setting (largest kn, smallest dt, largest box, whole
sample); the error of a setting is ``|q - q_ref| / q_ref`` with its combined standard error, so a
difference below the statistics shows as an error no larger than its error bar.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import fields, replace

import numpy as np
import xarray as xr

from .protocol import ShearProtocol, ShearRun
from .steady_state import summarise

__all__ = ["knob_study", "truncated_sample", "SAMPLE_FRACTIONS"]

#: fractions of the steady sample the sampled-strain knob analyses.
SAMPLE_FRACTIONS = (0.25, 0.5, 1.0)


def _scalar(ds: xr.Dataset, name: str) -> float:
    return float(np.asarray(ds[name].values).squeeze())


def _protocol(state: xr.Dataset) -> ShearProtocol:
    return ShearProtocol(**{f.name: state.attrs[f"protocol_{f.name}"] for f in fields(ShearProtocol)
                            if f"protocol_{f.name}" in state.attrs})


def truncated_sample(state: xr.Dataset, fraction: float) -> dict:
    """The analysis of a state file on the first ``fraction`` of its run after the transient.

    Returns the :func:`~granflow.dem.steady_state.summarise` dictionary, with ``wall_time`` scaled by the
    fraction of chunks kept (the cost of running only that long).
    """
    protocol = _protocol(state)
    run = ShearRun.from_dataset(state, prefix="series_")
    transient = int(np.searchsorted(run.strain, protocol.transient_strain))
    keep = transient + int(round(fraction * (run.strain.size - transient)))
    series = {name: getattr(run, name)[:keep] for name in ShearRun._SERIES}
    short = replace(run, strain=run.strain[:keep], wall_time=run.wall_time * keep / run.strain.size, **series)
    return summarise(short, protocol)


def knob_study(nominal: Sequence[xr.Dataset], variants: Mapping[str, Sequence[xr.Dataset]],
               size: xr.Dataset | None = None) -> xr.Dataset:
    """The knob study dataset (dims ``setting``, ``phi``).

    Parameters
    ----------
    nominal : sequence of Dataset
        The production state files of the knob phi (one per phi, with their raw series).
    variants : mapping
        Variant name (e.g. ``kn2``, ``spc100``) -> its state files, in the order of ``nominal``.
    size : Dataset, optional
        The size study (:func:`granflow.dem.size.size_study`) of the same eps, for the ``box`` knob.
    """
    phi = np.array([_scalar(ds, "phi") for ds in nominal])
    rows: list[tuple[str, float, list[dict]]] = []         # (knob, value, per-phi {mu, mu_err, pe, pe_err, wall})

    def entry(ds):
        return {k: _scalar(ds, k) for k in ("mu", "mu_err", "pe", "pe_err", "wall_time")}

    base = [entry(ds) for ds in nominal]
    proto = _protocol(nominal[0])
    rows.append(("kn", proto.kn, base))
    rows.append(("steps_per_contact", float(proto.steps_per_contact), base))
    for name, states in variants.items():
        p = _protocol(states[0])
        knob, value = ("kn", p.kn) if p.kn != proto.kn else ("steps_per_contact", float(p.steps_per_contact))
        rows.append((knob, value, [entry(ds) for ds in states]))
    for fraction in SAMPLE_FRACTIONS:
        summaries = [truncated_sample(ds, fraction) for ds in nominal]
        rows.append(("sampled_strain", float(np.mean([s["sampled_strain"] for s in summaries])),
                     [{k: float(s[k]) for k in ("mu", "mu_err", "pe", "pe_err", "wall_time")} for s in summaries]))
    if size is not None:
        for box in size["box"].values:
            one = size.sel(box=box).reindex(phi=phi, method="nearest", tolerance=1e-9)
            rows.append(("box", float(box), [{"mu": float(one["mu"].values[k]), "mu_err": float(one["mu_err"].values[k]),
                                              "pe": float(one["pe"].values[k]), "pe_err": float(one["pe_err"].values[k]),
                                              "wall_time": np.nan} for k in range(phi.size)]))
    # the converged setting of each knob is its largest value: kn, steps per contact (smallest dt), box, sample
    knobs = np.array([r[0] for r in rows])
    values = np.array([r[1] for r in rows])
    table = {k: np.array([[e[k] for e in r[2]] for r in rows]) for k in ("mu", "mu_err", "pe", "pe_err", "wall_time")}
    data = {}
    for q in ("mu", "pe"):
        err = np.full_like(table[q], np.nan)
        err_sd = np.full_like(table[q], np.nan)
        for knob in set(knobs):
            idx = np.flatnonzero(knobs == knob)
            ref = idx[np.argmax(values[idx])]
            err[idx] = np.abs(table[q][idx] / table[q][ref] - 1.0)
            err_sd[idx] = np.hypot(table[f"{q}_err"][idx], table[f"{q}_err"][ref]) / np.abs(table[q][ref])
            err_sd[ref] = table[f"{q}_err"][ref] / np.abs(table[q][ref])
        data[f"{q}_error"] = (("setting", "phi"), err, {"long_name": f"relative deviation of {q} from the knob's "
                                                        "converged setting", "units": "1"})
        data[f"{q}_error_err"] = (("setting", "phi"), err_sd, {"long_name": f"combined standard error of {q}_error",
                                                               "units": "1"})
    names = {"mu": "effective friction mu", "mu_err": "standard error of mu", "pe": "simulated Pe_max",
             "pe_err": "standard error of Pe_max", "wall_time": "wall time of the run"}
    for k, v in table.items():
        data[k] = (("setting", "phi"), v, {"long_name": names[k], "units": "s" if k == "wall_time" else "1"})
    coords = {"setting": ("setting", np.arange(len(rows)), {"long_name": "knob setting index", "units": "1"}),
              "knob": ("setting", knobs.astype(str), {"long_name": "protocol knob varied"}),
              "value": ("setting", values, {"long_name": "value of the knob", "units": "1"}),
              "phi": ("phi", phi, {"long_name": "packing fraction", "units": "1"})}
    return xr.Dataset(data, coords=coords, attrs={"title": "granflow DEM accuracy against protocol knobs",
                                                  "eps": _scalar(nominal[0], "eps"),
                                                  "reference": "the knob's most converged setting (docs/dem.md)"})
