"""Snakemake adapter: concatenate the phi slabs of one GITT dataset -> results/gitt/<run>/<stem>.nc."""

from granflow.io import check_inputs, write_dataset
from granflow.progress import configure_logging
from granflow.pipeline.slabs import combine_slabs

log = configure_logging(snakemake.log[0], "gitt_assemble")  # noqa: F821 (injected by Snakemake)
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
dataset = snakemake.params.dataset  # noqa: F821
paths = list(snakemake.input)  # noqa: F821
ds = combine_slabs(paths)
ds.attrs["title"] = f"granflow GITT {dataset['run']} dataset {dataset['stem']}"
ds.attrs["slabs"] = ", ".join(paths)
log.info("assembled %d slab(s) of %s: %s; %d of %d points converged", len(paths), dataset["stem"], dict(ds.sizes),
         int(ds["converged"].sum()), ds["converged"].size)
write_dataset(ds, snakemake.output[0], config=dataset,  # noqa: F821
              history=f"snakemake rule gitt_assemble, {len(paths)} slab(s) of {dataset['stem']}")
log.info("wrote %s", snakemake.output[0])  # noqa: F821
