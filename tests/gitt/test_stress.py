"""GITT stress ingredients: dilute limits of the statics, the q-integral, the Enskog closed form."""

import numpy as np
import pytest
from scipy.integrate import quad

from granflow.mct import statics
from granflow.gitt.stress import enskog_viscosity, tau_enskog, bare_pressure
from granflow.hard_spheres import chi_cm, chi_cs


def test_dilute_vertex_of_the_stress_integrand():
    # n c(q) -> -24 phi (sin q - q cos q)/q^3, so S'S'/S^2 -> 576 phi^2 [3q cos q - 3 sin q + q^2 sin q]^2 / q^8
    q = np.linspace(0.3, 30, 300)
    for phi in [1e-4, 1e-5]:
        ds = statics.structure_factor_derivative(q, phi)
        s = statics.structure_factor(q, phi)
        exact = 576 * phi**2 * (3 * q * np.cos(q) - 3 * np.sin(q) + q**2 * np.sin(q)) ** 2 / q**8
        ratio = (ds * ds / s**2) / exact
        mask = exact > 1e-3 * exact.max()
        print(f"phi={phi}: max |ratio - 1| = {np.abs(ratio[mask] - 1).max():.2e}")
        assert np.abs(ratio[mask] - 1).max() < 30 * phi


def test_q_integral_of_the_dilute_limit_is_pi_over_10():
    f = lambda q: (3 * q * np.cos(q) + (q * q - 3) * np.sin(q)) ** 2 / q**6
    total = sum(quad(f, a, a + 10, limit=200)[0] for a in np.arange(0, 4000, 10))
    tail = 0.5 / 4000  # the integrand averages 1/(2 q^2) at large q
    print(f"int_0^4000 = {total:.6f}, plus tail {tail:.1e}; pi/10 = {np.pi / 10:.6f}")
    assert total + tail == pytest.approx(np.pi / 10, rel=1e-5)


def test_enskog_stress_closed_form_and_chapman_cowling_limit():
    """``tau-bar^E = a* eta*_E`` with ``a* = gammadot/nu_0 = (5/4) Pe`` (nu_0 = (4/5) omega_c, docs/physics.md §2) and
    ``eta*_E = 1 + (16/5) phi chi + (64/25)(1 + 12/pi)(phi chi)^2`` (CS chi), i.e. chi times the Enskog
    viscosity ``eta/eta_0 = 1/chi + (4/5)(4 phi) + (4/25)(1 + 12/pi)(4 phi)^2 chi`` -- written out here."""
    phi = np.linspace(1e-3, 0.6, 50)
    u = phi * chi_cs(phi)
    eta = 1 + 16 / 5 * u + 64 / 25 * (1 + 12 / np.pi) * u**2
    np.testing.assert_allclose(enskog_viscosity(phi), eta, rtol=1e-13)
    b_rho = 4 * phi
    enskog = 1 / chi_cs(phi) + 0.8 * b_rho + 4 / 25 * (1 + 12 / np.pi) * b_rho**2 * chi_cs(phi)
    np.testing.assert_allclose(enskog_viscosity(phi), chi_cs(phi) * enskog, rtol=1e-13)
    np.testing.assert_allclose(tau_enskog(phi, 0.08), 1.25 * 0.08 * eta, rtol=1e-13)
    assert tau_enskog(1e-9, 0.08) == pytest.approx(0.1, rel=1e-7)   # dilute: Newtonian a* (eta*_E -> 1)


def test_bare_pressure_chi_switch():
    phi = np.array([0.2, 0.5])
    np.testing.assert_allclose(bare_pressure(phi), 1 + 4 * phi * chi_cm(phi))
    np.testing.assert_allclose(bare_pressure(phi, "carnahan_starling"), 1 + 4 * phi * chi_cs(phi))


@pytest.mark.parametrize("phi", [0.05, 0.4])
def test_advected_stress_equals_unadvected_at_vanishing_strain(phi):
    # at Pe = 1e-4 the strain at which the correlators have decayed is < 0.3, so a(t) - 1 < 0.015 and
    # Phi_{k(t)} = Phi_k to that order: the two stress_correlator branches must agree to ~(a - 1)^2,
    # in particular the last grid point must not drop out of the advected integrand once a(t) > 1
    from granflow.gitt.correlators import solve_sheared
    from granflow.gitt.stress import kernel_integrals
    from granflow.gitt.switches import Switches

    run = solve_sheared(phi, 0.85, 1e-4)
    adv = kernel_integrals(run, 0.85, Switches(stress_correlator="advected"))
    bare = kernel_integrals(run, 0.85, Switches(stress_correlator="unadvected"))
    strain = run.gammadot * run.solution.t[-1]
    print(f"phi={phi}: final strain {strain:.3f}", {k: adv[k] / bare[k] - 1 for k in adv})
    assert strain < 0.3
    assert adv["tau_kernel"] == pytest.approx(bare["tau_kernel"], rel=1e-5)
    for key in ("pressure_kernel_1", "pressure_kernel_2"):
        assert adv[key] == pytest.approx(bare[key], rel=1e-4)


def test_advected_square_keeps_the_mean_of_dephased_sound_and_agrees_where_phi_is_smooth():
    """Phi^2 at k a(t) by interpolating Phi^2 (the stress rule) or Phi (the rule before), on Delta q = 0.4."""
    from granflow.gitt.stress import _squared_at_advected

    q = (np.arange(100) + 0.5) * 0.4
    factor = np.array([1.0, 1.0137])                      # a(t): at rest, and a small strain
    t = 20.0                                                # sound dephased: c dq t = 8 rad between neighbours
    sound = np.cos(q * t)[None, :].repeat(2, axis=0)
    square_first = _squared_at_advected(q, 0.4, sound, factor, True)
    phi_first = _squared_at_advected(q, 0.4, sound, factor, True, square_first=False)
    np.testing.assert_allclose(square_first[0], sound[0] ** 2, rtol=1e-12)   # on the nodes: exact, both ways
    np.testing.assert_allclose(phi_first[0], sound[0] ** 2, rtol=1e-12)
    inner = q * factor[1] < q[-1]
    assert square_first[1][inner].mean() == pytest.approx(0.5, abs=0.05)      # the continuum mean of cos^2
    assert phi_first[1][inner].mean() < 0.4                                    # Phi interpolated loses amplitude
    smooth = np.exp(-0.05 * q)[None, :].repeat(2, axis=0)
    exact = np.exp(-0.1 * q * factor[1])
    for rule in (True, False):
        got = _squared_at_advected(q, 0.4, smooth, factor, True, square_first=rule)[1][inner]
        np.testing.assert_allclose(got, exact[inner], rtol=4e-4)   # O(dq^2): (0.1 dq)^2 / 8 = 2e-4


def test_advected_interpolation_is_numpy_interp_with_the_cell_rule():
    # the compiled walk against np.interp row by row, zero beyond the last cell (q_max + dq/2), bitwise
    from granflow.gitt.stress import _squared_at_advected
    q = (np.arange(100) + 0.5) * 0.4
    values = np.random.default_rng(3).uniform(-0.2, 1.0, (40, q.size))
    factor = np.concatenate([[1.0], np.sqrt(1.0 + np.linspace(0.0, 3.0, 39) ** 2)])
    expected = np.array([np.where(q * f <= q[-1] + 0.2, np.interp(q * f, q, v * v), 0.0) for f, v in zip(factor, values)])
    got = _squared_at_advected(q, 0.4, values, factor, True)
    assert np.array_equal(got, expected)
    assert got[0, -1] == values[0, -1] ** 2 and got[-1, -1] == 0.0
