"""Accuracy presets: one table, one default for API / solver / Bagnold, resolution, overrides, extra presets."""

import inspect

import numpy as np
import pytest

from granflow import grids, presets
from granflow.accuracy import presets_dataset
from granflow.bagnold_state import bagnold as bagnold_api
from granflow.gitt.bagnold import bagnold_point
from granflow.gitt.rheology import Accuracy
from granflow.grids import grid_from_name
from granflow.mct.timedoubling import SolverSettings


def test_every_preset_sets_every_knob_and_the_names_say_what_they_buy():
    assert presets.PRESET_NAMES == ("draft", "standard", "precise", "reference")
    for name in presets.PRESET_NAMES:
        assert set(presets.PRESETS[name]) == set(presets.KNOBS), name
        assert presets.resolve(name) == presets.PRESETS[name]


def test_the_default_preset_is_standard_everywhere():
    """Accuracy(), the Bagnold tolerance of granflow.bagnold and bagnold_point all start from `standard`."""
    assert presets.DEFAULT_PRESET == "standard"
    std = presets.resolve()
    assert std == presets.PRESETS["standard"]
    acc = Accuracy.from_knobs(std)
    pe_rtol = acc.pe_max_rtol
    ref = Accuracy()
    assert grid_from_name(acc.grid) == grid_from_name(ref.grid) == grid_from_name((std["grid_m"], std["grid_dq"]))
    assert acc.solver == ref.solver == SolverSettings(**presets.solver_knobs(std))
    api_rtol = bagnold_api("gitt", 0.3, 0.85, effect="enskog").attrs["pe_max_rtol"]
    assert inspect.signature(bagnold_point).parameters["rtol"].default is None
    assert pe_rtol == api_rtol == Accuracy().pe_max_rtol == std["pe_max_rtol"]
    assert ref.as_attrs()["accuracy_preset"] == "standard"


def test_draft_is_the_former_gitt_default():
    r = presets.resolve("draft")
    assert (r["points_per_block"], r["h0"], r["decay_threshold"], r["rtol"], r["atol"], r["pe_max_rtol"]) == \
        (64, 1e-6, 1e-6, 1e-9, 1e-12, 1e-4)
    assert (r["grid_m"], r["grid_dq"]) == (100, 0.4)


def test_presets_are_ordered_by_resolution():
    draft, std, precise, ref = (presets.resolve(n) for n in presets.PRESET_NAMES)
    assert draft["points_per_block"] < std["points_per_block"] < precise["points_per_block"] <= ref["points_per_block"]
    assert draft["grid_dq"] == std["grid_dq"] > precise["grid_dq"] == ref["grid_dq"]
    assert std["pe_max_rtol"] > precise["pe_max_rtol"] > ref["pe_max_rtol"]
    assert {k for k in presets.KNOBS if precise[k] != ref[k]} == {"h0", "decay_threshold", "pe_max_rtol", "phi_density",
                                                                   "pe_density", "eps_density", "n_scan",
                                                                   "points_per_quality", "max_points_per_block"}
    # standard adapts N everywhere; precise and the reference keep N = 512 (the sheared glass needs it) and
    # raise it only in the dilute gas, the reference further
    assert draft["points_per_quality"] is None and std["points_per_quality"] > 0
    for r in (precise, ref):
        assert r["min_points_per_block"] == r["points_per_block"] == 512 < r["max_points_per_block"]
    assert precise["max_points_per_block"] < ref["max_points_per_block"]
    assert precise["points_per_quality"] < ref["points_per_quality"]
    assert std["min_points_per_block"] < std["points_per_block"] < precise["points_per_block"]


def test_the_quiescent_mct_settings_are_the_solver_defaults():
    assert SolverSettings() == SolverSettings(**presets.solver_knobs(presets.MCT_QUIESCENT))


def test_every_preset_keeps_the_model_cutoff_and_builds_solver_settings():
    for name in presets.PRESET_NAMES:
        r = presets.resolve(name)
        assert presets.q_cutoff(r) == pytest.approx(40.0), name
        acc = Accuracy.from_knobs(r, name)
        assert isinstance(acc.solver, SolverSettings) and acc.as_attrs()["accuracy_preset"] == name


def test_overrides_replace_one_knob_and_grid_names_expand():
    r = presets.resolve("standard", {"h0": 1e-7})
    assert r["h0"] == 1e-7 and r["points_per_block"] == presets.PRESETS["standard"]["points_per_block"]
    assert presets.resolve("draft", {"grid": "fine"})["grid_m"] == 200
    r = presets.resolve("precise", {"grid": [150, 0.25], "points_per_block": "128"})
    assert (r["grid_m"], r["grid_dq"], r["points_per_block"]) == (150, 0.25, 128)
    assert presets.overrides_of("precise", r) == {"grid_m": 150, "grid_dq": 0.25, "points_per_block": 128}


def test_record_names_the_preset_and_its_overrides():
    import json

    rec = presets.record("standard", presets.resolve("standard"))
    assert rec["accuracy_preset"] == "standard" and json.loads(rec["accuracy_overrides"]) == {}
    assert json.loads(rec["accuracy_knobs"]) == presets.PRESETS["standard"]
    rec = presets.record("draft", presets.resolve("draft", {"points_per_block": 128}))
    assert rec["accuracy_preset"] == "draft+overrides" and json.loads(rec["accuracy_overrides"]) == {"points_per_block": 128}
    acc, _ = Accuracy.from_options({"preset": "precise", "h0": 1e-6})
    attrs = acc.as_attrs()
    assert attrs["accuracy_preset"] == "precise+overrides" and json.loads(attrs["accuracy_overrides"]) == {"h0": 1e-6}


