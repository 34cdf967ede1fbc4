"""Reconstructions of GITT the printed equations leave open, and the Bagnold mu(phi) each one gives.

Each reconstruction is a named set of :class:`~granflow.gitt.switches.Switches` values with the basis
for it (docs/liquid_gas.md §2 has the derivations and the sources).  :func:`study` computes the
Bagnold point for every reconstruction on an (eps, phi) grid, and :func:`summary` what the paper's
liquid-gas statement needs of each curve: an interior maximum (where, how high), ``mu < 1`` on the
grid, and the mu(I) law fitted to the liquid branch (paper eqMuI; granflow.analysis.timescale).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace

import numpy as np
import xarray as xr

from .. import package_data
from ..parallel import map_points
from ..variables import Variable
from ..gitt.bagnold import bagnold_chain
from ..gitt.rheology import Accuracy
from ..gitt.switches import Switches

__all__ = ["STORED_FILE", "stored_path", "load_stored", "with_stored", "label_coordinates", "Reconstruction", "RECONSTRUCTIONS", "reconstruction_switches", "reconstruction_accuracy", "study", "summary", "interior_maximum",
           "markdown_table", "PAPER_PHI_MAX", "LIQUID_PHI_MIN"]

log = logging.getLogger(__name__)

#: the paper's statement: mu_GITT(phi) has its maximum near phi = 0.40 (eps = 0.85 and 0.99).
PAPER_PHI_MAX = 0.40
#: lower end of the liquid branch for the mu(I) fit (the toy_model_fit scene's liquid_phi_min).
LIQUID_PHI_MIN = 0.42


@dataclass(frozen=True)
class Reconstruction:
    """One reading of the GITT equations.

    Attributes
    ----------
    switches : dict
        :class:`Switches` fields that differ from the defaults.
    basis : str
        Where it comes from (source, or "probe" when no source was found).
    supported : bool
        True when a source supports it for granular ITT or for the ITT it is built on.
    solver : dict
        :class:`~granflow.mct.timedoubling.SolverSettings` overrides for this reconstruction only (the
        two-time kernel costs ~N/2 one-time solves: it runs with fewer points per block).
    resolution : dict
        :class:`~granflow.gitt.resolution.Resolution` overrides for this reconstruction only (a fixed N:
        ``points_per_quality = None``).
    """

    switches: dict = field(default_factory=dict)
    basis: str = ""
    supported: bool = True
    solver: dict = field(default_factory=dict)
    resolution: dict = field(default_factory=dict)


#: the reconstructions of the study (docs/liquid_gas.md §2), printed-as-is first.
RECONSTRUCTIONS: dict[str, Reconstruction] = {
    "printed": Reconstruction({}, "the paper's equations as printed (eqMCT one-time ISHSM kernel, eqTauGITT, "
                                  "pressure equation), gamma_c = sqrt(3) everywhere"),
    "gamma_c_kernel_0.1": Reconstruction(
        {"gamma_c_kernel": 0.1},
        "Fuchs & Cates ISHSM strain scale: cage-breaking strain gamma_c ~ 0.1 in the kernel advection "
        "(mctspy isotropically_sheared_model default gammac = 0.1)"),
    "gamma_c_stress_0.1": Reconstruction(
        {"gamma_c_stress": 0.1}, "the same gamma_c = 0.1 in the stress and pressure integrands only"),
    "gamma_c_both_0.1": Reconstruction(
        {"gamma_c_kernel": 0.1, "gamma_c_stress": 0.1},
        "gamma_c = 0.1 in the kernel and the integrands, as in the Brownian ISHSM implementation"),
    "gamma_c_stress_20": Reconstruction(
        {"gamma_c_stress": 20.0},
        "probe: a stress autocorrelation that survives to large strains (no source)", supported=False),
    "pressure_trace": Reconstruction(
        {"pressure_trace": "stress_vertex"},
        "the other isotropic reduction of the trace of the Fuchs & Cates stress tensor: the stress vertex "
        "advected, 1/(90 pi^2) instead of 1/(36 pi^2) (derived in docs/liquid_gas.md §2)"),
    "unadvected_integrands": Reconstruction(
        {"stress_vertex": "unadvected", "stress_correlator": "unadvected"},
        "probe: quiescent Green-Kubo vertex S'(k)^2 and Phi_k in the integrands (no granular-ITT source found)",
        supported=False),
    "exact_angles": Reconstruction(
        {"stress_angles": "exact"},
        "the ITT stress tensor (Fuchs & Cates generalised Green-Kubo form, granular factor, the paper's orientation) "
        "integrated exactly over the directions of k, with the isotropic correlator: no isotropic reduction of "
        "the stress and pressure vertices (docs/liquid_gas.md §2.2)"),
    "consistent": Reconstruction(
        {"kappa": 1.5},
        "the printed equations with the consistent power balance: dissipated power density (3/2) n Gamma_d omega_c T, "
        "so tau-bar Pe = (3/2) Gamma_d at the Bagnold point (docs/physics.md §4.6)"),
    "exact_angles_consistent": Reconstruction(
        {"stress_angles": "exact", "kappa": 1.5},
        "exact_angles with the consistent power balance kappa = 3/2 (docs/physics.md §4.6, docs/liquid_gas.md §2.6)"),
    "two_time": Reconstruction(
        {"memory_kernel": "two_time"},
        "the paper's eqmMCT as printed: two-time kernel m_q(t, tau) with advected statics, vertices at t and tau, "
        "Phi_{k(tau)}(t - tau), A_{q(t)} S(q(t)) (granflow.gitt.two_time); the two-time structure of ITT under "
        "time-dependent flow (Brader et al. 2007, 2009); N = 64 points per block",
        solver={"points_per_block": 64}, resolution={"points_per_quality": None}),
}


def reconstruction_switches(name: str, base: dict | None = None) -> Switches:
    """The :class:`Switches` of reconstruction ``name`` on top of ``base`` (e.g. config ``gitt.switches``)."""
    if name not in RECONSTRUCTIONS:
        raise ValueError(f"unknown reconstruction {name!r}; known: {sorted(RECONSTRUCTIONS)}")
    return Switches(**{**(base or {}), **RECONSTRUCTIONS[name].switches})


_META = {
    "mu": Variable("effective friction at the Bagnold point", "1", "mu = tau/P at Pe_max (eqPow2), per reconstruction"),
    "pe_max": Variable("Bagnold Peclet number", "1", "gammadot/omega_c solving eqPow2; NaN where the search failed"),
    "tau": Variable("shear stress tau/(nT)", "1", "tau^E + tau^K at Pe_max"),
    "tau_kernel": Variable("kernel shear stress tau^K/(nT)", "1", "eqTauGITT kernel term at Pe_max"),
    "tau_enskog": Variable("Enskog shear stress tau^E/(nT)", "1", "(5/4) Pe_max eta*_E(phi) (docs/physics.md item 15)"),
    "omega_c": Variable("Enskog collision frequency", "sqrt(T/m)/sigma", "24 phi chi/sqrt(pi) (docs/physics.md §2)"),
    "pressure": Variable("pressure P/(nT)", "1", "P0 + P^K at Pe_max"),
    "pressure_0": Variable("bare pressure P0/(nT)", "1", "1 + 4 phi chi"),
    "n_solves": Variable("GITT solves of the search", "1", "correlator solves of the Bagnold search", dtype="int64"),
    "wall_time": Variable("wall time", "s", "seconds for the Bagnold search of the point"),
    "converged": Variable("Bagnold point found", "1", "search converged with converged solves, finite outputs and P > 0",
                          dtype="bool"),
}

#: CF attributes of the coordinates of a reconstruction dataset (phi and eps: granflow.api.coordinate_attrs).
_COORDS = {
    "reconstruction": {"units": "1", "long_name": "reconstruction of the GITT equations",
                       "description": "a name of granflow.studies.reconstructions.RECONSTRUCTIONS (docs/liquid_gas.md §2)"},
    "basis": {"units": "1", "long_name": "basis of the reconstruction", "description": "the source or reasoning behind it"},
    "supported": {"units": "1", "long_name": "reconstruction with a source",
                  "description": "True: a reading with a basis in the ITT literature; False: a probe without a source"},
    "switches": {"units": "1", "long_name": "GITT switches of the reconstruction",
                 "description": "the granflow.gitt.switches overrides, as a Python dict literal"},
    "gitt_switches": {"units": "1", "long_name": "all GITT switches of the reconstruction",
                      "description": "the base switches with the overrides, the repr of granflow.gitt.switches.Switches"},
    "points_per_block": {"units": "1", "long_name": "points per time-doubling block N",
                         "description": "the reconstruction's fixed N, or the preset's N_max of the adaptive N"},
}


def label_coordinates(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` with units and long_name on every coordinate of a reconstruction dataset."""
    from ..variables import coordinate_attrs

    table = {**coordinate_attrs(), **_COORDS}
    for name in ds.coords:
        if name in table:
            ds[name].attrs.update(table[name])
    return ds


