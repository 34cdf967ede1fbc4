"""The symbolic derivations (sympy) reproduce the numerical truncated expansions."""

import numpy as np
import pytest

sp = pytest.importorskip("sympy")

from granflow.kinetic import derivations, dilute_elastic, sheared_enskog  # noqa: E402


@pytest.mark.parametrize("convention", ["paper", "consistent"])
def test_lun_virial2_coefficients_match_sympy_series(convention):
    coeffs, (r, x) = derivations.lun_mu_virial2(convention)
    for d in [0.5, 0.15, 1e-3]:
        symbolic = [float(c.subs({r: 1 - d / 2, x: d * (2 - d)})) for c in coeffs]
        np.testing.assert_allclose(dilute_elastic.mu_virial2_coefficients(d, convention), symbolic, rtol=1e-12)


@pytest.mark.parametrize("convention", ["paper", "consistent"])
def test_sheared_enskog_virial_pressure_matches_sympy_series(convention):
    x = 1 - 0.85**2
    symbolic = derivations.sheared_enskog_pressure_series(x, convention)
    numeric = sheared_enskog.taylor_coefficients(lambda z: sheared_enskog.pressure_total(z, x, convention), 4)
    print(convention, "P^tot virial coefficients at eps = 0.85:", symbolic)
    np.testing.assert_allclose(numeric, symbolic, rtol=1e-9)
