"""Friction curves below the Bagnold point: mu(Pe) for ``Pe = x Pe_max``, ``x`` log-spaced up to 1.

Paper figMas99/figMas85 (docs/physics.md §4.6 "Below Bagnold"): for Pe < Pe_max the power balance is
closed by a fluidisation power ``P_D-bar = kappa Gamma_d - tau-bar(Pe) Pe >= 0`` that does not enter
the correlator equations, so mu(Pe) comes straight from fixed-Pe solves.  One job computes one phi
slab: the Bagnold point first, then the ratio grid ``x = Pe/Pe_max``.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import xarray as xr

from ..inelasticity import one_minus_eps2
from ..parallel import map_points
from ..variables import Variable, coordinate_attrs
from .bagnold import bagnold_chain, bagnold_point, phi_chains
from .rheology import Accuracy, point
from .switches import Switches

__all__ = ["flow_curve", "flow_curve_chain", "flow_curves"]


def flow_curve(phi: float, eps: float, ratios, effect: str = "full", switches: Switches | None = None,
               accuracy: Accuracy | None = None, pe_rtol: float | None = None, bagnold: dict | None = None) -> dict:
    """mu, tau, P and the fluidisation power at ``Pe = ratio * Pe_max(phi, eps)``.

    ``bagnold`` is the Bagnold point of (phi, eps) if already found (:func:`flow_curve_chain`);
    otherwise it is searched here.  Returns a dict of 1-d arrays over ``ratios`` (``pe``, ``mu``,
    ``tau``, ``pressure``, ``power_fluidisation``, ``converged``, ``wall_time``) and the Bagnold
    scalars ``pe_max``, ``mu_max``, ``bagnold_converged``, ``n_solves``.
    """
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    bag = bagnold if bagnold is not None else bagnold_point(phi, eps, effect, switches, accuracy, pe_rtol)
    ratios = np.asarray(ratios, dtype=float)
    keys = ("mu", "tau", "pressure", "converged", "wall_time")
    rows = {k: np.full(ratios.size, np.nan) for k in keys}
    kappa_gamma = switches.kappa * one_minus_eps2(1.0 - eps) / 3.0
    if np.isfinite(bag["pe_max"]):
        for i, x in enumerate(ratios):
            r = bag if x == 1.0 else point(phi, eps, x * bag["pe_max"], effect, switches, accuracy)
            for k in keys:
                rows[k][i] = r[k]
    pe = ratios * bag["pe_max"]
    return {**rows, "pe": pe, "power_fluidisation": kappa_gamma - rows["tau"] * pe,
            "pe_max": bag["pe_max"], "mu_max": bag["mu"], "n_solves": bag["n_solves"],
            "bagnold_converged": bool(bag["converged"])}


def flow_curve_chain(phis, eps: float, ratios, effect: str = "full", switches: Switches | None = None,
                     accuracy: Accuracy | None = None, pe_rtol: float | None = None) -> list[dict]:
    """:func:`flow_curve` for a phi chain: the Bagnold points continued along phi (:func:`bagnold_chain`)."""
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    bags = bagnold_chain(phis, eps, effect, switches, accuracy, pe_rtol)
    return [flow_curve(p, eps, ratios, effect, switches, accuracy, pe_rtol, bagnold=b) for p, b in zip(phis, bags)]


_META = {
    "pe": Variable("Peclet number", "1", "Pe = x Pe_max(phi), gammadot/omega_c"),
    "mu": Variable("effective friction tau/P", "1", "GITT mu at fixed Pe below the Bagnold point (figMas99/85)"),
    "tau": Variable("shear stress tau/(nT)", "1", "tau-bar of the selected effect"),
    "pressure": Variable("pressure P/(nT)", "1", "P-bar (docs/physics.md §4.5)"),
    "power_fluidisation": Variable("fluidisation power P_D/(n T omega_c)", "1",
                                   "kappa Gamma_d - tau-bar Pe >= 0 below the Bagnold point (eqPow, docs/physics.md §4.6)"),
    "converged": Variable("point converged", "1", "fixed-Pe solve converged (1) or not (0)", dtype="bool"),
    "wall_time": Variable("wall time", "s", "seconds per fixed-Pe point"),
    "pe_max": Variable("Bagnold Peclet number", "1", "root of tau-bar Pe = kappa Gamma_d (eqPow2); NaN where the search failed", may_be_nan=True),
    "mu_max": Variable("effective friction at Pe_max", "1", "mu(Pe_max); NaN where the search failed", may_be_nan=True),
    "bagnold_converged": Variable("Bagnold point found", "1", "root bracketed and converged", dtype="bool"),
    "n_solves": Variable("GITT solves of the Bagnold search", "1", "correlator solves at the run's accuracy used to find Pe_max",
                         dtype="int64"),
}


def flow_curves(phi, eps: float, ratios, effect: str = "full", switches: Switches | None = None,
                accuracy: Accuracy | None = None, pe_rtol: float | None = None, scheduler: str = "synchronous",
                num_workers: int | None = None, chains: int = 1) -> xr.Dataset:
    """:func:`flow_curve` for every phi: Dataset dims ``(phi, ratio)``.

    The phi grid is cut into ``chains`` contiguous chains (the dask tasks), each continued along phi
    (:func:`flow_curve_chain`); the results depend on ``chains`` (within ``pe_rtol``), not on the scheduler.
    ``pe_rtol`` defaults to the accuracy's ``pe_max_rtol``.
    """
    phi = np.atleast_1d(np.asarray(phi, dtype=float))
    ratios = np.asarray(ratios, dtype=float)
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    pe_rtol = accuracy.pe_max_rtol if pe_rtol is None else pe_rtol
    parts = [[p for _, p in part] for part in phi_chains(list(enumerate(phi)), chains)]
    chunks = map_points(lambda part: flow_curve_chain(part, eps, ratios, effect, switches, accuracy, pe_rtol),
                        parts, scheduler, num_workers, label=f"flow curves eps={eps} ({len(parts)} chains)")
    by_phi = {p: r for part, chunk in zip(parts, chunks) for p, r in zip(part, chunk)}
    results = [by_phi[float(p)] for p in phi]
    data = {}
    for name, meta in _META.items():
        stacked = np.array([r[name] for r in results], dtype=float)
        dims = ("phi", "ratio") if stacked.ndim == 2 else ("phi",)
        data[name] = (dims, stacked.astype(meta.dtype), meta.attrs())
    data["status"] = (("phi", "ratio"), np.where(data["converged"][1], "converged", "failed"),
                      {"units": "1", "long_name": "point status", "description": "converged: the solve at this Pe "
                       "(and the Bagnold search of its phi) converged; failed otherwise (see the log)"})
    coords = coordinate_attrs()
    return xr.Dataset(data, coords={
        "phi": ("phi", phi, coords["phi"]),
        "ratio": ("ratio", ratios, coords["ratio"]),
        "eps": ((), float(eps), coords["eps"])},
        attrs={"model": "gitt", "effect": effect, **switches.as_attrs(), **replace(accuracy, pe_max_rtol=pe_rtol).as_attrs()})