def reconstruction_accuracy(name: str, accuracy: Accuracy) -> Accuracy:
    """``accuracy`` with the solver and resolution overrides of reconstruction ``name``
    (:attr:`Reconstruction.solver`, :attr:`Reconstruction.resolution`)."""
    rec = RECONSTRUCTIONS[name]
    if rec.solver:
        accuracy = replace(accuracy, solver=replace(accuracy.solver, **rec.solver))
    if rec.resolution:
        accuracy = replace(accuracy, resolution=replace(accuracy.resolution, **rec.resolution))
    return accuracy


def _bagnold_chain(item):
    """The Bagnold points of one (reconstruction, eps) along its phi grid, by continuation (:func:`bagnold_chain`)."""
    name, phis, eps, base, accuracy, rtol = item
    out = bagnold_chain(phis, eps, "full", reconstruction_switches(name, base), reconstruction_accuracy(name, accuracy),
                        rtol=rtol)
    for res in out:
        res["converged"] = bool(res["converged"]) and res["status"] == "converged"
    return out


def study(names, phi, eps, accuracy: Accuracy | None = None, base: dict | None = None, rtol: float = 1e-4,
          scheduler: str = "synchronous", num_workers: int | None = None) -> xr.Dataset:
    """Bagnold points of each reconstruction on the (eps, phi) grid: dims ``(reconstruction, eps, phi)``.

    Each (reconstruction, eps) is one chain along phi (continuation, :func:`~granflow.gitt.bagnold.bagnold_chain`);
    the chains are the units ``scheduler`` distributes.
    """
    accuracy = accuracy or Accuracy()
    names = list(names)
    phi = np.atleast_1d(np.asarray(phi, float))
    eps = np.atleast_1d(np.asarray(eps, float))
    chains = [(a, b) for a in range(len(names)) for b in range(eps.size)]
    items = [(names[a], phi.tolist(), float(eps[b]), base, accuracy, rtol) for a, b in chains]
    done = map_points(_bagnold_chain, items, scheduler, num_workers, label="gitt reconstruction chains")
    index = [(a, b, c) for a, b in chains for c in range(phi.size)]
    results = [res for chain in done for res in chain]
    shape = (len(names), eps.size, phi.size)
    data = {}
    for var, meta in _META.items():
        arr = np.zeros(shape, dtype=meta.dtype)
        for ix, res in zip(index, results):
            arr[ix] = res[var]
        data[var] = (("reconstruction", "eps", "phi"), arr, meta.attrs())
    status = np.empty(shape, dtype=object)
    for ix, res in zip(index, results):
        status[ix] = res["status"]
    data["status"] = (("reconstruction", "eps", "phi"), status.astype(str),
                      {"units": "1", "long_name": "status of the Bagnold search",
                       "description": "converged, not_bracketed, max_solves, solver_failed, non_finite or "
                                      "non_positive_pressure (granflow.gitt.bagnold.bagnold_point)"})
    coords = {"reconstruction": ("reconstruction", names), "eps": ("eps", eps), "phi": ("phi", phi),
              "basis": ("reconstruction", [RECONSTRUCTIONS[n].basis for n in names]),
              "supported": ("reconstruction", [RECONSTRUCTIONS[n].supported for n in names]),
              "switches": ("reconstruction", [repr(RECONSTRUCTIONS[n].switches) for n in names]),
              "gitt_switches": ("reconstruction", [repr(reconstruction_switches(n, base)) for n in names]),
              "points_per_block": ("reconstruction", [reconstruction_accuracy(n, accuracy).solver.points_per_block
                                                      for n in names])}
    return label_coordinates(xr.Dataset(data, coords=coords, attrs={"model": "gitt", "source": "granflow.studies.reconstructions "
                                                                    "(docs/liquid_gas.md)", **accuracy.as_attrs()}))