def test_unknown_knob_is_a_clear_error():
    with pytest.raises(ValueError, match=r"unknown accuracy knob 'points_per_blok'.*did you mean 'points_per_block'"):
        presets.resolve("standard", {"points_per_blok": 128})


def test_unknown_preset_and_bad_values():
    with pytest.raises(ValueError, match="unknown preset 'standart'.*'standard'"):
        presets.resolve("standart")
    with pytest.raises(ValueError, match="positive"):
        presets.resolve("standard", {"h0": -1})
    with pytest.raises(ValueError, match="integer"):
        presets.resolve("standard", {"grid_m": 10.5})
    with pytest.raises(ValueError, match="multiple of 4"):
        Accuracy.from_knobs(presets.resolve("standard", {"points_per_block": 30}))


def test_extra_presets_complete_from_the_default_and_cannot_redefine_the_table():
    table = {"talk": {"grid": "coarse"}}
    t = presets.resolve("talk", table=table)
    assert (t["grid_m"], t["grid_dq"]) == (50, 0.8)
    assert t["points_per_block"] == presets.PRESETS[presets.DEFAULT_PRESET]["points_per_block"]
    assert presets.resolve("precise", table=table) == presets.PRESETS["precise"]
    with pytest.raises(ValueError, match="built in"):
        presets.resolve("talk", table={"standard": {"points_per_block": 256}})
    with pytest.raises(ValueError, match="unknown accuracy knob"):
        presets.resolve("talk", table={"talk": {"bogus": 1}})


def test_options_for_evaluate_bagnold_and_config():
    r = presets.resolve("draft")
    opts = presets.gitt_options(r)
    acc, rest = Accuracy.from_options({"preset": "draft", **opts})
    assert not rest and acc.solver == Accuracy.from_knobs(r).solver and acc.preset == "draft"
    cfg = presets.config_accuracy(r)
    assert {"grid", "points_per_block", "h0", "t_max", "decay_threshold", "pe_max_rtol"} <= set(cfg)
    b = presets.config_accuracy(presets.resolve("standard", {"rtol": 1e-6}))
    assert b["pe_max_rtol"] == 1e-3 and b["rtol"] == 1e-6
    params = inspect.signature(bagnold_api).parameters
    assert "pe_max_rtol" in params and "rtol" not in params   # the solver rtol travels in **options


def test_one_accuracy_from_a_preset_to_a_dict_and_back():
    """Accuracy is frozen, carries pe_max_rtol, and survives the plain dict of a rule param unchanged."""
    import dataclasses
    import json

    precise = Accuracy.from_preset("precise", {"h0": 1e-6})
    assert precise.pe_max_rtol == presets.PRESETS["precise"]["pe_max_rtol"] and precise.solver.h0 == 1e-6
    data = json.loads(json.dumps(precise.to_dict()))          # as a Snakemake param travels
    assert Accuracy.from_dict(data) == precise
    assert Accuracy.from_options({"accuracy": data, "kappa": 1.0}) == (precise, {"kappa": 1.0})
    with pytest.raises(dataclasses.FrozenInstanceError):
        precise.pe_max_rtol = 1.0
    with pytest.raises(ValueError, match="not both"):
        Accuracy.from_options({"accuracy": precise, "h0": 1e-3})
    with pytest.raises(ValueError, match="unknown accuracy knobs"):
        Accuracy.from_dict({**data, "bogus": 1})
    attrs = precise.as_attrs()
    assert attrs["pe_max_rtol"] == precise.pe_max_rtol and attrs["accuracy_preset"] == "precise+overrides"
    assert json.loads(attrs["accuracy_overrides"]) == {"h0": 1e-6}
    assert Accuracy() == Accuracy.from_preset() == Accuracy.from_knobs(presets.resolve())


def test_scale_grid_and_presets_dataset():
    spec = {"start": 0.002, "stop": 0.6, "num": 300}
    assert grids.scale_grid(spec, 0.5)["num"] == 150
    assert grids.scale_grid(spec, 0.001)["num"] == 2
    assert grids.scale_grid([0.1, 0.2], 2.0) == [0.1, 0.2]
    ds = presets_dataset()
    assert list(ds.preset.values) == list(presets.PRESET_NAMES)
    for v in ds.data_vars:
        assert {"units", "long_name", "description"} <= set(ds[v].attrs), v
    assert np.allclose(ds.q_cutoff, 40.0)


def test_options_drive_granflow_bagnold_and_evaluate_like_from_knobs():
    import granflow

    r = presets.resolve("draft", {"grid": (30, 40.0 / 30), "points_per_block": 32, "rtol": 1e-8})
    acc = Accuracy.from_knobs(r)
    pe_rtol = acc.pe_max_rtol
    direct = bagnold_point(0.4, 0.85, "full", None, acc, pe_rtol)
    ds = bagnold_api("gitt", 0.4, 0.85, **presets.config_accuracy(r))
    assert float(ds.pe_max) == direct["pe_max"] and ds.attrs["solver_rtol"] == 1e-8
    ev = granflow.evaluate("gitt", 0.4, 0.85, direct["pe_max"], **presets.gitt_options(r))
    assert float(ev.mu) == pytest.approx(direct["mu"], rel=1e-6)   # the Bagnold outputs are interpolated at the root


def test_a_derived_result_inherits_the_record_of_its_inputs():
    import json

    std = presets.record("standard", presets.resolve("standard"))
    draft = presets.record("draft", presets.resolve("draft", {"points_per_block": 128}))
    assert presets.inherited(std, std) == std
    mixed = presets.inherited(std, draft)
    assert mixed["accuracy_preset"] == "draft+overrides, standard"
    assert [k["points_per_block"] for k in json.loads(mixed["accuracy_knobs"])] == [384, 128]
    assert presets.inherited({"title": "gas model"}) == presets.CLOSED_FORM
