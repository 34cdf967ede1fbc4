"""The versioned DEM reference: the simulated Bagnold states the reproduction draws without running LAMMPS.

``src/granflow/data/dem_reference.nc`` (a few kB, in the repository) holds, per (eps, phi), the
production-box states of the DEM study with their standard errors, flags and protocol, and the
size study (dims box, phi at its eps). ``snakemake -j2 dem`` regenerates it (rule ``dem_reference``,
:mod:`granflow.dem.reference_build`); :func:`load` opens it; ``tests/dem/test_reference.py`` checks a short
fresh run against it. A driven LAMMPS run reads it (its Pe_max and Bagnold stress), so this module is
part of the runs' rerun hash; the building of the file is not. Cheap to import (xarray is loaded by
:func:`load`): the workflow reads :func:`path` at parse time.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

from .. import package_data

if TYPE_CHECKING:  # pragma: no cover - annotations only: the paths are read at parse time, without xarray
    import xarray as xr

__all__ = ["load", "path", "flow_path", "load_flow"]


def path():
    """Location of the reference file inside the installed package."""
    return package_data.path("dem_reference.nc")


@lru_cache(maxsize=1)
def load() -> xr.Dataset:
    """The DEM reference as an in-memory Dataset (dims ``eps``, ``phi``; size study on ``box``).

    ``pe`` is the simulated Bagnold Peclet number Pe_max; ``valid`` marks the steady, homogeneous,
    size-converged states the verdicts use (docs/dem.md §5, §9).
    """
    return package_data.load("dem_reference.nc")


def flow_path():
    """Location of the versioned flow curves below the Bagnold point (:mod:`granflow.dem.flow_curve`)."""
    return package_data.path("dem_flow_curves.nc")


@lru_cache(maxsize=1)
def load_flow() -> xr.Dataset | None:
    """The simulated flow curves (dims ``eps``, ``phi``, ``ratio``; ``snakemake -j2 dem_flow``), or None if absent."""
    return package_data.load("dem_flow_curves.nc", missing_ok=True)
