"""Snakemake adapter: nominal and variant states of the knob phi -> results/dem/knobs.nc."""

from granflow.dem.knobs import knob_study
from granflow.io import read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "dem_knobs")  # noqa: F821 (injected by Snakemake)
names = list(snakemake.params.variants)  # noqa: F821
nominal = [read_dataset(p) for p in snakemake.input.nominal]  # noqa: F821
variant_states = [read_dataset(p) for p in snakemake.input.variants]  # noqa: F821
variants = {}
for name, state in zip(names, variant_states):
    variants.setdefault(name, []).append(state)
size = read_dataset(snakemake.input.size_study[0]) if snakemake.input.size_study else None  # noqa: F821
ds = knob_study(nominal, variants, size)
log.info("knob study: %d settings x %d phi", ds.sizes["setting"], ds.sizes["phi"])
write_dataset(ds, snakemake.output[0], history="snakemake rule dem_knobs")  # noqa: F821
