"""The accuracy study on a tiny configuration: structure, zero error at the reference, Pareto fronts, coarsening."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from granflow import accuracy, presets
from granflow.gitt.rheology import Accuracy

#: a tiny study (seconds): one point, a cheap reference, two knobs
CHEAP = {"phi": [0.40], "eps": [0.85], "low_pe": 1e-5, "effect": "full", "repeats": 1, "memory": True,
         "reference": {"grid_m": 30, "grid_dq": 40.0 / 30, "points_per_block": 64, "h0": 1e-6, "decay_threshold": 1e-6,
                       "pe_max_rtol": 1e-6},
         "knobs": {"points_per_block": [16, 32], "pe_max_rtol": [1e-2]}}


@pytest.fixture(scope="module")
def reference():
    return accuracy.reference_run(CHEAP)


@pytest.fixture(scope="module")
def study(reference):
    return accuracy.study(CHEAP, reference=reference)


def test_study_structure(study):
    assert study.sizes["knob"] == 2 and study.sizes["setting"] == 3
    assert list(study.regime.values) == list(accuracy.REGIMES)
    assert study.error_mu.dims == ("knob", "setting", "regime", "phi", "eps")
    assert study.error_pe_max.dims == ("knob", "setting", "phi", "eps")
    for name in ("mu", "pressure", "pe_max", "error_mu", "error_pressure", "error_pe_max", "wall_time", "peak_memory",
                 "max_error_mu", "max_error_pressure", "max_error_pe_max", "total_wall_time"):
        assert {"units", "long_name", "description"} <= set(study[name].attrs), name
    ppb = study.sel(knob="points_per_block")
    assert list(ppb.value.values) == [16, 32, 64]
    rt = study.sel(knob="pe_max_rtol")
    assert np.isnan(rt.value.values[-1]) and np.isnan(rt.max_error_mu.values[-1])   # padding


def test_reference_has_zero_error_and_times_are_positive(study):
    ref = study.where(study.is_reference)
    for obs in ("mu", "pressure", "pe_max"):
        assert float(ref[f"max_error_{obs}"].max()) == 0.0
    real = np.isfinite(study.value)
    assert bool((study.total_wall_time.where(real) > 0).sum() == real.sum())
    assert bool((study.wall_time > 0).where(real, True).all())
    assert float(study.peak_memory.where(real).min()) > 0
    assert bool(study.converged.sel(knob="points_per_block").all())


def test_error_grows_when_points_per_block_are_coarsened(study):
    e = study.sel(knob="points_per_block").max_error_mu.values     # N = 16, 32, 64 (reference)
    print("max error of mu at N = 16, 32, 64:", e)
    assert e[0] > e[1] > e[2] == 0.0
    t = study.sel(knob="points_per_block").total_wall_time.values
    assert t[0] < t[2]


def test_pe_max_rtol_reuses_the_low_pe_reference(study):
    rt = study.sel(knob="pe_max_rtol", setting=1)
    assert float(rt.value) == 1e-2
    assert float(rt.error_mu.sel(regime="low_pe").max()) == 0.0
    assert 0 < float(rt.error_pe_max.max()) < 1e-2


def test_knob_settings():
    ref = presets.resolve("draft")
    g = accuracy.knob_setting(ref, "grid_m", 200)
    assert g["grid_m"] == 200 and g["grid_m"] * g["grid_dq"] == pytest.approx(40.0)
    q = accuracy.knob_setting(ref, "q_cutoff", 48.0)
    assert q["grid_dq"] == 0.4 and q["grid_m"] == 120
    r = accuracy.knob_setting(ref, "rtol", 1e-6)
    assert r["atol"] == pytest.approx(1e-9)
    n = accuracy.knob_setting(presets.resolve("reference"), "points_per_block", 64)   # adaptive in the gas
    acc = Accuracy.from_knobs(n, "n64")
    assert n["points_per_quality"] is None and acc.solver_at(0.01, 0.99).points_per_block == 64
    with pytest.raises(ValueError, match="unknown"):
        accuracy.knob_setting(ref, "nope", 1)


def test_combine_and_named_settings(reference, study):
    part = accuracy.study({**CHEAP, "knobs": {"h0": [1e-5]}}, reference=reference)
    both = accuracy.combine([study, part])
    assert list(both.knob.values) == ["points_per_block", "pe_max_rtol", "h0"]
    assert float(both.sel(knob="h0").max_error_mu.max()) > 0
    named = accuracy.evaluate_settings({"ref": CHEAP["reference"], "n16": {**CHEAP["reference"], "points_per_block": 16}},
                                       study, CHEAP)
    assert float(named.max_error_mu.sel(name="ref")) == 0.0
    assert float(named.max_error_mu.sel(name="n16")) == pytest.approx(
        float(study.sel(knob="points_per_block", setting=0).max_error_mu), rel=1e-9)
    assert "| n16 |" in accuracy.summary_table(named) and "(ref)" in accuracy.summary_table(both)


def test_pareto_front_on_synthetic_data():
    err = np.array([1.0, 0.5, 0.5, 0.1, 0.2, np.nan])
    t = np.array([1.0, 2.0, 3.0, 10.0, 20.0, 0.1])
    assert accuracy.pareto_front(err, t).tolist() == [True, True, False, True, False, False]
    assert accuracy.pareto_front([0.1, 0.1], [1.0, 1.0]).tolist() == [True, True]   # ties dominate nobody
    with pytest.raises(ValueError):
        accuracy.pareto_front([1.0], [1.0, 2.0])


def test_pareto_of_a_study(study):
    p = accuracy.pareto(study)
    assert p.sizes["candidate"] == int(np.isfinite(study.value).sum())
    for obs in accuracy.OBSERVABLES:
        on = p[f"on_front_{obs}"].values
        assert on.any()
        # the cheapest setting is always on the front, the exact reference too (zero error)
        assert on[np.argmin(p.total_wall_time.values)]
        assert on[p[f"max_error_{obs}"].values == 0].any()


def test_gas_scan_study_structure():
    ds = accuracy.gas_scan_study({"n_scan": [60, 240], "eps": [0.85, 0.99], "cases": [["sheared_enskog", "total"]],
                                  "repeats": 1, "conventions": ["paper"], "phi_range": [1e-3, 0.6]})
    assert ds.phi_min.dims == ("n_scan", "convention", "case", "eps", "minimum")
    assert float(ds.max_error_phi_min.sel(n_scan=240)) == 0.0
    assert (ds.wall_time > 0).all()
    assert {"units", "long_name", "description"} <= set(ds.error_phi_min.attrs)


def test_the_study_settings_come_from_the_config_only():
    """No defaults in the code: a configuration lacking a key is refused, naming it; config.yaml has them all."""
    import yaml

    with pytest.raises(ValueError, match="effect"):
        accuracy.reference_run({k: v for k, v in CHEAP.items() if k != "effect"})
    with pytest.raises(ValueError, match="phi_range"):
        accuracy.gas_scan_study({"n_scan": [40], "eps": [0.9], "conventions": ["paper"], "cases": None, "repeats": 1})
    shipped = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())["accuracy"]
    assert set(accuracy.STUDY_KEYS) <= set(shipped) and set(accuracy.GAS_KEYS) <= set(shipped["gas"])


def test_named_settings_take_preset_names_and_presets_with_a_shortcut_undone():
    got = accuracy.named_settings(["draft", {"standard_fixed_n": {"preset": "standard", "points_per_quality": None}}])
    assert got["draft"] == "draft"
    fixed = got["standard_fixed_n"]
    assert fixed["points_per_quality"] is None
    assert {k: v for k, v in fixed.items() if k != "points_per_quality"} == \
        {k: v for k, v in accuracy.resolve("standard").items() if k != "points_per_quality"}
    with pytest.raises(ValueError):
        accuracy.named_settings([{"a": {}, "b": {}}])
    with pytest.raises(ValueError, match="unknown accuracy knob"):
        accuracy.named_settings([{"x": {"preset": "standard", "points_per_qualty": 3}}])


def test_a_knob_that_is_off_in_the_reference_is_studied_from_its_limit():
    # points_per_quality None (fixed N) is the limit k -> inf; k = 2 gives N = 16 in the liquid (Q ~ 3.4 at 0.4)
    ref = {**CHEAP["reference"], "points_per_quality": None, "min_points_per_block": 16}
    cfg = {**CHEAP, "reference": ref, "knobs": {"points_per_quality": [2.0]}, "memory": False}
    ds = accuracy.study(cfg)
    sub = ds.sel(knob="points_per_quality")
    assert np.isinf(sub.value.values).sum() == 1 and 2.0 in sub.value.values
    assert bool(sub.is_reference.values[np.isinf(sub.value.values)][0])
    coarse = sub.isel(setting=int(np.flatnonzero(sub.value.values == 2.0)[0]))
    assert float(coarse.max_error_mu) > 0
    assert "| points_per_quality | none (ref) |" in accuracy.summary_table(ds)
