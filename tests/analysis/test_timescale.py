"""Time-scale toy model, Pade and mu(I) laws, inertial number (granflow.analysis.timescale)."""

import numpy as np
import pytest
from scipy import integrate, special

from granflow.analysis import timescale as ts
from granflow.hard_spheres import chi
from granflow.mct import statics
from granflow.mct.dynamics import collision_frequency


# ---------------------------------------------------------------- strain quadrature, closed forms
@pytest.mark.parametrize("wi", [0.05, 0.7, 2.0, 30.0])
def test_strain_quadrature_exponential_decay_closed_form(wi):
    """gamma_c -> inf: int e^{-2 g/Wi}/sqrt(1+g^2/3) dg = sqrt(3) (pi/2)[H0(p) - Y0(p)], p = 2 sqrt(3)/Wi."""
    g, w, truncated = ts.strain_quadrature(wi, np.inf)
    p = 2 * np.sqrt(3) / wi
    stress = np.sqrt(3) * 0.5 * np.pi * (special.struve(0, p) - special.y0(p))
    pressure = 3 * (0.5 * np.pi * (special.struve(1, p) - special.y1(p)) - 1)
    assert not truncated
    assert w.sum() == pytest.approx(stress, rel=1e-10)
    assert (w * g).sum() == pytest.approx(pressure, rel=1e-9)
    # independent check of the closed forms themselves
    direct = integrate.quad(lambda x: np.exp(-2 * x / wi) / np.sqrt(1 + x * x / 3), 0, np.inf)[0]
    assert stress == pytest.approx(direct, rel=1e-8)


@pytest.mark.parametrize("gamma_c", [0.02, 0.3, 3.0])
def test_strain_quadrature_gaussian_decay_closed_form(gamma_c):
    """Gamma -> 0: int e^{-2 g^2/gc^2}/f dg = sqrt(3) e^{b/2} K0(b/2)/2 and the gamma-moment via erfc, b = 6/gc^2."""
    g, w, _ = ts.strain_quadrature(np.inf, gamma_c)
    b = 6 / gamma_c**2
    stress = np.sqrt(3) * special.k0e(b / 2) / 2
    pressure = 1.5 * np.sqrt(np.pi / b) * special.erfcx(np.sqrt(b))
    assert w.sum() == pytest.approx(stress, rel=1e-10)
    assert (w * g).sum() == pytest.approx(pressure, rel=1e-10)
    direct = integrate.quad(lambda x: x * np.exp(-2 * x * x / gamma_c**2) / np.sqrt(1 + x * x / 3), 0, np.inf)[0]
    assert pressure == pytest.approx(direct, rel=1e-8)


def test_strain_quadrature_reports_truncation():
    assert ts.strain_quadrature(1e6, 1e6, strain_max=100.0)[2]
    assert not ts.strain_quadrature(1e6, 1.0, strain_max=100.0)[2]
    with pytest.raises(ValueError):
        ts.strain_quadrature(0.0, 1.0)


# ---------------------------------------------------------------- toy-model integrals
def _independent_toy_integrals(phi, eps, wi, gamma_c, grid):
    """Adaptive scipy quad in strain, separately for every grid wavenumber, then the k sums."""
    g = statics.grid_from_name(grid)
    q, dq = g.q, g.dq
    s = statics.structure_factor(q, phi)
    ds = statics.structure_factor_derivative(q, phi)
    tau = p1 = p2 = 0.0
    for qi, si, dsi in zip(q, s, ds):
        def integrand(x, moment):
            f = np.sqrt(1 + x * x / 3)
            return x**moment * np.exp(-2 * x / wi - 2 * x * x / gamma_c**2) / f * statics.structure_factor_derivative(qi * f, phi)
        a = integrate.quad(integrand, 0, np.inf, args=(0,), limit=400, epsabs=0, epsrel=1e-11)[0]
        b = integrate.quad(integrand, 0, np.inf, args=(1,), limit=400, epsabs=0, epsrel=1e-11)[0]
        tau += dq * qi**4 * dsi / si**2 * a
        p1 += dq * qi**4 * dsi / si**2 * b
        p2 += dq * qi**3 * (si * si - si) / si**2 * b
    pre = (1 + eps) / (np.pi**2 * 6 * phi / np.pi)
    return {"tau_kernel": pre / 120 * tau, "pressure_kernel_1": pre / 72 * p1, "pressure_kernel_2": pre / 24 * p2}


