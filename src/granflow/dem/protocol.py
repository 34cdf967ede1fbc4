"""The protocol of one sheared LAMMPS run and the record of its output (docs/dem.md §2).

* :class:`ShearProtocol`: the numerical and protocol parameters (box, stiffness, time step, strains,
  sampling, seed); its defaults are the production protocol of the knob study (docs/dem.md §10).
  :mod:`granflow.dem.validity` reads them from this module's source, without importing it.
* :func:`n_particles`: ``N = round(phi L^3 / (pi/6))`` spheres of unit diameter in the cubic box of
  edge ``L``.
* :func:`target_shear_rate`: ``gammadot = Pe_E omega_c(T = 1)``, with the Enskog-only Bagnold estimate
  ``Pe_E = sqrt(4 Gamma_d / (5 eta*_E))`` (:func:`granflow.gitt.bagnold.pe_max_enskog`, docs/physics.md
  §4.6, with d = 1 - eps) and the Enskog collision frequency ``omega_c = 24 phi chi_CS / sqrt(pi)`` at T = 1
  (:func:`granflow.mct.dynamics.collision_frequency`): the shear rate whose Bagnold temperature is of
  order 1. In the hard-sphere limit the Bagnold state does not depend on it (T ~ gammadot^2): it fixes the
  unit of temperature only.
* :class:`ShearRun`: the per-chunk series and per-snapshot profiles of a run, and their netCDF form
  (:meth:`ShearRun.to_dataset`, :meth:`ShearRun.from_dataset`), so that the analysis
  (:mod:`granflow.dem.steady_state`) can be redone from a state file.

The run itself, and the protocol step by step, is :func:`granflow.dem.shear.run_shear`.

Units: sigma = m = 1 (LAMMPS lj units, grain density 6/pi); lengths in sigma, stiffness in m/t^2,
temperatures in m sigma^2/t^2, pressures in m/(sigma t^2), powers per volume in m/(sigma t^3); each
series of :class:`ShearRun` carries its units in its netCDF attributes.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import ClassVar

import numpy as np
import xarray as xr

__all__ = ["ShearProtocol", "ShearRun", "n_particles", "target_shear_rate", "GRAIN_DENSITY"]

#: mass density of the grains, m / (pi sigma^3 / 6) with sigma = m = 1.
GRAIN_DENSITY = 6.0 / math.pi


@dataclass(frozen=True)
class ShearProtocol:
    """Numerical and protocol parameters of one sheared run (docs/dem.md).

    The defaults are the production protocol, chosen from the knob study (docs/dem.md §10): kn = 4e5 (2e5
    failed the stiffness check at phi = 0.58), 50 steps per contact, the L = 10 box (size-converged where the
    states are homogeneous), 8 + 24 strain units.

    Attributes
    ----------
    box : float
        Box edge L in sigma.
    kn : float
        Normal stiffness in m/t^2 (with T ~ 1, the dimensionless stiffness kn sigma^2/T).
    steps_per_contact : int
        Time steps per binary contact duration t_c.
    transient_strain, sample_strain : float
        Strain of the run before and after the nominal end of the transient (the MSER rule decides
        the actual start of the steady state).
    max_extensions : int
        How often a run whose temperature is not yet stationary
        (:func:`~granflow.dem.stationarity.mser_truncation`) is extended by ``sample_strain``.
    chunk_strain : float
        Strain per sample (chunk).
    snapshots_per_chunk : int or None
        Snapshots per chunk for the profiles and the dissipation rate. None: enough for about 20
        contacts per chunk, at most 10 (a snapshot sees about ``N omega_c t_c / 2`` contacts at T = 1:
        0.2 at phi = 0.05, 150 at phi = 0.55).
    insert_phi : float
        Packing fraction of the random insertion; denser states are compressed from it.
    compress_time : float
        Duration of the compression (units sigma sqrt(m/T)).
    start_temperature : float
        Temperature of the initial velocities and of the compression thermostat. The Bagnold state at
        the chosen shear rate has T ~ 0.5-0.8 (docs/dem.md §7): starting near it shortens the transient,
        which matters at eps -> 1 where T relaxes over a strain ~ 1/sqrt(1 - eps^2).
    bins : int
        Number of y bins of the homogeneity profiles.
    n_blocks : int
        Blocks of the error estimate.
    seed : int
        Random seed of insertion and initial velocities.
    density_tolerance, velocity_tolerance : float
        Homogeneity thresholds (:func:`~granflow.dem.sampling.homogeneity`).
    """

    box: float = 10.0
    kn: float = 4.0e5
    steps_per_contact: int = 50
    transient_strain: float = 8.0
    sample_strain: float = 24.0
    max_extensions: int = 2
    chunk_strain: float = 0.1
    snapshots_per_chunk: int | None = None
    insert_phi: float = 0.3
    compress_time: float = 5.0
    start_temperature: float = 0.6
    bins: int = 5
    n_blocks: int = 10
    seed: int = 12345
    density_tolerance: float = 0.15
    velocity_tolerance: float = 0.05

    def as_attrs(self) -> dict:
        """netCDF attributes ``protocol_<name>``."""
        return {f"protocol_{k}": v for k, v in asdict(self).items()}


@dataclass
class ShearRun:
    """Raw output of one run: per-chunk series and per-snapshot profiles.

    Attributes
    ----------
    phi, eps, gammadot : float
        State and imposed shear rate.
    n : int
        Number of particles.
    volume : float
        Box volume.
    strain : ndarray (chunks,)
        Strain at the end of each chunk.
    temperature : ndarray (chunks,)
        Chunk mean of the granular temperature.
    pressure_kinetic, pressure_contact : ndarray (chunks, 6)
        Chunk means of the kinetic and contact pressure tensors (xx, yy, zz, xy, xz, yz), LAMMPS sign
        convention (pressure = minus stress).
    dissipation : ndarray (chunks,)
        Dashpot power per volume at the snapshots' full-step velocities
        (:func:`~granflow.dem.energy.dissipation_rate`), mean of the chunk's snapshots.
    dissipation_integrator : ndarray (chunks,)
        Dashpot power per volume the integrator removes
        (:func:`~granflow.dem.energy.integrator_dissipation_rate`), mean of the chunk's snapshots.
    energy : ndarray (chunks,)
        Peculiar kinetic plus spring energy per volume at the end of the chunk
        (:func:`~granflow.dem.energy.mechanical_energy`).
    overlap_max : ndarray (chunks,)
        Largest overlap over the chunk's snapshots, in sigma.
    density_profile, y_profile, velocity_profile : ndarray (chunks, bins)
        Counts, summed heights and summed streaming velocities per y bin, summed over the chunk's
        snapshots.
    wall_time : float
        Seconds of the sheared part.
    particle_steps_per_second : float
    extensions : int
        Number of times the run was extended by ``sample_strain`` because T was not yet stationary.
    ranks : int
        MPI ranks of the run.
    power_driving : ndarray (chunks,)
        Power per volume the random driving added over each chunk (:mod:`granflow.dem.driving`), measured
        from the driving's own energy tally; zeros for an undriven (Bagnold) run.
    """

    phi: float
    eps: float
    gammadot: float
    n: int
    volume: float
    strain: np.ndarray
    temperature: np.ndarray
    pressure_kinetic: np.ndarray
    pressure_contact: np.ndarray
    dissipation: np.ndarray
    dissipation_integrator: np.ndarray
    energy: np.ndarray
    overlap_max: np.ndarray
    density_profile: np.ndarray
    y_profile: np.ndarray
    velocity_profile: np.ndarray
    wall_time: float
    particle_steps_per_second: float
    extensions: int = 0
    ranks: int = 1
    power_driving: np.ndarray | None = None

    def __post_init__(self):
        if self.power_driving is None:       # an undriven run (and the files written before the driving existed)
            self.power_driving = np.zeros_like(np.asarray(self.temperature, dtype=float))

    _SERIES: ClassVar[dict] = {
        "temperature": (("strain",), "granular temperature T (chunk means)", "m sigma^2/t^2"),
        "pressure_kinetic": (("strain", "component"), "kinetic pressure tensor (chunk means)", "m/(sigma t^2)"),
        "pressure_contact": (("strain", "component"), "contact pressure tensor (chunk means)", "m/(sigma t^2)"),
        "dissipation": (("strain",), "dashpot power per volume at full-step velocities (snapshot means)", "m/(sigma t^3)"),
        "dissipation_integrator": (("strain",), "dashpot power per volume removed by the integrator (snapshot means)",
                                   "m/(sigma t^3)"),
        "energy": (("strain",), "peculiar kinetic + spring energy per volume at the chunk end", "m/(sigma t^2)"),
        "overlap_max": (("strain",), "largest overlap of the chunk's snapshots", "sigma"),
        "density_profile": (("strain", "bin"), "particle counts per y bin (summed over snapshots)", "1"),
        "y_profile": (("strain", "bin"), "summed heights per y bin", "sigma"),
        "velocity_profile": (("strain", "bin"), "summed streaming velocities u_x per y bin", "sigma/t"),
        "power_driving": (("strain",), "power per volume the random driving adds (chunk means; 0 undriven)",
                          "m/(sigma t^3)"),
    }
    _SCALARS: ClassVar[tuple] = ("phi", "eps", "gammadot", "n", "volume", "wall_time", "particle_steps_per_second",
                                 "extensions", "ranks")

    def to_dataset(self) -> xr.Dataset:
        """The raw series as a Dataset (dims ``strain``, ``component`` = xx yy zz xy xz yz, ``bin``), so that
        the analysis can be redone from the file (:meth:`from_dataset`)."""
        data = {name: (dims, getattr(self, name), {"long_name": long, "units": units,
                                                   "description": "LAMMPS sign convention: pressure = -stress"})
                for name, (dims, long, units) in self._SERIES.items()}
        coords = {"strain": ("strain", self.strain, {"long_name": "strain gammadot t at the end of the chunk", "units": "1"}),
                  "component": ("component", ["xx", "yy", "zz", "xy", "xz", "yz"])}
        return xr.Dataset(data, coords=coords, attrs={f"run_{k}": getattr(self, k) for k in self._SCALARS})

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, prefix: str = "") -> "ShearRun":
        """Rebuild a run from :meth:`to_dataset` output, or from a state file (``prefix="series_"``)."""
        scalars = {k: ds.attrs[f"run_{k}"] for k in cls._SCALARS if f"run_{k}" in ds.attrs}
        scalars["n"], scalars["extensions"] = int(scalars["n"]), int(scalars.get("extensions", 0))
        scalars["ranks"] = int(scalars.get("ranks", 1))
        series = {name: np.asarray(ds[prefix + name].values) for name in cls._SERIES if prefix + name in ds}
        return cls(strain=np.asarray(ds["strain"].values), **scalars, **series)


def n_particles(phi: float, box: float) -> int:
    """``N = round(phi L^3 / (pi/6))`` spheres of unit diameter."""
    return int(round(phi * box**3 / (math.pi / 6.0)))


def target_shear_rate(phi: float, eps: float) -> float:
    """``gammadot = Pe_E omega_c(T = 1)``: the shear rate whose Bagnold temperature is of order 1 (module docstring)."""
    from ..gitt.bagnold import pe_max_enskog  # here: the readers of DEM runs (figures, claims) need no GITT solver
    from ..mct.dynamics import collision_frequency

    pe = float(pe_max_enskog(phi, 1.0 - eps))
    return pe * collision_frequency(phi)
