"""Transition finder: located minima against closed forms, thresholds against a known saddle-node."""

import numpy as np
import pytest
from scipy.optimize import brentq

from granflow.contact import chi_cs
from granflow.kinetic import dilute_elastic as de
from granflow.transitions import boundary_crossing, find_minima, gas_transitions, mu_function, threshold

PHI_SCAN = np.linspace(1e-3, 0.6, 600)


@pytest.mark.parametrize("convention", ["paper", "consistent"])
@pytest.mark.parametrize("eps", [0.5, 0.85, 0.9999])
def test_lun_minimum_matches_closed_form(eps, convention):
    # mu_de depends on phi only through u = phi chi, with a minimum at the closed-form u*(eps)
    d = 1 - eps
    u_star = de.minimum_u(d)
    phi_star = brentq(lambda p: p * chi_cs(p) - u_star, 1e-6, 0.6, xtol=1e-15)
    minima = find_minima(mu_function("dilute_elastic", "full", convention), PHI_SCAN, d)
    print(f"eps={eps} {convention}: Brent {minima[0]['phi']:.10f}, closed form {phi_star:.10f}")
    assert len(minima) == 1
    assert minima[0]["phi"] == pytest.approx(phi_star, abs=1e-7)


def test_virial2_minimum_is_the_vertex_of_the_parabola():
    d = 0.15
    m0, m1, m2 = de.mu_virial2_coefficients(d)
    minima = find_minima(mu_function("dilute_elastic", "virial2", "paper"), PHI_SCAN, d)
    assert minima[0]["phi"] == pytest.approx(-m1 / (2 * m2), abs=1e-7)
    # depth relative to the lower scan end: the parabola at phi = 0.6 or at phi = 1e-3
    lower_end = min(m0 + m1 * PHI_SCAN[[0, -1]] + m2 * PHI_SCAN[[0, -1]] ** 2)
    assert minima[0]["depth"] == pytest.approx(lower_end - (m0 - m1**2 / (4 * m2)), rel=1e-6)


def saddle(phi, d):
    """Cubic with a minimum at 0.3 + sqrt(s/3) for s = d - 0.1 > 0 that vanishes at d = 0.1 (eps = 0.9)."""
    z = np.asarray(phi) - 0.3
    return z**3 - (np.asarray(d) - 0.1) * z


def test_saddle_node_threshold_of_a_known_cubic():
    minima = find_minima(saddle, PHI_SCAN, 0.13)
    assert len(minima) == 1 and minima[0]["phi"] == pytest.approx(0.4, abs=1e-7)
    assert minima[0]["side"] == -1  # the partner maximum is at smaller phi (0.2)
    assert find_minima(saddle, PHI_SCAN, 0.07) == []
    d_star, phi_star, ok = threshold(saddle, minima[0], 0.13, 0.07, margin=0.01)
    assert ok and d_star == pytest.approx(0.1, abs=1e-9) and phi_star == pytest.approx(0.3, abs=1e-4)


def test_boundary_crossing_of_a_moving_parabola():
    f = lambda phi, d: (np.asarray(phi) - (np.asarray(d) - 0.049)) ** 2  # minimum at d - 0.049
    d_star, ok = boundary_crossing(f, 1e-3, 0.1, 0.02)
    assert ok and d_star == pytest.approx(0.05, abs=1e-9)
    assert boundary_crossing(f, 1e-3, 0.1, 0.09) == (pytest.approx(np.nan, nan_ok=True), False)


def test_gas_transitions_dataset_and_paper_numbers():
    eps = np.array([0.85, 0.95, 0.985, 0.99, 0.9999])
    ds = gas_transitions(cases=[("dilute_elastic", "full"), ("maxwell", "bare")], eps=eps, n_scan=400)
    assert set(ds.phi_min.dims) == {"convention", "case", "eps", "minimum"}
    for name in ("phi_min", "depth", "eps_threshold", "n_minima"):
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["description"]
    lun = ds.sel(case="dilute_elastic/full", convention="paper")
    assert np.all(lun.n_minima == 1)
    imm = ds.sel(case="maxwell/bare", convention="paper")
    print("IMM-bare (paper) minima:", imm.n_minima.values, "threshold eps:", imm.eps_threshold.values,
          "relative depth at 0.99:", float(imm.relative_depth.sel(eps=0.99, minimum=0)))
    assert imm.n_minima.sel(eps=0.85) == 0 and imm.n_minima.sel(eps=0.9999) == 1
    assert 0.985 < float(imm.eps_threshold[0]) < 0.99 and imm.threshold_kind[0] == 1
