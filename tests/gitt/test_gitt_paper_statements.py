"""The paper's GITT statements (docs/physics.md §R), each as a test that prints its measured number.

Defaults of docs/physics.md §9 throughout, at the ``draft`` accuracy preset (seconds per test; the
claims table evaluates the pipeline's ``standard`` datasets).  A test asserts only what physics requires;
whether the paper's statement holds (e.g. the maximum of the Bagnold mu near phi = 0.40, claims
``gitt_mu_max_085/099``) is recorded PASS/FAIL in the claims table (:mod:`granflow.claims`), never
locked in here.
"""

from functools import lru_cache

import numpy as np
import pytest

from granflow.gitt.bagnold import bagnold_point, pe_max_enskog
from granflow.gitt.rheology import Accuracy, point
from granflow.presets import resolve

DRAFT = Accuracy.from_knobs(resolve("draft"), "draft")


@lru_cache(maxsize=None)
def bag(phi, eps, effect="full"):
    return bagnold_point(phi, eps, effect, accuracy=DRAFT)


@pytest.mark.parametrize("eps", [0.85, 0.99])
def test_pe_max_decreases_with_phi(eps):
    pe = [bag(p, eps)["pe_max"] for p in (0.3, 0.4, 0.5)]
    print(f"eps={eps}: Pe_max at phi = 0.3, 0.4, 0.5: {pe}")
    assert pe[0] > pe[1] > pe[2]


def test_kernel_only_pe_max_grows_without_bound_as_phi_to_0():
    """Kernel-only Bagnold point: tau^K ~ c phi Pe when dilute (test_stress_integrals), so tau^K Pe = kappa Gamma_d
    gives Pe_max ~ phi^(-1/2), slope -1/2 in the resolved limit (a coarse time grid only steepens it)."""
    phi = (0.1, 0.03, 0.01)
    pe = [bag(p, 0.99, "kernel")["pe_max"] for p in phi]
    slope = np.log(pe[2] / pe[0]) / np.log(phi[2] / phi[0])
    print(f"kernel-only Pe_max at phi = {phi}: {pe}; d log Pe / d log phi = {slope:.3f}")
    assert pe[0] < pe[1] < pe[2] and slope < -0.4


def test_enskog_and_full_pe_max_meet_as_phi_to_0():
    """The kernel's share of Pe_max vanishes about linearly in phi (measured at standard, printed with -s:
    -16 %, -5.4 %, -1.8 %, -0.42 % at phi = 0.1, 0.03, 0.01, 0.003)."""
    standard = Accuracy.from_knobs(resolve("standard"), "standard")
    phis = (0.1, 0.03, 0.01, 0.003)
    dev = {p: bagnold_point(p, 0.99, "full", accuracy=standard)["pe_max"] / float(pe_max_enskog(p, 0.01)) - 1
           for p in phis}
    print("Pe_max(full)/Pe_max(enskog) - 1:", dev)
    assert all(dev[a] < dev[b] < 0 for a, b in zip(phis, phis[1:]))
    assert abs(dev[0.003]) < 0.01 and dev[0.01] / dev[0.003] > 2


@pytest.mark.parametrize("phi", [0.01, 0.1, 0.3])
def test_gas_correlator_decays_once_at_t_omega_c_of_order_1(phi):
    """figPhi/figPhig: in the gas Phi decays in a single step at t omega_c ~ 1.

    Measured: the envelope max_{t' >= t} |Phi_q(t')| at q ~ 7 crosses 1/e at t omega_c between 0.3 and 10;
    at phi <= 0.2 Phi oscillates about 0 under that envelope (underdamped: nu_q < 2 Omega_q).
    """
    r = point(phi, 0.85, 1e-3, "full", accuracy=DRAFT, keep_correlators=True)
    i = int(np.argmin(np.abs(r["q"] - 7.0)))
    phi_q, t = r["phi_q"][:, i], r["t"] * r["omega_c"]
    envelope = np.maximum.accumulate(np.abs(phi_q)[::-1])[::-1]
    t_e = t[np.argmax(envelope < np.exp(-1))]
    print(f"phi={phi}: envelope of Phi_q(q=7) reaches 1/e at t omega_c = {t_e:.3f}")
    assert 0.3 < t_e < 10


@pytest.mark.parametrize("phi,eps,pe", [(0.01, 0.5, 1e-8), (0.01, 0.9999, 0.05), (0.6, 0.5, 1e-8),
                                        (0.6, 0.9999, 1e-8), (0.6, 0.5, 0.02), (0.3, 0.7, 1e-8)])
def test_no_nan_at_the_corners(phi, eps, pe):
    r = point(phi, eps, pe, "full", accuracy=DRAFT)
    print(phi, eps, pe, r["status"], r["mu"], r["blocks"], r["max_iterations"])
    assert np.isfinite(r["mu"]) and r["mu"] > 0
    assert r["converged"] or r["status"] in ("max_iterations", "non_finite")


@pytest.fixture(scope="module")
def phi_c_085():
    from granflow.mct.glass import glass_transition

    return glass_transition(eps=0.85, lo=0.50, hi=0.60, xtol=1e-6)["phi_c"]   # standard grid, as the GITT default


@pytest.mark.parametrize("offset", [-1e-4, 1e-4])
def test_near_the_glass_transition_at_tiny_pe_converges_or_is_flagged(offset, phi_c_085):
    phi_c = phi_c_085
    r = point(phi_c + offset, 0.85, 1e-7, "full", accuracy=DRAFT)
    print(f"phi_c{offset:+g}: {r['status']}, blocks {r['blocks']}, max iterations/point {r['max_iterations']}, mu {r['mu']:.4g}")
    assert np.isfinite(r["mu"]) and r["max_iterations"] < 10_000
    assert r["converged"] or r["status"] != "converged"
