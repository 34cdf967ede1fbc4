"""The status of a closed-form gas-model point: whether its numbers mean something.

A closed form always returns numbers; they describe a state only where they are finite and the pressure
is positive.  :func:`closed_form_status` marks every point of a gas-model Dataset (as the GITT points
carry the status of their solve):

* ``closed_form``: mu, tau, the pressure (and the temperature where there is one) finite, P > 0;
* ``undefined``: mu finite but the variant defines no temperature, hence no tau or P (``virial2``);
* ``non_finite``: mu not finite, or a stress or the temperature infinite (float64 overflow, e.g. the dilute
  elastic model at phi = 1e-60, d = 1e-300: P = inf);
* ``non_positive_pressure``: ``P <= 0``, where ``mu ~ 1/sqrt(P)`` is undefined;
* ``pressure_cancelled``: ``0 < P < PRESSURE_CANCELLED * P0`` (the models reduced by nT, P0 = 1 + 4 phi chi):
  the truncated corrections of a pressure closure (the IMM/BGK ``eps_expanded``, O((1 - eps)^2)) cancel more
  than 90 % of the bare pressure, so the truncation is not converged there; mu ~ 1/sqrt(P) grows without
  bound towards the P = 0 boundary (mu = 4.4 at phi = 0.12, eps = 0.1149, P/P0 = 0.009).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

__all__ = ["STATUSES", "PRESSURE_CANCELLED", "closed_form_status", "meaningful"]

#: the largest P/P0 at which a closure pressure still counts as cancelled by its corrections.
PRESSURE_CANCELLED = 0.1

STATUSES = ("closed_form", "undefined", "non_finite", "non_positive_pressure", "pressure_cancelled")

_ATTRS = {"long_name": "status of the closed-form point", "units": "1",
          "description": "closed_form: finite, P > 0; undefined: the variant defines mu only (no temperature); "
                         "non_finite: mu not finite or a stress/temperature infinite; non_positive_pressure: P <= 0; "
                         f"pressure_cancelled: 0 < P < {PRESSURE_CANCELLED:g} P0, the closure's corrections cancel the "
                         "bare pressure (granflow.kinetic.status)"}


def closed_form_status(ds: xr.Dataset, nt_reduced: bool = True, extra_positive: tuple[str, ...] = ()) -> xr.DataArray:
    """Per-point status of a gas-model Dataset (``mu``, ``tau``, ``pressure``, optional ``temperature``).

    Parameters
    ----------
    ds : xarray.Dataset
        A gas-model evaluation (or its Bagnold state).
    nt_reduced : bool
        The pressure is ``P/(nT)`` (sheared Enskog, IMM, BGK): compare it with ``P0 = 1 + 4 phi chi_CS``.
    extra_positive : tuple of str
        Variables that must also be finite and > 0 (``pe_max`` of a Bagnold state).
    """
    from ..hard_spheres import chi_cs

    mu = ds["mu"]
    others = [ds[k] for k in ("tau", "pressure", "temperature") if k in ds]
    infinite = xr.zeros_like(mu, dtype=bool)
    undefined = xr.zeros_like(mu, dtype=bool)
    for var in others:
        infinite = infinite | np.isinf(var)
        undefined = undefined | np.isnan(var)
    non_finite = ~np.isfinite(mu) | infinite
    for name in extra_positive:
        non_finite = non_finite | ~(np.isfinite(ds[name]) & (ds[name] > 0))
    p = ds["pressure"] if "pressure" in ds else xr.full_like(mu, np.nan)
    status = xr.full_like(mu, "closed_form", dtype=object)
    if nt_reduced:
        p0 = 1.0 + 4.0 * ds["phi"] * chi_cs(ds["phi"])
        status = xr.where(np.isfinite(p) & (p > 0) & (p < PRESSURE_CANCELLED * p0), "pressure_cancelled", status)
    status = xr.where(np.isfinite(p) & (p <= 0), "non_positive_pressure", status)
    status = xr.where(undefined & ~non_finite & ~(p <= 0), "undefined", status)
    status = xr.where(non_finite, "non_finite", status)
    out = status.astype(str).transpose(*mu.dims)
    out.attrs = dict(_ATTRS)
    return out


def meaningful(status: xr.DataArray) -> xr.DataArray:
    """True where a closed-form point describes a state (status ``closed_form``)."""
    return status == "closed_form"
