"""Drawing functions on synthetic results whose answer is known."""

from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from granflow.pipeline.gitt_jobs import scene_default_gitt_datasets, scene_gitt_datasets
from granflow.pipeline.scenes import load_scenes
from granflow.analysis.liquid_gas import liquid_gas_transition
from granflow.plotting.base import SceneData
from granflow.plotting.gas import minimum_branches
from granflow.plotting.regime import draw_liquid_gas

REPO = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((REPO / "config.yaml").read_text())


def test_liquid_gas_map_draws_interior_and_edge_maxima():
    scene = load_scenes(CONFIG)["regime_map_liquid_gas"]
    results, bagnold = {}, {}
    for (effect, eps), path in scene_gitt_datasets(scene).items():
        mu = 1.0 - (scene.phi - 0.41) ** 2 if eps < 0.9 else scene.phi ** 2
        ds = xr.Dataset({"mu": (("eps", "phi"), mu[None, :]),
                         "converged": (("eps", "phi"), np.ones((1, scene.phi.size), bool))},
                        coords={"eps": [eps], "phi": scene.phi})
        results[path] = ds
        bagnold[scene.gitt.dataset_stem(effect, eps)] = ds
    fig = draw_liquid_gas(SceneData(scene, results=results, liquid_gas=liquid_gas_transition(bagnold)))
    right = fig.axes[1]
    interior, edge = right.get_lines()[:2]
    assert np.allclose(interior.get_ydata(), 0.41, atol=1e-9) and len(interior.get_xdata()) == 2
    assert np.allclose(edge.get_ydata(), scene.phi.max()) and len(edge.get_xdata()) == 2


def test_minimum_branches_are_cut_where_a_minimum_appears():
    # eps grid with one minimum at phi 0.2 for 1 - eps < 0.05 and a second one at 0.4 appearing above
    eps = np.array([0.99, 0.97, 0.96, 0.9, 0.85])
    one_minus = 1 - eps
    n = np.where(one_minus < 0.05, 1, 2)
    phi_min = np.full((1, 1, eps.size, 2), np.nan)
    phi_min[0, 0, :, 0] = np.where(n == 1, 0.2, 0.1)  # sorted by phi: index 0 jumps to the new minimum
    phi_min[0, 0, n == 2, 1] = 0.2
    tr = xr.Dataset({"phi_min": (("convention", "case", "eps", "minimum"), phi_min),
                     "n_minima": (("convention", "case", "eps"), n[None, None].astype(float))},
                    coords={"convention": ["paper"], "case": ["m/v"], "case_model": ("case", ["m"]),
                            "case_variant": ("case", ["v"]), "eps": eps})
    branches = minimum_branches(tr, "m", "v", "paper")
    assert len(branches) == 3
    for x, phi in branches:
        assert np.ptp(phi) == 0.0  # no line joins 0.2 and 0.1
    assert sorted(len(x) for x, _ in branches) == [2, 2, 3]


def test_minimum_branches_are_cut_at_a_jump_with_the_same_count():
    eps = np.array([0.99, 0.9, 0.8, 0.7])
    phi_min = np.array([0.2, 0.21, 0.4, 0.41]).reshape(1, 1, 4, 1)  # one minimum, but it jumps 0.21 -> 0.40
    tr = xr.Dataset({"phi_min": (("convention", "case", "eps", "minimum"), phi_min),
                     "n_minima": (("convention", "case", "eps"), np.ones((1, 1, 4)))},
                    coords={"convention": ["paper"], "case": ["m/v"], "case_model": ("case", ["m"]),
                            "case_variant": ("case", ["v"]), "eps": eps})
    branches = minimum_branches(tr, "m", "v", "paper")
    assert [b.tolist() for _, b in branches] == [[0.2, 0.21], [0.4, 0.41]]


def test_switch_scene_draws_the_defaults_beside_the_switched_curve():
    from granflow.plotting.gitt import draw_switch

    scene = load_scenes(CONFIG)["switch_pressure_sign"]
    (key, path), = scene_gitt_datasets(scene).items()
    default_path = scene_default_gitt_datasets(scene)[key]
    assert default_path != path and default_path.endswith("bagnold/full_eps0.85.nc")
    phi = scene.phi

    def bagnold(mu, sign):
        return xr.Dataset({"mu": (("eps", "phi"), mu[None]), "converged": (("eps", "phi"), np.ones((1, phi.size), bool))},
                          coords={"eps": [0.85], "phi": phi}, attrs={"switch_pressure_sign": sign, "switch_kappa": 1.0})

    fig = draw_switch(SceneData(scene, results={path: bagnold(2 * phi, -1), default_path: bagnold(phi, 1)}))
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    assert np.allclose(lines["reproduction defaults"].get_ydata(), phi)
    assert np.allclose(lines["switched: pressure_sign = -1"].get_ydata(), 2 * phi)  # only the switch that differs
