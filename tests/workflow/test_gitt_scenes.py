"""GITT/MCT scenes without running Snakemake: derived datasets, settings overrides, closed forms, maxima."""

import copy

import numpy as np
import pytest
import yaml

from granflow.pipeline.plan import Plan
from granflow.pipeline.scenes import load_scenes
from granflow.gitt.bagnold import enskog_bagnold

from .conftest import REPO


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((REPO / "config.yaml").read_text())


def test_datasets_are_the_union_of_the_scenes_phi(config):
    ds = Plan(config).gitt_datasets
    full99 = ds["bagnold/full_eps0.99"]
    wanted = set()
    for name in ("figMu99", "figMuSto", "figPeSto", "figPeMath", "regime_map_liquid_gas"):
        wanted |= set(load_scenes(config)[name].phi.tolist())
    assert set(full99.phi) == wanted
    assert [p for slab in full99.slab_phi() for p in slab] == sorted(wanted)
    assert all(len(s) <= config["gitt"]["slab_size"] for s in full99.slab_phi())
    # enskog Bagnold is closed form: never a dataset
    assert not [k for k in ds if "enskog" in k]
    assert ds["fixed_pe/full_eps0.85_pe2e-07_corr"].correlators


def test_scene_overrides_name_their_datasets_apart(config):
    cfg = copy.deepcopy(config)
    cfg["scenes"]["figMu85"]["gitt"] = {"run": "bagnold", "effects": ["full"], "switches": {"kappa": 1.5}}
    ds = Plan(cfg).gitt_datasets
    tagged = [k for k in ds if k.startswith("bagnold/full_eps0.85_s") and ds[k].switches["kappa"] == 1.5]
    assert len(tagged) == 1  # (the switch_* scenes have tagged datasets of their own)
    assert ds["bagnold/full_eps0.85"].switches["kappa"] == 1.0  # regime map keeps the defaults
    assert tagged[0] + ".nc" in Plan(cfg).scene_inputs("figMu85")[0]


def test_eps_one_only_for_mct(config):
    cfg = copy.deepcopy(config)
    cfg["scenes"]["figMu85"]["eps"] = [1.0]
    with pytest.raises(ValueError, match="eps = 1"):
        load_scenes(cfg)
    assert Plan(config).mct_grid["d"] == [1e-9, 0.15]


def test_enskog_curve_matches_the_gitt_closed_form():
    import xarray as xr

    import granflow
    from granflow.gitt.stress import enskog_viscosity

    phi = np.array([0.01, 0.1, 0.3])
    see = xr.Dataset({"viscosity": (("convention", "eps", "phi"), enskog_viscosity(phi)[None, None, :])},
                     coords={"convention": ["paper"], "eps": [0.99], "phi": phi})
    ours = enskog_bagnold(see, 0.99)
    ref = granflow.bagnold("gitt", phi, 0.99, effect="enskog")  # closed form, no solver
    for name in ("pe_max", "tau", "mu"):
        np.testing.assert_allclose(ours[name].values, ref[name].values, rtol=1e-10)
    np.testing.assert_allclose(ours["pressure"].values, ref["pressure_0"].values, rtol=1e-12)
