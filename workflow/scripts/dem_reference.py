"""Snakemake adapter: production datasets + size study -> the versioned reference src/granflow/data/dem_reference.nc."""

from granflow.dem.reference_build import build
from granflow.io import read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "dem_reference")  # noqa: F821 (injected by Snakemake)
size = read_dataset(snakemake.input.size_study[0]) if snakemake.input.size_study else None  # noqa: F821
ds = build([read_dataset(p) for p in snakemake.input.production], size)  # noqa: F821
log.info("reference: eps %s, %d valid states of %d", ds.eps.values.tolist(), int(ds["valid"].sum()), ds["valid"].size)
write_dataset(ds, snakemake.output[0], config={"dem": dict(snakemake.config["dem"])},  # noqa: F821
              history="snakemake rule dem_reference")
