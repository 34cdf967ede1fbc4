"""The spring-dashpot mapping eps -> (eta, t_c), against an independent ODE integration and LAMMPS."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from granflow.dem.collision import measured_restitution
from granflow.dem.contact import HookeanContact, damping_ratio


def _restitution_by_ode(contact: HookeanContact) -> float:
    """Integrate m_eff x'' = -kn x - eta x' from contact (x = 0, x' = 1) until the overlap is zero again."""
    m, k, eta = contact.reduced_mass, contact.kn, contact.damping

    def rhs(_, y):
        return [y[1], (-k * y[0] - eta * y[1]) / m]

    def leaves(_, y):
        return y[0]

    leaves.terminal, leaves.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 10 * contact.contact_time), [0.0, 1.0], events=leaves, rtol=1e-11, atol=1e-14,
                    first_step=1e-9 * contact.contact_time, max_step=contact.contact_time / 200)
    return -sol.y_events[0][0][1], sol.t_events[0][0]


@pytest.mark.parametrize("eps", [0.5, 0.7, 0.85, 0.99, 1.0 - 1e-9])
def test_closed_form_matches_the_damped_oscillator(eps):
    contact = HookeanContact(eps, 2.0e5)
    e, duration = _restitution_by_ode(contact)
    assert e == pytest.approx(eps, rel=1e-7)
    assert duration == pytest.approx(contact.contact_time, rel=1e-6)


def test_damping_ratio_limits():
    assert damping_ratio(1.0) == 0.0
    d = 1e-6
    assert damping_ratio(1.0 - d) == pytest.approx(d / math.pi, rel=1e-5)     # zeta ~ (1 - eps)/pi
    with pytest.raises(ValueError, match="eps=1.5"):
        damping_ratio(1.5)


def test_lammps_collision_converges_to_eps_at_first_order():
    contact = HookeanContact(0.85, 2.0e5)
    errors = np.array([abs(measured_restitution(contact, n) - 0.85) for n in (25, 50, 100)])
    assert errors[1] < 2e-3                       # the production time step (50 per contact)
    order = np.log2(errors[:-1] / errors[1:])
    assert np.all((order > 0.7) & (order < 1.5))     # velocity Verlet with a dashpot: first order in dt


def test_dashpot_work_is_the_energy_lost_in_a_collision():
    """Stepping one LAMMPS collision: the integrator's dashpot work equals the kinetic energy lost up to a
    first-order error of the discrete spring, which vanishes with dt (0.1 % at 50 steps per contact)."""
    from granflow.dem.collision import collision_energy_budget

    contact = HookeanContact(0.7, 4.0e5)
    gaps = []
    for steps in (50, 100, 200):
        loss, work = collision_energy_budget(contact, steps)
        gaps.append(abs(work / loss - 1.0))
        assert loss == pytest.approx(0.5 * 2 * (1 - 0.7**2), rel=0.01)     # m_eff g^2 (1 - e^2)/2 with g = 2
    assert gaps[0] < 2e-3 and gaps[2] < gaps[1] < gaps[0] and gaps[2] < 1e-4
