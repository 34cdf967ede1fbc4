"""The master-curve analysis on simulated flow curves: a known law is recovered, invalid states are left out."""

import numpy as np
import pytest

from granflow.analysis.grain_master_curve import grain_flow_curves, grain_master_curve
from granflow.dem.flow_curve import flow_reference

from synthetic_flow import PE_MAX, RATIOS, curves as _curves, curves_with_extra, law


def test_grain_master_curve_recovers_the_law_of_the_curves():
    flow = flow_reference([_curves(0.85)])
    mc = grain_master_curve(0.85, flow=flow, normalise="bagnold")
    assert float(mc.x0_global) == pytest.approx(0.5, rel=1e-3)        # the x0 the synthetic curves follow
    assert (mc.collapse_metric.values < 1e-3).all()
    # mu errors 0.01 mu + 1e-4 (synthetic_flow.state), mu_max errors 0.003, in quadrature, RMS over each curve
    for phi, mu_max in ((0.1, 0.36), (0.3, 0.34)):
        mu = np.array([law(phi, r * PE_MAX[phi]) for r in RATIOS])
        expected = np.sqrt(np.mean((0.01 + 1e-4 / mu) ** 2 + (0.003 / mu_max) ** 2))
        assert float(mc.collapse_noise.sel(phi=phi)) == pytest.approx(expected, rel=1e-9)
    assert grain_master_curve(0.7, flow=flow) is None


def test_invalid_states_are_left_out():
    flow = flow_reference([_curves(0.85)])
    flow["valid"][0, 0, 1] = False
    curves = grain_flow_curves(0.85, flow)
    assert np.isnan(float(curves.mu[0, 1])) and np.isfinite(float(curves.mu[0, 0]))


def test_a_ratio_one_phi_lacks_leaves_the_analysis_unchanged():
    """An extra ratio at phi 0.1 only: phi 0.3 has NaN there, its noise floor is the mean over its own states, and
    the law is recovered as without it."""
    flow = flow_reference([curves_with_extra(0.85)])
    mc = grain_master_curve(0.85, flow=flow, normalise="bagnold")
    assert mc.ratio.values.tolist() == [0.3, 0.5, 0.6, 0.7, 1.0] and np.isnan(float(mc.y.sel(phi=0.3, ratio=0.6)))
    assert float(mc.x0_global) == pytest.approx(0.5, rel=1e-3) and (mc.collapse_metric.values < 1e-3).all()
    plain = grain_master_curve(0.85, flow=flow_reference([_curves(0.85)]), normalise="bagnold")
    assert float(mc.collapse_noise.sel(phi=0.3)) == pytest.approx(float(plain.collapse_noise.sel(phi=0.3)), rel=1e-12)


def test_both_normalisations():
    """Driven (default): y = 1 at ratio 1 by construction, a bias of every driven mu cancels; bagnold: the bias
    shows as y(1) = 1 - bias."""
    flow = flow_reference([_curves(0.85)])
    flow["mu"] = flow["mu"] * 0.98                                       # a uniform 2 % driving bias
    driven = grain_master_curve(0.85, flow=flow)
    bagnold = grain_master_curve(0.85, flow=flow, normalise="bagnold")
    np.testing.assert_allclose(driven.y.sel(ratio=1.0), 1.0)
    np.testing.assert_allclose(bagnold.y.sel(ratio=1.0), 0.98)
    assert float(driven.x0_global) == pytest.approx(0.5, rel=1e-3)
    with pytest.raises(ValueError):
        grain_master_curve(0.85, flow=flow, normalise="other")


def test_thinning_against_a_known_law():
    """On the master law y = (1 + x0)/(1 + x0/x), y/x = (1 + x0)/(x + x0): grains with x0 = 0.5 (the synthetic
    curves) against a 'GITT' curve with x0 = 2 on a fine grid; the excess (y/x - 1) ratio follows in closed form."""
    import xarray as xr

    from granflow.analysis.grain_master_curve import thinning

    grains = grain_master_curve(0.85, flow=flow_reference([_curves(0.85)]), normalise="bagnold")
    x = np.geomspace(1e-3, 1.0, 200)
    gitt = xr.Dataset({"x": (("phi", "ratio"), np.tile(x, (2, 1))),
                       "y": (("phi", "ratio"), np.tile(x * 3.0 / (x + 2.0), (2, 1)))},
                      coords={"phi": [0.1, 0.3], "ratio": x})
    out = thinning(grains, gitt, ratio=0.3)
    assert out["phi"].values.tolist() == [0.1, 0.3]                     # only the phi both hold
    xg = out["x"].values
    np.testing.assert_allclose(out["y_over_x"], 1.5 / (xg + 0.5), rtol=1e-3)
    np.testing.assert_allclose(out["y_over_x_gitt"], 3.0 / (xg + 2.0), rtol=1e-4)
    np.testing.assert_allclose(out["excess_ratio"], (1.5 / (xg + 0.5) - 1) / (3.0 / (xg + 2.0) - 1), rtol=1e-2)
    assert (out["excess_ratio_err"] > 0).all()
