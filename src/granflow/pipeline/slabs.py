"""Assembling a dataset from the per-job phi slabs it was computed in (the ``gitt_assemble`` rule).

Each slab is a complete dataset over a few phi values; :func:`combine_slabs` joins them by phi with
``xr.combine_by_coords(join="exact")`` (every other coordinate must agree).  Correlator slabs share the
time-doubling grid of their settings but stop at different times: each is first put on the longest grid
(NaN after its own last time, as within one slab), keeping the attributes of ``t``.
"""

from __future__ import annotations

import xarray as xr

from ..io import read_dataset
from ..mct.timedoubling import shared_times

__all__ = ["combine_slabs", "SLAB_ATTRS"]

#: per-file provenance of the slabs: replaced by the assembled file's own.
SLAB_ATTRS = ("title", "history", "config_sha256", "config_yaml", "creation_time", "git_commit", "software_versions")


def combine_slabs(slabs) -> xr.Dataset:
    """Combine slab datasets (or paths to them) by phi; the slabs' own provenance attributes are dropped."""
    slabs = [read_dataset(s) if not isinstance(s, xr.Dataset) else s.copy() for s in slabs]
    if "t" in slabs[0].dims:
        longest = shared_times(s["t"].values for s in slabs)
        t_attrs = dict(slabs[0]["t"].attrs)
        slabs = [s.assign_coords(t=longest[: s.sizes["t"]]).reindex(t=longest).assign_coords(t=("t", longest, t_attrs))
                 for s in slabs]
    for s in slabs:
        for key in SLAB_ATTRS:
            s.attrs.pop(key, None)
    return xr.combine_by_coords(slabs, join="exact", combine_attrs="drop_conflicts")
