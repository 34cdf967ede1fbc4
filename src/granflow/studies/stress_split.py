"""Where the excess stress comes from: the parts of tau and P of each theory beside the simulated ones, state by state.

For every valid state of the DEM reference (eps, phi, the simulated Pe_max and its kinetic and contact parts of
tau-bar = tau/(nT) and P-bar = P/(nT)), the theories are evaluated **at the simulated state**, not at their own
Bagnold point:

* **GITT** (paper eqTauGITT and the pressure equation; :func:`granflow.gitt.rheology.point`) at
  ``Pe_GITT = Pe_DEM chi_CS/chi_GITT``: the same shear rate and temperature, since both define
  ``Pe = gammadot/omega_c`` with ``omega_c = 24 phi chi sqrt(T/pi)/sigma`` but the simulation's chi is
  Carnahan-Starling and GITT's the one of its ``chi`` switch (Clisby-McCoy; the ratio is within 0.3 % of 1 on
  phi <= 0.58). Parts: the Enskog stress ``tau^E = (5/4) Pe eta*_E``, the kernel stress ``tau^K``, the bare
  pressure ``P0 = 1 + 4 phi chi`` and the kernel pressure ``P^K = P^K1 + P^K2``; one entry per reading
  (``printed``; ``exact_angles``: the exact angular integral of the stress tensor, docs/liquid_gas.md §2.6). The
  power-balance convention (kappa) only selects the Bagnold Pe, so it does not enter here.
* **sheared Enskog** (Montanero et al.; :func:`granflow.kinetic.sheared_enskog.stress_at`) at
  ``a* = (5/4) Pe_DEM``: kinetic and collisional parts of tau and P.

Units: every stress and pressure reduced by nT (dimensionless), as in the reference.
"""

from __future__ import annotations

import logging

import numpy as np
import xarray as xr

from ..gitt.rheology import Accuracy, point
from ..gitt.stress import contact_value
from ..gitt.switches import Switches
from ..hard_spheres import chi_cs
from ..kinetic.sheared_enskog import stress_at
from ..parallel import map_points
from ..variables import Variable

__all__ = ["READINGS", "DEM_PARTS", "gitt_pe", "stress_split"]

log = logging.getLogger(__name__)

#: the GITT readings of the split: switch overrides on top of the config's switches.
READINGS = {"printed": {}, "exact_angles": {"stress_angles": "exact"}}
#: the reference's parts of the simulated stress and pressure (each with its ``_err``).
DEM_PARTS = ("tau", "tau_kinetic", "tau_contact", "pressure", "pressure_kinetic", "pressure_contact", "mu", "pe")

_GITT = {
    "gitt_tau_enskog": Variable("GITT Enskog shear stress tau^E/(nT)", "1", "(5/4) Pe eta*_E(phi) at the simulated state"),
    "gitt_tau_kernel": Variable("GITT kernel shear stress tau^K/(nT)", "1", "eqTauGITT kernel term at the simulated state"),
    "gitt_tau": Variable("GITT shear stress tau/(nT)", "1", "tau^E + tau^K"),
    "gitt_pressure_0": Variable("GITT bare pressure P0/(nT)", "1", "1 + 4 phi chi (chi of the GITT switch)"),
    "gitt_pressure_kernel": Variable("GITT kernel pressure P^K/(nT)", "1", "P^K1 + P^K2 at the simulated state"),
    "gitt_pressure": Variable("GITT pressure P/(nT)", "1", "P0 + P^K"),
    "gitt_mu": Variable("GITT friction tau/P", "1", "at the simulated state (not GITT's own Bagnold point)"),
    "gitt_converged": Variable("GITT solve converged", "1", "the solve converged and its correlators decayed",
                               dtype="bool"),
}
_SEE = {
    "see_tau_kinetic": Variable("sheared Enskog kinetic shear stress/(nT)", "1", "a* tau^{k,(1)} + a*^3 tau^{k,(3)}"),
    "see_tau_collisional": Variable("sheared Enskog collisional shear stress/(nT)", "1",
                                    "a* tau^{c,(1)} + a*^3 tau^{c,(3)}"),
    "see_tau": Variable("sheared Enskog shear stress/(nT)", "1", "kinetic + collisional"),
    "see_pressure_kinetic": Variable("sheared Enskog kinetic pressure/(nT)", "1", "1 (the kinetic trace vanishes)"),
    "see_pressure_collisional": Variable("sheared Enskog collisional pressure/(nT)", "1",
                                         "4 phi chi_CS + (a*^2/3) sum_i tau^{c,(2)}_ii"),
    "see_pressure": Variable("sheared Enskog pressure/(nT)", "1", "kinetic + collisional"),
    "see_mu": Variable("sheared Enskog friction tau/P", "1", "at the simulated state"),
}


