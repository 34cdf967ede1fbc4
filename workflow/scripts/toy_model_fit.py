"""Snakemake adapter: time-scale law fits to full GITT output -> results/analysis/<scene>.nc.

* Pade law mu(Wi, I) (paper eqMuGITT) fitted to every converged flow-curve sample of the scene's phi
  inside the phi range of the relaxation correlators: ``I`` from Pe and P-bar (docs/physics.md §2),
  ``Wi = Pe / Gamma_bar`` with ``Gamma_bar(phi) = 1 / (omega_c t_e)``, ``t_e`` the time where the
  quiescent-limit (fixed small Pe) GITT correlator at ``fit.q`` falls to 1/e (interpolated in ln phi).
* mu(I) law (eqMuI) fitted to the liquid Bagnold branch: the flow curves at Pe = Pe_max for
  ``phi >= fit.liquid_phi_min``.
"""

import numpy as np
import xarray as xr

from granflow.analysis.timescale import fit_dataset, fit_mu_of_i_dataset, fit_mu_pade, inertial_number, mu_of_i, mu_pade
from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "toy_model_fit")  # noqa: F821 (injected by Snakemake)
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
fit = dict(snakemake.params.fit)  # noqa: F821
q = float(fit.get("q", 7.0))
liquid = float(fit.get("liquid_phi_min", 0.42))
flow = read_dataset(snakemake.input.flow_curves)  # noqa: F821
flow = flow.sel(phi=np.asarray(snakemake.params.phi), method="nearest", tolerance=1e-9)  # noqa: F821
corr = read_dataset(snakemake.input.correlators).sel(eps=float(flow.eps), method="nearest").isel(pe=0)  # noqa: F821

# relaxation rate Gamma/omega_c from the 1/e time of Phi_q(t) at the wavenumber nearest q
phi_c = corr.phi.values
gamma_bar = np.full(phi_c.size, np.nan)
for i, ph in enumerate(phi_c):
    c = corr.phi_q.sel(phi=ph).sel(q=q, method="nearest").values
    t = corr.t.values
    ok = np.isfinite(c) & (t > 0)
    t, c = t[ok], c[ok]
    below = np.flatnonzero(c < np.exp(-1.0))
    if below.size and below[0] > 0 and bool(corr.converged.sel(phi=ph)):
        j = below[0]
        te = np.exp(np.interp(-1.0, np.log([c[j], c[j - 1]]), np.log([t[j], t[j - 1]])))
        gamma_bar[i] = 1.0 / (float(corr.omega_c.sel(phi=ph)) * te)
log.info("Gamma/omega_c at q = %.2f: %s", float(corr.q.sel(q=q, method="nearest")),
         dict(zip(phi_c.round(3).tolist(), gamma_bar.tolist())))
good = np.isfinite(gamma_bar)
inside = (flow.phi >= phi_c[good].min() - 1e-9) & (flow.phi <= phi_c[good].max() + 1e-9)
g_flow = np.exp(np.interp(np.log(flow.phi.values), np.log(phi_c[good]), np.log(gamma_bar[good])))
ok = flow.converged.astype(bool) & flow.bagnold_converged.astype(bool) & inside
pe, mu, pres = (np.asarray(a.values, float) for a in xr.broadcast(flow.pe, flow.mu, flow.pressure))
phi2 = np.broadcast_to(flow.phi.values[:, None], pe.shape)
wi = pe / g_flow[:, None]
inert = inertial_number(pe, phi2, pres)
sel = np.asarray(ok.values, bool) & np.isfinite(mu) & (mu > 0)

