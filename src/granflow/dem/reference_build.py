"""Building the versioned DEM reference from the production datasets and the size study (rule ``dem_reference``).

Per (eps, phi) the production-box states with their errors and flags; ``valid = steady & homogeneous &
size_converged``; at the size study's eps the 1/N extrapolations replace the production-box values
(docs/dem.md §9, §11). The file is opened with :func:`granflow.dem.reference.load`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

__all__ = ["build", "REFERENCE_VARIABLES"]

#: state variables copied from the production datasets (each with its ``_err``).
REFERENCE_VARIABLES = ("mu", "pe", "pressure", "temperature", "tau", "tau_kinetic", "tau_contact",
                       "pressure_kinetic", "pressure_contact", "power_balance", "power_balance_dashpot")
_FLAGS = ("homogeneous", "steady", "n_particles", "relaxation_strain", "sampled_strain", "wall_time")


def _size_converged(size: xr.Dataset, phi: np.ndarray) -> np.ndarray:
    """The size study's verdict at each phi run in at least two boxes; a phi between two such ones (a finer
    point around an extremum, or a phi the larger boxes skipped) is converged when both neighbours are."""
    keep = size["size_studied"].values.astype(bool) if "size_studied" in size else np.ones(size.sizes["phi"], bool)
    studied = size["phi"].values[keep]
    verdict = size["size_converged"].values.astype(bool)[keep]
    out = np.zeros(phi.size, dtype=bool)
    for k, p in enumerate(phi):
        match = np.flatnonzero(np.abs(studied - p) < 1e-9)
        if match.size:
            out[k] = verdict[match[0]]
        elif studied.min() < p < studied.max():
            hi = int(np.searchsorted(studied, p))
            out[k] = bool(verdict[hi - 1] and verdict[hi])
    return out


def _extrapolated_at_size_eps(out: xr.Dataset, size: xr.Dataset) -> xr.Dataset:
    """At the size study's eps, mu, Pe_max, P and T are the 1/N extrapolations (with their errors) wherever
    at least two boxes were run; the production-box values stay as ``<name>_production``."""
    eps = float(size["eps"])
    k = int(np.argmin(np.abs(out["eps"].values - eps)))
    if abs(float(out["eps"].values[k]) - eps) > 1e-9:
        return out
    studied = size["size_studied"].values.astype(bool)
    for name in ("mu", "pe", "pressure", "temperature"):
        for suffix in ("", "_err"):
            var = f"{name}{suffix}"
            out[f"{var}_production"] = out[var].copy()
            out[f"{var}_production"].attrs = {**out[var].attrs, "long_name": f"{out[var].attrs.get('long_name', var)}, "
                                              "production box (before the extrapolation)"}
            values = out[var].values.copy()
            for j, p in enumerate(size["phi"].values):
                i = np.flatnonzero(np.abs(out["phi"].values - p) < 1e-9)
                if i.size and studied[j]:
                    values[k, i[0]] = float(size[f"{name}_inf{suffix}"].values[j])
            out[var] = (out[var].dims, values, {**out[var].attrs, "description": out[var].attrs.get("description", "")
                                                + f"; at eps = {eps:g} the 1/N extrapolation of the size study where it ran"})
    return out


def build(production: Sequence[xr.Dataset], size: xr.Dataset | None) -> xr.Dataset:
    """The reference from the assembled production datasets (one per eps) and the size study.

    ``valid = steady & homogeneous & size_converged``, where ``size_converged`` comes from the size
    study at its eps (it is measured there only; the attribute ``size_study_eps`` says so) and is
    taken for every eps at the same phi.
    """
    parts = []
    for ds in production:
        keep = [v for name in REFERENCE_VARIABLES for v in (name, f"{name}_err")] + list(_FLAGS)
        parts.append(ds[[k for k in keep if k in ds]])
    out = xr.concat(parts, dim="eps", join="outer", combine_attrs="drop_conflicts").sortby("eps")
    if size is not None:
        out["size_converged"] = ("phi", _size_converged(size, out.phi.values))
        out = _extrapolated_at_size_eps(out, size)
        for name in ("mu", "pe"):
            for suffix in ("", "_err"):
                by_box = size[f"{name}{suffix}"].rename(phi="phi_size")
                out[f"{name}{suffix}_by_box"] = by_box
            out[f"{name}_inf"] = size[f"{name}_inf"].rename(phi="phi_size")
            out[f"{name}_inf_err"] = size[f"{name}_inf_err"].rename(phi="phi_size")
        out["homogeneous_by_box"] = size["homogeneous"].fillna(False).astype(bool).rename(phi="phi_size")
        out["n_particles_by_box"] = size["n_particles"].fillna(0).astype(np.int64).rename(phi="phi_size")
        out["phi_size"].attrs = {"long_name": "packing fraction of the size study", "units": "1"}
        out.attrs["size_study_eps"] = float(size["eps"])
    else:
        out["size_converged"] = xr.zeros_like(out["mu"], dtype=bool)
    out["size_converged"].attrs = {"long_name": "production box within 2 errors of the 1/N extrapolation",
                                   "units": "1", "description": "measured in the size study (attribute size_study_eps)"}
    valid = out["steady"].fillna(False).astype(bool) & out["homogeneous"].fillna(False).astype(bool) \
        & out["size_converged"].broadcast_like(out["steady"])
    out["valid"] = valid.transpose(*out["steady"].dims)
    out["valid"].attrs = {"long_name": "state used in the verdicts", "units": "1",
                          "description": "steady, homogeneous and size-converged (docs/dem.md)"}
    out["n_particles"] = out["n_particles"].fillna(0).astype(np.int64)
    out.attrs["title"] = "granflow DEM reference: simulated Bagnold states"
    out.attrs["regenerate"] = "snakemake -j2 dem (rule dem_reference)"
    return out
