"""Snakemake adapter: evaluate one gas model over its grid and write results/kinetic/<model>.nc."""

import time

import numpy as np

from granflow.api import sweep
from granflow.io import write_dataset
from granflow.presets import CLOSED_FORM
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "kinetic_model")  # noqa: F821 (injected by Snakemake)
model = snakemake.wildcards.model  # noqa: F821
grid = snakemake.params.grid  # noqa: F821
phi, eps = np.asarray(grid["phi"]), np.asarray(grid["eps"])
log.info("model %s: %d phi x %d eps x conventions %s", model, phi.size, eps.size, grid["conventions"])
start = time.perf_counter()
ds = sweep(model, phi, eps, conventions=grid["conventions"])
ds.attrs["title"] = f"granflow gas model {model}: every convention and variant on the (eps, phi) grid"
ds.attrs.update(CLOSED_FORM)  # no numerical knob: accuracy_preset none
log.info("evaluated %s in %.2f s: %s", model, time.perf_counter() - start, dict(ds.sizes))
for name, var in ds.data_vars.items():
    n_bad = int((~np.isfinite(var.values)).sum()) if var.dtype.kind == "f" else 0
    if n_bad:
        log.warning("%s: %d of %d values are not finite", name, n_bad, var.size)
statuses = dict(zip(*np.unique(ds["status"].values, return_counts=True)))
log.info("statuses %s", statuses)
if set(statuses) - {"closed_form", "undefined"}:
    log.warning("points whose closed form means nothing (granflow.kinetic.status): %s", statuses)
write_dataset(ds, snakemake.output[0], config={"model": model, **grid},  # noqa: F821
              history=f"snakemake rule kinetic_model, model={model}")
log.info("wrote %s", snakemake.output[0])  # noqa: F821
