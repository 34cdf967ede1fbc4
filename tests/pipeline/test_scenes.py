"""Scene config -> grids and inputs (granflow.pipeline.scenes, the Plan), checked on the shipped config.yaml."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from granflow.grids import grid_values
from granflow.pipeline.plan import Plan
from granflow.pipeline.scenes import load_scenes

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[2] / "config.yaml").read_text())

PAPER_EPS = {
    "figLun1": [0.85], "figLun2": [0.85], "figPS1": [0.85], "figPS2": [0.85], "figMuS1": [0.85, 0.90],
    "figMuS2": [0.85], **{f"fig{k}{i}": [e] for k in ("IMMMu", "IMMMue", "IMMMuv", "MuMu")
                          for i, e in zip((1, 2, 3), (0.9999, 0.99, 0.85))},
}


def test_every_gas_figure_of_the_paper_has_a_scene_with_its_eps():
    loaded = load_scenes(CONFIG)
    for name, eps in PAPER_EPS.items():
        assert loaded[name].figure == name
        assert loaded[name].eps == tuple(eps), name
        assert loaded[name].conventions == ("paper",), name
    assert {"audit_conventions", "regime_map_gas"} <= set(loaded)


def test_imm_scenes_use_the_three_closures():
    loaded = load_scenes(CONFIG)
    for key, closure in (("IMMMu", "bare"), ("IMMMue", "eps_expanded"), ("IMMMuv", "virial")):
        for i in (1, 2, 3):
            scene = loaded[f"fig{key}{i}"]
            assert scene.variants == {"sheared_enskog": ("total",), "maxwell": (closure,)}


def test_model_eps_is_the_union_of_its_scenes_and_the_configured_extras():
    no_extra = {**CONFIG, "models": {m: {} for m in CONFIG["models"]}}
    assert Plan(no_extra).model_eps("sheared_enskog").tolist() == [0.85, 0.9, 0.99, 0.9999]
    assert Plan(no_extra).model_eps("bgk").tolist() == [0.85, 0.99]
    with_extra = {**CONFIG, "models": {**no_extra["models"], "sheared_enskog": {"eps": [0.7]}}}
    assert Plan(with_extra).model_eps("sheared_enskog").tolist() == [0.7, 0.85, 0.9, 0.99, 0.9999]


def test_transition_eps_contains_fine_grid_and_marked_scene_eps():
    eps = Plan(CONFIG).transition_eps()
    assert eps.min() == 0.5 and eps.max() == 0.9999 and len(eps) >= 120
    assert {0.85, 0.99, 0.9999} <= set(eps.tolist())


def test_scene_inputs():
    assert Plan(CONFIG).scene_inputs("figMuS1") == ["results/kinetic/sheared_enskog.nc"]
    assert Plan(CONFIG).scene_inputs("figMuMu3") == [
        "results/kinetic/sheared_enskog.nc", "results/kinetic/dilute_elastic.nc", "results/kinetic/transitions.nc"]
    assert Plan(CONFIG).scene_inputs("regime_map_gas") == ["results/kinetic/transitions.nc"]


@pytest.mark.parametrize("spec, expected", [
    ([0.3, 0.1, 0.1], [0.1, 0.3]),
    ({"values": [0.2]}, [0.2]),
    ({"start": 0.1, "stop": 0.3, "num": 3}, [0.1, 0.2, 0.3]),
    ({"start": 0.5, "stop": 0.99, "num": 2, "spacing": "log_d"}, [0.5, 0.99]),
])
def test_grid_values(spec, expected):
    assert grid_values(spec).tolist() == expected


def test_grid_values_are_decimal_clean_and_log_d_dense_towards_one():
    values = grid_values(CONFIG["phi_grids"]["paper"])
    assert len(values) == 300 and values[0] == 0.002 and values[1] == 0.004 and values[-1] == 0.6
    assert values[150] == 0.302
    eps = grid_values({"start": 0.5, "stop": 0.9999, "num": 5, "spacing": "log_d"})
    np.testing.assert_allclose(np.diff(np.log(1 - eps)), np.log(1e-4 / 0.5) / 4)


def test_curves_of_a_scene():
    curves = list(load_scenes(CONFIG)["figPS1"].curves())
    assert [(c.variable, c.variant) for c in curves] == [
        ("pressure_0", "kinetic"), ("pressure_0", "collisional"), ("pressure_0", "total"),
        ("pressure", "kinetic"), ("pressure", "collisional"), ("pressure", "total")]
