"""Transition finder: located minima against closed forms, thresholds against a known saddle-node."""

import numpy as np
import pytest
from scipy.optimize import brentq

from granflow.hard_spheres import chi_cs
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


# ----------------------------------------------------------------- edge cases with exactly known extrema
EDGE_SCAN = np.linspace(0.0, 1.0, 101)        # step 0.01; ends and phi = 0.5 are scan points


def parabola(x0):
    return lambda phi, d: (np.asarray(phi) - x0) ** 2


def test_minimum_in_the_first_interval():
    (m,) = find_minima(parabola(0.004), EDGE_SCAN, 0.0)
    assert m["phi"] == pytest.approx(0.004, abs=1e-9)
    # bounding maxima: the scan ends, mu = 0.004^2 at phi = 0 (lower) and 0.996^2 at phi = 1
    assert m["side"] == -1 and m["partner"] == 0.0 and m["depth"] == pytest.approx(0.004**2, rel=1e-6)


def test_minimum_in_the_last_interval():
    (m,) = find_minima(parabola(0.996), EDGE_SCAN, 0.0)
    assert m["phi"] == pytest.approx(0.996, abs=1e-9)
    assert m["side"] == 1 and m["partner"] == 1.0 and m["depth"] == pytest.approx(0.004**2, rel=1e-6)


@pytest.mark.parametrize("x0,partner,side", [(0.6, 1.0, 1), (0.4, 0.0, -1)])
def test_partner_maximum_at_the_scan_end(x0, partner, side):
    # the lower bounding "maximum" is the nearer scan end, at distance 0.4: depth 0.16 exactly
    (m,) = find_minima(parabola(x0), EDGE_SCAN, 0.0)
    assert m["phi"] == pytest.approx(x0, abs=1e-9)
    assert (m["partner"], m["side"]) == (partner, side) and m["depth"] == pytest.approx(0.16, rel=1e-12)


def test_two_minima_share_the_maximum_between_them():
    a = 0.255                                   # minima at 0.5 -+ a, off the scan; maximum a^4 at 0.5 (on it)
    f = lambda phi, d: ((np.asarray(phi) - 0.5) ** 2 - a * a) ** 2
    left, right = find_minima(f, EDGE_SCAN, 0.0)
    assert left["phi"] == pytest.approx(0.5 - a, abs=1e-9) and right["phi"] == pytest.approx(0.5 + a, abs=1e-9)
    assert (left["side"], left["partner"]) == (1, 0.5) and (right["side"], right["partner"]) == (-1, 0.5)
    for m in (left, right):   # the ends (0.25 - a^2)^2 = 0.0346 lie above the central maximum a^4 = 0.0042
        assert m["mu"] == pytest.approx(0.0, abs=1e-15) and m["depth"] == pytest.approx(a**4, rel=1e-9)


def test_two_minima_with_the_outer_end_as_the_lower_maximum():
    # f = -cos(3 pi phi) on [0, 1]: minima at 0 (end, not interior) and 2/3; maxima at 1/3 (on no scan point) and 1
    f = lambda phi, d: -np.cos(3 * np.pi * np.asarray(phi)) + 0.1 * np.asarray(phi)
    minima = find_minima(f, EDGE_SCAN, 0.0)
    # f' = 3 pi sin(3 pi phi) + 0.1 = 0 near phi = 2/3 + 0.1/(9 pi^2) ... solve exactly by Brent on the closed form
    exact = brentq(lambda p: 3 * np.pi * np.sin(3 * np.pi * p) + 0.1, 0.6, 0.7, xtol=1e-14)
    assert len(minima) == 1 and minima[0]["phi"] == pytest.approx(exact, abs=1e-8)
    # the right bound is the end phi = 1 (f = 1.1), the left bound the maximum near 1/3 (f ~ 1.033): lower is left
    assert minima[0]["side"] == -1 and minima[0]["partner"] == pytest.approx(1 / 3, abs=0.01)


@pytest.mark.parametrize("f", [lambda phi, d: np.asarray(phi) ** 3 + np.asarray(phi),
                               lambda phi, d: -(np.asarray(phi) - 0.5) ** 2,
                               lambda phi, d: (np.asarray(phi) + 0.5) ** 2,
                               lambda phi, d: np.zeros_like(np.asarray(phi, dtype=float))])
def test_no_interior_minimum(f):
    # monotonic, a single maximum, a minimum outside the scan, constant: none found
    assert find_minima(f, EDGE_SCAN, 0.0) == []
