"""Parse-time reads of the versioned result files: the settings a file was computed at (netCDF4, no xarray).

A versioned file written by a workflow job (:func:`granflow.io.write_dataset`) carries that job's settings in
its ``config_yaml`` attribute.  A rule that reads such a file instead of recomputing it may do so only at the
settings it was computed at: :func:`computed_at` says whether they are the settings of this parse.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

__all__ = ["job_settings", "computed_at"]


def job_settings(path: str | Path) -> dict | None:
    """The job settings stored in a versioned file (its ``config_yaml`` attribute), None if the file is absent."""
    path = Path(path)
    if not path.exists():
        return None
    import netCDF4
    import yaml

    with netCDF4.Dataset(path) as ds:
        text = ds.getncattr("config_yaml") if "config_yaml" in ds.ncattrs() else ""
    return yaml.safe_load(text) or {}


def computed_at(path: str | Path, settings: Mapping, keys) -> bool:
    """Whether the file at ``path`` exists and was computed with ``settings[k]`` for every ``k`` of ``keys``."""
    stored = job_settings(path)
    return stored is not None and all(stored.get(k) == settings.get(k) for k in keys)
