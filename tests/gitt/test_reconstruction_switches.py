"""Reconstruction switches of the liquid-gas study: strain scales, stress vertex, pressure trace.

The angular prefactors are checked against a quadrature over the unit sphere of the Fuchs-Cates
tensor numerators (independent of the code's constants); the switches against limits in which two
readings must agree (no shear, infinite strain scale).
"""

import math

import numpy as np
import pytest

from granflow.gitt.correlators import solve_sheared
from granflow.gitt.kernel import advection_factor
from granflow.gitt.stress import PRESSURE_TRACE_FACTOR, kernel_integrals
from granflow.gitt.switches import Switches


def _sphere_average(f, n=64):
    """Average of f(x, y, z) over the unit sphere (Gauss-Legendre in cos(theta) x uniform phi)."""
    u, w = np.polynomial.legendre.leggauss(n)
    ph = np.linspace(0, 2 * np.pi, 2 * n, endpoint=False)
    uu, pp = np.meshgrid(u, ph, indexing="ij")
    s = np.sqrt(1 - uu**2)
    x, y, z = s * np.cos(pp), s * np.sin(pp), uu
    return float(np.sum(w[:, None] * f(x, y, z)) / (2 * 2 * n))


@pytest.mark.parametrize("gamma", [0.3, 1.0, 2.5])
def test_angular_averages_of_the_itt_tensor_numerators(gamma):
    # k(-t) = (k_x, k_y + gamma k_x, k_z) for the flow v_x = gammadot y; unit k
    shear = _sphere_average(lambda x, y, z: x * x * y * (y + gamma * x))
    trace_shear_vertex = _sphere_average(lambda x, y, z: x * (y + gamma * x) * 1.0)
    trace_stress_vertex = _sphere_average(lambda x, y, z: x * y * (x * x + (y + gamma * x) ** 2 + z * z))
    assert shear == pytest.approx(1 / 15, rel=1e-12)
    assert trace_shear_vertex == pytest.approx(gamma / 3, rel=1e-12)
    assert trace_stress_vertex == pytest.approx(2 * gamma / 15, rel=1e-12)
    # prefactors: (kT/2) int d^3k/(2 pi)^3 = (kT/2)/(2 pi^2) int k^2 dk; P = trace/3
    pre = 0.5 / (2 * np.pi**2)
    assert pre * shear * np.pi**2 == pytest.approx(1 / 60)
    assert pre * trace_shear_vertex / gamma / 3 * np.pi**2 == pytest.approx(PRESSURE_TRACE_FACTOR["shear_vertex"])
    assert pre * trace_stress_vertex / gamma / 3 * np.pi**2 == pytest.approx(PRESSURE_TRACE_FACTOR["stress_vertex"])


def test_strain_scale_switches_validate_and_default_to_sqrt3():
    s = Switches()
    assert s.gamma_c_kernel == s.gamma_c_stress == pytest.approx(math.sqrt(3))
    assert Switches(gamma_c_kernel=2).gamma_c_kernel == 2.0
    for bad in (0, -1.0, float("nan"), float("inf"), True, "1"):
        with pytest.raises(ValueError):
            Switches(gamma_c_stress=bad)
    with pytest.raises(ValueError):
        Switches(stress_vertex="both")
    with pytest.raises(ValueError):
        Switches(pressure_trace="x")


def test_advection_factor_strain_scale():
    t = np.array([0.0, 1.0, 10.0])
    np.testing.assert_allclose(advection_factor(0.5, t), np.sqrt(1 + (0.5 * t) ** 2 / 3), rtol=1e-14)
    np.testing.assert_allclose(advection_factor(0.5, t, 0.1), np.sqrt(1 + (5 * t) ** 2), rtol=1e-14)


@pytest.fixture(scope="module")
def run():
    return solve_sheared(0.3, 0.85, 0.02)


def test_infinite_kernel_strain_scale_is_the_unsheared_kernel():
    # gamma_c_kernel -> inf removes the advection of c(k(t)): the correlator of Pe = 0 (same solver)
    a = solve_sheared(0.3, 0.85, 0.02, Switches(gamma_c_kernel=1e12)).solution
    b = solve_sheared(0.3, 0.85, 0.0).solution
    n = min(a.t.size, b.t.size)
    np.testing.assert_allclose(a.t[:n], b.t[:n])
    assert np.max(np.abs(a.phi[:n] - b.phi[:n])) < 1e-9


def test_small_kernel_strain_scale_decorrelates_faster(run):
    fast = solve_sheared(0.3, 0.85, 0.02, Switches(gamma_c_kernel=0.1)).solution
    i = np.argmin(np.abs(run.kernel.q - 7.0))
    t = 30.0 / run.gammadot * 0.01   # strain 0.3
    assert np.interp(t, fast.t, fast.phi[:, i]) < np.interp(t, run.solution.t, run.solution.phi[:, i])


def test_infinite_stress_strain_scale_is_the_unadvected_integrand(run):
    # gamma_c_stress -> inf: k(t) = k, 1/sqrt(...) = 1, so the advected and unadvected vertices agree
    far = Switches(gamma_c_stress=1e12)
    a = kernel_integrals(run, 0.85, far)
    b = kernel_integrals(run, 0.85, Switches(gamma_c_stress=1e12, stress_vertex="unadvected",
                                             stress_correlator="unadvected"))
    for k in a:
        assert a[k] == pytest.approx(b[k], rel=1e-12)
    # and a smaller strain scale cuts the stress integral (faster decorrelation of the vertex)
    assert kernel_integrals(run, 0.85, Switches(gamma_c_stress=0.1))["tau_kernel"] < kernel_integrals(run, 0.85)["tau_kernel"]


