"""Sheared Enskog expansion: identities and limits derived independently of the code."""

import numpy as np
import pytest

import granflow
from granflow.hard_spheres import chi_cs
from granflow.kinetic import sheared_enskog as se

PHI = np.linspace(1e-4, 0.6, 61)


def test_kinetic_trace_vanishes_identically():
    c = se.coefficients(PHI)
    np.testing.assert_allclose(c.trace_k2, 0.0, atol=1e-12)
    np.testing.assert_allclose(sum(c.tau_k2), 0.0, atol=1e-12)


def test_bare_pressure_is_hard_sphere_equation_of_state():
    c = se.coefficients(PHI)
    np.testing.assert_allclose(c.pressure_0, 1 + 4 * PHI * chi_cs(PHI), rtol=1e-14)


def test_first_order_stress_is_enskog_viscosity():
    u = PHI * chi_cs(PHI)
    eta = 1 + 16 / 5 * u + 64 / 25 * (1 + 12 / np.pi) * u**2
    np.testing.assert_allclose(se.coefficients(PHI).tau1, eta, rtol=1e-13)


def test_dilute_coefficients_match_grad_bgk_usf():
    c = se.coefficients(np.array([1e-12]))
    assert c.alpha2[0] == pytest.approx(-0.8)
    assert c.alpha4[0] == pytest.approx(1 / 3)
    assert c.tau3[0] == pytest.approx(-2 / 3)
    assert c.omega2[0] == pytest.approx(3 / 32)
    s = se.state(1e-12, 1e-8, "consistent")
    x = 1e-8 * (2 - 1e-8)
    assert s["a_star"] / np.sqrt(x) == pytest.approx(np.sqrt(5 / 8), rel=1e-7)
    a1 = np.sqrt(5 / 8)
    a3 = a1**5 / (2 * 5 / 8) * (3 / 32 / a1**2 + 2 / 3)
    assert a3 == pytest.approx(0.2018, abs=1e-4)


def energy_balance_a_squared(c, x):
    """Exact root a*^2 of x (omega0 + omega2 a^2) = tau1 a^2 + tau3 a^4 (docs/physics.md §7.2), small branch."""
    # tau3 A^2 + (tau1 - x omega2) A - x omega0 = 0
    b = c.tau1 - x * c.omega2
    return 2 * x * se.OMEGA0 / (b + np.sqrt(b * b + 4 * c.tau3 * x * se.OMEGA0))


def test_alpha4_inverts_the_energy_balance():
    # eps(a) = sqrt(1 - x(a)) with x(a) = (tau1 a^2 + tau3 a^4)/(omega0 + omega2 a^2):
    # (eps - 1 - alpha2 a^2)/a^4 -> alpha4, which is the seed's alpha4 formula with alpha2 < 0 (K5)
    phi = np.array([0.05, 0.2, 0.4])
    c = se.coefficients(phi)
    a = 1e-2
    x_of_a = (c.tau1 * a**2 + c.tau3 * a**4) / (se.OMEGA0 + c.omega2 * a**2)
    eps = np.sqrt(1 - x_of_a)
    estimate = (eps - 1 - c.alpha2 * a**2) / a**4
    np.testing.assert_allclose(estimate, c.alpha4, rtol=2e-3)


def test_consistent_a_star_solves_energy_balance_to_next_order():
    # consistent (A): a* - a*_exact = O(x^(5/2)); the paper's a1 misses it at O(x^(1/2))
    phi = np.array([0.01, 0.2, 0.45])
    c = se.coefficients(phi)
    for convention, order in [("consistent", 2.5), ("paper", 0.5)]:
        errs = []
        for d in [1e-2, 5e-3, 2.5e-3]:
            x = d * (2 - d)
            exact = np.sqrt(energy_balance_a_squared(c, x))
            errs.append(np.abs(se.state(phi, d, convention)["a_star"] - exact))
        errs = np.array(errs)
        measured = np.log(errs[:-1] / errs[1:]) / np.log(2 * (2 - 1e-2) / (2 - 5e-3))
        print(convention, "a* error orders in x:", measured.ravel())
        np.testing.assert_allclose(measured, order, atol=0.06)


@pytest.mark.parametrize("convention,limit", [("consistent", np.sqrt(5 / 8)), ("paper", np.sqrt(5 / 4))])
def test_dilute_near_elastic_limit(convention, limit):
    d = np.array([1e-8, 1e-12])
    ds = granflow.evaluate("sheared_enskog", 1e-9, d=d, convention=convention)
    ratio = ds.mu.values / np.sqrt(d * (2 - d))
    print(convention, "mu/sqrt(1-eps^2):", ratio)
    np.testing.assert_allclose(ratio, limit, rtol=1e-7)


@pytest.mark.parametrize("convention", ["paper", "consistent"])
def test_equals_dilute_elastic_at_every_phi_as_eps_to_1(convention):
    d = 1e-9
    see = granflow.evaluate("sheared_enskog", PHI, d=d, convention=convention)
    lun = granflow.evaluate("dilute_elastic", PHI, d=d, convention=convention)
    rel = np.abs(see.mu / lun.mu - 1).max()
    print(convention, "max |mu_sEe/mu_de - 1| at d = 1e-9:", float(rel))
    assert rel < 1e-6
    # and they differ at eps = 0.85 (paper figMuMu3)
    assert np.abs(granflow.evaluate("sheared_enskog", PHI, 0.85, convention=convention).mu
                  / granflow.evaluate("dilute_elastic", PHI, 0.85, convention=convention).mu - 1).max() > 0.02


