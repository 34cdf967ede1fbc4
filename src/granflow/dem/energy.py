"""The contacts of a sheared snapshot and its energy bookkeeping: the terms of the power balance.

Without thermostat, the peculiar kinetic plus spring energy E of homogeneous simple shear obeys
(docs/dem.md §8, the continuous identity for Lees-Edwards shear)

    dE/dt = -P_xy gammadot V - D,

with ``-P_xy gammadot`` the shear heating per volume (P_xy the kinetic plus contact-virial pressure
tensor LAMMPS reports, pressure = minus stress) and D the power of the dashpots. From the positions,
velocities and forces of one snapshot this module computes:

* the touching pairs through the Lees-Edwards boundaries of the tilted box (:func:`find_contacts`,
  :class:`Contacts`): minimum image in fractional coordinates; the image one box up moves faster by
  ``gammadot Ly`` along x;
* the continuous dashpot power ``D = eta sum_contacts v_n^2`` at full-step velocities
  (:func:`dissipation_rate`);
* the dashpot power the velocity-Verlet integrator removes, ``D_n = eta sum_contacts v_n^{(n-1/2)} v_n^{(n)}``
  (:func:`integrator_dissipation_rate`), exact for the discrete dynamics; it differs from the continuous
  one at first order in ``dt/t_c``;
* ``E = sum m |v - u(y)|^2 / 2 + sum_contacts kn delta^2 / 2`` with ``u(y) = gammadot (y - y_lo) e_x``
  (:func:`mechanical_energy`);

and, from a run's chunk series, the shear heating (:func:`shear_heating`). The contact law (kn, eta) is
:class:`~granflow.dem.contact.HookeanContact`. :func:`~granflow.dem.shear.run_shear` samples every chunk
with these functions while it runs, so this module is part of the simulation and of its rerun hash
(workflow/rules/dem.smk).

Units: sigma = m = 1 (LAMMPS lj units); lengths in sigma, energies in m sigma^2/t^2, the dashpot powers
of one snapshot in energy per time m sigma^2/t^3 (whole box), the shear heating per volume in
m/(sigma t^3).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover - annotation only
    from .protocol import ShearRun

__all__ = ["Contacts", "find_contacts", "dissipation_rate", "integrator_dissipation_rate", "mechanical_energy",
           "shear_heating"]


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
    from scipy.spatial import cKDTree  # here: the readers of DEM summaries (figures, claims) need no KD-tree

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


def shear_heating(run: ShearRun) -> np.ndarray:
    """Shear power per volume ``-P_xy gammadot`` of each chunk (kinetic + contact), energy/(time volume)."""
    return -(run.pressure_kinetic[:, 3] + run.pressure_contact[:, 3]) * run.gammadot

