"""Snakemake adapter: the liquid-gas transitions (maxima of the GITT Bagnold mu) -> results/analysis/transitions_liquid_gas.nc."""

from granflow.analysis.liquid_gas import liquid_gas_transition
from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.presets import inherited
from granflow.progress import configure_logging

smk = snakemake  # noqa: F821 (injected by Snakemake)
log = configure_logging(smk.log[0], "liquid_gas_transition")
check_inputs(smk.input)  # a corrupt input is named and moved aside: the next run rebuilds it
inputs = dict(zip(smk.params.stems, smk.input))  # dataset stem -> path
datasets = {stem: read_dataset(path) for stem, path in inputs.items()}
out = liquid_gas_transition(datasets)
out.attrs.update(inherited(*(ds.attrs for ds in datasets.values())))  # the accuracy record of the inputs
for i in range(out.sizes["dataset"]):
    row = out.isel(dataset=i)
    log.info("%s: phi_max = %.4f, mu_max = %.4f, status %d, %d converged points on [%.3g, %.3g]",
             str(row.dataset.values), float(row.phi_max), float(row.mu_max), int(row.status), int(row.n_points),
             float(row.phi_lo), float(row.phi_hi))
write_dataset(out, smk.output[0], config={"inputs": inputs}, history="snakemake rule liquid_gas_transition")
log.info("wrote %s", smk.output[0])
