"""The contacts and the energy bookkeeping of a snapshot, on hand-made pairs whose answer is worked out by hand."""

import numpy as np
import pytest

from granflow.dem.energy import dissipation_rate, find_contacts, integrator_dissipation_rate, mechanical_energy


def test_dissipation_of_a_lees_edwards_image_pair():
    """Two spheres touching across the top face: the image above moves faster by gammadot L."""
    h = np.diag([4.0, 4.0, 4.0])
    x = np.array([[1.0, 3.7, 2.0], [1.0, 0.2, 2.0]])       # distance across the face: 0.5
    v = np.array([[0.0, 0.3, 0.0], [0.0, -0.1, 0.0]])
    gammadot, eta = 0.25, 3.0
    # image of sphere 2 at y = 4.2 moves with (gammadot * 4, -0.1, 0); normal along y: v_n = 0.3 - (-0.1)
    assert dissipation_rate(x, v, h, np.zeros(3), gammadot, eta) == pytest.approx(eta * 0.4**2)
    x_far = x.copy()
    x_far[1, 1] = 1.0
    assert dissipation_rate(x_far, v, h, np.zeros(3), gammadot, eta) == 0.0


def test_integrator_dissipation_uses_the_half_step_velocity():
    """eta v_n(t - dt/2) v_n(t): the dashpot force of the step (half-step velocity) times the full-step velocity."""
    h = np.diag([4.0, 4.0, 4.0])
    x = np.array([[1.0, 1.0, 1.0], [1.6, 1.0, 1.0]])          # touching along x, overlap 0.4
    v = np.array([[0.5, 0.0, 0.0], [-0.5, 0.0, 0.0]])
    f = np.array([[-2.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    dt, eta = 0.1, 3.0
    contacts = find_contacts(x, h, np.zeros(3))
    assert contacts.overlap == pytest.approx([0.4])
    # v_n = (v_i - v_j).n with n from j to i (-x): -(0.5 - (-0.5)) = -1; half step: v - dt/2 f -> 0.6, -0.6: -1.2
    assert integrator_dissipation_rate(contacts, v, f, dt, 0.0, eta) == pytest.approx(eta * 1.2 * 1.0)
    assert integrator_dissipation_rate(contacts, v, 0 * f, dt, 0.0, eta) == pytest.approx(dissipation_rate(x, v, h, np.zeros(3), 0.0, eta))
    # peculiar kinetic energy (streaming u_x = gammadot y removed) plus the spring kn delta^2/2
    assert mechanical_energy(contacts, x, v, np.zeros(3), 0.0, kn=10.0) == pytest.approx(0.25 + 0.8)
    assert mechanical_energy(contacts, x, v + [0.2, 0, 0], np.zeros(3), 0.2, kn=10.0) == pytest.approx(0.25 + 0.8)


def test_shear_heating_is_minus_the_total_shear_pressure_times_the_rate():
    """LAMMPS's sign (pressure = -stress): a sheared fluid has P_xy < 0 and is heated, kinetic and contact parts add."""
    from types import SimpleNamespace

    from granflow.dem.energy import shear_heating

    pk, pc = np.zeros((2, 6)), np.zeros((2, 6))
    pk[:, 3], pc[:, 3] = [-0.1, -0.2], [-0.3, 0.0]
    heat = shear_heating(SimpleNamespace(pressure_kinetic=pk, pressure_contact=pc, gammadot=0.5))
    assert heat == pytest.approx([0.2, 0.1])
