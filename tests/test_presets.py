"""Accuracy presets: the default equals the current GITT defaults, resolution, overrides, tables, errors."""

import inspect

import numpy as np
import pytest

from granflow import presets
from granflow.bagnold import bagnold as bagnold_api
from granflow.gitt.bagnold import bagnold_point
from granflow.gitt.correlators import DEFAULT_SETTINGS
from granflow.gitt.rheology import Accuracy
from granflow.mct.statics import grid_from_name
from granflow.mct.timedoubling import SolverSettings


def test_every_preset_sets_every_knob():
    for name in presets.PRESET_NAMES:
        assert set(presets.PRESETS[name]) == set(presets.KNOBS), name
        assert presets.resolve(name) == presets.PRESETS[name]


def test_legacy_is_the_current_gitt_default():
    r = presets.resolve("legacy")
    acc, pe_rtol = presets.to_accuracy(r)
    ref = Accuracy()
    assert grid_from_name(acc.grid) == grid_from_name(ref.grid) == grid_from_name("standard")
    assert acc.solver == ref.solver == SolverSettings(**DEFAULT_SETTINGS)
    api_rtol = bagnold_api("gitt", 0.3, 0.85, effect="enskog").attrs["pe_max_rtol"]  # no preset: 1e-4
    point_rtol = inspect.signature(bagnold_point).parameters["rtol"].default
    assert pe_rtol == api_rtol == point_rtol == 1e-4
    assert (r["points_per_block"], r["h0"], r["decay_threshold"], r["rtol"], r["atol"]) == (64, 1e-6, 1e-6, 1e-9, 1e-12)
    assert presets.q_cutoff(r) == pytest.approx(40.0)


def test_default_differs_from_legacy_in_the_measured_knobs_only():
    d, legacy = presets.resolve(), presets.resolve("legacy")
    changed = {k for k in presets.KNOBS if d[k] != legacy[k]}
    assert changed == {"grid_m", "grid_dq", "points_per_block", "h0"}
    assert (d["grid_m"], d["grid_dq"], d["points_per_block"]) == (200, 0.2, 512)
    ref, fast = presets.resolve("reference"), presets.resolve("fast")
    assert fast["points_per_block"] <= d["points_per_block"] <= ref["points_per_block"]
    assert fast["grid_dq"] >= d["grid_dq"] >= ref["grid_dq"]


def test_every_preset_keeps_the_model_cutoff_and_builds_solver_settings():
    for name in presets.PRESET_NAMES:
        r = presets.resolve(name)
        assert presets.q_cutoff(r) == pytest.approx(40.0), name
        acc, _ = presets.to_accuracy(r)
        assert isinstance(acc.solver, SolverSettings)


def test_overrides_replace_one_knob_and_grid_names_expand():
    r = presets.resolve("fast", {"h0": 1e-7})
    assert r["h0"] == 1e-7 and r["points_per_block"] == presets.PRESETS["fast"]["points_per_block"]
    assert presets.resolve("default", {"grid": "fine"})[("grid_m")] == 200
    r = presets.resolve("default", {"grid": [150, 0.25], "points_per_block": "128"})
    assert (r["grid_m"], r["grid_dq"], r["points_per_block"]) == (150, 0.25, 128)


def test_unknown_knob_is_a_clear_error():
    with pytest.raises(ValueError, match=r"unknown accuracy knob 'points_per_blok'.*did you mean 'points_per_block'"):
        presets.resolve("default", {"points_per_blok": 128})


def test_unknown_preset_and_bad_values():
    with pytest.raises(ValueError, match="unknown preset 'fats'.*'fast'"):
        presets.resolve("fats")
    with pytest.raises(ValueError, match="positive"):
        presets.resolve("default", {"h0": -1})
    with pytest.raises(ValueError, match="integer"):
        presets.resolve("default", {"grid_m": 10.5})
    with pytest.raises(ValueError, match="multiple of 4"):
        presets.to_accuracy(presets.resolve("default", {"points_per_block": 30}))


def test_a_table_from_config_completes_partial_entries():
    table = {"default": {"points_per_block": 256}, "talk": {"grid": "coarse"}}
    r = presets.resolve("default", table=table)
    assert r["points_per_block"] == 256 and r["h0"] == presets.PRESETS["default"]["h0"]
    t = presets.resolve("talk", table=table)
    assert (t["grid_m"], t["grid_dq"]) == (50, 0.8)
    assert t["points_per_block"] == presets.PRESETS["default"]["points_per_block"]
    with pytest.raises(ValueError, match="unknown preset 'fast'"):
        presets.resolve("fast", table=table)
    with pytest.raises(ValueError, match="unknown accuracy knob"):
        presets.resolve("talk", table={"talk": {"bogus": 1}})


def test_options_for_evaluate_bagnold_and_config():
    r = presets.resolve("legacy")
    opts = presets.gitt_options(r)
    acc, rest = Accuracy.from_options(opts)
    assert not rest and acc.solver == Accuracy().solver
    cfg = presets.config_accuracy(r)
    assert {"grid", "points_per_block", "h0", "t_max", "decay_threshold", "pe_max_rtol"} <= set(cfg)
    b = presets.bagnold_options(presets.resolve("fast", {"rtol": 1e-6}))
    assert b["pe_max_rtol"] == 1e-3 and b["rtol"] == 1e-6
    params = inspect.signature(bagnold_api).parameters
    assert "pe_max_rtol" in params and "rtol" not in params   # the solver rtol travels in **options


def test_scale_grid_and_presets_dataset():
    spec = {"start": 0.002, "stop": 0.6, "num": 300}
    assert presets.scale_grid(spec, 0.5)["num"] == 150
    assert presets.scale_grid(spec, 0.001)["num"] == 2
    assert presets.scale_grid([0.1, 0.2], 2.0) == [0.1, 0.2]
    ds = presets.presets_dataset()
    assert list(ds.preset.values) == list(presets.PRESET_NAMES)
    for v in ds.data_vars:
        assert {"units", "long_name", "description"} <= set(ds[v].attrs), v
    assert np.allclose(ds.q_cutoff, 40.0)


def test_options_drive_granflow_bagnold_and_evaluate_like_to_accuracy():
    import granflow

    r = presets.resolve("legacy", {"grid": (30, 40.0 / 30), "points_per_block": 32, "rtol": 1e-8})
    acc, pe_rtol = presets.to_accuracy(r)
    direct = bagnold_point(0.4, 0.85, "full", None, acc, pe_rtol)
    ds = bagnold_api("gitt", 0.4, 0.85, **presets.bagnold_options(r))
    assert float(ds.pe_max) == direct["pe_max"] and ds.attrs["solver_rtol"] == 1e-8
    ev = granflow.evaluate("gitt", 0.4, 0.85, direct["pe_max"], **presets.gitt_options(r))
    assert float(ev.mu) == pytest.approx(direct["mu"], rel=1e-12)
