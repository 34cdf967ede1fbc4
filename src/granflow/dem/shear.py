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
4. **Preparation.** Random insertion without overlap at ``min(phi, insert_phi)`` with velocities at
   ``start_temperature``, then (denser states) an isotropic compression to ``phi`` with a Berendsen
   thermostat at ``start_temperature``, then the affine velocity profile ``u_x = gammadot (y - y_lo)``
   is added.
5. **Shear.** ``fix deform xy erate gammadot remap v`` (Lees-Edwards boundaries on the tilted
   triclinic box, ``flip yes``), ``fix nve/sphere``, no thermostat. The granular temperature is
   ``compute temp/deform`` (peculiar velocities, 3N degrees of freedom); the pressure tensor is
   ``compute pressure`` with that temperature (kinetic part from peculiar velocities) plus the contact
   virial, stored separately.
6. **Sampling.** Chunks of ``chunk_strain``: each gives the chunk average of T and of the kinetic and
   contact pressure tensors (``fix ave/time``), and ``snapshots_per_chunk`` snapshots for the
   y-profiles (density, streaming velocity), the dashpot power and the peculiar kinetic plus spring
   energy (computed from the gathered positions, velocities and forces, independently of the stress:
   :mod:`granflow.dem.energy`, docs/dem.md §8). The run lasts ``transient_strain + sample_strain``; the
   steady state starts where the MSER-5 rule on T puts it (:func:`~granflow.dem.stationarity.mser_truncation`).
7. **Below the Bagnold point** (optional): a prescribed shear rate and a random driving on the peculiar
   velocities (:mod:`granflow.dem.driving`), whose power is recorded per chunk (docs/dem.md §13).

The parameters of a run and the record of its output are :mod:`granflow.dem.protocol`
(:class:`~granflow.dem.protocol.ShearProtocol`, :class:`~granflow.dem.protocol.ShearRun`); this module holds
the LAMMPS set-up and the loop that runs and samples the chunks.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from ..mct.dynamics import collision_frequency
from .contact import HookeanContact
from .driving import FIX_ID, LangevinDriving
from .energy import find_contacts, integrator_dissipation_rate, mechanical_energy
from .engine import open_lammps
from .protocol import GRAIN_DENSITY, ShearProtocol, ShearRun, n_particles, target_shear_rate
from .stationarity import mser_truncation
from .validity import check_protocol

__all__ = ["run_shear", "decomposition_settings"]

log = logging.getLogger(__name__)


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


def decomposition_settings(ranks: int) -> tuple[str, float]:
    """LAMMPS's Newton flag and neighbour skin (sigma) for a run on ``ranks`` MPI ranks (docs/dem.md §6).

    Neither changes a force: the skin only sets which pairs the neighbour list holds (every one within
    ``diameter + skin``, rebuilt as soon as an atom has moved half of it, so no contact is ever missed),
    and Newton's third law only decides whether a pair that straddles two subdomains is computed once
    (its force sent back to the other rank) or on both ranks. On one rank: ``newton on`` and skin 0.2, the
    protocol the stored one-rank states were run with. On several: ``newton off``, which saves the
    reverse exchange of forces and torques every step, and skin 0.1, which halves the candidate pairs of
    the pair loop and shrinks the ghost shell every step exchanges, at twice the list builds
    (``benchmarks/dem_ranks.py`` measures both).
    """
    return ("on", 0.2) if ranks <= 1 else ("off", 0.1)


def _setup(lmp, phi: float, contact: HookeanContact, protocol: ShearProtocol, dt: float,
           settings: tuple[str, float] | None = None) -> int:
    """Insert, and compress with a thermostat at ``start_temperature``; returns the number of particles.

    ``settings`` (Newton flag, skin) default to the :func:`decomposition_settings` of the instance's ranks.
    """
    L = protocol.box
    n = n_particles(phi, L)
    phi0 = min(phi, protocol.insert_phi)
    L0 = L * (phi / phi0) ** (1.0 / 3.0)
    newton, skin = settings or decomposition_settings(int(lmp.extract_setting("world_size")))
    lmp.commands_string(f"""
newton {newton}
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
neighbor {skin} bin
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