@pytest.mark.parametrize("phi,eps,wi,gamma_c", [(0.4, 0.9, 3.0, 0.8), (0.15, 0.7, 0.2, 5.0)])
def test_toy_integrals_against_per_wavenumber_quad(phi, eps, wi, gamma_c):
    ref = _independent_toy_integrals(phi, eps, wi, gamma_c, "coarse")
    out = ts.toy_integrals(phi, eps, wi, gamma_c, grid="coarse")
    for key, value in ref.items():
        assert out[key] == pytest.approx(value, rel=1e-8), key


def test_small_wi_is_the_newtonian_green_kubo_limit():
    """Wi -> 0: only gamma << 1 contributes, f ~ 1: tau^K -> pre/120 J1(1) Wi/2, P1 -> pre/72 J1(1) Wi^2/4."""
    phi, eps = 0.3, 0.85
    q, dq = statics.STANDARD_GRID.q, statics.STANDARD_GRID.dq
    s, ds = statics.structure_factor(q, phi), statics.structure_factor_derivative(q, phi)
    j1 = dq * np.sum(q**4 * ds * ds / s**2)
    j2 = dq * np.sum(q**3 * ds * (s * s - s) / s**2)
    pre = (1 + eps) / (np.pi**2 * 6 * phi / np.pi)
    errors = []
    for wi in [1e-2, 1e-3]:
        out = ts.toy_integrals(phi, eps, wi, np.inf)
        errors.append(abs(out["tau_kernel"] / (pre / 120 * j1 * wi / 2) - 1))
        assert out["pressure_kernel_1"] == pytest.approx(pre / 72 * j1 * wi**2 / 4, rel=3e-3)
        assert out["pressure_kernel_2"] == pytest.approx(pre / 24 * j2 * wi**2 / 4, rel=3e-3)
    # measured 2.3e-5 at Wi = 1e-2 and 2.2e-7 at 1e-3: the correction is O(Wi^2) (f - 1 ~ gamma^2/6)
    assert errors[1] < 1e-6
    assert errors[1] < 0.02 * errors[0]


def test_kernel_terms_depend_on_pe_and_gamma_only_through_wi():
    a = ts.toy_model(0.35, 0.85, 1e-3, 2e-3, 0.4)
    b = ts.toy_model(0.35, 0.85, 4e-3, 8e-3, 0.4)
    for key in ("tau_kernel", "pressure_kernel_1", "pressure_kernel_2"):
        assert b[key] == pytest.approx(a[key], rel=1e-12)
    assert b["tau_enskog"] == pytest.approx(4 * a["tau_enskog"], rel=1e-12)
    assert a["wi"] == pytest.approx(0.5)
    assert a["mu"] == pytest.approx(a["tau"] / a["pressure"])
    assert a["pressure"] == pytest.approx(a["p0"] + a["pressure_kernel_1"] + a["pressure_kernel_2"])
    assert a["inertial"] == pytest.approx(float(ts.inertial_number(1e-3, 0.35, a["pressure"])))
    k = ts.toy_model(0.35, 0.85, 1e-3, 2e-3, 0.4, enskog=False)
    assert k["tau"] == k["tau_kernel"] and k["tau_enskog"] == 0.0


def test_pressure_sign_switch_flips_only_the_second_term():
    plus = ts.toy_integrals(0.3, 0.85, 1.0, 0.5, pressure_sign=1.0)
    minus = ts.toy_integrals(0.3, 0.85, 1.0, 0.5, pressure_sign=-1.0)
    assert minus["pressure_kernel_2"] == pytest.approx(-plus["pressure_kernel_2"])
    assert minus["pressure_kernel_2"] != 0
    assert minus["tau_kernel"] == plus["tau_kernel"]
    assert minus["pressure_kernel_1"] == plus["pressure_kernel_1"]


def test_large_gamma_c_tends_to_the_exponential_limit():
    ref = ts.toy_integrals(0.3, 0.85, 1.5, np.inf)
    near = ts.toy_integrals(0.3, 0.85, 1.5, 1e4)
    for key in ("tau_kernel", "pressure_kernel_1", "pressure_kernel_2"):
        assert near[key] == pytest.approx(ref[key], rel=1e-6)
    # and the strain-scale channel lowers the stress monotonically
    taus = [ts.toy_integrals(0.3, 0.85, 1.5, gc)["tau_kernel"] for gc in (0.1, 0.3, 1.0, 3.0)]
    assert np.all(np.diff(taus) > 0) and taus[-1] < ref["tau_kernel"]


