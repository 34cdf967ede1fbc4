"""The validity map's verdicts on synthetic grains with known answers (granflow.dem.agreement)."""

import numpy as np
import pytest
import xarray as xr

from granflow.dem.agreement import NO_VALUE, OUTSIDE, UNDECIDED, WITHIN, agreement, validity_map, verdict
from granflow.dem.comparison import model_at_states, model_distance

PHI = np.array([0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.58])


def _reference(rel_err=0.01, valid=None):
    """Two eps of grains: mu = 0.3 + 0.1 phi, Pe = 0.02/phi, relative standard error ``rel_err``."""
    mu = np.tile(0.3 + 0.1 * PHI, (2, 1))
    pe = np.tile(0.02 / PHI, (2, 1))
    valid = np.ones(mu.shape, bool) if valid is None else np.asarray(valid, bool)
    return xr.Dataset({"mu": (("eps", "phi"), mu), "mu_err": (("eps", "phi"), rel_err * mu),
                       "pe": (("eps", "phi"), pe), "pe_err": (("eps", "phi"), rel_err * pe),
                       "valid": (("eps", "phi"), valid)}, coords={"eps": [0.85, 0.99], "phi": PHI})


def _curve(mu_factor=1.0, pe_factor=1.0, phi=np.linspace(0.01, 0.6, 200)):
    return xr.Dataset({"mu": ("phi", mu_factor * (0.3 + 0.1 * phi)), "pe": ("phi", pe_factor * 0.02 / phi)},
                      coords={"phi": phi})


def test_verdict_bands():
    """Within when |delta| + 2 sigma <= t, outside when |delta| - 2 sigma > t, undecided between, no value on NaN."""
    codes = verdict([0.02, -0.02, 0.04, 0.10, 0.045, np.nan], [0.01, 0.01, 0.01, 0.01, 0.0, 0.01], 0.05)
    assert codes.tolist() == [WITHIN, WITHIN, UNDECIDED, OUTSIDE, WITHIN, NO_VALUE]


def test_a_model_identical_to_the_grains_is_within_five_percent():
    ref = _reference()
    out = agreement(ref.isel(eps=0), {"grains": _curve()})
    assert np.abs(out["mu_deviation"]).max() < 1e-3 and np.abs(out["pe_deviation"]).max() < 1e-2
    assert (out["mu_verdict"] == WITHIN).all() and (out["pe_verdict"] == WITHIN).all()
    assert model_distance(ref.isel(eps=0), _curve())["liquid"] == pytest.approx(0.0, abs=1e-3)


def test_a_model_off_by_ten_percent():
    """10 % high, 1 % DEM error: beyond 5 % and within 20 % at every state; with a 4 % DEM error undecided at 5 %."""
    out = agreement(_reference().isel(eps=0), {"high": _curve(mu_factor=1.1)})
    assert out["mu_deviation"].values == pytest.approx(0.1, abs=1e-3)
    assert out["mu_deviation_err"].values == pytest.approx(0.011, rel=1e-3)   # (model/DEM) sigma/DEM
    assert (out["mu_verdict"].sel(threshold=0.05) == OUTSIDE).all()
    assert (out["mu_verdict"].sel(threshold=0.2) == WITHIN).all()
    noisy = agreement(_reference(rel_err=0.04).isel(eps=0), {"high": _curve(mu_factor=1.1)})
    assert (noisy["mu_verdict"].sel(threshold=0.05) == UNDECIDED).all()


def test_no_value_outside_the_model_grid_and_at_flagged_states():
    valid = np.ones((2, PHI.size), bool)
    valid[0, 2] = False
    ref = _reference(valid=valid)
    short = _curve(phi=np.linspace(0.01, 0.35, 50))
    out = agreement(ref.isel(eps=0), {"short": short})
    codes = out["mu_verdict"].sel(threshold=0.05, model="short").values
    assert codes[2] == NO_VALUE and (codes[PHI > 0.35] == NO_VALUE).all() and (codes[[0, 1, 3]] == WITHIN).all()
    assert model_at_states(ref.isel(eps=0), short)["phi"].size == PHI.size - 1


def test_map_over_eps_fills_absent_models_with_no_value():
    ref = _reference()
    out = validity_map(ref, {0.85: {"a": _curve(), "b": _curve(pe_factor=3.0)}, 0.99: {"a": _curve(mu_factor=0.5)}})
    assert out["mu_verdict"].dims == ("threshold", "eps", "phi", "model")
    assert (out["mu_verdict"].sel(eps=0.99, model="b") == NO_VALUE).all()
    assert (out["pe_verdict"].sel(eps=0.85, model="b") == OUTSIDE).all()
    assert out["mu_deviation"].sel(eps=0.99, model="a").values == pytest.approx(-0.5)
    assert out["mu_curve"].sel(eps=0.85, model="b").dropna("phi_curve").size == 200
