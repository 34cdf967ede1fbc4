"""Snakemake adapter: the stress split (granflow.studies.stress_split) of one GITT reading, or the readings assembled
-> results/analysis/stress_split/<reading>.nc, results/analysis/stress_split.nc."""

import xarray as xr

from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

smk = snakemake  # noqa: F821 (injected by Snakemake)
log = configure_logging(smk.log[0], f"stress_split.{smk.rule}")
check_inputs(smk.input)  # a corrupt input is named and moved aside: the next run rebuilds it
job = dict(smk.params.job)
if smk.rule == "stress_split_reading":
    from granflow.dem.reference import load
    from granflow.gitt.rheology import Accuracy
    from granflow.studies.stress_split import stress_split

    log.info("GITT %s at the simulated states, accuracy %s, switches %s", job["reading"], job["accuracy"], job["switches"])
    ds = stress_split(load(), [job["reading"]], job["switches"], Accuracy.from_dict(job["accuracy"]))
    bad = int((~ds["gitt_converged"].values & ds["valid"].values[None]).sum())
    log.info("%d of %d solves converged", int(ds["valid"].sum()) - bad, int(ds["valid"].sum()))
    write_dataset(ds, smk.output[0], config=job, history="snakemake rule stress_split_reading")
else:
    parts = [read_dataset(p) for p in smk.input]
    gitt = [v for v in parts[0].data_vars if "reading" in parts[0][v].dims]
    out = parts[0].drop_vars(gitt).merge(xr.concat([p[gitt] for p in parts], dim="reading")).sel(reading=job["readings"])
    out.attrs = parts[0].attrs
    for r in out.reading.values:
        ratio = (out["gitt_tau"].sel(reading=r) / out["dem_tau"]).values
        log.info("%s: GITT tau / simulated tau from %.3g to %.3g", r, float(ratio[ratio == ratio].min()),
                 float(ratio[ratio == ratio].max()))
    write_dataset(out, smk.output[0], config=job, history="snakemake rule stress_split")
log.info("wrote %s", smk.output[0])