def test_splits_add_up():
    ds = granflow.sweep("sheared_enskog", PHI, [0.6, 0.85, 0.99], conventions=["paper"])
    s = ds.sel(convention="paper")
    np.testing.assert_allclose(s.tau.sel(variant="kinetic") + s.tau.sel(variant="collisional"),
                               s.tau.sel(variant="total"), rtol=1e-13)
    np.testing.assert_allclose(s.pressure.sel(variant="kinetic"), s.pressure_0, rtol=1e-14)
    np.testing.assert_allclose(s.pressure.sel(variant="kinetic") + s.pressure.sel(variant="collisional") - s.pressure_0,
                               s.pressure.sel(variant="total"), rtol=1e-13)
    np.testing.assert_allclose(s.mu.sel(variant="total"), s.tau.sel(variant="total") / s.pressure.sel(variant="total"))


def test_bagnold_peclet_numbers_differ_by_the_convention_factor():
    # Pe(1) = (4/5) a*, Pe(2) = Gamma_d/tau: at leading order their ratio is 2.4 omega0 a1^2 tau1,
    # i.e. 3 (paper, a1^2 = 2 omega0/tau1) and 3/2 (consistent): docs/physics.md item 11, K9
    for convention, ratio in [("paper", 3.0), ("consistent", 1.5)]:
        ds = granflow.evaluate("sheared_enskog", [1e-6, 0.3], d=1e-8, convention=convention)
        measured = (ds.pe_max_1 / ds.pe_max_2).values
        print(convention, "Pe(1)/Pe(2) as eps -> 1:", measured)
        np.testing.assert_allclose(measured, ratio, rtol=1e-6)


@pytest.mark.parametrize("convention", ["paper", "consistent"])
def test_virial_pressure_truncation_scales_as_phi_to_the_5th(convention):
    phi = np.array([0.004, 0.002, 0.001])
    x = 0.5  # at x = 0.2775 the phi^5 coefficient of the consistent P nearly vanishes (phi^6 dominates)
    err = np.abs(se.pressure_virial(phi, x, convention) - se.pressure_total(phi, x, convention))
    orders = np.log2(err[:-1] / err[1:])
    print(convention, "O(phi^4) virial pressure error orders:", orders)
    np.testing.assert_allclose(orders, 5.0, atol=0.06)


@pytest.mark.parametrize("convention", ["paper", "consistent"])
def test_eps_expanded_pressure_truncation_scales_as_d_cubed(convention):
    phi = np.array([0.1, 0.4])
    d = np.array([0.004, 0.002, 0.001])[:, None]
    err = np.abs(se.pressure_eps_expanded(phi, d, convention) - se.pressure_total(phi, d * (2 - d), convention))
    orders = np.log2(err[:-1] / err[1:])
    print(convention, "O((1-eps)^2) pressure error orders:", orders.ravel())
    np.testing.assert_allclose(orders, 3.0, atol=0.06)


def test_taylor_coefficients_of_a_known_function():
    coeffs = se.taylor_coefficients(lambda z: 1 / (1 - 2 * z), 6)
    np.testing.assert_allclose(coeffs, 2.0 ** np.arange(7), rtol=1e-9)


def test_printed_alpha2_sign_gives_nan():
    # docs/physics.md K5: with alpha2 = +tau1/(2 omega0) as printed, a1 = 1/sqrt(-alpha2) is NaN for every phi
    c = se.coefficients(PHI)
    with np.errstate(invalid="ignore"):
        a1_printed = 1 / np.sqrt(-(c.tau1 / (2 * se.OMEGA0)))
    assert np.all(np.isnan(a1_printed))
    assert np.all(np.isfinite(se.state(PHI, 0.15)["a_star"]))


def test_printed_pressure_prefactor_is_a_ninth():
    # eqPtot prints (a*/3)^2 instead of a*^2/3 (K7): the excess pressure would be 3x too small
    s = se.state(PHI, 0.15, "paper")
    c = se.coefficients(PHI)
    printed = (s["a_star"] / 3) ** 2 * (c.trace_k2 + c.trace_c2)
    np.testing.assert_allclose(s["delta_p_collisional"], 3 * printed, rtol=1e-13)


def test_stress_at_a_given_shear_rate():
    """stress_at: the dilute limit tau^k = a* (1 - (2/3) a*^2) with no collisional part; its Bagnold a* reproduces
    the Bagnold state near eps = 1 (the cubic terms differ at relative order 1 - eps^2); P = P0 + Delta P exactly."""
    from granflow.kinetic.sheared_enskog import stress_at

    dilute = stress_at(1e-8, 0.3)
    assert float(dilute["tau_kinetic"]) == pytest.approx(0.3 * (1 - 2 / 3 * 0.09), rel=1e-6)
    assert abs(float(dilute["tau_collisional"])) < 1e-6 and abs(float(dilute["pressure_collisional"])) < 1e-6
    for d in (1e-3, 0.15):
        s = se.state(0.3, d)
        t = stress_at(0.3, s["a_star"])
        assert float(t["pressure_total"]) == pytest.approx(float(s["pressure_0"] + s["delta_p_collisional"]), rel=1e-12)
    near = se.state(0.3, 1e-3)
    assert float(stress_at(0.3, near["a_star"])["tau_total"]) == pytest.approx(float(near["tau_total"]), rel=2e-5)