out = xr.Dataset(coords={"phi": flow.phi, "ratio": flow.ratio})
attrs = lambda ln, d: {"units": "1", "long_name": ln, "description": d}  # noqa: E731
out["pe"] = (("phi", "ratio"), pe, attrs("Peclet number", "flow-curve Pe = x Pe_max"))
out["mu"] = (("phi", "ratio"), mu, attrs("effective friction", "GITT mu of the flow curves"))
out["pressure"] = (("phi", "ratio"), pres, {**attrs("pressure P/(nT)", "GITT P-bar of the flow curves"), "reduction": "nT"})
out["wi"] = (("phi", "ratio"), wi, attrs("Weissenberg number", "Wi = Pe / Gamma_bar(phi)"))
out["inertial"] = (("phi", "ratio"), inert, attrs("inertial number", "I = Pe 24 sqrt(phi) chi/(sqrt(pi) sqrt(P-bar))"))
out["gamma_bar"] = (("phi",), g_flow, attrs("Gamma/omega_c", "relaxation rate interpolated in ln phi"))
out["in_pade_fit"] = (("phi", "ratio"), sel, attrs("in Pade fit", "sample used for the Pade fit"))
out["phi_relax"] = (("phi_relax",), phi_c, attrs("packing fraction", "phi of the relaxation correlators"))
out["gamma_bar_measured"] = (("phi_relax",), gamma_bar, attrs("Gamma/omega_c", "1/(omega_c t_e), Phi_q(t_e) = 1/e"))
try:
    pade = fit_mu_pade(wi[sel], inert[sel], mu[sel])
    pade_ds = fit_dataset(pade, law="eqMuGITT: mu = mu1/(1 + Wi0/Wi) + (mu2 - mu1)/(1 + I0/I)")
    out["mu_pade"] = (("phi", "ratio"), np.where(sel, mu_pade(wi, inert, *pade.values), np.nan),
                      attrs("Pade law", "fitted eqMuGITT at the samples"))
    log.info("Pade fit: %s, rms %.3g, success %s", dict(zip(pade.names, np.round(pade.values, 5))), pade.rms, pade.success)
except (ValueError, RuntimeError) as err:
    log.warning("Pade fit failed: %s", err)
    pade_ds = xr.Dataset({n: ((), np.nan) for n in ("mu1", "mu1_err", "mu2", "mu2_err", "wi0", "wi0_err", "i0", "i0_err")},
                         attrs={"law": "eqMuGITT", "success": 0, "rms": np.nan, "chi2": np.nan, "dof": 0})
for name in pade_ds.data_vars:
    out[f"pade_{name}"] = pade_ds[name]
out.attrs.update({f"pade_{k}": v for k, v in pade_ds.attrs.items()})

bag = flow.sel(ratio=flow.ratio.max()).drop_vars("ratio")
where = (bag.phi >= liquid - 1e-9) & bag.converged.astype(bool)
mui = fit_mu_of_i_dataset(bag, mu="mu", pe="pe", pressure="pressure", where=where)
for name in mui.data_vars:
    out[f"mui_{name}"] = mui[name].rename(sample="mui_sample") if "sample" in mui[name].dims else mui[name]
keep = np.asarray(where.values, bool)
order = np.argsort(inertial_number(bag.pe.values, bag.phi.values, bag.pressure.values)[keep])  # as the fit sorts
out["mui_phi"] = (("mui_sample",), bag.phi.values[keep][order], attrs("packing fraction", "phi of each mu(I) sample"))
out["mui_fit"] = (("mui_sample",), mu_of_i(mui.inertial.values, float(mui.mu1), float(mui.mu2), float(mui.i0)),
                  attrs("mu(I) law", "fitted eqMuI at the samples"))
out.attrs.update({f"mui_{k}": v for k, v in mui.attrs.items()})
log.info("mu(I) fit on phi >= %g: mu1 = %.4g +- %.2g, mu2 = %.4g +- %.2g, I0 = %.4g +- %.2g", liquid,
         float(mui.mu1), float(mui.mu1_err), float(mui.mu2), float(mui.mu2_err), float(mui.i0), float(mui.i0_err))
out = out.assign_coords(eps=flow.eps)
out.attrs.update({k: v for k, v in flow.attrs.items() if k.startswith(("switch_", "grid_", "solver_", "accuracy_"))})
out.attrs.update(title="granflow time-scale law fits (eqMuGITT, eqMuI) to GITT flow curves", q=q, liquid_phi_min=liquid,
                 flow_curves=snakemake.input.flow_curves, correlators=snakemake.input.correlators)  # noqa: F821
write_dataset(out, snakemake.output[0], config={"fit": fit, "phi": list(snakemake.params.phi)},  # noqa: F821
              history="snakemake rule toy_model_fit")
log.info("wrote %s", snakemake.output[0])  # noqa: F821
