"""Snakemake adapter: concatenate the phi slabs of one GITT dataset -> results/gitt/<run>/<stem>.nc."""

import xarray as xr

from granflow.io import read_dataset, write_dataset
from granflow.mct.timedoubling import shared_times
from granflow.progress import configure_logging

#: per-file provenance of the slabs: replaced by the assembled file's own.
_SLAB_ATTRS = ("title", "history", "config_sha256", "config_yaml", "creation_time", "git_commit", "software_versions")


def combine_slabs(paths) -> xr.Dataset:
    """Load the slabs and combine them by phi (``join="exact"``: every other coordinate must agree).

    Correlator slabs share the time-doubling grid of their settings but stop at different times:
    each is first put on the longest grid (NaN after its own last time, as within one slab).
    """
    slabs = [read_dataset(p) for p in paths]
    if "t" in slabs[0].dims:
        longest = shared_times(s["t"].values for s in slabs)
        slabs = [s.assign_coords(t=longest[: s.sizes["t"]]).reindex(t=longest) for s in slabs]
    for s in slabs:
        for key in _SLAB_ATTRS:
            s.attrs.pop(key, None)
    return xr.combine_by_coords(slabs, join="exact", combine_attrs="drop_conflicts")


log = configure_logging(snakemake.log[0], "gitt_assemble")  # noqa: F821 (injected by Snakemake)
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
