"""A head-on binary collision in LAMMPS: the measured restitution coefficient of the contact law.

Two spheres approach along x with relative speed ``2 speed``; after the contact the ratio of the
separation speed to the approach speed is the restitution coefficient the simulation realises. It
converges to :attr:`~granflow.dem.contact.HookeanContact.eps` as the time step goes to zero (first
order in ``dt``), which is how the contact mapping of docs/dem.md is tested.
"""

from __future__ import annotations

from .contact import HookeanContact
from .engine import open_lammps
from .protocol import GRAIN_DENSITY

__all__ = ["measured_restitution", "collision_energy_budget"]


def _two_spheres(contact: HookeanContact, dt: float, speed: float) -> str:
    return f"""
units lj
atom_style sphere
boundary f f f
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single -1 0 0
create_atoms 1 single 1 0 0
set atom * diameter 1.0 density {GRAIN_DENSITY}
velocity all set 0 0 0
set atom 1 vx {speed}
set atom 2 vx {-speed}
pair_style granular
pair_coeff * * hooke {contact.kn} {contact.damping} tangential linear_nohistory 0 0 damping velocity
comm_modify vel yes
fix integrate all nve/sphere
timestep {dt}
"""


def measured_restitution(contact: HookeanContact, steps_per_contact: int = 50, speed: float = 1.0) -> float:
    """Simulate one head-on collision and return ``-(v2 - v1)_after / (v2 - v1)_before`` (dimensionless).

    Parameters
    ----------
    contact : HookeanContact
        Contact law (``mass`` must be 1: the spheres are made with the grain density 6/pi).
    steps_per_contact : int
        Time steps per contact duration ``t_c``.
    speed : float
        Speed of each sphere towards the other (units sigma sqrt(T/m)).
    """
    if contact.mass != 1.0:
        raise ValueError("the simulated spheres have unit mass")
    dt = contact.contact_time / steps_per_contact
    gap = 1.0                                                   # centre distance 2, contact at 1
    steps = int((gap / (2.0 * speed) + 2.0 * contact.contact_time) / dt) + 1
    lmp = open_lammps()
    try:
        lmp.commands_string(_two_spheres(contact, dt, speed) + f"run {steps}\n")
        v = lmp.numpy.extract_atom("v")
        return float((v[1, 0] - v[0, 0]) / (2.0 * speed))
    finally:
        lmp.close()


def collision_energy_budget(contact: HookeanContact, steps_per_contact: int = 50, speed: float = 1.0) -> tuple[float, float]:
    """Kinetic energy lost in one head-on LAMMPS collision, and the work the dashpot did in it.

    The collision is stepped one time step at a time; at each step the dashpot work of the integrator is
    ``dt eta v_n^{(n-1/2)} v_n^{(n)}`` (:func:`granflow.dem.energy.integrator_dissipation_rate`). The two
    differ by the net work of the spring over the collision, which velocity Verlet does not make zero
    when the force also depends on the (half-step) velocity: an error of the discrete dynamics that
    vanishes with the time step (docs/dem.md §8).

    Returns
    -------
    (kinetic_loss, dashpot_work) : tuple of float
        Energies in units m sigma^2/t^2.
    """
    if contact.mass != 1.0:
        raise ValueError("the simulated spheres have unit mass")
    dt = contact.contact_time / steps_per_contact
    approach = int((1.0 / (2.0 * speed) - 2.0 * dt) / dt)          # gap 1 closed at 2 speed: just before the contact
    lmp = open_lammps()
    try:
        lmp.commands_string(_two_spheres(contact, dt, speed) + f"run {approach}\n")
        v0 = lmp.numpy.extract_atom("v")[:2].copy()
        kinetic_before = 0.5 * float((v0 * v0).sum())
        work, touched, step = 0.0, False, 0
        while step < 10 * steps_per_contact:
            lmp.command("run 1 pre no post no")
            step += 1
            x = lmp.numpy.extract_atom("x")[:2]
            v = lmp.numpy.extract_atom("v")[:2].copy()
            f = lmp.numpy.extract_atom("f")[:2].copy()
            inside = (x[1, 0] - x[0, 0]) < 1.0
            if inside:
                touched = True
                half = v - 0.5 * dt * f
                work += dt * contact.damping * (half[1, 0] - half[0, 0]) * (v[1, 0] - v[0, 0])
            elif touched:
                break
        kinetic_after = 0.5 * float((v * v).sum())
    finally:
        lmp.close()
    return kinetic_before - kinetic_after, work
