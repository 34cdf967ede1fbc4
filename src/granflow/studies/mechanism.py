"""What sets the Bagnold friction of GITT: decomposition of mu, Weissenberg number, accumulation strains.

At the Bagnold point (``Pe = Pe_max``, :mod:`.bagnold`) the friction of GITT is

    mu = (tau-bar^E + tau-bar^K) / (P0 + P-bar^K1 + P-bar^K2)

(paper eqTauGITT and the pressure equation after it; docs/physics.md §4.4-4.5).  For the liquid-gas
maximum of the paper, mu must fall with phi, which needs the kernel pressure terms to outgrow P0 and
tau^K (docs/liquid_gas.md §1).  This module measures, per (phi, eps):

* the decomposition ``tau^E/P``, ``tau^K/P`` (they add up to mu), ``P^K1/P0`` and ``P^K2/P0``;
* the structural relaxation time ``t_Gamma``: the time at which the correlator ``Phi_q(t)`` at
  ``q = Q_RELAX`` (the main peak of S(q), default 7) falls to ``1/e`` in a solve at a small Peclet number
  ``PE_RELAX`` (the quiescent limit; the same definition as the ``Gamma`` of the toy-model fits), in
  units of ``1/omega_c``, and the Weissenberg number ``Wi = gammadot t_Gamma = Pe_max omega_c t_Gamma``
  (paper: ``Wi = t_Gamma/t_gamma``).  Where the low-Pe correlator decays only by shear (glass,
  phi above the MCT transition) ``t_Gamma`` is bounded by ``1/(PE_RELAX omega_c)``; ``strain_relax``
  (``PE_RELAX omega_c t_Gamma``) flags it (of order 1 then, << 1 for a structural decay);
* the strain at which ``Phi_q`` of the Bagnold-point solve has fallen to 1/e (``strain_decay``);
* the strain by which 90 % of tau^K and of ``P^K = P^K1 + P^K2`` have accumulated: the first strain
  where the cumulative trapezoid integral of the integrands of :func:`.stress.kernel_integrands` reaches
  ``ACCUMULATED`` of its total.

Units: sigma = m = T = 1; stresses and pressures reduced by nT; strains dimensionless.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np
import xarray as xr
from scipy.integrate import cumulative_trapezoid

from ..parallel import map_points
from ..variables import Variable, coordinate_attrs
from ..gitt.bagnold import bagnold_chain, bagnold_point
from ..gitt.correlators import solve_sheared
from ..gitt.rheology import Accuracy
from ..gitt.stress import kernel_integrands
from ..gitt.switches import Switches

__all__ = ["Q_RELAX", "PE_RELAX", "ACCUMULATED", "decay_time", "accumulation_strain", "decompose",
           "bagnold_results", "mechanism_dataset"]

log = logging.getLogger(__name__)

#: wavenumber (1/sigma) of the correlator that defines t_Gamma: near the main peak of S(q).
Q_RELAX = 7.0
#: Peclet number of the quiescent-limit solve defining t_Gamma (the figPhi value of the paper).
PE_RELAX = 2.0e-7
#: fraction of a stress or pressure integral that defines its accumulation strain.
ACCUMULATED = 0.9


def decay_time(t, phi_t, level: float = math.exp(-1.0)) -> float:
    """First time at which ``phi_t`` falls below ``level`` (log-log interpolation). NaN if it never does.

    Parameters
    ----------
    t, phi_t : 1-d arrays
        Stored times (increasing, > 0 used) and the correlator at one wavenumber.
    """
    t, phi_t = np.asarray(t, float), np.asarray(phi_t, float)
    ok = np.isfinite(phi_t) & (t > 0)
    t, phi_t = t[ok], phi_t[ok]
    below = np.flatnonzero(phi_t < level)
    if below.size == 0 or below[0] == 0:
        return float("nan")
    j = below[0]
    if phi_t[j] <= 0:  # crossed through zero: linear interpolation in t
        return float(np.interp(level, [phi_t[j], phi_t[j - 1]], [t[j], t[j - 1]]))
    return float(np.exp(np.interp(math.log(level), np.log([phi_t[j], phi_t[j - 1]]), np.log([t[j], t[j - 1]]))))


def accumulation_strain(strain, t, integrand, fraction: float = ACCUMULATED) -> float:
    """Strain at which the cumulative integral ``int_0^t integrand dt'`` first reaches ``fraction`` of its total.

    Trapezoid rule on the stored times (the rule of :func:`.stress.kernel_integrals`), linear
    interpolation in the strain between stored points.  NaN if the total is zero or not finite.
    """
    strain, t, integrand = (np.asarray(a, float) for a in (strain, t, integrand))
    cum = cumulative_trapezoid(integrand, t, initial=0.0)
    total = cum[-1]
    if not np.isfinite(total) or total == 0.0:
        return float("nan")
    frac = cum / total
    j = int(np.argmax(frac >= fraction))
    if frac[j] < fraction:
        return float("nan")
    if j == 0:
        return float(strain[0])
    return float(np.interp(fraction, [frac[j - 1], frac[j]], [strain[j - 1], strain[j]]))


def _at_q(run, q: float) -> np.ndarray:
    i = int(np.argmin(np.abs(run.kernel.q - q)))
    return run.solution.phi[:, i]


def decompose(phi: float, eps: float, switches: Switches | None = None, accuracy: Accuracy | None = None,
              rtol: float = 1e-4, q_relax: float = Q_RELAX, pe_relax: float = PE_RELAX, bag: dict | None = None) -> dict:
    """The mechanism variables of one (phi, eps) at the Bagnold point (see the module docstring).

    Runs the Bagnold search (unless its result ``bag`` is given, e.g. from a continuation chain), one
    solve at Pe_max (for the time-resolved integrands) and one at ``pe_relax`` (for t_Gamma).
    """
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    start = time.perf_counter()
    if bag is None:
        bag = bagnold_point(phi, eps, "full", switches, accuracy, rtol=rtol)
    else:
        start -= bag["wall_time"]
    out = {k: float(bag[k]) for k in ("mu", "pe_max", "tau", "pressure", "pressure_0", "tau_kernel", "tau_enskog",
                                      "omega_c")}
    ok = bag["status"] == "converged" and bool(bag["converged"])
    nan = float("nan")
    out.update(pressure_kernel_1=nan, pressure_kernel_2=nan, strain90_tau=nan, strain90_pressure=nan,
               strain_decay=nan, t_gamma=nan, strain_relax=nan, wi=nan)
    if ok:
        settings = accuracy.solver_at(phi, eps, switches.chi)
        run = solve_sheared(phi, eps, bag["pe_max"], switches, accuracy.grid_at(phi), settings)
        terms = kernel_integrands(run, eps, switches)
        t, strain = terms["t"], terms["strain"]
        p_k = terms["pressure_kernel_1"] + terms["pressure_kernel_2"]
        out.update(pressure_kernel_1=float(np.trapezoid(terms["pressure_kernel_1"], t)),
                   pressure_kernel_2=float(np.trapezoid(terms["pressure_kernel_2"], t)),
                   strain90_tau=accumulation_strain(strain, t, terms["tau_kernel"]),
                   strain90_pressure=accumulation_strain(strain, t, p_k),
                   strain_decay=run.gammadot * decay_time(t, _at_q(run, q_relax)))
        relax = solve_sheared(phi, eps, pe_relax, switches, accuracy.grid_at(phi), settings)
        t_e = decay_time(relax.solution.t, _at_q(relax, q_relax))
        out.update(t_gamma=relax.omega_c * t_e, strain_relax=relax.gammadot * t_e,
                   wi=bag["pe_max"] * relax.omega_c * t_e)
    p = out["pressure"]
    out.update(mu_enskog=out["tau_enskog"] / p, mu_kernel=out["tau_kernel"] / p,
               p1_over_p0=out["pressure_kernel_1"] / out["pressure_0"],
               p2_over_p0=out["pressure_kernel_2"] / out["pressure_0"],
               converged=ok, status=bag["status"], wall_time=time.perf_counter() - start)
    log.info("mechanism phi=%g eps=%g: mu=%.4g (E %.3g + K %.3g), P1/P0=%.3g P2/P0=%.3g, Wi=%.3g, "
             "strain90 tau=%.3g P=%.3g (%.1f s)", phi, eps, out["mu"], out["mu_enskog"], out["mu_kernel"],
             out["p1_over_p0"], out["p2_over_p0"], out["wi"], out["strain90_tau"], out["strain90_pressure"],
             out["wall_time"])
    return out


_META = {
    "mu": Variable("effective friction at the Bagnold point", "1", "mu = (tau^E + tau^K)/(P0 + P^K1 + P^K2) at Pe_max"),
    "pe_max": Variable("Bagnold Peclet number", "1", "gammadot/omega_c solving eqPow2 with no fluidisation power"),
    "mu_enskog": Variable("Enskog part of mu", "1", "tau-bar^E/P-bar at Pe_max (docs/physics.md item 15)"),
    "mu_kernel": Variable("kernel part of mu", "1", "tau-bar^K/P-bar at Pe_max (eqTauGITT); mu_enskog + mu_kernel = mu"),
    "p1_over_p0": Variable("first kernel pressure over P0", "1", "P-bar^K1/P0: the trace term (1/(36 pi^2) as printed)"),
    "p2_over_p0": Variable("second kernel pressure over P0", "1", "P-bar^K2/P0: the (S^2 - S) term (1/(12 pi^2))"),
    "pressure_0": Variable("bare pressure P0/(nT)", "1", "1 + 4 phi chi (docs/physics.md item 16)"),
    "pressure": Variable("pressure P/(nT) at Pe_max", "1", "P0 + P^K1 + P^K2"),
    "tau_kernel": Variable("kernel shear stress tau^K/(nT)", "1", "eqTauGITT kernel term at Pe_max"),
    "tau_enskog": Variable("Enskog shear stress tau^E/(nT)", "1", "(5/4) Pe_max eta*_E(phi)"),
    "omega_c": Variable("Enskog collision frequency", "sqrt(T/m)/sigma", "24 phi chi/sqrt(pi)"),
    "t_gamma": Variable("structural relaxation time omega_c t_Gamma", "1",
                        f"omega_c times the 1/e time of Phi_q at q = {Q_RELAX} in a solve at Pe = {PE_RELAX:g}"),
    "strain_relax": Variable("shear strain of the low-Pe decay", "1",
                             f"Pe {PE_RELAX:g} omega_c t_Gamma: << 1 for a structural decay, O(1) when only shear decorrelates (glass)"),
    "wi": Variable("Weissenberg number at the Bagnold point", "1", "Wi = gammadot t_Gamma = Pe_max omega_c t_Gamma"),
    "strain_decay": Variable("strain of the 1/e decay at the Bagnold point", "1",
                             f"gammadot t at which Phi_q (q = {Q_RELAX}) of the Pe_max solve falls to 1/e"),
    "strain90_tau": Variable("accumulation strain of tau^K", "1",
                             f"strain by which {ACCUMULATED:.0%} of the tau^K integral has accumulated"),
    "strain90_pressure": Variable("accumulation strain of P^K", "1",
                                  f"strain by which {ACCUMULATED:.0%} of the P^K1 + P^K2 integral has accumulated"),
    "converged": Variable("Bagnold point found and solves converged", "1", "bagnold status converged"),
    "wall_time": Variable("wall time", "s", "seconds for the Bagnold search and the two extra solves"),
}


#: the Bagnold outputs :func:`decompose` takes from a search
_BAGNOLD_KEYS = ("mu", "pe_max", "tau", "pressure", "pressure_0", "tau_kernel", "tau_enskog", "omega_c", "wall_time")


def bagnold_results(points: xr.Dataset, eps: float, phi, switches: Switches, accuracy: Accuracy) -> list[dict]:
    """The Bagnold points of one ``eps`` along ``phi`` from a reconstruction dataset of one reconstruction
    (:func:`granflow.studies.reconstructions.study`, dims ``(eps, phi)``), as :func:`decompose` takes them.

    Raises
    ------
    ValueError
        If the dataset was computed with other switches or accuracy, or lacks a (phi, eps): then its chain is
        not the one :func:`mechanism_dataset` would run.
    """
    if str(points["gitt_switches"].values) != repr(switches):
        raise ValueError(f"the Bagnold points were computed with switches {points['gitt_switches'].values}, "
                         f"not {switches!r}")
    wanted = accuracy.as_attrs()
    other = {k: v for k, v in wanted.items() if str(points.attrs.get(k)) != str(v)}
    if other:
        raise ValueError(f"the Bagnold points were computed at another accuracy ({sorted(other)} differ)")
    row = points.sel(eps=eps, phi=np.asarray(phi, float), method="nearest", tolerance=1e-9)
    return [{**{k: float(row[k].values[i]) for k in _BAGNOLD_KEYS}, "status": str(row["status"].values[i]),
             "converged": bool(row["converged"].values[i])} for i in range(row.sizes["phi"])]


def mechanism_dataset(phi, eps, switches: Switches | None = None, accuracy: Accuracy | None = None,
                      rtol: float = 1e-4, scheduler: str = "synchronous", num_workers: int | None = None,
                      bagnold: xr.Dataset | None = None) -> xr.Dataset:
    """:func:`decompose` on an (eps, phi) grid, as a dataset with dims ``(eps, phi)``.

    The Bagnold points of each eps are one continuation chain along phi
    (:func:`~granflow.gitt.bagnold.bagnold_chain`), or, when ``bagnold`` holds that chain already (the
    ``printed`` reconstruction of the same grid, switches and accuracy: :func:`bagnold_results`), read from it;
    ``scheduler`` distributes the eps chains.
    """
    switches = switches or Switches()
    accuracy = accuracy or Accuracy()
    phi = np.atleast_1d(np.asarray(phi, float))
    eps = np.atleast_1d(np.asarray(eps, float))

    def chain(e):
        if bagnold is not None:
            bags = bagnold_results(bagnold, e, phi, switches, accuracy)
        else:
            bags = bagnold_chain(phi.tolist(), e, "full", switches, accuracy, rtol=rtol)
        return [decompose(p, e, switches, accuracy, rtol, bag=b) for p, b in zip(phi.tolist(), bags)]

    done = map_points(chain, eps.tolist(), scheduler, num_workers, label="gitt mechanism chains")
    items = [(i, j) for i in range(eps.size) for j in range(phi.size)]
    results = [res for row in done for res in row]
    data = {}
    for name, meta in _META.items():
        arr = np.zeros((eps.size, phi.size), dtype=bool if name == "converged" else float)
        for it, res in zip(items, results):
            arr[it[0], it[1]] = res[name]
        data[name] = (("eps", "phi"), arr, meta.attrs())
    status = np.empty((eps.size, phi.size), dtype=object)
    for it, res in zip(items, results):
        status[it] = res["status"]
    data["status"] = (("eps", "phi"), status.astype(str),
                      {"units": "1", "long_name": "status of the Bagnold search",
                       "description": "granflow.gitt.bagnold.bagnold_point status; the decomposition is NaN unless converged"})
    coords = coordinate_attrs()
    return xr.Dataset(data, coords={"eps": ("eps", eps, coords["eps"]), "phi": ("phi", phi, coords["phi"])},
                      attrs={"model": "gitt", "source": "granflow.studies.mechanism (docs/liquid_gas.md §1)",
                             "q_relax": Q_RELAX, "pe_relax": PE_RELAX, "accumulated": ACCUMULATED,
                             **switches.as_attrs(), **accuracy.as_attrs()})
