"""The calibration map (granflow.studies.calibration): the fit recovers a known parameter, its curvature error agrees
with a brute-force scan, and the versioned file keeps its contract and agrees with a fresh evaluation."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from granflow.dem.comparison import REGIMES
from granflow.gitt.bagnold import bagnold_chain
from granflow.gitt.rheology import Accuracy
from granflow.gitt.stress import bare_pressure, enskog_viscosity
from granflow.gitt.switches import CalibratedSwitches
from granflow.studies import calibration as cal


def _synthetic_reference(eps, phi, mu, pe, rel_err=0.01):
    """A DEM-reference-shaped dataset (dims eps, phi) holding the given mu, Pe_max and relative errors."""
    shape = (len(eps), len(phi))
    mu, pe = np.broadcast_to(mu, shape), np.broadcast_to(pe, shape)
    return xr.Dataset({"mu": (("eps", "phi"), mu), "mu_err": (("eps", "phi"), rel_err * mu),
                       "pe": (("eps", "phi"), pe), "pe_err": (("eps", "phi"), rel_err * pe),
                       "valid": (("eps", "phi"), np.ones(shape, bool))}, coords={"eps": eps, "phi": phi})


def test_scan_recovers_kappa_from_the_closed_form_enskog_bagnold_point():
    # grains generated from the Enskog-only Bagnold point written out here (docs/physics.md §4.6):
    # Pe = sqrt(4 kappa Gamma_d / (5 eta_E)), mu = (5/4) Pe eta_E / (1 + 4 phi chi), kappa = 1.37 (not a scan value)
    kappa, eps, phi = 1.37, 0.85, np.array([0.05, 0.2, 0.4])
    gamma_d = (1 - eps ** 2) / 3
    eta = enskog_viscosity(phi)
    pe = np.sqrt(4 * kappa * gamma_d / (5 * eta))
    mu = 1.25 * pe * eta / bare_pressure(phi)
    ref = _synthetic_reference([eps], phi, mu, pe)
    ds = cal.scan("kappa", ref, effect="enskog")
    assert str(ds.fit_status.values[0, 0]) == "converged"
    assert float(ds.best[0, 0]) == pytest.approx(kappa, rel=2e-3)
    # Pe ~ sqrt(kappa) and mu ~ sqrt(kappa): the curvature error follows from d ln q / d ln kappa = 1/2 exactly
    # sigma_x^-2 = sum over 6 terms of (1/2)^2/(0.01^2 + 0.05^2) for x = ln kappa
    expected = 1 / math.sqrt(6 * 0.25 / (0.01 ** 2 + 0.05 ** 2))
    assert float(ds.error[0, 0]) / kappa == pytest.approx(expected, rel=0.02)
    assert float(ds.chi2_best[0, 0]) < 1e-4 and np.all(np.nan_to_num(ds.residual_mu.values) < 1e-3)
    assert float(ds.chi2_default[0, 0]) > 1.0   # the reproduction's kappa = 1 is off


def _quadratic_model(p, phi):
    """ln q(p) per state: a smooth nonlinear dependence on p (the 'model' of the curvature test)."""
    return np.log(0.3) + 0.8 * (p - 1.0) * phi[None, :] + 0.3 * (p - 1.0) ** 2 * (1 + phi[None, :])


def test_curvature_error_agrees_with_a_brute_force_scan():
    phi = np.array([0.1, 0.3, 0.5])
    truth = 1.23
    mu_dem = np.exp(_quadratic_model(np.array([truth]), phi))[0] * np.array([1.03, 0.98, 1.05])
    pe_dem = np.exp(_quadratic_model(np.array([truth]), phi))[0] * np.array([0.97, 1.02, 1.01])
    err = 0.02 * mu_dem, 0.02 * pe_dem
    values = np.array([0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8])
    q = np.exp(_quadratic_model(values[:, None], phi))
    fit = cal.fit_scan(values, q, q, mu_dem, err[0], pe_dem, err[1], "linear", floor=0.05)
    assert fit["status"] == "converged"
    fine = np.linspace(0.6, 1.8, 200001)
    qf = np.exp(_quadratic_model(fine[:, None], phi))
    chi2 = cal.chi_square(qf, qf, mu_dem, err[0], pe_dem, err[1], 0.05)
    k = int(np.argmin(chi2))
    inside = fine[chi2 <= chi2[k] + 1.0]
    assert fit["best"] == pytest.approx(fine[k], abs=1e-3)
    assert fit["error"] == pytest.approx((inside[-1] - inside[0]) / 2, rel=0.03)
    assert fit["chi2_min"] == pytest.approx(chi2[k], rel=1e-3)


def test_fit_at_a_scan_end_says_so_and_gives_no_error():
    values = np.array([1.0, 2.0, 3.0, 4.0])
    mu = np.outer(values, np.ones(2))            # grains at 10: the scan never reaches them
    fit = cal.fit_scan(values, mu, mu, np.full(2, 10.0), np.full(2, 0.1), np.full(2, 10.0), np.full(2, 0.1))
    assert fit["status"] == "at_upper_bound" and fit["best"] == 4.0 and math.isnan(fit["error"])
    mu[1, 0] = np.nan                             # a failed Bagnold point removes its scan value: 3 left
    assert cal.fit_scan(values, mu, mu, np.full(2, 10.0), np.full(2, 0.1), np.full(2, 10.0),
                        np.full(2, 0.1))["status"] == "too_few_scan_values"


def test_calibrated_setting_sets_the_parameter_only():
    acc = Accuracy.from_preset("draft")
    sw, a = cal.calibrated_setting("cutoff", 48.0, acc)
    assert a.grid == (120, 0.4) and sw == CalibratedSwitches()
    sw, a = cal.calibrated_setting("gamma_c", 0.4, acc)
    assert (sw.gamma_c_kernel, sw.gamma_c_stress) == (0.4, 0.4) and a == acc
    assert cal.calibrated_setting("kappa", 2.7, acc)[0].kappa == 2.7
    with pytest.raises(ValueError, match="multiple"):
        cal.calibrated_setting("cutoff", 41.0, acc)
    for name, c in cal.CALIBRATIONS.items():   # every scan holds the reproduction value
        assert min(abs(v - c.default) for v in c.values) < 1e-12, name


# -- the versioned file (regenerated by `snakemake -j2 calibration`) ----------------------------------------------

def test_versioned_file_contract():
    from granflow.dem.reference import load as load_grains

    ds = cal.load()
    ref = load_grains()
    assert list(ds.calibration.values) == list(cal.CALIBRATIONS)
    np.testing.assert_allclose(ds.eps.values, ref.eps.values)
    np.testing.assert_allclose(ds.phi.values, ref.phi.values)
    assert list(ds.regime.values) == list(REGIMES)
    assert set(np.unique(ds.fit_status.values)) <= {"converged", "at_lower_bound", "at_upper_bound", "too_few_scan_values",
                                                "best_not_converged"}
    np.testing.assert_array_equal(ds.used.values, np.broadcast_to(ref.valid.values, ds.used.shape))
    conv = ds.converged.values
    assert np.all(np.isfinite(ds.best.values[conv])) and np.all(ds.error.values[conv] > 0)
    assert np.all(np.isfinite(ds.mu.values[ds.used.values & (ds.point_status.values == "converged")]))
    for name in ds.data_vars:
        assert {"units", "long_name"} <= set(ds[name].attrs), name
    for key in ("git_commit", "creation_time", "model_floor", "accuracy_preset", "cpu_seconds", "regenerate"):
        assert key in ds.attrs, key
    for name in ds.calibration.values:                # the scan holds the reproduction value
        one = ds.sel(calibration=name)
        assert np.nanmin(np.abs(one.scan_value.values - float(one.default_value))) < 1e-12


def test_versioned_file_agrees_with_a_fresh_evaluation():
    ds = cal.load()
    knobs = json.loads(ds.attrs["accuracy_knobs"])
    accuracy = Accuracy.from_knobs(knobs, ds.attrs["accuracy_preset"])
    name, eps = "kappa", 0.85
    one = ds.sel(calibration=name, eps=eps)
    phi = float(one.phi.values[one.used.values][0])
    best = float(one.best)
    switches, acc = cal.calibrated_setting(name, best, accuracy)
    fresh = bagnold_chain([phi], eps, "full", switches, acc)[0]
    assert fresh["converged"]
    assert fresh["pe_max"] == pytest.approx(float(one.pe_max.sel(phi=phi)), rel=2e-3)
    assert fresh["mu"] == pytest.approx(float(one.mu.sel(phi=phi)), rel=2e-3)


def test_generated_table_of_the_docs_is_current():
    from pathlib import Path

    from granflow.doc_blocks import replace_block

    doc = Path(__file__).resolve().parents[2] / "docs" / "liquid_gas.md"
    text = doc.read_text()
    assert replace_block(text, cal.TABLE_MARKERS, cal.markdown_table(cal.load())) == text, \
        "run `python -m granflow calibration-table --write`"