def interior_maximum(phi, mu, valid=None) -> tuple[float, float, bool]:
    """``(phi_max, mu_max, interior)`` of ``mu(phi)`` by the project's liquid-gas maximum finder
    (:func:`granflow.analysis.liquid_gas.locate_maximum`: the highest refined interior local maximum, else
    the grid end where mu is largest)."""
    from ..extrema import locate_maximum

    found = locate_maximum(phi, mu, valid)
    return found["phi_max"], found["mu_max"], bool(found["interior"])


def summary(ds: xr.Dataset, liquid_phi_min: float = LIQUID_PHI_MIN) -> xr.Dataset:
    """Per (reconstruction, eps): interior maximum, ``mu < 1``, and the mu(I) fit of the liquid branch.

    The mu(I) law ``mu1 + (mu2 - mu1)/(1 + I0/I)`` (paper eqMuI) is fitted to the converged Bagnold points
    with ``phi >= liquid_phi_min`` (``I`` from Pe_max and P-bar, docs/physics.md §2).  In the paper's
    liquid, mu falls with phi while I falls too, so ``mu2 > mu1``; ``mu1 > mu2`` is the inverted fit.
    """
    from ..analysis.timescale import fit_mu_of_i, inertial_number

    names, eps = ds.reconstruction.values, ds.eps.values
    shape = (names.size, eps.size)
    out = {k: np.full(shape, np.nan) for k in ("phi_max", "mu_max", "mu_largest", "mu1", "mu2", "i0")}
    interior = np.zeros(shape, bool)
    fit_ok = np.zeros(shape, bool)
    for a, name in enumerate(names):
        for b, e in enumerate(eps):
            sub = ds.sel(reconstruction=name, eps=e)
            ok = sub.converged.values.astype(bool) & np.isfinite(sub.mu.values)
            p_max, m_max, inner = interior_maximum(sub.phi.values, sub.mu.values, ok)
            out["phi_max"][a, b], out["mu_max"][a, b], interior[a, b] = p_max, m_max, inner
            out["mu_largest"][a, b] = np.nanmax(np.where(ok, sub.mu.values, np.nan)) if ok.any() else np.nan
            liq = ok & (sub.phi.values >= liquid_phi_min - 1e-12)
            if liq.sum() >= 4:
                inert = inertial_number(sub.pe_max.values[liq], sub.phi.values[liq], sub.pressure.values[liq])
                try:
                    fit = fit_mu_of_i(inert, sub.mu.values[liq])
                    out["mu1"][a, b], out["mu2"][a, b], out["i0"][a, b] = (fit[k] for k in ("mu1", "mu2", "i0"))
                    fit_ok[a, b] = bool(fit.success)
                except (RuntimeError, ValueError) as err:  # too few distinct points, or no convergence
                    log.warning("mu(I) fit %s eps=%g failed: %s", name, e, err)
    dims = ("reconstruction", "eps")
    attrs = lambda ln, d: {"units": "1", "long_name": ln, "description": d}  # noqa: E731
    res = xr.Dataset({
        "phi_max": (dims, out["phi_max"], attrs("phi of the largest mu", "parabola-refined maximum; at a grid end when not interior")),
        "mu_max": (dims, out["mu_max"], attrs("largest mu", "mu at phi_max")),
        "interior_maximum": (dims, interior, attrs("interior maximum", "the largest mu is not at an end of the phi grid")),
        "mu_largest": (dims, out["mu_largest"], attrs("largest mu on the grid", "max over converged points")),
        "mu_below_1": (dims, out["mu_largest"] < 1.0, attrs("mu < 1 everywhere", "largest mu on the grid below 1")),
        "mu1": (dims, out["mu1"], attrs("mu(I) law mu1", "eqMuI fit to the liquid Bagnold branch")),
        "mu2": (dims, out["mu2"], attrs("mu(I) law mu2", "eqMuI fit to the liquid Bagnold branch")),
        "i0": (dims, out["i0"], attrs("mu(I) law I0", "eqMuI fit to the liquid Bagnold branch")),
        "mu_of_i_fit_ok": (dims, fit_ok, attrs("mu(I) fit converged", "least-squares fit succeeded")),
    }, coords={"reconstruction": names, "eps": eps})
    res = label_coordinates(res)
    res.attrs["liquid_phi_min"] = liquid_phi_min
    res.attrs["paper_phi_max"] = PAPER_PHI_MAX
    return res


