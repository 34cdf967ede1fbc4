"""Snakemake adapter: DEM states + model datasets -> results/dem/comparison_eps<eps>.{nc,csv}."""

import xarray as xr

from granflow.claims import write_claims_csv
from granflow.dem.comparison import comparison_table, model_curves
from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "dem_compare")  # noqa: F821 (injected by Snakemake)
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
eps = float(snakemake.wildcards.eps)  # noqa: F821
paths = {k: v for k, v in snakemake.input.items() if k != "dem"}  # noqa: F821
dem = read_dataset(snakemake.input.dem)  # noqa: F821
curves = model_curves(paths, eps)
table = comparison_table(dem, curves)
for key, result, value in zip(table.key.values, table.result.values, table.value.values):
    log.info("%s: %s (%.4g)", key, result, value)
stacked = xr.concat([c.expand_dims(model=[name]) for name, c in curves.items()], dim="model", join="outer")
stacked["mu"].attrs = {"long_name": "effective friction mu of the model at Pe_max", "units": "1"}
stacked["pe"].attrs = {"long_name": "Bagnold Peclet number Pe_max of the model", "units": "1"}
stacked["phi"].attrs = {"long_name": "packing fraction", "units": "1"}
out = xr.merge([stacked, table], combine_attrs="override")
out.attrs = {"title": f"granflow DEM against the models, eps = {eps:g}", **table.attrs}
write_dataset(out, snakemake.output[0], config={"eps": eps, "inputs": dict(paths)},  # noqa: F821
              history="snakemake rule dem_compare")
write_claims_csv(table, snakemake.output[1])  # noqa: F821
log.info("wrote %s", ", ".join(snakemake.output))  # noqa: F821