def gitt_pe(phi, pe_dem, chi: str = "clisby_mccoy"):
    """GITT's Pe at the simulated shear rate and temperature: ``Pe_DEM chi_CS(phi)/chi(phi)`` (module docstring)."""
    return np.asarray(pe_dem, float) * chi_cs(phi) / contact_value(phi, chi)


def _solve(item):
    phi, eps, pe, switches, accuracy = item
    return point(phi, eps, pe, "full", switches, accuracy)


def stress_split(reference: xr.Dataset, readings=tuple(READINGS), base: dict | None = None,
                 accuracy: Accuracy | None = None, scheduler: str = "synchronous",
                 num_workers: int | None = None) -> xr.Dataset:
    """The split of every valid state of ``reference``: dims ``(eps, phi)`` for the grains and sheared Enskog,
    ``(reading, eps, phi)`` for GITT (module docstring). ``base``: the config's GITT switches."""
    accuracy = accuracy or Accuracy()
    readings = list(readings)
    eps, phi = reference["eps"].values, reference["phi"].values
    valid = reference["valid"].fillna(False).astype(bool).values
    switches = {r: Switches(**{**(base or {}), **READINGS[r]}) for r in readings}
    cells = [(i, j) for i in range(eps.size) for j in range(phi.size) if valid[i, j]]
    pe_dem = reference["pe"].values
    items = [(float(phi[j]), float(eps[i]), float(gitt_pe(phi[j], pe_dem[i, j], switches[r].chi)), switches[r], accuracy)
             for r in readings for i, j in cells]
    done = map_points(_solve, items, scheduler, num_workers, label="gitt at the simulated states")
    where = [(k // len(cells), *cells[k % len(cells)]) for k in range(len(items))]   # (reading, eps, phi) of each
    shape = (len(readings), eps.size, phi.size)
    data = {}
    for name, meta in _GITT.items():
        arr = np.full(shape, False if meta.dtype == "bool" else np.nan, dtype=meta.dtype)
        key = name.removeprefix("gitt_")
        for ix, res in zip(where, done):
            arr[ix] = res["pressure_0"] + res["pressure_kernel"] if key == "pressure" else res[key]
        data[name] = (("reading", "eps", "phi"), arr, meta.attrs())
    pe_gitt = np.full(shape, np.nan)
    for ix, item in zip(where, items):
        pe_gitt[ix] = item[2]
    data["gitt_pe"] = (("reading", "eps", "phi"), pe_gitt,
                       {"long_name": "GITT Peclet number of the simulated state", "units": "1",
                        "description": "Pe_DEM chi_CS/chi_GITT: the simulated shear rate and temperature"})
    for (r, i, j), res in zip(where, done):
        if not res["converged"]:
            log.warning("stress split: GITT %s at eps = %g, phi = %g did not converge (%s)", readings[r], eps[i], phi[j],
                        res["status"])
    mask = np.where(valid, 1.0, np.nan)
    see = stress_at(phi[None, :], 1.25 * pe_dem)
    see["mu"] = see["tau_total"] / see["pressure_total"]
    for name, meta in _SEE.items():
        key = name.removeprefix("see_")
        value = see[key] if key in see else see[f"{key}_total"]
        data[name] = (("eps", "phi"), value * mask, meta.attrs())
    for name in DEM_PARTS:
        for suffix in ("", "_err"):
            var = reference[f"{name}{suffix}"]
            data[f"dem_{name}{suffix}"] = (("eps", "phi"), var.values * mask,
                                           {**var.attrs, "description": f"simulated grains: {var.attrs.get('description', '')}"})
    data["valid"] = (("eps", "phi"), valid, {"long_name": "state used (valid in the DEM reference)", "units": "1"})
    coords = {"reading": ("reading", readings, {"long_name": "GITT reading", "units": "1",
                                                "description": "; ".join(f"{r}: {READINGS[r] or 'as printed'}" for r in readings)}),
              "eps": ("eps", eps, {"long_name": "coefficient of restitution", "units": "1"}),
              "phi": ("phi", phi, {"long_name": "packing fraction", "units": "1"})}
    return xr.Dataset(data, coords=coords, attrs={
        "title": "granflow stress split: the parts of tau and P of the grains, GITT and sheared Enskog at the simulated states",
        "reduction": "stresses and pressures over nT"})
