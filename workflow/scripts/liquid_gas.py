"""Snakemake adapter of the liquid-gas study (granflow.studies.mechanism, granflow.studies.reconstructions).

Rules mu_decomposition, reconstruction (one reconstruction), reconstructions (assemble, with the stored readings,
+ summary), reconstructions_stored (the versioned readings) and liquid_gas_flow_curves (figMas85 flow curves and master-curve x0 per reconstruction).
"""

import numpy as np
import xarray as xr

from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

rule = snakemake.rule  # noqa: F821 (injected by Snakemake)
log = configure_logging(snakemake.log[0], f"liquid_gas.{rule}")  # noqa: F821
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
job = dict(snakemake.params.job)  # noqa: F821
threads = int(snakemake.threads)  # noqa: F821
scheduler = "synchronous" if threads == 1 else "threads"


def _accuracy(job):
    from granflow.gitt.rheology import Accuracy

    acc = Accuracy.from_dict(job["accuracy"])
    return acc, acc.pe_max_rtol


if rule == "mu_decomposition":
    from granflow.studies.mechanism import mechanism_dataset
    from granflow.gitt.switches import Switches

    acc, rtol = _accuracy(job)
    log.info("mechanism at eps %s, phi %s, switches %s", job["eps"], job["phi"], job["switches"])
    printed = read_dataset(snakemake.input.bagnold).sel(reconstruction="printed")  # noqa: F821 (the same chains)
    ds = mechanism_dataset(job["phi"], job["eps"], Switches(**job["switches"]), acc, rtol, scheduler, threads,
                           bagnold=printed)
    bad = int((~ds.converged).sum())
    if bad:
        log.warning("%d of %d points did not converge (NaN in the mechanism variables)", bad, ds.converged.size)
    write_dataset(ds, snakemake.output[0], config=job, history="snakemake rule mu_decomposition",  # noqa: F821
                  title="granflow GITT mechanism of the Bagnold friction")
elif rule in ("reconstruction", "reconstruction_extra"):
    from granflow.studies.reconstructions import study

    acc, rtol = _accuracy(job)
    name = job["reconstruction"]
    log.info("reconstruction %s at eps %s, phi %s (base switches %s)", name, job["eps"], job["phi"], job["switches"])
    ds = study([name], job["phi"], job["eps"], acc, job["switches"], rtol, scheduler, threads)
    for e in ds.eps.values:
        mu = ds.mu.sel(reconstruction=name, eps=e)
        log.info("eps=%g mu(phi) = %s", e, dict(zip(ds.phi.values.round(3).tolist(), mu.values.round(4).tolist())))
    write_dataset(ds, snakemake.output[0], config=job, history="snakemake rule reconstruction",  # noqa: F821
                  title=f"granflow GITT Bagnold mu(phi), reconstruction {name}")
elif rule in ("reconstructions", "reconstructions_extra", "reconstructions_stored"):
    from granflow.studies.reconstructions import label_coordinates, load_stored, summary, with_stored

    parts = []
    for path in snakemake.input:  # noqa: F821
        part = read_dataset(path)
        if "points_per_block" not in part.coords:  # written before per-reconstruction solver settings existed
            part = part.assign_coords(points_per_block=("reconstruction", [int(part.attrs["solver_points_per_block"])]))
        parts.append(part)
    ds = xr.concat(parts, dim="reconstruction")
    if rule == "reconstructions_stored":   # the versioned readings: the Bagnold points only, the summary is the study's
        write_dataset(label_coordinates(ds), snakemake.output[0], config=job,  # noqa: F821
                      history="snakemake rule reconstructions_stored (snakemake -j2 liquid_gas_stored)",
                      title="granflow GITT reconstruction readings read by rule all (docs/liquid_gas.md §5)")
    else:
        if job.get("stored"):
            log.info("readings from the versioned file (docs/liquid_gas.md §5): %s", ", ".join(job["stored"]))
            ds = with_stored(ds, load_stored(), job["names"])
        ds = label_coordinates(ds.merge(summary(ds)))
        for name in ds.reconstruction.values:
            for e in ds.eps.values:
                s = ds.sel(reconstruction=name, eps=e)
                log.info("%s eps=%g: largest mu %.3f at phi %.3f (interior %s), mu < 1: %s, mu(I) mu1 %.3g mu2 %.3g",
                         name, e, float(s.mu_max), float(s.phi_max), bool(s.interior_maximum), bool(s.mu_below_1),
                         float(s.mu1), float(s.mu2))
        write_dataset(ds, snakemake.output[0], config={"inputs": list(snakemake.input), **job},  # noqa: F821
                      history="snakemake rule reconstructions", title="granflow GITT reconstruction study")
elif rule == "liquid_gas_flow_curves":
    from granflow.analysis.master_curve import master_curve_dataset
    from granflow.gitt.flowcurve import flow_curves
    from granflow.studies.reconstructions import reconstruction_accuracy, reconstruction_switches

    if not job:
        raise ValueError("liquid_gas.flow is not set in config.yaml")
    acc, rtol = _accuracy(job)
    names, rows = job["reconstructions"], []
    for name in names:
        flow = flow_curves(job["flow_phi"], job["flow_eps"], np.asarray(job["ratios"]), "full",
                           reconstruction_switches(name, job["switches"]), reconstruction_accuracy(name, acc), rtol,
                           scheduler, threads)
        ok = flow.converged.astype(bool) & flow.bagnold_converged.astype(bool)
        data = flow[["pe", "mu", "pe_max", "mu_max"]].copy()
        data["mu"] = flow.mu.where(ok)
        mc = master_curve_dataset(data, threshold=job["threshold"])
        row = xr.Dataset({"mu": flow.mu, "pe": flow.pe, "converged": flow.converged, "x0": mc.x0,
                          "x0_global": mc.x0_global, "collapse_metric": mc.collapse_metric,
                          "collapse_phi_min": ((), mc.attrs["collapse_phi_min"]),
                          "collapse_phi_max": ((), mc.attrs["collapse_phi_max"])})
        log.info("%s: x0_global %.4g, collapse range [%.3f, %.3f]", name, float(mc.x0_global),
                 mc.attrs["collapse_phi_min"], mc.attrs["collapse_phi_max"])
        rows.append(row.drop_vars("eps", errors="ignore"))
    ds = xr.concat(rows, dim="reconstruction").assign_coords(reconstruction=names)
    meta = {"x0": ("per-phi Pe0/Pe_max", "master-curve fit of eqMupe per phi (granflow.analysis.master_curve)"),
            "x0_global": ("global Pe0/Pe_max", "single x0 of the collapse (figMas85)"),
            "collapse_phi_min": ("lower end of the collapse range", "longest phi run with metric <= threshold"),
            "collapse_phi_max": ("upper end of the collapse range", "longest phi run with metric <= threshold"),
            "collapse_metric": ("collapse metric", "ln-x weighted RMS of ln(y/y_master)")}
    for k, (ln, d) in meta.items():
        ds[k].attrs.update(units="1", long_name=ln, description=d)
    ds.attrs["eps"] = job["flow_eps"]
    write_dataset(ds, snakemake.output[0], config=job, history="snakemake rule liquid_gas_flow_curves",  # noqa: F821
                  title="granflow GITT reconstructions: figMas85 flow curves and master-curve x0")
else:
    raise ValueError(f"liquid_gas.py does not serve rule {rule}")
log.info("wrote %s", snakemake.output[0])  # noqa: F821
