"""Accuracy presets: the default equals the current GITT defaults, resolution, overrides, tables, errors."""

import inspect

import numpy as np
import pytest

import granflow
from granflow import presets
from granflow.gitt.correlators import DEFAULT_SETTINGS
from granflow.gitt.rheology import Accuracy
from granflow.mct.statics import grid_from_name
from granflow.mct.timedoubling import SolverSettings


def test_every_preset_sets_every_knob():
    for name in presets.PRESET_NAMES:
        assert set(presets.PRESETS[name]) == set(presets.KNOBS), name
        assert presets.resolve(name) == presets.PRESETS[name]


def test_default_is_the_current_gitt_default():
    r = presets.resolve()
    acc, pe_rtol = presets.to_accuracy(r)
    ref = Accuracy()
    assert grid_from_name(acc.grid) == grid_from_name(ref.grid) == grid_from_name("standard")
    assert acc.solver == ref.solver == SolverSettings(**DEFAULT_SETTINGS)
    bagnold_rtol = inspect.signature(granflow.bagnold).parameters["rtol"].default
    assert pe_rtol == bagnold_rtol == 1e-4
    assert (r["points_per_block"], r["h0"], r["decay_threshold"], r["rtol"], r["atol"]) == (64, 1e-6, 1e-6, 1e-9, 1e-12)
    assert presets.q_cutoff(r) == pytest.approx(40.0)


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
    assert (t["grid_m"], t["grid_dq"]) == (50, 0.8) and t["points_per_block"] == 64
    with pytest.raises(ValueError, match="unknown preset 'fast'"):
        presets.resolve("fast", table=table)
    with pytest.raises(ValueError, match="unknown accuracy knob"):
        presets.resolve("talk", table={"talk": {"bogus": 1}})


def test_options_for_evaluate_bagnold_and_config():
    r = presets.resolve("default")
    opts = presets.gitt_options(r)
    acc, rest = Accuracy.from_options(opts)
    assert not rest and acc.solver == Accuracy().solver
    cfg = presets.config_accuracy(r)
    assert {"grid", "points_per_block", "h0", "t_max", "decay_threshold", "pe_max_rtol"} <= set(cfg)
    b = presets.bagnold_options(r)
    assert b["rtol"] == 1e-4 and "atol" in b
    with pytest.raises(ValueError, match="Pe_max tolerance"):
        presets.bagnold_options(presets.resolve("default", {"rtol": 1e-6}))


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
