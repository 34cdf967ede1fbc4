"""``granflow.bagnold(model, phi, eps)``: the Bagnold state (no fluidisation power) of every model.

* ``gitt``: Pe_max from the power balance solved self-consistently (:mod:`granflow.gitt.bagnold`),
  one (phi, eps) point at a time, spread with dask (:func:`granflow.parallel.map_points`);
* the gas models are evaluated in their own Bagnold state, in closed form, and their
  ``Pe_max = gammadot/omega_c`` follows from their reduced shear rate:
  sheared Enskog ``Pe(1) = (4/5) a*`` (with ``Pe(2) = Gamma_d/tau-bar`` also returned), IMM and BGK
  ``Pe = (4/5) gammadot/nu_0`` (``nu_0 = (4/5) omega_c``), dilute elastic
  ``Pe = sqrt(pi)/(24 phi chi sqrt(T-bar))`` from ``T-bar = T/(sigma gammadot)^2``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .api import evaluate, label_grid
from .hard_spheres import chi_cs
from .domain import check_options, check_point
from .kinetic.status import closed_form_status, meaningful
from .parallel import map_points
from .variables import Variable, coordinate_attrs, reduction_of

__all__ = ["bagnold"]

_META = {
    "pe_max": Variable("Bagnold Peclet number Pe_max", "1", "gammadot/omega_c where the power balance holds with no fluidisation power (eqPow2); NaN where the search failed (see status)", may_be_nan=True),
    "mu": Variable("effective friction at the Bagnold point", "1", "mu = tau/P at Pe_max; NaN where the search failed (see status)", may_be_nan=True),
    "tau": Variable("shear stress at the Bagnold point", "1", "tau-bar at Pe_max (units of the model's tau); NaN where the search failed", may_be_nan=True),
    "pressure": Variable("pressure at the Bagnold point", "1", "P-bar at Pe_max (units of the model's pressure); NaN where the search failed", may_be_nan=True),
    "n_solves": Variable("number of GITT solves", "1", "correlator solves used by the root finder (0: closed form)",
                         dtype="int64"),
    "wall_time": Variable("wall time", "s", "wall-clock seconds for the point"),
    "converged": Variable("Bagnold point found", "1", "root bracketed and converged with converged solves, its outputs "
                          "finite and at the returned Pe_max (or a closed form with status closed_form)", dtype="bool"),
}
_GITT_REDUCED = {
    "tau": Variable("shear stress tau/(nT) at the Bagnold point", "1", "tau-bar at Pe_max (GITT, eqTauGITT); NaN where the search failed",
                    may_be_nan=True),
    "pressure": Variable("pressure P/(nT) at the Bagnold point", "1", "P-bar at Pe_max (GITT, pressure equation); NaN where the search failed",
                         may_be_nan=True),
}
_GITT_EXTRA = {
    "tau_kernel": Variable("kernel shear stress tau^K/(nT) at Pe_max", "1", "eqTauGITT kernel term (docs/physics.md §4.4); NaN where the search failed", may_be_nan=True),
    "tau_enskog": Variable("Enskog shear stress tau^E/(nT) at Pe_max", "1", "(5/4) Pe eta*_E (docs/physics.md item 15); NaN where the search failed", may_be_nan=True),
    "pressure_0": Variable("bare pressure P0/(nT)", "1", "1 + 4 phi chi (docs/physics.md item 16)"),
    "blocks": Variable("time-doubling blocks of the last solve", "1", "at Pe_max", dtype="int64"),
    "points_per_block": Variable("points per time-doubling block N", "1",
                                 "N of the solves (adaptive: granflow.gitt.resolution, docs/numerics.md §4.1; 0: closed form)",
                                 dtype="int64"),
    "grid_m": Variable("wavenumbers M of the solves", "1", "M at the cutoff M dq = 40 (refined from fine_grid_phi on: "
                       "granflow.gitt.resolution; 0: closed form)", dtype="int64"),
    "n_predictor_solves": Variable("cheap predictor solves", "1", "solves at the predictor accuracy (granflow.gitt.bagnold.PREDICTOR) that predicted the start of the search; also in wall_time",
                                   dtype="int64"),
}


def _gas_bagnold(model, phi, d, options):
    ds = evaluate(model, phi, d=d, **options)
    if model == "sheared_enskog":
        pe, extra = ds.pe_max_1, {"pe_max_2": ds.pe_max_2}
    elif model in ("maxwell", "bgk"):
        pe, extra = 0.8 * ds.shear_rate, {}
    elif model == "dilute_elastic":
        phi_da = ds.phi
        pe, extra = np.sqrt(np.pi) / (24.0 * phi_da * chi_cs(phi_da) * np.sqrt(ds.temperature)), {}
    else:
        raise ValueError(f"no Bagnold state for model {model!r}")
    out = xr.Dataset({"pe_max": pe, "mu": ds.mu, "tau": ds.tau, "pressure": ds.pressure, **extra})
    out["n_solves"] = xr.zeros_like(ds.mu, dtype=np.int64)
    out["wall_time"] = xr.zeros_like(ds.mu)
    out["status"] = closed_form_status(out, nt_reduced=model != "dilute_elastic", extra_positive=("pe_max",))
    out["status"] = xr.where(ds["status"] == "undefined", "undefined", out["status"]).astype(str)  # virial2: no Pe_max
    out["converged"] = meaningful(out["status"])
    for name, meta in _META.items():
        out[name].attrs = {**out[name].attrs, **meta.attrs()}
    out["pe_max"].attrs["description"] += {"sheared_enskog": "; Pe(1) = (4/5) a*", "maxwell": "; (4/5) gammadot/nu_0",
                                           "bgk": "; (4/5) gammadot/nu_0",
                                           "dilute_elastic": "; sqrt(pi)/(24 phi chi sqrt(T-bar))"}[model]
    out["status"].attrs = {"long_name": "status", "units": "1", "description": "closed_form: the gas models' own Bagnold "
                           "state, finite with P > 0 and Pe_max > 0; undefined: the variant does not define Pe_max (NaN); "
                           "non_finite, non_positive_pressure, pressure_cancelled: see granflow.kinetic.status "
                           "(converged = False)"}
    for name in ("tau", "pressure"):  # keep the model's reduction (P/(nT) or P/(rho sigma^2 gammadot^2))
        model_name = ds[name].attrs["long_name"]
        out[name].attrs.update(long_name=f"{model_name} at the Bagnold point", description=ds[name].attrs["description"])
        out[name].attrs.pop("reduction", None)
        if reduction_of(model_name):
            out[name].attrs["reduction"] = reduction_of(model_name)
    out.attrs = dict(ds.attrs)
    for name, attrs in coordinate_attrs().items():
        if name in out.coords:
            out[name].attrs.update(attrs)
    return out


def bagnold(model: str, phi, eps=None, *, d=None, effect: str | None = None, pe_max_rtol: float | None = None,
            scheduler: str | None = None, num_workers: int | None = None, extrapolate: bool = False,
            chains: int | None = None, continuation: bool | None = None, max_solves: int | None = None,
            **options) -> xr.Dataset:
    """The Bagnold point of ``model`` on a (phi, eps) grid.

    Parameters
    ----------
    model : str
        ``gitt`` or a gas model.
    phi, eps, d
        As in :func:`granflow.evaluate` (arrays become dimensions).
    effect : {"full", "kernel", "enskog"}, optional
        GITT stress terms (default ``full``; ``enskog`` is closed form and runs no solver).  The gas
        models refuse these GITT options (``pe_max_rtol``, ``scheduler``, ``num_workers``, ``chains``,
        ``continuation``, ``max_solves``).
    pe_max_rtol : float, optional
        Relative tolerance on Pe_max (GITT); default that of ``preset=``
        (:data:`granflow.presets.DEFAULT_PRESET` if none is given).  The solver's own ``rtol`` is an
        accuracy option.
    scheduler, num_workers
        How the GITT chains are spread (:func:`granflow.parallel.map_points`; default synchronous).
    chains : int, optional
        GITT (default 1): the phi grid of every eps is cut into this many contiguous chains (the dask tasks),
        each computed in increasing phi with continuation (:func:`granflow.gitt.bagnold.bagnold_chain`).
        The results depend on ``chains`` (within ``pe_max_rtol``), never on the scheduler.
    continuation : bool, optional
        GITT: start each point from its neighbours' Pe_max (default) or alone from the Enskog point.
    max_solves : int, optional
        GITT (default 30): solves allowed per point (status ``max_solves`` and NaN results beyond).
    extrapolate : bool
        Opt in to ``phi >= 0.64`` (up to ``pi/(3 sqrt 2)``), see :mod:`granflow.domain`.
    **options
        GITT switches and accuracy knobs (``preset=`` names a preset of :mod:`granflow.presets`,
        single knobs override it), or the gas models' ``convention`` / ``variant``.

    Returns
    -------
    xarray.Dataset
        ``pe_max``, ``mu``, ``tau``, ``pressure``, ``status``, ``converged``, ``n_solves``,
        ``wall_time`` (GITT also ``tau_kernel``, ``tau_enskog``, ``pressure_0``, ``blocks``).
    """
    given = {k: v for k, v in (("effect", effect), ("pe_max_rtol", pe_max_rtol), ("scheduler", scheduler),
                                ("num_workers", num_workers), ("chains", chains), ("continuation", continuation),
                                ("max_solves", max_solves)) if v is not None}
    check_options(model, {**options, **given}, "bagnold")
    phi_in, d_in, _ = check_point(model, phi, eps, d, extrapolate=extrapolate, options=options, entry="bagnold")
    if model != "gitt":
        return _gas_bagnold(model, phi_in, d_in, {**options, "extrapolate": extrapolate})
    effect, scheduler = effect or "full", scheduler or "synchronous"
    chains, continuation, max_solves = chains or 1, True if continuation is None else continuation, max_solves or 30
    from .gitt.bagnold import bagnold_chain, phi_chains
    from .gitt.rheology import Accuracy
    from .gitt.switches import Switches

    switches, rest = Switches.from_options(options)
    accuracy, rest = Accuracy.from_options({**rest, **({} if pe_max_rtol is None else {"pe_max_rtol": pe_max_rtol})})
    pe_max_rtol = accuracy.pe_max_rtol
    rest.pop("convention", None)
    if rest:
        raise TypeError(f"unknown GITT options: {sorted(rest)}")
    phis, ds_ = np.atleast_1d(phi_in), np.atleast_1d(d_in)
    tasks = [(a, float(dd), [(b, float(p)) for b, p in part])
             for a, dd in enumerate(ds_) for part in phi_chains(list(enumerate(phis)), chains)]

    def run(task):
        a, dd, part = task
        res = bagnold_chain([p for _, p in part], 1.0 - dd, effect, switches, accuracy, pe_max_rtol,
                            max_solves, continuation=continuation, d=dd)
        return [((a, b), r) for (b, _), r in zip(part, res)]

    chunks = map_points(run, tasks, scheduler, num_workers, label=f"bagnold gitt {effect} ({len(tasks)} chains)")
    pairs = [pair for chunk in chunks for pair in chunk]
    items = [idx for idx, _ in pairs]
    results = [res for _, res in pairs]
    shape = (ds_.size, phis.size)
    data = {}
    for name, meta in {**_META, **_GITT_REDUCED, **_GITT_EXTRA}.items():
        arr = np.zeros(shape, dtype=meta.dtype)
        for it, res in zip(items, results):
            arr[it] = res[name]
        data[name] = (("eps", "phi"), arr, meta.attrs())
    for name, desc in (("status", "the point's: outcome of the Bagnold search: converged, closed_form, not_bracketed, "
                             "max_solves, solver_failed, non_finite or non_positive_pressure (a root whose outputs mean nothing)"),
                       ("solver_status", "of the correlator solve the outputs come from (the one at Pe_max, or the last "
                                         "one tried): closed_form, converged, decayed, max_iterations, non_finite, not_decayed")):
        arr = np.empty(shape, dtype=object)
        for it, res in zip(items, results):
            arr[it] = res[name]
        data[name] = (("eps", "phi"), arr.astype(str), {"long_name": name.replace("_", " "), "units": "1", "description": desc})
    out = xr.Dataset(data, attrs={"model": "gitt", "effect": effect, **switches.as_attrs(), **accuracy.as_attrs()})
    out = label_grid(out, phi_in, d_in)
    return out

