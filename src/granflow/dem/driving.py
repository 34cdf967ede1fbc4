"""A random driving below the Bagnold point: the simulated fluidisation power P_D of eqPow.

Below the Bagnold point (``Pe < Pe_max``) the shear heating ``tau gammadot`` no longer balances the
collisional dissipation ``D``; the paper closes the power balance with a fluidisation power
``P_D = D - tau gammadot`` (eqPow) that comes from the randomly driven granular fluid of the ITT
reference state (Kranz, Sperl and Zippelius, PRL 104, 225701 (2010)): random forces on the peculiar
velocities that keep the fluid at the temperature of the sheared one, and otherwise leave its dynamics
alone.  The simulated driving (docs/dem.md §13) is LAMMPS's own ``fix langevin``:

* a random force of variance ``24 m T_b / (tau_L dt)`` per component (uniform numbers), summed to zero
  over the box (``zero yes``: total momentum is conserved, no bias of the mean flow);
* a drag ``-m c / tau_L`` on the peculiar velocity ``c = v - gammadot (y - y_lo) e_x`` only
  (``fix_modify temp`` with the ``compute temp/deform`` of the shear; the streaming profile is not damped);
* ``tally yes``: the energy the fix adds at each step is accumulated, so that ``P_D`` is measured from
  the driving itself.

The mean power of this force on ``3N`` peculiar degrees of freedom is ``3 N (T_b - T) / tau_L``
(noise ``3 N T_b / tau_L``, drag ``-2 K / tau_L = -3 N T / tau_L``).  For ``tau_L -> infinity`` at fixed
``T_b / tau_L`` it is the white-noise driving of van Noije and Ernst (Granular Matter 1, 57 (1998))
that Kranz et al. use; the drag is the free parameter that keeps the temperature bounded, and the
flow curves are checked not to depend on it (docs/dem.md §13).  Its time is counted in collision
times, ``tau_L = damping_collisions / omega_c``.

Units: sigma = m = 1 (LAMMPS lj units); temperatures in m sigma^2/t^2, powers per volume in
m/(sigma t^3).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from ..mct.dynamics import collision_frequency

__all__ = ["LangevinDriving", "FIX_ID", "driven_shear_rate", "bath_temperature", "langevin_driving",
           "mean_power"]

#: LAMMPS fix ID of the driving (its scalar is minus the energy the fix added during the last ``run``).
FIX_ID = "drive"


@dataclass(frozen=True)
class LangevinDriving:
    """The random driving of one run (module docstring).

    Attributes
    ----------
    bath_temperature : float
        ``T_b`` of the random force, m sigma^2/t^2.
    damping_time : float
        ``tau_L`` of the drag on the peculiar velocities, t.
    seed : int
        Seed of the random force.
    """

    bath_temperature: float
    damping_time: float
    seed: int = 4242

    def __post_init__(self):
        if not (self.bath_temperature > 0.0 and self.damping_time > 0.0):
            raise ValueError(f"driving needs T_b > 0 and tau_L > 0, got {self.bath_temperature!r}, {self.damping_time!r}")

    def commands(self, temperature_compute: str) -> str:
        """The LAMMPS commands: ``fix langevin`` with the drag on the peculiar velocities of ``temperature_compute``."""
        t_b = self.bath_temperature
        return (f"fix {FIX_ID} all langevin {t_b!r} {t_b!r} {self.damping_time!r} {int(self.seed)} zero yes tally yes\n"
                f"fix_modify {FIX_ID} temp {temperature_compute}\n"
                # the tally restarts when it is evaluated at the first step of a run: thermo output evaluates it
                # there, so that the fix's scalar is the energy of the last run alone
                f"thermo_style custom step f_{FIX_ID}\n")

    def as_attrs(self) -> dict:
        """netCDF attributes ``driving_<name>``."""
        return {f"driving_{k}": v for k, v in asdict(self).items()}


def driven_shear_rate(phi: float, ratio: float, pe_max: float, temperature: float = 1.0) -> float:
    """``gammadot = ratio Pe_max omega_c(phi, T)``: the shear rate of ``Pe = ratio Pe_max`` at temperature T (1/t).

    ``omega_c = 24 phi chi_CS sqrt(T/pi)`` (:func:`~granflow.mct.dynamics.collision_frequency`, sigma = m = 1).
    """
    return float(ratio * pe_max * collision_frequency(phi) * temperature**0.5)


def bath_temperature(ratio: float, pe_max: float, tau_bagnold: float, damping_collisions: float,
                     temperature: float = 1.0) -> float:
    """``T_b`` whose driving holds the temperature T at ``Pe = ratio Pe_max`` (estimate; the run measures T).

    In the hard-sphere limit the dissipation per volume at fixed phi, eps and Pe is ``D = n T omega_c d(Pe)``
    with ``d(Pe_max) = tau-bar_B Pe_max`` at the Bagnold point (``tau-bar = -P_xy/(n T)``; eqPow2 with the
    simulated kappa), and ``d`` depends weakly on Pe.  With a Newtonian ``tau-bar = tau-bar_B Pe/Pe_max`` the
    shear heating is ``n T omega_c tau-bar_B Pe_max ratio^2``, so the driving must supply

        ``P_D = n T omega_c tau-bar_B Pe_max (1 - ratio^2)``,

    and its mean power ``3 n (T_b - T)/tau_L`` (module docstring) with ``tau_L = damping_collisions/omega_c``
    gives ``T_b = T [1 + damping_collisions tau-bar_B Pe_max (1 - ratio^2) / 3]``.  At ``ratio = 1``,
    ``T_b = T``: the drag and the noise balance and the state is the Bagnold state.
    """
    return float(temperature * (1.0 + damping_collisions * tau_bagnold * pe_max * (1.0 - ratio * ratio) / 3.0))


def langevin_driving(phi: float, ratio: float, pe_max: float, tau_bagnold: float, damping_collisions: float,
                     seed: int = 4242, temperature: float = 1.0) -> LangevinDriving:
    """The driving of one flow-curve state: :func:`bath_temperature` and ``tau_L = damping_collisions / omega_c(T)``."""
    omega = collision_frequency(phi) * temperature**0.5
    return LangevinDriving(bath_temperature(ratio, pe_max, tau_bagnold, damping_collisions, temperature),
                           damping_collisions / omega, seed)


def mean_power(driving: LangevinDriving, n: int, volume: float, temperature: float) -> float:
    """Expected driving power per volume ``3 N (T_b - T) / (tau_L V)`` at the measured T (m/(sigma t^3))."""
    return 3.0 * n * (driving.bath_temperature - temperature) / (driving.damping_time * volume)
