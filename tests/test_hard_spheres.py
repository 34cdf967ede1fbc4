"""Contact values: Carnahan-Starling and the Clisby-McCoy resummation (docs/physics.md §4.8)."""

import numpy as np
import pytest

from granflow.hard_spheres import chi, chi_cm, chi_cs, chi_series_coefficients


def test_carnahan_starling_closed_form_and_virial_start():
    assert chi_cs(0.5) == pytest.approx(6.0)
    # chi = 1 + (5/2) phi + ...: B3/B2^2 = 5/8 exactly (exact third virial coefficient)
    h = 1e-6
    assert (chi_cs(h) - 1.0) / h == pytest.approx(2.5, rel=1e-5)


def test_series_reproduces_exact_low_virial_coefficients():
    c = chi_series_coefficients()
    assert c[0] == 1.0 and c[1] == pytest.approx(2.5)  # B2, B3 exact
    assert c[2] == pytest.approx(18.3648 / 4, rel=1e-5)  # b3 from B4/B2^3 = 0.2869495


@pytest.mark.parametrize("phi,expected", [(0.30, 2.4866), (0.40, 3.7159), (0.50, 6.0060), (0.55, 7.9471), (0.60, 10.8927)])
def test_pade_44_table_of_physics_md(phi, expected):
    assert chi_cm(phi) == pytest.approx(expected, abs=1.5e-4)


def test_pade_reproduces_the_series_it_is_built_from():
    # Taylor coefficients of the [4/4] approximant equal the nine input coefficients
    from granflow.kinetic.sheared_enskog import taylor_coefficients

    coeffs = taylor_coefficients(lambda z: chi_cm(z), 8, radius=0.1)
    np.testing.assert_allclose(coeffs, chi_series_coefficients(), rtol=1e-7)


def test_pade_has_no_pole_and_stays_close_to_cs():
    phi = np.linspace(1e-4, 0.8, 4001)
    values = chi_cm(phi)
    assert np.all(np.isfinite(values)) and np.all(np.diff(values) > 0)
    dense = phi <= 0.6
    assert np.max(np.abs(values[dense] / chi_cs(phi[dense]) - 1)) < 0.01


def test_closure_switch():
    assert chi(0.4, "clisby_mccoy") == chi_cm(0.4)
    assert chi(0.4) == chi_cs(0.4)
    with pytest.raises(ValueError):
        chi(0.4, "percus_yevick")
    with pytest.raises(ValueError):
        chi_cm(0.4, order=(5, 5))


@pytest.mark.parametrize("m,n", [(4, 4), (3, 5), (5, 3), (8, 0), (2, 1)])
def test_pade_coefficients_agree_with_scipy(m, n):
    from scipy.interpolate import pade

    from granflow.hard_spheres import pade_coefficients

    c = chi_series_coefficients()
    p, q = pade_coefficients(c, m, n)
    p_ref, q_ref = pade(c[: m + n + 1], n, m)
    np.testing.assert_allclose(p[::-1], p_ref.coeffs, rtol=1e-10)
    np.testing.assert_allclose(q[::-1], q_ref.coeffs, rtol=1e-10)


def test_pade_coefficients_of_the_exponential_series():
    # Pade[1/1] of exp(x) is (1 + x/2)/(1 - x/2), independent of the library
    from math import factorial

    from granflow.hard_spheres import pade_coefficients

    p, q = pade_coefficients([1.0 / factorial(j) for j in range(3)], 1, 1)
    np.testing.assert_allclose(p, [1.0, 0.5])
    np.testing.assert_allclose(q, [1.0, -0.5])
