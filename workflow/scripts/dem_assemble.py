"""Snakemake adapter: DEM states -> results/dem/bagnold_eps<eps>.nc (along phi) or stiffness_eps<eps>.nc."""

from granflow.dem.steady_state import assemble_states, resummarise, stiffness_check
from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "dem_assemble")  # noqa: F821 (injected by Snakemake)
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
output = snakemake.output[0]  # noqa: F821
if "nominal" in snakemake.input.keys():  # noqa: F821
    ds = stiffness_check(resummarise(read_dataset(snakemake.input.nominal)),  # noqa: F821
                         [resummarise(read_dataset(p)) for p in snakemake.input.stiff])  # noqa: F821
    for kn in ds.kn.values[1:]:
        one = ds.sel(kn=kn)
        log.info("stiffness check kn=%g: |Delta mu| = %.4g, combined error %.4g, within error: %s", kn,
                 float(one["mu_difference"]), float(one["mu_difference_err"]), bool(one["within_error"]))
else:
    ds = assemble_states([read_dataset(p) for p in snakemake.input])  # noqa: F821
    log.info("assembled %d states; %d homogeneous, %d steady", ds.sizes["phi"], int(ds["homogeneous"].sum()),
             int(ds["steady"].sum()))
write_dataset(ds, output, history=f"snakemake rule {snakemake.rule}")  # noqa: F821
log.info("wrote %s", output)
