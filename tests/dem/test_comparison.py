"""Extrema of the simulated mu(phi) and the model distance, on synthetic data with known answers."""

import numpy as np
import pytest
import xarray as xr

from granflow.dem.comparison import comparison_table, extrema, model_distance


def _dem(phi, mu, err=0.005, homogeneous=None):
    phi = np.asarray(phi, float)
    n = phi.size
    homogeneous = np.ones(n, bool) if homogeneous is None else np.asarray(homogeneous, bool)
    data = {"mu": mu, "mu_err": np.full(n, err), "pe": 0.1 / phi, "pe_err": np.full(n, 1e-3),
            "homogeneous": homogeneous, "steady": np.ones(n, bool)}
    return xr.Dataset({k: (("eps", "phi"), np.asarray(v)[None, :]) for k, v in data.items()},
                      coords={"eps": [0.85], "phi": phi})


PHI = np.array([0.05, 0.1, 0.2, 0.3, 0.4, 0.45, 0.5, 0.55, 0.58])


def test_interior_significant_maximum():
    mu = 0.5 - 2.0 * (PHI - 0.4) ** 2
    found = extrema(_dem(PHI, mu))
    assert found["maximum"]["phi"] == pytest.approx(0.4) and found["maximum"]["significant"]
    assert not found["minimum"]["interior"]


def test_a_minimum_and_a_maximum_with_higher_ends():
    """The simulated shape: high dilute end, shallow minimum, shallow maximum, low dense end."""
    mu = np.array([0.374, 0.345, 0.331, 0.333, 0.3445, 0.3452, 0.343, 0.330, 0.302])
    err = np.array([0.02, 0.006, 0.0045, 0.002, 0.0015, 0.0008, 0.0009, 0.0006, 0.0007])
    dem = _dem(PHI, mu)
    dem["mu_err"] = (("eps", "phi"), err[None, :])
    found = extrema(dem)
    assert found["maximum"]["interior"] and 0.4 < found["maximum"]["phi"] < 0.5
    assert found["minimum"]["interior"] and 0.1 < found["minimum"]["phi"] < 0.3
    # the minimum stands (0.374 - 0.331)/hypot(0.02, 0.0045) = 2.1 errors below the dilute end
    assert found["minimum"]["margin"] == pytest.approx((0.374 - 0.331) / np.hypot(0.02, 0.0045))


def test_maximum_within_errors_is_not_significant():
    mu = 0.3 + 0.001 * np.sin(PHI * 20)
    found = extrema(_dem(PHI, mu, err=0.01))
    assert not found["maximum"]["significant"] and not found["minimum"]["significant"]


def test_flagged_runs_are_left_out():
    mu = 0.3 - 0.1 * PHI
    mu[4] = 1.0                                          # an outlier in a banded run
    homogeneous = np.ones(PHI.size, bool)
    homogeneous[4] = False
    found = extrema(_dem(PHI, mu, homogeneous=homogeneous))
    assert not found["maximum"]["interior"] and not found["minimum"]["interior"]


def test_distance_is_the_rms_log_ratio_per_regime():
    mu = np.full(PHI.size, 0.3)
    dem = _dem(PHI, mu)
    fine = np.linspace(0.01, 0.6, 600)
    curve = xr.Dataset({"mu": ("phi", np.where(fine < 0.2, 0.3 * np.e, 0.3)), "pe": ("phi", 0.1 / fine)},
                       coords={"phi": fine})
    d = model_distance(dem, curve)
    assert d["gas"] == pytest.approx(1.0, abs=1e-2) and d["liquid"] == pytest.approx(0.0, abs=1e-12)
    assert model_distance(dem, curve, "pe")["dense_gas"] == pytest.approx(0.0, abs=1e-3)
    short = curve.sel(phi=slice(0.0, 0.3))
    assert np.isnan(model_distance(dem, short)["liquid"])


def test_table_names_the_closest_model():
    dem = _dem(PHI, np.full(PHI.size, 0.3))
    fine = np.linspace(0.01, 0.6, 600)
    good = xr.Dataset({"mu": ("phi", np.full(600, 0.31)), "pe": ("phi", 0.1 / fine)}, coords={"phi": fine})
    bad = xr.Dataset({"mu": ("phi", np.full(600, 0.5)), "pe": ("phi", 0.3 / fine)}, coords={"phi": fine})
    table = comparison_table(dem, {"good": good, "bad": bad})
    rows = dict(zip(table.key.values, table.result.values))
    assert rows["dem_closest_mu_liquid"] == "good" and rows["dem_closest_pe_gas"] == "good"


def test_model_curves_never_substitute_another_eps(tmp_path):
    from granflow.dem.comparison import model_curves
    from granflow.io import write_dataset

    phi = np.linspace(0.05, 0.6, 12)
    ds = xr.Dataset({"mu": (("eps", "phi"), np.full((1, 12), 0.3)), "pe_max": (("eps", "phi"), np.full((1, 12), 0.1)),
                     "converged": (("eps", "phi"), np.ones((1, 12), bool))}, coords={"eps": [0.85], "phi": phi})
    path = write_dataset(ds, tmp_path / "gitt.nc")
    assert "GITT (reproduction)" in model_curves({"gitt": str(path)}, 0.85)
    assert model_curves({"gitt": str(path)}, 0.7) == {}


def test_a_printed_reconstruction_is_merged_into_the_gitt_curve(tmp_path):
    """model_curves: the reconstruction 'printed' of an extra set fills the phi the GITT dataset lacks (same reading);
    where both have a value the GITT dataset's is kept; other reconstructions are curves of their own."""
    from granflow.dem.comparison import model_curves

    gitt = xr.Dataset({"mu": (("eps", "phi"), [[0.30, 0.40]]), "pe_max": (("eps", "phi"), [[0.1, 0.05]]),
                       "converged": (("eps", "phi"), [[True, True]])}, coords={"eps": [0.7], "phi": [0.3, 0.5]})
    rec = xr.Dataset({"mu": (("reconstruction", "eps", "phi"), [[[0.2, 0.99]], [[0.25, 0.5]]]),
                      "pe_max": (("reconstruction", "eps", "phi"), [[[0.2, 0.1]], [[0.3, 0.2]]]),
                      "converged": (("reconstruction", "eps", "phi"), [[[True, True]], [[True, True]]])},
                     coords={"reconstruction": ["printed", "exact_angles"], "eps": [0.7], "phi": [0.1, 0.3]})
    gitt.to_netcdf(tmp_path / "gitt.nc")
    rec.to_netcdf(tmp_path / "rec.nc")
    curves = model_curves({"gitt": str(tmp_path / "gitt.nc"), "reconstructions_grains": str(tmp_path / "rec.nc")}, 0.7)
    merged = curves["GITT (reproduction)"]
    assert merged["phi"].values.tolist() == [0.1, 0.3, 0.5]
    assert merged["mu"].values.tolist() == [0.2, 0.30, 0.40]
    assert curves["GITT (exact_angles)"]["mu"].values.tolist() == [0.25, 0.5]
    assert model_curves({"gitt": str(tmp_path / "gitt.nc")}, 0.85) == {}
