"""Homogeneous simple shear of inelastic soft spheres in LAMMPS: the simulated Bagnold state.

Protocol (docs/dem.md, each choice with its reason):

1. **Particles.** ``N = phi L^3 / (pi/6)`` spheres of diameter sigma = 1 and mass m = 1 in a periodic
   cubic box of edge ``L`` (default 10 sigma: large enough for a liquid's correlations, small enough
   to suppress the clustering and shear-banding instabilities of inelastic shear flow).
2. **Contacts.** ``pair_style granular`` with a Hookean normal force and the viscous damping of
   :class:`~granflow.dem.contact.HookeanContact` (``damping velocity``), tangential stiffness and
   friction 0 (frictionless: rotations are never excited). Time step ``t_c / steps_per_contact``.
3. **Stiffness.** The dimensionless stiffness ``kn sigma^2 / T`` is set through ``T ~ 1``: the shear
   rate is chosen as ``gammadot = Pe_E omega_c(T = 1)`` with the Enskog-only estimate
   ``Pe_E = sqrt(4 Gamma_d/(5 eta*_E))`` of the Bagnold point, so that the steady temperature is of
   order 1 and the typical overlap is ``sqrt(m_eff T/kn) ~ 1.1e-3 sigma`` at the default ``kn = 4e5``.
   In the hard-sphere limit the Bagnold state does not depend on gammadot (T ~ gammadot^2): the
   choice only fixes the unit of temperature.
4. **Preparation.** Random insertion without overlap at ``min(phi, insert_phi)``, then (denser states)
   an isotropic compression to ``phi`` with a Berendsen thermostat at T = 1, then the affine
   velocity profile ``u_x = gammadot (y - y_lo)`` is added.
5. **Shear.** ``fix deform xy erate gammadot remap v`` (Lees-Edwards boundaries on the tilted
   triclinic box, ``flip yes``), ``fix nve/sphere``, no thermostat. The granular temperature is
   ``compute temp/deform`` (peculiar velocities, 3N degrees of freedom); the pressure tensor is
   ``compute pressure`` with that temperature (kinetic part from peculiar velocities) plus the contact
   virial, stored separately.
6. **Sampling.** Chunks of ``chunk_strain``: each gives the chunk average of T and of the kinetic and
   contact pressure tensors (``fix ave/time``), and ``snapshots_per_chunk`` snapshots for the
   y-profiles (density, streaming velocity) and the collisional dissipation rate ``sum_contacts eta v_n^2`` (the power of
   the dashpots, computed here from positions and velocities, independently of the stress). The run
   lasts ``transient_strain + sample_strain``; the steady state starts where the MSER-5 rule on T
   puts it (:func:`~granflow.dem.stationarity.mser_truncation`).
7. **Below the Bagnold point** (optional): a prescribed shear rate and a random driving on the peculiar
   velocities (:mod:`granflow.dem.driving`), whose power is recorded per chunk (docs/dem.md §13).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass
from typing import ClassVar
import numpy as np
import xarray as xr
from scipy.spatial import cKDTree

from ..gitt.bagnold import pe_max_enskog
from ..mct.dynamics import collision_frequency
from .contact import HookeanContact
from .driving import FIX_ID, LangevinDriving
from .engine import open_lammps
from .stationarity import mser_truncation
from .validity import check_protocol

__all__ = ["ShearProtocol", "ShearRun", "Contacts", "run_shear", "find_contacts", "dissipation_rate",
           "integrator_dissipation_rate", "mechanical_energy", "n_particles", "shear_heating"]

log = logging.getLogger(__name__)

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
        Dashpot power per volume at the snapshots' full-step velocities (:func:`dissipation_rate`),
        mean of the chunk's snapshots.
    dissipation_integrator : ndarray (chunks,)
        Dashpot power per volume the integrator removes (:func:`integrator_dissipation_rate`), mean of
        the chunk's snapshots.
    energy : ndarray (chunks,)
        Peculiar kinetic plus spring energy per volume at the end of the chunk (:func:`mechanical_energy`).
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
    """``gammadot = Pe_E omega_c(T = 1)``: the shear rate whose Bagnold temperature is of order 1 (see step 3)."""
    pe = float(pe_max_enskog(phi, 1.0 - eps))
    return pe * collision_frequency(phi)


@dataclass(frozen=True)
class Contacts:
    """Touching pairs of one snapshot (minimum image through Lees-Edwards boundaries).

    Attributes
    ----------
    i, j : ndarray of int
        Particle indices of each touching pair.
    image_y : ndarray
        Image shift of j relative to i along y, in box heights (-1, 0 or 1): the image one box up
        moves faster by ``gammadot Ly`` along x.
    normal : ndarray (pairs, 3)
        Unit vector from j (its image) to i.
    overlap : ndarray
        ``diameter - |r_ij|`` in sigma.
    ly : float
        Box height, for the Lees-Edwards velocity offset.
    """

    i: np.ndarray
    j: np.ndarray
    image_y: np.ndarray
    normal: np.ndarray
    overlap: np.ndarray
    ly: float

    def normal_velocity(self, v: np.ndarray, gammadot: float) -> np.ndarray:
        """Relative normal velocity ``(v_i - v_j') . n`` of each pair, j' the image of j (LE offset)."""
        dv = v[self.i] - v[self.j]
        dv[:, 0] -= self.image_y * gammadot * self.ly
        return np.einsum("ij,ij->i", dv, self.normal)


def find_contacts(x, box_matrix, origin, diameter: float = 1.0) -> Contacts:
    """The touching pairs of one snapshot.

    Parameters
    ----------
    x : ndarray (N, 3)
        Positions in the box frame.
    box_matrix : ndarray (3, 3)
        Upper-triangular cell matrix H with columns the edge vectors (``[[Lx, xy, xz], [0, Ly, yz],
        [0, 0, Lz]]``).
    origin : ndarray (3,)
        Lower corner of the box.
    diameter : float
        Contact distance.

    Notes
    -----
    Candidate pairs come from a k-d tree on the fractional coordinates ``s = H^-1 (x - origin)``
    (periodic with period 1), searched within ``||H^-1||_2 diameter``, which bounds the fractional
    distance of every touching pair; the minimum image and the true distance are then computed with H.
    """
    h_inv = np.linalg.inv(box_matrix)
    s = np.mod((x - origin) @ h_inv.T, 1.0)
    tree = cKDTree(s, boxsize=1.0)
    pairs = tree.query_pairs(np.linalg.norm(h_inv, 2) * diameter * (1.0 + 1e-9), output_type="ndarray")
    empty = np.zeros(0)
    if pairs.size == 0:
        return Contacts(empty.astype(int), empty.astype(int), empty, np.zeros((0, 3)), empty, float(box_matrix[1, 1]))
    i, j = pairs[:, 0], pairs[:, 1]
    ds = s[i] - s[j]
    image = np.rint(ds)
    dr = (ds - image) @ box_matrix.T
    dist = np.sqrt(np.einsum("ij,ij->i", dr, dr))
    touching = dist < diameter
    return Contacts(i[touching], j[touching], image[touching, 1], dr[touching] / dist[touching, None],
                    diameter - dist[touching], float(box_matrix[1, 1]))


def dissipation_rate(x, v, box_matrix, origin, gammadot: float, damping: float, diameter: float = 1.0) -> float:
    """Dashpot power ``sum_{contacts} eta v_n^2`` (energy per time) of one snapshot, from its velocities.

    The dashpot of the continuous contact law at the snapshot's full-step velocities. The integrator
    applies the dashpot with half-step velocities instead: :func:`integrator_dissipation_rate` is the
    energy it actually removes (docs/dem.md §8).

    Parameters
    ----------
    x, v : ndarray (N, 3)
        Positions and velocities in the box frame (LAMMPS: velocities include the streaming profile
        ``gammadot (y - y_lo)``).
    box_matrix, origin : ndarray
        Cell matrix and lower corner (:func:`find_contacts`).
    gammadot : float
        Shear rate; the periodic image one box up in y moves faster by ``gammadot Ly`` along x
        (Lees-Edwards).
    damping : float
        Dashpot coefficient eta.
    diameter : float
        Contact distance.
    """
    vn = find_contacts(x, box_matrix, origin, diameter).normal_velocity(v, gammadot)
    return float(damping * np.sum(vn * vn))


def integrator_dissipation_rate(contacts: Contacts, v, f, dt: float, gammadot: float, damping: float,
                                mass: float = 1.0) -> float:
    """Energy per time the velocity-Verlet integrator removes through the dashpots at one step.

    LAMMPS computes the force of step n at ``x_n`` with the half-step velocities
    ``v_{n-1/2} = v_n - (dt/2) f_n / m``; the two half kicks of that force change the kinetic energy by
    exactly ``dt f_n . (v_{n-1/2} + v_{n+1/2})/2 = dt f_n . v_n``. The dashpot part of ``f_n`` is
    ``-eta v_n^{(n-1/2)} n`` per contact, so the dissipated power is

        ``D_n = eta sum_{contacts} v_n^{(n-1/2)} v_n^{(n)}``

    (normal relative velocities, Lees-Edwards images included), exact for the discrete dynamics; the
    continuous ``eta v_n^2`` of :func:`dissipation_rate` differs from it at first order in ``dt/t_c``.

    Parameters
    ----------
    contacts : Contacts
        The touching pairs at ``x_n``.
    v, f : ndarray (N, 3)
        Full-step velocities and the forces of the step (LAMMPS ``v`` and ``f`` after a ``run``).
    dt : float
        Time step.
    gammadot, damping : float
        Shear rate and dashpot coefficient eta.
    mass : float
        Particle mass (1 in granflow's units).
    """
    v_half = v - 0.5 * dt * f / mass
    return float(damping * np.sum(contacts.normal_velocity(v_half, gammadot) * contacts.normal_velocity(v, gammadot)))


def mechanical_energy(contacts: Contacts, x, v, origin, gammadot: float, kn: float, mass: float = 1.0) -> float:
    """Peculiar kinetic plus spring energy ``sum m |v - u(y)|^2 / 2 + sum_contacts kn delta^2 / 2``.

    The energy whose rate of change is shear heating minus dissipation,
    ``dE/dt = -P_xy gammadot V - D`` (docs/dem.md §8), with ``u(y) = gammadot (y - y_lo)`` the profile
    ``compute temp/deform`` removes.
    """
    c = v.copy()
    c[:, 0] -= gammadot * (x[:, 1] - origin[1])
    return float(0.5 * mass * np.sum(c * c) + 0.5 * kn * np.sum(contacts.overlap**2))


def _snapshots(protocol: ShearProtocol, n: int, phi: float, contact: HookeanContact) -> int:
    """Snapshots per chunk: the protocol's, or enough for ~20 contacts (at most 10)."""
    if protocol.snapshots_per_chunk is not None:
        return int(protocol.snapshots_per_chunk)
    contacts = 0.5 * n * collision_frequency(phi) * contact.contact_time
    return int(np.clip(np.ceil(20.0 / max(contacts, 1e-12)), 1, 10))


def _split(steps: int, parts: int) -> list[int]:
    """``steps`` split into ``parts`` nearly equal positive runs."""
    parts = max(1, min(parts, steps))
    base, extra = divmod(steps, parts)
    return [base + (1 if k < extra else 0) for k in range(parts)]


def _setup(lmp, phi: float, contact: HookeanContact, protocol: ShearProtocol, dt: float) -> int:
    """Insert, compress and equilibrate at T = 1; returns the number of particles."""
    L = protocol.box
    n = n_particles(phi, L)
    phi0 = min(phi, protocol.insert_phi)
    L0 = L * (phi / phi0) ** (1.0 / 3.0)
    lmp.commands_string(f"""
units lj
atom_style sphere
boundary p p p
region box prism 0 {L0} 0 {L0} 0 {L0} 0 0 0
create_box 1 box
create_atoms 1 random {n} {protocol.seed} NULL overlap 1.0 maxtry 10000
set atom * diameter 1.0 density {GRAIN_DENSITY}
velocity all create {protocol.start_temperature} {protocol.seed + 1} dist gaussian mom yes
pair_style granular
pair_coeff * * hooke {contact.kn} {contact.damping} tangential linear_nohistory 0 0 damping velocity
comm_modify vel yes
neighbor 0.2 bin
neigh_modify every 1 delay 0 check yes
fix integrate all nve/sphere
timestep {dt}
""")
    created = int(lmp.get_natoms())
    if created != n:
        raise RuntimeError(f"random insertion placed {created} of {n} spheres at phi={phi0}")
    if L0 > L * (1.0 + 1e-12):
        log.info("compressing %d spheres from phi=%.3g to %.3g over %g time units", n, phi0, phi, protocol.compress_time)
        steps = max(1, int(round(protocol.compress_time / dt)))
        lmp.commands_string(f"""
fix compress all deform 1 x final 0 {L} y final 0 {L} z final 0 {L} remap x
fix hold all temp/berendsen {protocol.start_temperature} {protocol.start_temperature} 0.5
run {steps}
unfix compress
unfix hold
""")
    return n


def run_shear(phi: float, eps: float, protocol: ShearProtocol | None = None, progress: bool = True,
              gammadot: float | None = None, driving: LangevinDriving | None = None) -> ShearRun:
    """Shear one state (phi, eps) in LAMMPS and return its raw series (see the module docstring).

    Parameters
    ----------
    phi : float
        Packing fraction.
    eps : float
        Normal restitution coefficient.
    protocol : ShearProtocol, optional
    progress : bool
        Log a line per 10 % of the run with elapsed time and ETA.
    gammadot : float, optional
        Shear rate; default :func:`target_shear_rate` (the Bagnold state at T ~ 1).
    driving : LangevinDriving, optional
        A random driving on the peculiar velocities (a state below the Bagnold point,
        :mod:`granflow.dem.driving`); its power is recorded per chunk.
    """
    protocol = protocol or ShearProtocol()
    check_protocol(protocol, phi, eps)  # the hard-sphere Bagnold problem only (granflow.dem.validity)
    contact = HookeanContact(eps, protocol.kn)
    dt = contact.contact_time / protocol.steps_per_contact
    gammadot = target_shear_rate(phi, eps) if gammadot is None else float(gammadot)
    steps_per_chunk = max(10, int(round(protocol.chunk_strain / (gammadot * dt))))
    steps_per_chunk -= steps_per_chunk % 10
    n_chunks = int(math.ceil((protocol.transient_strain + protocol.sample_strain) / (gammadot * dt * steps_per_chunk)))
    L = protocol.box
    lmp = open_lammps()
    try:
        n = _setup(lmp, phi, contact, protocol, dt)
        ranks = int(lmp.extract_setting("world_size"))
        lmp.commands_string(f"""
compute tpec all temp/deform
compute_modify tpec extra/dof 0
compute pkin all pressure tpec ke
compute pcon all pressure NULL virial
velocity all ramp vx 0 {gammadot * L} y 0 {L} sum yes units box
fix shear all deform 1 xy erate {gammadot} remap v flip yes
fix sample all ave/time 10 {steps_per_chunk // 10} {steps_per_chunk} c_tpec c_pkin[*] c_pcon[*]
""")
        if driving is not None:
            lmp.commands_string(driving.commands("tpec"))
        volume = L**3
        sub_steps = _split(steps_per_chunk, _snapshots(protocol, n, phi, contact))
        sampler = _ChunkSampler(lmp, n, volume, gammadot, contact, dt, protocol.bins, sub_steps, driving is not None)
        label = f"phi={phi:.3f} eps={eps:.3f}"
        start = time.perf_counter()
        sampler.sample(n_chunks, label if progress else None, start)
        extensions = 0
        extra = int(math.ceil(protocol.sample_strain / (gammadot * dt * steps_per_chunk)))
        while extensions < protocol.max_extensions and not mser_truncation(sampler.temperature)[1]:
            extensions += 1
            log.info("%s: not stationary after strain %.1f; extending by %.1f (%d of %d)", label,
                     len(sampler.temperature) * steps_per_chunk * dt * gammadot, protocol.sample_strain,
                     extensions, protocol.max_extensions)
            sampler.sample(extra, label if progress else None, start)
        wall = time.perf_counter() - start
    finally:
        lmp.close()
    series = sampler.arrays()
    n_chunks = series["temperature"].size
    strain = np.arange(1, n_chunks + 1) * steps_per_chunk * dt * gammadot
    return ShearRun(phi, eps, gammadot, n, volume, strain, wall_time=wall,
                    particle_steps_per_second=n * n_chunks * steps_per_chunk / wall, extensions=extensions,
                    ranks=ranks, **series)


def _gather(lmp, name: str, n: int) -> np.ndarray:
    """Per-atom vector ``name`` of all ``n`` atoms, ordered by atom ID, on every MPI rank (collective)."""
    return np.ctypeslib.as_array(lmp.gather_atoms(name, 1, 3)).reshape(n, 3).copy()


class _ChunkSampler:
    """Runs chunks of the sheared LAMMPS instance and collects their averages and snapshots.

    Every rank runs the same Python: the snapshots are gathered (collective) and analysed on each.
    """

    def __init__(self, lmp, n, volume, gammadot, contact, dt, bins, sub_steps, driven=False):
        self.lmp, self.n, self.volume, self.gammadot, self.contact, self.dt = lmp, n, volume, gammadot, contact, dt
        self.bins, self.sub_steps, self.driven = bins, sub_steps, driven
        self.rows: dict[str, list] = {k: [] for k in ShearRun._SERIES}

    @property
    def temperature(self) -> np.ndarray:
        return np.asarray(self.rows["temperature"])

    def sample(self, count: int, label: str | None, start: float) -> None:
        """Run ``count`` chunks; log a line per 10 % with elapsed time and ETA when ``label`` is given."""
        lmp, n, eta = self.lmp, self.n, self.contact.damping
        report_every = max(1, count // 10)
        for c in range(count):
            full = integrator = overlap = energy = driven = 0.0
            counts, heights, speeds = np.zeros(self.bins), np.zeros(self.bins), np.zeros(self.bins)
            for steps in self.sub_steps:
                lmp.command(f"run {steps}")
                if self.driven:   # the fix's tally restarts at every run and counts the energy it removed
                    driven -= float(lmp.extract_fix(FIX_ID, 0, 0))
                lo, hi, xy, yz, xz, _, _ = lmp.extract_box()
                h = np.array([[hi[0] - lo[0], xy, xz], [0.0, hi[1] - lo[1], yz], [0.0, 0.0, hi[2] - lo[2]]])
                x, v, f = (_gather(lmp, name, n) for name in ("x", "v", "f"))
                contacts = find_contacts(x, h, np.asarray(lo))
                vn = contacts.normal_velocity(v, self.gammadot)
                full += eta * float(np.sum(vn * vn)) / self.volume
                integrator += integrator_dissipation_rate(contacts, v, f, self.dt, self.gammadot, eta) / self.volume
                overlap = max(overlap, float(contacts.overlap.max(initial=0.0)))
                energy = mechanical_energy(contacts, x, v, np.asarray(lo), self.gammadot, self.contact.kn) / self.volume
                y = np.mod(x[:, 1] - lo[1], h[1, 1])
                b = np.minimum((y / h[1, 1] * self.bins).astype(int), self.bins - 1)
                counts += np.bincount(b, minlength=self.bins)
                heights += np.bincount(b, weights=y, minlength=self.bins)
                speeds += np.bincount(b, weights=v[:, 0], minlength=self.bins)
            values = [lmp.extract_fix("sample", 0, 1, k) for k in range(13)]
            snaps = len(self.sub_steps)
            for key, value in (("temperature", values[0]), ("pressure_kinetic", values[1:7]),
                               ("pressure_contact", values[7:13]), ("dissipation", full / snaps),
                               ("dissipation_integrator", integrator / snaps), ("energy", energy),
                               ("overlap_max", overlap), ("density_profile", counts),
                               ("y_profile", heights), ("velocity_profile", speeds),
                               ("power_driving", driven / (sum(self.sub_steps) * self.dt * self.volume))):
                self.rows[key].append(value)
            if label and ((c + 1) % report_every == 0 or c + 1 == count):
                elapsed = time.perf_counter() - start
                log.info("%s: chunk %d/%d, T=%.3g, elapsed %.1f s, ETA %.1f s", label, c + 1, count,
                         values[0], elapsed, elapsed / (c + 1) * (count - c - 1))

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(v, dtype=float) for k, v in self.rows.items()}


def shear_heating(run: ShearRun) -> np.ndarray:
    """Shear power per volume ``-P_xy gammadot`` of each chunk (kinetic + contact), energy/(time volume)."""
    return -(run.pressure_kinetic[:, 3] + run.pressure_contact[:, 3]) * run.gammadot

