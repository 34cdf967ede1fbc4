"""Assembling driven DEM states into flow curves, the driving check and the versioned flow-curve file."""

import json

import numpy as np
import pytest
import xarray as xr

from granflow.dem.flow_curve import driving_check, flow_curve_dataset, flow_reference
from granflow.dem.study import (bagnold_values, driven_json, driven_path, driving_check_states, flow_curve_states,
                                flow_ratios, sample_collisions)

from synthetic_flow import (MU_MAX, PE_MAX, RATIOS, curves as _curves, curves_with_extra, law,
                            reference as _reference, state as _state)

def test_flow_curve_dataset_has_the_gitt_names_on_phi_and_ratio():
    ds = _curves()
    assert ds["mu"].dims == ("phi", "ratio") and ds.ratio.values.tolist() == list(RATIOS)
    for name in ("pe", "mu", "tau", "pressure", "power_fluidisation", "temperature", "steady", "homogeneous"):
        assert name in ds and ds[name].notnull().all(), name
    np.testing.assert_allclose(ds["ratio_measured"], np.broadcast_to(RATIOS, (2, 4)), rtol=1e-12)
    assert float(ds.eps) == 0.85 and ds["pe_max"].values.tolist() == [0.2, 0.1]


def test_driving_check_is_zero_on_the_nominal_curve_and_sees_a_shift():
    """A check run on the nominal law at another measured ratio agrees (interpolation), a run 10 % off does not."""
    curves = _curves()
    on = _state(0.3, 0.5, damping=20.0, shift=1.1)                  # reaches x = 0.55, mu on the law
    off = _state(0.1, 0.5, damping=20.0)
    off["mu"] = off["mu"] * 1.10
    ds = driving_check([curves], [on, off], nominal=50.0).sel(eps=0.85, ratio=0.5)
    assert ds["damping_collisions"].values.tolist() == [20.0, 50.0]
    assert bool(ds["within_error"].sel(phi=0.3, damping_collisions=20.0))
    # ln-linear interpolation of a smooth law between x = 0.5 and 0.7: far below the 1 % errors
    assert abs(float(ds["mu_difference"].sel(phi=0.3, damping_collisions=20.0))) < 2e-3
    assert not bool(ds["within_error"].sel(phi=0.1, damping_collisions=20.0))
    assert float(ds["mu_difference"].sel(phi=0.1, damping_collisions=50.0)) == 0.0


def test_flow_reference_stacks_eps_and_keeps_the_check_apart():
    curves = [_curves(0.85), _curves(0.99)]
    check = driving_check([curves[0]], [_state(0.3, 0.5, damping=20.0)], nominal=50.0)
    ref = flow_reference(curves, check)
    assert ref["mu"].dims == ("eps", "phi", "ratio") and ref.eps.values.tolist() == [0.85, 0.99]
    assert ref["valid"].all() and "check_mu" in ref
    assert ref["check_mu"].dims == ("check_eps", "check_phi", "check_ratio", "damping_collisions")


def test_study_paths_of_the_flow_curves():
    dem = {"box": 10, "flow_curves": {"eps": [0.85], "phi": [0.1, 0.3], "ratios": [0.5, 1.0],
                                      "settings": {"damping_collisions": 50},
                                      "driving_check": {"eps": [0.85], "phi": [0.3], "ratios": [0.5],
                                                        "damping_collisions": [20]}}}
    assert flow_curve_states(dem, 0.85)[0] == driven_path(10, 0.85, 0.1, 0.5) == \
        "results/dem/driven/L10/eps0.85_phi0.1_r0.5.nc"
    assert driving_check_states(dem) == [(0.85, 0.3, 0.5, "c20")]
    assert json.loads(driven_json(dem, 0.5, "c20")) == {"ratio": 0.5, "damping_collisions": 20.0}
    with pytest.raises(ValueError):
        driven_json(dem, 0.5, "kn2")


def test_extra_ratios_add_states_at_their_eps_and_phi_only():
    dem = {"box": 10, "flow_curves": {"eps": [0.85, 0.99], "phi": [0.1, 0.2], "ratios": [0.6, 1.0],
                                      "extra_ratios": [{"eps": 0.99, "phi": 0.1, "ratios": [0.825, 0.675, 1.0]}]}}
    assert flow_ratios(dem, 0.99, 0.1) == [0.6, 0.675, 0.825, 1.0]        # ascending, 1.0 not twice
    assert flow_ratios(dem, 0.99, 0.2) == flow_ratios(dem, 0.85, 0.1) == [0.6, 1.0]
    assert flow_curve_states(dem, 0.99) == [driven_path(10, 0.99, phi, r) for phi, r in
                                            ((0.1, 0.6), (0.1, 0.675), (0.1, 0.825), (0.1, 1.0), (0.2, 0.6), (0.2, 1.0))]
    assert len(flow_curve_states(dem, 0.85)) == 4


