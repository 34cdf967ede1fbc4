"""Dilute elastic model (Lun et al. 1984): limits derived independently of the code."""

import numpy as np
import pytest

import granflow
from granflow.hard_spheres import chi_cs
from granflow.kinetic import dilute_elastic as de

SQRT_PI = np.sqrt(np.pi)


def enskog_viscosity(phi):
    """Chapman-Cowling/Enskog shear viscosity over its dilute value, as a function of u = phi chi."""
    u = phi * chi_cs(phi)
    return 1.0 + 16.0 / 5.0 * u + 64.0 / 25.0 * (1.0 + 12.0 / np.pi) * u**2


@pytest.mark.parametrize("convention,limit", [("consistent", np.sqrt(5 / 8)), ("paper", np.sqrt(5 / 4))])
def test_dilute_near_elastic_limit(convention, limit):
    # Kinetic theory: eta0 = (5/16) sqrt(m T/pi)/sigma^2 and the Enskog cooling rate give
    # mu -> sqrt(5/8) sqrt(1-eps^2); the paper's normalisation is sqrt(2) larger (docs/physics.md §A).
    d = np.array([1e-6, 1e-9, 1e-12])
    ds = granflow.evaluate("dilute_elastic", 1e-9, d=d, convention=convention)
    ratio = ds.mu.values / np.sqrt(d * (2 - d))
    print(convention, "mu/sqrt(1-eps^2) at phi=1e-9:", ratio)
    np.testing.assert_allclose(ratio, limit, rtol=1e-7)


def test_f2_is_the_enskog_viscosity_at_eps_1():
    phi = np.linspace(0.01, 0.6, 50)
    chi = chi_cs(phi)
    _, f2, _ = de.lun_functions(phi, 0.0, chi)
    np.testing.assert_allclose(f2, 5 * SQRT_PI / (96 * chi) * enskog_viscosity(phi), rtol=1e-13)


def test_consistent_convention_obeys_the_energy_balance():
    # tau gammadot = Lun's dissipation (12/sqrt(pi))(1-eps^2) rho_p phi^2 chi T^(3/2)/sigma,
    # in the model's reduced units: tau-bar = (x F5 / phi) T-bar^(3/2)
    phi = np.linspace(0.02, 0.6, 30)
    eps = np.array([0.5, 0.85, 0.99])
    x = 1 - eps[:, None] ** 2
    f5 = 12 / SQRT_PI * chi_cs(phi) * phi**2
    for convention, expected_ratio in [("consistent", 1.0), ("paper", 0.5)]:
        ds = granflow.evaluate("dilute_elastic", phi, eps, convention=convention)
        f5_conv = f5 * (8.0 if convention == "paper" else 1.0)
        balance = x * f5_conv / phi * ds.temperature.values ** 1.5
        ratio = ds.tau.values / balance
        print(convention, "tau-bar / dissipation:", ratio.min(), ratio.max())
        np.testing.assert_allclose(ratio, expected_ratio, rtol=1e-12)


def test_regular_mu_equals_tau_over_pressure():
    ds = granflow.evaluate("dilute_elastic", np.linspace(0.05, 0.6, 12), [0.6, 0.9], convention="consistent")
    np.testing.assert_allclose(ds.mu, ds.tau / ds.pressure, rtol=1e-13)


def test_boltzmann_meets_full_only_when_dilute():
    ds = granflow.sweep("dilute_elastic", [1e-5, 0.6], 0.85, conventions=["paper"], variants=["full", "boltzmann"])
    mu = ds.mu.sel(convention="paper")
    assert mu.sel(variant="boltzmann", phi=1e-5) == pytest.approx(float(mu.sel(variant="full", phi=1e-5)), rel=1e-4)
    assert abs(float(mu.sel(variant="boltzmann", phi=0.6) / mu.sel(variant="full", phi=0.6)) - 1) > 0.05


@pytest.mark.parametrize("convention", ["paper", "consistent"])
def test_virial2_truncation_error_scales_as_phi_cubed(convention):
    phi = np.array([1e-3, 5e-4, 2.5e-4])
    ds = granflow.sweep("dilute_elastic", phi, 0.85, conventions=[convention], variants=["full", "virial2"])
    mu = ds.mu.sel(convention=convention)
    err = np.abs((mu.sel(variant="full") - mu.sel(variant="virial2")).values)
    orders = np.log2(err[:-1] / err[1:])
    print(convention, "virial-2 error orders:", orders)
    np.testing.assert_allclose(orders, 3.0, atol=0.07)


def test_minimum_closed_form_is_a_minimum_of_mu_in_u():
    # mu depends on phi only through u = phi chi: check d mu/du = 0 at u* numerically
    for d in [0.05, 0.15, 0.3]:
        u_star = de.minimum_u(d)
        r = 1 - d / 2
        a, b, c = de._f2_bracket(r)
        g = lambda u: np.sqrt(a + b * u + c * u * u) / (1 + 4 * r * u)
        h = 1e-5
        assert abs(g(u_star + h) - g(u_star - h)) < 1e-9
        assert g(u_star) < g(u_star + 0.05) and g(u_star) < g(u_star - 0.05)


def test_printed_f2_sign_gives_nan():
    # docs/physics.md K1: with -12/pi (as printed) F2 < 0 near phi = 0.3 at eps = 0.85 and mu = sqrt(<0)
    phi, eps = 0.3, 0.85
    r = (1 + eps) / 2
    chi = chi_cs(phi)
    f2_printed = 5 * SQRT_PI / 96 * (1 / (r * (2 - r) * chi) + 1.6 * (3 * r - 1) / (2 - r) * phi
                                     + 2.56 * r * chi * ((3 * r - 2) / (2 - r) - 12 / np.pi) * phi**2)
    print("printed F2 at phi=0.3, eps=0.85:", f2_printed)
    assert f2_printed < 0
    with np.errstate(invalid="ignore"):
        assert np.isnan(np.sqrt((1 - eps**2) * f2_printed))
    assert np.isfinite(granflow.evaluate("dilute_elastic", phi, eps).mu)


def test_unknown_variant_rejected():
    with pytest.raises(ValueError):
        granflow.evaluate("dilute_elastic", 0.2, 0.85, variant="virial3")
