"""Snakemake adapter: quiescent MCT correlators of every MCT scene -> results/mct/quiescent_correlators.nc."""

import numpy as np

from granflow.api import evaluate
from granflow.io import write_dataset
from granflow.mct.model import label_elastic
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "mct_quiescent")  # noqa: F821 (injected by Snakemake)
grid = snakemake.params.grid  # noqa: F821
accuracy = grid["accuracy"]
phi, d = np.asarray(grid["phi"]), np.asarray(grid["d"])
log.info("quiescent MCT: phi %s x d %s, settings %s", phi.tolist(), d.tolist(), accuracy)
ds = label_elastic(evaluate("mct", phi=phi, d=d, **accuracy), grid["elastic_d"])
ds.attrs["title"] = "granflow quiescent granular MCT correlators (scene quiescent_correlators)"
log.info("statuses %s", dict(zip(*np.unique(ds["status"].values, return_counts=True))))
write_dataset(ds, snakemake.output[0], config=grid,  # noqa: F821
              history="snakemake rule mct_quiescent")
log.info("wrote %s", snakemake.output[0])  # noqa: F821