def test_a_ratio_one_phi_lacks_is_nan_and_flagged_in_the_curves_and_the_file():
    ds = curves_with_extra(0.99)
    assert ds.ratio.values.tolist() == [0.3, 0.5, 0.6, 0.7, 1.0]
    hole = ds.sel(phi=0.3, ratio=0.6)
    assert np.isnan(float(hole.mu)) and np.isnan(float(hole.sample_collisions))
    assert not bool(hole.steady) and not bool(hole.homogeneous) and ds["steady"].dtype == bool
    assert float(ds.mu.sel(phi=0.1, ratio=0.6)) == pytest.approx(float(law(0.1, 0.6 * PE_MAX[0.1])))
    ref = flow_reference([_curves(0.85), ds])                         # another eps without the extra ratio
    assert ref.ratio.values.tolist() == [0.3, 0.5, 0.6, 0.7, 1.0] and ref["valid"].dtype == bool
    assert int(ref["valid"].sum()) == 2 * 2 * len(RATIOS) + 1
    assert not bool(ref["valid"].sel(eps=0.85, phi=0.1, ratio=0.6))


def test_a_state_listed_for_longer_sampling_samples_longer_and_the_driving_check_does_not():
    dem = {"box": 10, "flow_curves": {"eps": [0.99], "phi": [0.3, 0.5], "ratios": [0.3, 1.0],
                                      "settings": {"sample_collisions": 200},
                                      "longer_sampling": [{"eps": 0.99, "phi": 0.5, "ratios": [0.3], "sample_collisions": 1200}]}}
    assert sample_collisions(dem, 0.99, 0.5, 0.3) == 1200.0
    assert sample_collisions(dem, 0.99, 0.5, 1.0) is None and sample_collisions(dem, 0.99, 0.3, 0.3) is None
    assert json.loads(driven_json(dem, 0.3, "", 0.99, 0.5))["sample_collisions"] == 1200.0
    assert json.loads(driven_json(dem, 1.0, "", 0.99, 0.5))["sample_collisions"] == 200
    assert json.loads(driven_json(dem, 0.3, "c50", 0.99, 0.5))["sample_collisions"] == 200


def test_bagnold_values_name_the_state_a_driven_run_is_built_from(tmp_path):
    path = tmp_path / "ref.nc"
    _reference().to_netcdf(path)
    assert bagnold_values(str(path), 0.85, 0.3) == "pe_max=0.1,tau=1.3,valid=True"
    assert bagnold_values(str(path), 0.85, 0.2) == "absent"
    new = _reference()
    new["pe"] = new["pe"] * 2.0
    new.to_netcdf(tmp_path / "new.nc")
    (tmp_path / "new.nc").replace(path)  # read once per parse, but a new file is read again
    assert bagnold_values(str(path), 0.85, 0.3) == "pe_max=0.2,tau=1.3,valid=True"


def test_log_interpolation_is_a_local_power_law():
    from granflow.dem.flow_curve import interpolate_log

    xs, ys = np.array([0.3, 0.5, 1.0]), 2.0 * np.array([0.3, 0.5, 1.0]) ** 1.5
    assert interpolate_log(0.4, xs, ys) == pytest.approx(2.0 * 0.4**1.5)          # exact for a power law
    assert interpolate_log(0.29, xs, ys) == pytest.approx(2.0 * 0.29**1.5)        # within 10 % beyond the end
    assert np.isnan(interpolate_log(0.2, xs, ys)) and np.isnan(interpolate_log(0.4, xs[:1], ys[:1]))


def test_drag_fit_recovers_a_one_over_c_bias():
    """mu(c) = mu_B (1 - 2/c) at ratio 1, on the law's x: the fit through c = 20, 50, 100 and the undriven Bagnold
    point (c = infinity) gives mu_inf = mu_B and the bias -2/50 at the nominal c = 50."""
    curves = _curves()
    mu_b = MU_MAX[0.3]
    checks = []
    for c in (20.0, 100.0):
        st = _state(0.3, 1.0, damping=c)
        st["mu"] = st["mu"] * (1 - 2.0 / c)
        checks.append(st)
    curves["mu"].loc[{"phi": 0.3, "ratio": 1.0}] = mu_b * (1 - 2.0 / 50.0)
    ds = driving_check([curves], checks, nominal=50.0).sel(eps=0.85, phi=0.3, ratio=1.0)
    assert float(ds["mu_infinite_drag"]) == pytest.approx(mu_b, rel=1e-6)
    assert float(ds["drag_bias"]) == pytest.approx(-2.0 / 50.0, rel=1e-4)


def test_the_production_box_bagnold_mu_is_kept_beside_the_extrapolated_one():
    ref = _reference()
    ref["mu_production"] = ref["mu"] * 1.02
    ref["mu_err_production"] = ref["mu_err"]
    ds = flow_curve_dataset([_state(p, r) for p in PE_MAX for r in RATIOS], ref)
    np.testing.assert_allclose(ds["mu_max_box"], ds["mu_max"] * 1.02)
    np.testing.assert_allclose(_curves()["mu_max_box"], _curves()["mu_max"])


def test_the_flow_curves_record_the_sampled_length_of_each_state():
    ds = _curves()
    assert ds["sample_collisions"].dims == ("phi", "ratio")
    assert (ds["sample_collisions"].sel(ratio=0.3) == 800.0).all() and (ds["sample_collisions"].sel(ratio=1.0) == 200.0).all()
    assert "driven_sample_collisions" not in ds.attrs  # one value per state, not one for the file