def markdown_table(ds: xr.Dataset) -> str:
    """The study at a glance (docs/liquid_gas.md §3): per reconstruction and eps, mu(phi), the maximum,
    mu < 1 and the mu(I) fit of the liquid branch, from a ``reconstructions.nc`` dataset."""
    phi = ds.phi.values
    head = "| reconstruction | eps | " + " | ".join(f"{p:g}" for p in phi) + " | maximum | mu < 1 | mu(I): mu1, mu2 |"
    lines = [head, "|" + "---|" * (phi.size + 5)]
    for name in ds.reconstruction.values:
        for e in ds.eps.values:
            s = ds.sel(reconstruction=name, eps=e)
            mus = [f"{m:.3g}" if ok else "—" for m, ok in zip(s.mu.values, s.converged.values.astype(bool))]
            where = (f"interior, phi {float(s.phi_max):.2f}, mu {float(s.mu_max):.3g}" if bool(s.interior_maximum)
                     else f"none (largest at phi {float(s.phi_max):.2f})")
            lines.append(f"| {name} | {e:g} | " + " | ".join(mus) + f" | {where} | {'yes' if bool(s.mu_below_1) else 'no'} | "
                         f"{float(s.mu1):.3g}, {float(s.mu2):.3g} |")
    return "\n".join(lines)


