"""Loading LAMMPS (PyPI ``lammps``) without any environment variable set by hand.

The PyPI build of LAMMPS links against ``libmpi.so.12``, which the ``mpich`` wheel installs into the
environment's ``lib/`` directory: a location the dynamic loader does not search. :func:`open_lammps`
loads that library first (``RTLD_GLOBAL``, so LAMMPS resolves its MPI symbols against it), then
creates a LAMMPS instance with no log file and no screen output.
"""

from __future__ import annotations

import ctypes
import os
import sysconfig
from functools import lru_cache

__all__ = ["open_lammps", "lammps_version", "DemUnavailable"]


class DemUnavailable(ImportError):
    """LAMMPS (the ``dem`` extra) is not installed or cannot be loaded."""


@lru_cache(maxsize=1)
def _preload_mpi() -> str | None:
    """Load the mpich wheel's ``libmpi.so.12`` globally if it is there; return its path."""
    for root in {sysconfig.get_path("data"), os.path.dirname(os.path.dirname(sysconfig.get_path("stdlib")))}:
        path = os.path.join(root, "lib", "libmpi.so.12")
        if os.path.exists(path):
            ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
            return path
    return None


def open_lammps():
    """A fresh ``lammps.lammps`` instance (no log file, no screen output, no citation note), one OpenMP
    thread per MPI rank (the ranks are the parallelism of a DEM job).

    Raises
    ------
    DemUnavailable
        If the ``lammps`` or ``mpich`` package is missing (``pip install -e ".[dem]"``).
    """
    _preload_mpi()
    # One OpenMP thread per MPI rank: LAMMPS reads OMP_NUM_THREADS when an instance is created, and
    # Snakemake sets it to a job's `threads`, which for a DEM job are its MPI ranks. Two ranks of two
    # threads each on two cores spin in OpenMP's barriers: 8.5 times slower (docs/dem.md §6).
    os.environ["OMP_NUM_THREADS"] = "1"
    try:
        from lammps import lammps
    except ImportError as err:                      # pragma: no cover - depends on the install
        raise DemUnavailable('LAMMPS is not installed: pip install -e ".[dem]"') from err
    try:
        return lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    except OSError as err:                          # pragma: no cover - depends on the install
        raise DemUnavailable(f"LAMMPS could not be loaded ({err}); is the mpich package installed?") from err


@lru_cache(maxsize=1)
def lammps_version() -> str:
    """The LAMMPS version date (e.g. ``"20250722"``), as recorded in the DEM datasets."""
    lmp = open_lammps()
    try:
        return str(lmp.version())
    finally:
        lmp.close()
