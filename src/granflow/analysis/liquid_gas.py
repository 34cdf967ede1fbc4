"""The granular liquid-gas transition: the maximum of the GITT Bagnold friction mu(phi).

In the paper (section III, figMu85/figMu99) the gas and the liquid branches of the Bagnold friction
``mu(phi) = tau/P`` at ``Pe_max`` meet at a maximum of ``mu``; its packing fraction is the liquid-gas
transition ``phi_LG(eps)``.  This module locates it on solved Bagnold grids, as
:mod:`granflow.transitions` locates the minima of mu(phi) of the gas models (dilute -> dense gas):

* only converged points are used (the search itself is :func:`granflow.extrema.locate_maximum`);
* every interior discrete local maximum (a point larger than both neighbours) is refined by the
  parabola through it and its two neighbours (vertex clipped to that interval); the transition is the
  highest refined maximum;
* without an interior local maximum the curve is monotonic on the computed range: the largest
  value sits at an end of the grid, stored with ``status`` ``rising`` (largest at the largest phi:
  the maximum, if any, lies beyond the range) or ``falling`` (largest at the smallest phi).

:func:`liquid_gas_transition` builds ``results/analysis/transitions_liquid_gas.nc`` from every GITT
Bagnold dataset of the full equations (one row per dataset, coordinate ``dataset`` = its stem); the
figures select rows by stem, the claims table by :func:`transition_of` (same eps and GITT settings).
"""

from __future__ import annotations

import json
from typing import Mapping

import numpy as np
import xarray as xr

from ..extrema import FALLING, INTERIOR, NO_DATA, RISING, locate_maximum  # noqa: F401 (re-exported)
from ..variables import Variable

__all__ = ["locate_maximum", "liquid_gas_transition", "transition_of", "INTERIOR", "RISING", "FALLING", "NO_DATA"]


_META = {
    "phi_max": Variable("packing fraction of the liquid-gas transition", "1",
                        "phi of the highest interior maximum of the Bagnold mu(phi) (parabola through the discrete "
                        "maximum and its neighbours); without one, the grid end where mu is largest (see status)",
                        may_be_nan=True),
    "mu_max": Variable("effective friction at the liquid-gas transition", "1",
                       "Bagnold mu = tau/P at phi_max (parabola vertex; the grid value at an end)", may_be_nan=True),
    "phi_max_grid": Variable("grid packing fraction of the largest mu", "1",
                             "the discrete grid point of the maximum before refinement", may_be_nan=True),
    "status": Variable("kind of maximum", "1", "1: interior maximum, 2: mu largest at the largest phi (rising), "
                       "3: mu largest at the smallest phi (falling), 0: no converged point"),
    "global_maximum": Variable("whether the transition is the largest mu of the range", "1",
                               "1 if mu_max is at least every converged mu(phi) of the dataset (0: a higher value "
                               "elsewhere, e.g. mu rising again at the end of the range)"),
    "n_local_maxima": Variable("number of interior local maxima of mu(phi)", "1",
                               "discrete local maxima among the converged points (more than one: a noisy curve)"),
    "n_points": Variable("converged Bagnold points used", "1", "points with converged == true"),
    "phi_lo": Variable("smallest converged packing fraction", "1", "lower end of the searched range", may_be_nan=True),
    "phi_hi": Variable("largest converged packing fraction", "1", "upper end of the searched range", may_be_nan=True),
}


def liquid_gas_transition(bagnold: Mapping[str, xr.Dataset]) -> xr.Dataset:
    """The liquid-gas transition of every GITT Bagnold dataset (full equations).

    Parameters
    ----------
    bagnold : mapping
        Dataset stem (``bagnold/full_eps0.85[_<tag>]``) -> assembled Bagnold dataset (dims
        ``(eps, phi)`` with one eps, variables ``mu`` and ``converged``; attributes ``gitt_switches``,
        ``gitt_accuracy``).

    Returns
    -------
    xarray.Dataset
        Dim ``dataset`` (the stems, sorted); coordinates ``eps``, ``d`` (= 1 - eps), ``gitt_switches``,
        ``gitt_accuracy`` along it; the variables of :func:`locate_maximum`.
    """
    stems = sorted(bagnold)
    rows, eps = [], []
    for stem in stems:
        ds = bagnold[stem]
        if ds.sizes.get("eps", 1) != 1:
            raise ValueError(f"{stem}: a Bagnold dataset holds one eps, found {ds.sizes['eps']}")
        mu = ds["mu"].squeeze("eps", drop=False) if "eps" in ds["mu"].dims else ds["mu"]
        conv = ds["converged"].squeeze("eps") if "eps" in ds["converged"].dims else ds["converged"]
        rows.append(locate_maximum(mu["phi"].values, mu.values, conv.values.astype(bool)))
        eps.append(float(np.atleast_1d(ds["eps"].values)[0]))
    data = {}
    for name, meta in _META.items():
        dtype = np.int32 if name in ("status", "n_local_maxima", "n_points", "global_maximum") else float
        data[name] = ("dataset", np.array([r[name] for r in rows], dtype=dtype), meta.attrs())
    data["status"][2].update(flag_values=[NO_DATA, INTERIOR, RISING, FALLING],
                             flag_meanings="no_data interior rising falling")
    eps = np.array(eps)
    coords = {
        "dataset": ("dataset", stems, {"long_name": "GITT Bagnold dataset (results/gitt/<dataset>.nc)"}),
        "eps": ("dataset", eps, {"long_name": "restitution coefficient", "units": "1"}),
        "d": ("dataset", 1.0 - eps, {"long_name": "inelasticity d = 1 - eps", "units": "1"}),
        "gitt_switches": ("dataset", [_attr(bagnold[s], "gitt_switches") for s in stems],
                          {"long_name": "GITT switches of the dataset (JSON)"}),
        "gitt_accuracy": ("dataset", [_attr(bagnold[s], "gitt_accuracy") for s in stems],
                          {"long_name": "GITT accuracy settings of the dataset (JSON)"}),
    }
    return xr.Dataset(data, coords=coords, attrs={
        "title": "granflow liquid-gas transition: maxima of the GITT Bagnold mu(phi)",
        "method": "highest interior discrete local maximum of the converged points, refined by the parabola "
                  "through it and its neighbours; grid end (status rising/falling) without one"})


def _attr(ds: xr.Dataset, name: str) -> str:
    value = ds.attrs.get(name, "")
    return value if isinstance(value, str) else json.dumps(value, sort_keys=True)


def transition_of(table: xr.Dataset, bagnold: xr.Dataset) -> xr.Dataset:
    """The row of the liquid-gas ``table`` computed from the Bagnold dataset ``bagnold``: same eps and
    the same ``gitt_switches`` and ``gitt_accuracy`` attributes.  KeyError if there is none."""
    eps = float(np.atleast_1d(bagnold["eps"].values)[0])
    match = ((np.abs(table["eps"].values - eps) < 1e-12)
             & (table["gitt_switches"].values == _attr(bagnold, "gitt_switches"))
             & (table["gitt_accuracy"].values == _attr(bagnold, "gitt_accuracy")))
    if not match.any():
        raise KeyError(f"no liquid-gas transition row for eps = {eps:g} with switches {_attr(bagnold, 'gitt_switches')}")
    return table.isel(dataset=int(np.flatnonzero(match)[0]))