#: the versioned Bagnold points of the readings that ``rule all`` reads instead of recomputing (config
#: ``liquid_gas.stored``; written by ``snakemake -j2 liquid_gas_stored -R reconstructions_stored``, docs/liquid_gas.md §5)
STORED_FILE = "gitt_reconstructions.nc"

#: the attributes that say at which numerics a reconstruction dataset was computed (they must agree to merge)
_ACCURACY_ATTRS = ("grid_M", "grid_dq", "accuracy_preset", "accuracy_knobs", "accuracy_overrides", "pe_max_rtol")


def stored_path():
    """Location of the versioned reconstruction readings inside the installed package."""
    return package_data.path(STORED_FILE)


def load_stored() -> xr.Dataset:
    """The versioned reconstruction readings (:data:`STORED_FILE`) as an in-memory Dataset."""
    return package_data.load(STORED_FILE)


def with_stored(computed: xr.Dataset, stored: xr.Dataset, names) -> xr.Dataset:
    """The study of ``names`` (in that order): the reconstructions ``computed`` holds, the others from ``stored``.

    Both must be on the same (eps, phi) grid at the same numerics (:data:`_ACCURACY_ATTRS`), else the stored
    readings are of another setting: a ``ValueError`` says so and how to recompute them.
    """
    missing = [n for n in names if n not in computed.reconstruction.values and n not in stored.reconstruction.values]
    redo = "recompute them with `snakemake -j2 liquid_gas_stored -R reconstructions_stored`"
    if missing:
        raise ValueError(f"the stored reconstruction readings lack {missing}: {redo}")
    for dim in ("eps", "phi"):
        if computed[dim].size != stored[dim].size or not np.allclose(computed[dim].values, stored[dim].values,
                                                                     rtol=0, atol=1e-12):
            raise ValueError(f"the stored reconstruction readings are on {dim} = {stored[dim].values.tolist()}, the "
                             f"study on {computed[dim].values.tolist()}: {redo}")
    differ = [k for k in _ACCURACY_ATTRS if str(computed.attrs.get(k)) != str(stored.attrs.get(k))]
    if differ:
        raise ValueError(f"the stored reconstruction readings were computed at other numerics ({', '.join(differ)}): {redo}")
    parts = [computed.sel(reconstruction=[n]) if n in computed.reconstruction.values
             else stored.sel(reconstruction=[n]).assign_coords(eps=computed.eps, phi=computed.phi) for n in names]
    out = xr.concat(parts, dim="reconstruction", combine_attrs="override")
    return label_coordinates(out)