def test_q_independent_correlator_makes_the_kernel_stress_grow_with_the_cutoff():
    """Measured: with q-independent Phi, k^4 S'(k) S'(k f)/S^2 does not decay, so tau^K ~ q_max at small Wi.

    (The paper's dilute estimate converges only because it uses Phi_q = exp(-D0 q^2 t).)
    """
    small = [ts.toy_integrals(0.3, 0.85, 1e-3, np.inf, grid=(m, 0.4))["tau_kernel"] for m in (100, 200, 400)]
    np.testing.assert_allclose(np.diff(np.log(small)) / np.log(2), 1.0, atol=0.02)
    p2 = [ts.toy_integrals(0.3, 0.85, 1e-3, np.inf, grid=(m, 0.4))["pressure_kernel_2"] for m in (100, 200, 400)]
    assert abs(p2[2] / p2[1] - 1) < 0.01  # the second pressure term converges


# ---------------------------------------------------------------- inertial number
def test_inertial_number_against_its_definition_in_dimensional_units():
    """I = gammadot sigma sqrt(rho_p/P), rho_p = 6 m/(pi sigma^3), with arbitrary m, sigma, T."""
    rng = np.random.default_rng(2)
    for _ in range(5):
        m, sigma, temp = 10 ** rng.uniform(-2, 2, 3)
        phi, pe, pbar = rng.uniform(0.01, 0.6), 10 ** rng.uniform(-5, 0), rng.uniform(1, 50)
        c = float(chi(phi, "clisby_mccoy"))
        omega_c = 4 * np.sqrt(np.pi) * (6 * phi / (np.pi * sigma**3)) * sigma**2 * c * np.sqrt(temp / m)
        gammadot = pe * omega_c
        pressure = pbar * (6 * phi / (np.pi * sigma**3)) * temp
        rho_p = 6 * m / (np.pi * sigma**3)
        expected = gammadot * sigma * np.sqrt(rho_p / pressure)
        assert float(ts.inertial_number(pe, phi, pbar)) == pytest.approx(expected, rel=1e-12)
        assert float(ts.inertial_number(pe, phi, pbar, chi=2.0)) == pytest.approx(expected * 2.0 / c, rel=1e-12)
    assert collision_frequency(0.5, "carnahan_starling") == pytest.approx(40.62, abs=5e-3)  # docs/physics.md §2


# ---------------------------------------------------------------- friction laws and their fits
def test_pade_law_limits_and_the_papers_reduction():
    i = np.logspace(-4, 1, 30)
    mu1, mu2, wi0, i0 = 0.3, 0.7, 0.05, 0.02
    np.testing.assert_allclose(ts.mu_pade(1e30, i, mu1, mu2, wi0, i0), ts.mu_of_i(i, mu1, mu2, i0), rtol=1e-12)
    assert ts.mu_of_i(1e-12, mu1, mu2, i0) == pytest.approx(mu1, rel=1e-9)
    assert ts.mu_of_i(1e12, mu1, mu2, i0) == pytest.approx(mu2, rel=1e-9)
    # Wi0/Wi = I0/I gives mu2/(1 + I0/I) (the paper's eqMupe step), whatever mu1
    c = 3.0
    for m1 in (0.1, 0.5):
        np.testing.assert_allclose(ts.mu_pade(c * i, i, m1, mu2, c * i0, i0), mu2 / (1 + i0 / i), rtol=1e-12)
    # ... but only then: proportional Wi with Wi0/c != I0 does not reduce
    assert np.max(np.abs(ts.mu_pade(c * i, i, mu1, mu2, 2 * c * i0, i0) / (mu2 / (1 + i0 / i)) - 1)) > 0.05


def test_fit_mu_of_i_recovers_parameters():
    i = np.logspace(-4, 0, 30)
    truth = (0.38, 0.64, 0.28)
    res = ts.fit_mu_of_i(i, ts.mu_of_i(i, *truth))
    np.testing.assert_allclose(res.values, truth, rtol=1e-8)
    rng = np.random.default_rng(7)
    hits, trials = np.zeros(3), 150
    for _ in range(trials):
        mu = ts.mu_of_i(i, *truth) * (1 + 0.01 * rng.standard_normal(i.size))
        res = ts.fit_mu_of_i(i, mu, sigma=0.01)
        hits += np.abs(res.values - truth) < res.stderr
    assert np.all(hits / trials > 0.58) and np.all(hits / trials < 0.78), hits / trials


