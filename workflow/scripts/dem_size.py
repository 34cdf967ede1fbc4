"""Snakemake adapter: the assembled datasets of each box -> results/dem/size_eps<eps>.nc."""

from granflow.dem.size import size_study
from granflow.io import read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "dem_size")  # noqa: F821 (injected by Snakemake)
ds = size_study([read_dataset(p) for p in snakemake.input], float(snakemake.config["dem"]["box"]))  # noqa: F821
for phi in ds.phi.values:
    one = ds.sel(phi=phi)
    log.info("phi=%g: mu per box %s, mu_inf %.4f +- %.4f, shift %.1f errors; converged %s", phi,
             [round(float(v), 4) for v in one["mu"].values], float(one["mu_inf"]), float(one["mu_inf_err"]),
             float(one["mu_size_shift"]), bool(one["size_converged"]))
write_dataset(ds, snakemake.output[0], history="snakemake rule dem_size_study")  # noqa: F821
