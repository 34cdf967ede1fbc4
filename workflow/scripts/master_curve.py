"""Snakemake adapter: master-curve analysis of one flow-curve dataset -> results/analysis/master_curve/<stem>.nc."""

from granflow.analysis.master_curve import master_curve_dataset
from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "master_curve")  # noqa: F821 (injected by Snakemake)
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
settings = snakemake.params.settings  # noqa: F821
flow = read_dataset(snakemake.input[0])  # noqa: F821
flow = flow.sel(phi=snakemake.params.phi, method="nearest", tolerance=1e-9)  # noqa: F821 (the scene's phi only)
ok = flow["converged"].astype(bool) & flow["bagnold_converged"].astype(bool)
n_bad = int((~ok).sum())
if n_bad:
    log.warning("%d of %d samples not converged: left out (NaN)", n_bad, ok.size)
data = flow[["pe", "mu", "pe_max", "mu_max"]].copy()
data["mu"] = flow["mu"].where(ok)
fit_range = settings.get("fit_range")
out = master_curve_dataset(data, fit_range=tuple(fit_range) if fit_range else None,
                           threshold=float(settings.get("threshold", 0.05)))
out["converged"] = flow["converged"]
out["pe_max"] = flow["pe_max"]
out["mu_max"] = flow["mu_max"]
out = out.assign_coords(eps=flow["eps"])
out.attrs.update({k: v for k, v in flow.attrs.items() if k.startswith(("switch_", "grid_", "solver_", "accuracy_"))})
out.attrs.update(effect=flow.attrs.get("effect", ""), flow_curves=snakemake.input[0],  # noqa: F821
                 title=f"granflow master-curve analysis of {snakemake.input[0]}")  # noqa: F821
log.info("x0_global = %.4g +- %.2g; collapse range [%.3f, %.3f] (threshold %g); metric per phi %s",
         float(out.x0_global), float(out.x0_global_err), out.attrs["collapse_phi_min"], out.attrs["collapse_phi_max"],
         out.attrs["threshold"], dict(zip(out.phi.values.round(3).tolist(), out.collapse_metric.values.round(4).tolist())))
write_dataset(out, snakemake.output[0], config={"input": snakemake.input[0], "phi": list(snakemake.params.phi), **settings},  # noqa: F821
              history="snakemake rule master_curve")
log.info("wrote %s", snakemake.output[0])  # noqa: F821