def test_pressure_trace_rescales_only_the_first_pressure_term(run):
    a = kernel_integrals(run, 0.85)
    b = kernel_integrals(run, 0.85, Switches(pressure_trace="stress_vertex"))
    assert b["pressure_kernel_1"] / a["pressure_kernel_1"] == pytest.approx(36 / 90, rel=1e-13)
    assert b["tau_kernel"] == a["tau_kernel"] and b["pressure_kernel_2"] == a["pressure_kernel_2"]


def test_unadvected_vertex_agrees_at_vanishing_strain():
    # Newtonian limit: the strain over the decay is ~ 1e-4, S'(k(t)) = S'(k) to O(gamma^2)
    r = solve_sheared(0.2, 0.85, 1e-5)
    a = kernel_integrals(r, 0.85)
    b = kernel_integrals(r, 0.85, Switches(stress_vertex="unadvected"))
    assert b["tau_kernel"] == pytest.approx(a["tau_kernel"], rel=1e-5)
    assert b["tau_kernel"] != a["tau_kernel"]


def test_exact_first_order_trace_keeps_a_derivative_term_the_isotropic_reduction_drops():
    # <k_x k_y(-t) F(|k(-t)|)> = gamma [5 F + k F']/15 + O(gamma^2) for unit angular measure (docs/liquid_gas.md §2.2)
    k, gamma = 3.0, 1e-3
    F = lambda x: np.sin(x) / x**2  # noqa: E731 (any smooth k-dependence)
    dF = lambda x: (x * np.cos(x) - 2 * np.sin(x)) / x**3  # noqa: E731
    exact = _sphere_average(lambda x, y, z: x * (y + gamma * x) * F(k * np.sqrt(1 + 2 * gamma * x * y + (gamma * x) ** 2)), 80)
    assert exact / gamma == pytest.approx((5 * F(k) + k * dF(k)) / 15, rel=1e-4)
    assert abs(exact / gamma - F(k) / 3) > 0.5 * abs(F(k) / 3)   # the isotropic reduction is off at O(gamma)


def test_exact_angles_reduce_to_the_isotropic_stress_at_vanishing_strain():
    # strain ~ 1e-4 over the decay: |k(-t)| = k, both averages of the shear numerator are 1/15
    r = solve_sheared(0.2, 0.85, 1e-5)
    a = kernel_integrals(r, 0.85)
    b = kernel_integrals(r, 0.85, Switches(stress_angles="exact"))
    assert b["tau_kernel"] == pytest.approx(a["tau_kernel"], rel=1e-4)
    with pytest.raises(ValueError):
        Switches(stress_angles="exact", pressure_trace="stress_vertex")


def test_exact_angles_differ_from_the_isotropic_reduction_under_shear(run):
    a = kernel_integrals(run, 0.85)
    b = kernel_integrals(run, 0.85, Switches(stress_angles="exact"))
    print({k: (a[k], b[k]) for k in a})
    assert abs(b["tau_kernel"] / a["tau_kernel"] - 1) > 0.01 and b["pressure_kernel_1"] > 0


def test_calibrated_switches_are_the_only_path_to_a_continuous_kappa():
    from granflow.gitt.switches import CalibratedSwitches

    with pytest.raises(ValueError):
        Switches(kappa=1.3)                      # the reproduction's switches keep kappa in {1, 3/2}
    c = CalibratedSwitches(kappa=1.3)
    assert c.kappa == 1.3 and c.as_attrs()["switch_calibrated"] == "kappa" and "switch_calibrated" not in Switches().as_attrs()
    for bad in (0, -1.0, float("nan"), float("inf"), True):
        with pytest.raises(ValueError):
            CalibratedSwitches(kappa=bad)
    with pytest.raises(ValueError):
        CalibratedSwitches(pressure_sign=2)      # every other switch validated as before
    assert Switches(phi_mct_scale=0.9).phi_mct_scale == 0.9
    for bad in (0.0, 1.2, True):
        with pytest.raises(ValueError):
            Switches(phi_mct_scale=bad)


def test_density_mapping_moves_the_kernel_statics_only():
    # phi_MCT = s phi enters the memory kernel only. In the glass the long-time limit f_q of the MCT equation,
    # f/(1 - f) = m[f], involves the kernel and not Omega_q or nu_q: the mapped solve at phi must have the plateau of
    # the unmapped solve at s phi, whatever its (true-phi) frequencies; the unmapped solve at phi has another.
    from granflow.gitt.rheology import Accuracy

    acc = Accuracy.from_preset("draft")
    settings = acc.solver_at(0.58, 0.85)
    mapped = solve_sheared(0.58 / 0.95, 0.85, 0.0, Switches(phi_mct_scale=0.95), acc.grid, settings)
    at_s_phi = solve_sheared(0.58, 0.85, 0.0, Switches(), acc.grid, settings).solution
    assert np.max(np.abs(mapped.solution.phi[-1] - at_s_phi.phi[-1])) < 1e-6
    assert mapped.solution.phi[-1].min() > 0.1           # a glass: the plateau is there
    assert mapped.kernel.phi == pytest.approx(0.58 / 0.95)  # the stress integrals read the true phi's statics
    with pytest.raises(ValueError, match="one-time"):
        solve_sheared(0.3, 0.85, 0.02, Switches(phi_mct_scale=0.9, memory_kernel="two_time"))
    with pytest.raises(ValueError, match="close packing"):
        solve_sheared(0.62, 0.85, 0.02, Switches(phi_mct_scale=1.05))