def test_fit_mu_of_i_stops_unconverged_where_the_law_degenerates():
    """Few liquid points on a straight line in I: the law fits only with mu2 and I0 running off together.
    The fit stops at MU_OF_I_MAX_NFEV and says so; on the law itself it converges well inside that."""
    i = np.array([1e-3, 2e-3, 4e-3, 8e-3, 1.6e-2])
    for mu in (0.3 + 5.0 * i, 0.5 - 3.0 * i):
        res = ts.fit_mu_of_i(i, mu)
        assert not res.success and "function evaluations" in res.message
    res = ts.fit_mu_of_i(i, ts.mu_of_i(i, 0.3, 0.6, 4e-3))
    assert res.success
    np.testing.assert_allclose(res.values, (0.3, 0.6, 4e-3), rtol=1e-6)


def test_fit_mu_pade_recovers_parameters_on_independent_wi_and_i():
    wi, i = np.meshgrid(np.logspace(-3, 2, 12), np.logspace(-4, 0, 10))
    truth = (0.3, 0.7, 0.05, 0.02)
    res = ts.fit_mu_pade(wi, i, ts.mu_pade(wi, i, *truth))
    assert res.success
    np.testing.assert_allclose(res.values, truth, rtol=1e-7)
    rng = np.random.default_rng(8)
    zs = []
    for _ in range(40):
        mu = ts.mu_pade(wi, i, *truth) * (1 + 0.01 * rng.standard_normal(wi.shape))
        res = ts.fit_mu_pade(wi, i, mu)
        zs.append(np.abs(res.values - truth) / res.stderr)
    zs = np.array(zs)
    assert np.all(np.mean(zs < 1, axis=0) > 0.5) and np.all(np.mean(zs < 3, axis=0) > 0.95)


def test_fit_dataset_carries_values_errors_and_attrs():
    i = np.logspace(-4, 0, 20)
    res = ts.fit_mu_of_i(i, ts.mu_of_i(i, 0.4, 0.6, 0.1) * (1 + 0.01 * np.sin(9 * np.log(i))))
    ds = ts.fit_dataset(res, law="eqMuI")
    assert float(ds["i0"]) == res["i0"] and float(ds["i0_err"]) == res.error("i0") > 0
    assert ds.attrs["law"] == "eqMuI" and ds.attrs["dof"] == 17
    for var in ds.data_vars.values():
        assert {"units", "long_name", "description"} <= set(var.attrs)


def test_toy_model_dataset_and_mu_of_i_fit_on_it():
    phi = np.array([0.3, 0.45])
    pe = np.logspace(-4, -2, 4)
    ds = ts.toy_model_dataset(phi, pe, 0.85, np.array([1e-3, 1e-4]), 0.3, grid="coarse")
    assert ds["mu"].dims == ("phi", "pe")
    single = ts.toy_model(0.45, 0.85, float(pe[2]), 1e-4, 0.3, grid="coarse")
    assert float(ds["mu"].sel(phi=0.45).isel(pe=2)) == pytest.approx(single["mu"], rel=1e-12)
    for var in ds.data_vars.values():
        assert {"units", "long_name", "description"} <= set(var.attrs)
    # the mu(I) fit on synthetic rheology output built from known parameters
    pe_grid = np.logspace(-4, -1, 12)
    pbar = 5.0 + 100 * pe_grid
    phi_b = 0.5
    i = ts.inertial_number(pe_grid, phi_b, pbar)
    import xarray as xr
    data = xr.Dataset({"mu": ("pe", ts.mu_of_i(i, 0.35, 0.6, 0.05)), "pressure": ("pe", pbar)},
                      coords={"pe": pe_grid, "phi": phi_b})
    fit = ts.fit_mu_of_i_dataset(data)
    np.testing.assert_allclose([float(fit[k]) for k in ("mu1", "mu2", "i0")], [0.35, 0.6, 0.05], rtol=1e-7)
    np.testing.assert_allclose(fit["inertial"], np.sort(i))
    part = ts.fit_mu_of_i_dataset(data, where=data.pe > 2e-4)
    assert part.sizes["sample"] == int(np.sum(pe_grid > 2e-4))
