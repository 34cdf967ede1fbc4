"""Snakemake adapter: driven DEM states -> flow curves, the driving check, or the versioned flow-curve file."""

from granflow.dem.flow_curve import driving_check, flow_curve_dataset, flow_reference
from granflow.dem.reference import load as load_grains
from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

rule = snakemake.rule  # noqa: F821 (injected by Snakemake)
log = configure_logging(snakemake.log[0], rule)  # noqa: F821
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
if rule == "dem_flow_assemble":
    ds = flow_curve_dataset([read_dataset(p) for p in snakemake.input], load_grains())  # noqa: F821
    log.info("flow curves eps=%g: %d of %d states steady and homogeneous", float(ds.eps),
             int((ds["steady"] & ds["homogeneous"]).sum()), ds["steady"].size)
elif rule == "dem_driving_check":
    ds = driving_check([read_dataset(p) for p in snakemake.input.curves],  # noqa: F821
                       [read_dataset(p) for p in snakemake.input.checks], snakemake.params.nominal)  # noqa: F821
    log.info("driving check: %d of %d runs within 2 combined errors of the nominal flow curve",
             int(ds["within_error"].sum()), int(ds["within_error"].notnull().sum()))
else:
    ds = flow_reference([read_dataset(p) for p in snakemake.input.curves],  # noqa: F821
                        read_dataset(snakemake.input.check[0]) if snakemake.input.check else None)  # noqa: F821
write_dataset(ds, snakemake.output[0], history=f"snakemake rule {rule}")  # noqa: F821
log.info("wrote %s", snakemake.output[0])  # noqa: F821
