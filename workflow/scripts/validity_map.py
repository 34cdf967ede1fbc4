"""Snakemake adapter: the model datasets and the DEM reference -> results/analysis/validity_map.nc."""

from granflow.dem.agreement import summary_lines, validity_map
from granflow.dem.comparison import model_curves
from granflow.dem.reference import load
from granflow.io import check_inputs, write_dataset
from granflow.progress import configure_logging

smk = snakemake  # noqa: F821 (injected by Snakemake)
log = configure_logging(smk.log[0], "validity_map")
check_inputs(smk.input)  # a corrupt input is named and moved aside: the next run rebuilds it
inputs = {float(eps): dict(paths) for eps, paths in smk.params.inputs.items()}
curves = {eps: model_curves(paths, eps) for eps, paths in inputs.items()}
for eps, found in curves.items():
    log.info("eps = %g: %d model curves (%s)", eps, len(found), ", ".join(found))
out = validity_map(load(), curves)
for line in summary_lines(out, 0.05) + summary_lines(out, 0.20):
    log.info("%s", line)
write_dataset(out, smk.output[0], config={"inputs": {f"{e:g}": p for e, p in inputs.items()}},
              history="snakemake rule validity_map")
log.info("wrote %s", smk.output[0])
