"""Analysis scenes: master curves, toy-model fits, synthesis, switch settings and the claims rule.

Dry runs of the new scenes' job lists, the claims rule refusing to run without its inputs, and a tiny
real run of figMas99 (2 phi, 3 ratios, coarse grid) through the flow-curve slabs, the assembly, the
master-curve analysis and the figure.
"""

import copy

import numpy as np
import pytest
import xarray as xr
import yaml

from granflow.pipeline.plan import Plan
from granflow.pipeline.scenes import load_scenes

from .conftest import PROVENANCE, REPO, job_counts, run_snakemake

pytestmark = pytest.mark.workflow
TEST_CONFIG = REPO / "tests/workflow/config.test.yaml"


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((REPO / "config.yaml").read_text())


def _jobs(config, stem):
    return len(Plan(config).gitt_datasets[stem].job_paths())


def _assembled(config, *stems):
    return sum(Plan(config).gitt_datasets[s].assembled for s in stems)


def test_figMas99_runs_only_its_flow_curves_analysis_and_figure(tmp_path, config):
    result = run_snakemake(tmp_path, "-n", "results/figures/figMas99.png")
    assert result.returncode == 0, result.stderr + result.stdout
    stem = "flow_curve/full_eps0.99_x0.0001-1n11"
    counts = job_counts(result.stdout)
    assert counts.pop("gitt_assemble", 0) == _assembled(config, stem)
    assert counts == {"gitt_flow_curve_full": _jobs(config, stem), "master_curve": 1, "figure_figMas99": 1}
    assert "results/analysis/master_curve/figMas99/full_eps0.99_x0.0001-1n11.nc" in result.stdout
    assert "eps0.85" not in result.stdout and "kinetic" not in result.stdout


def test_figMas85_and_toy_fit_share_the_flow_curves(tmp_path, config):
    result = run_snakemake(tmp_path, "-n", "results/figures/figMas85.png", "results/figures/toy_model_fit.png")
    assert result.returncode == 0, result.stderr + result.stdout
    counts = job_counts(result.stdout)
    ds = Plan(config).gitt_datasets["flow_curve/full_eps0.85_x0.0001-1n11"]
    wanted = set(load_scenes(config)["figMas85"].phi) | set(load_scenes(config)["toy_model_fit"].phi)
    assert set(ds.phi) == wanted
    # flow curves at 0.85 + the figPhi correlators (relaxation rate) for the fit
    fixed = "fixed_pe/full_eps0.85_pe2e-07_corr"
    assembled = _assembled(config, "flow_curve/full_eps0.85_x0.0001-1n11", fixed)
    assert counts.pop("gitt_assemble", 0) == assembled
    assert counts == {"gitt_flow_curve_full": len(ds.job_paths()), "gitt_fixed_pe_full": _jobs(config, fixed),
                      "master_curve": 1, "toy_model_fit": 1,
                      "figure_figMas85": 1, "figure_toy_model_fit": 1}


def test_recap_and_regime_map_job_lists(tmp_path, config):
    # both read the liquid-gas transitions, computed from every Bagnold dataset of the full equations
    liquid_gas = Plan(config).liquid_gas_inputs
    bagnold_jobs = sum(_jobs(config, stem) for stem in liquid_gas)
    assembled = _assembled(config, *liquid_gas)
    result = run_snakemake(tmp_path, "-n", "results/figures/figRecap.png")
    assert result.returncode == 0, result.stderr + result.stdout
    counts = job_counts(result.stdout)
    assert counts.pop("gitt_assemble", 0) == assembled
    assert counts == {"kinetic_model": 2, "transitions": 1, "gitt_bagnold_full": bagnold_jobs,
                      "liquid_gas_transition": 1, "figure_figRecap": 1}
    result = run_snakemake(tmp_path, "-n", "results/figures/regime_map.png")
    assert result.returncode == 0, result.stderr + result.stdout
    counts = job_counts(result.stdout)
    assert counts.pop("gitt_assemble", 0) == assembled
    assert counts == {"transitions": 1, "gitt_bagnold_full": bagnold_jobs,
                      "liquid_gas_transition": 1, "figure_regime_map": 1}  # no gas-model dataset
    assert {f"bagnold/full_eps{e:g}" for e in (0.7, 0.85, 0.95, 0.99)} <= set(liquid_gas)


def test_switch_settings_get_their_own_small_datasets(config):
    ds = Plan(config).gitt_datasets
    paths = Plan(config).claims_inputs
    for name, switches in (("switch_pressure_sign", {"pressure_sign": -1}),
                           ("switch_unadvected", {"stress_correlator": "unadvected"})):
        path = paths[f"setting_{name}"]
        d = ds[path.removeprefix("results/gitt/").removesuffix(".nc")]
        assert d.phi == (0.3, 0.4, 0.5, 0.55) and d.job_paths() == [path]
        assert all(d.switches[k] == v for k, v in switches.items())
    assert paths["bagnold_full_085"] == "results/gitt/bagnold/full_eps0.85.nc"  # the defaults: shared with figMu85
    # the switch figures draw the defaults beside the switched curve: their phi are in the default dataset
    assert {0.3, 0.4, 0.5, 0.55} <= set(ds["bagnold/full_eps0.85"].phi)
    assert Plan(config).scene_inputs("switch_both")[-1] == "results/gitt/bagnold/full_eps0.85.nc"


def test_flow_curve_scene_validation(config):
    cfg = copy.deepcopy(config)
    cfg["scenes"]["figMas99"]["gitt"] = {"run": "flow_curve", "effects": ["full"], "ratios": [0.01, 0.1]}
    with pytest.raises(ValueError, match="ending at 1"):
        load_scenes(cfg)
    cfg["scenes"]["figMas99"]["gitt"]["ratios"] = [0.01, 0.2, 1.0]
    stem = load_scenes(cfg)["figMas99"].gitt.dataset_stem("full", 0.99)
    assert stem.startswith("flow_curve/full_eps0.99_x0.01-1n3h")  # not log-spaced: hashed apart


def test_claims_rule_refuses_to_run_without_its_inputs(tmp_path):
    # only the claims rule may run: every input is missing and cannot be made -> fails, writes nothing
    result = run_snakemake(tmp_path, "--cores", "1", "--allowed-rules", "claims", "results/claims.csv")
    assert result.returncode != 0
    assert "MissingInputException" in result.stderr + result.stdout
    assert not (tmp_path / "results/claims.csv").exists()


@pytest.fixture(scope="module")
def mas_run(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("mas_run")
    result = run_snakemake(workdir, "--cores", "2", "results/figures/figMas99.png", configfiles=[TEST_CONFIG],
                           timeout=600)
    assert result.returncode == 0, result.stderr[-6000:]
    return workdir


def test_tiny_master_curve_run(mas_run):
    stem = "full_eps0.99_x0.01-1n3"
    with xr.open_dataset(mas_run / f"results/gitt/flow_curve/{stem}.nc") as flow:
        assert flow.mu.dims == ("phi", "ratio") and flow.phi.values.tolist() == [0.1, 0.3]
        assert flow.converged.values.all() and flow.attrs["grid_M"] == 50
        np.testing.assert_allclose(flow.pe.isel(ratio=-1), flow.pe_max, rtol=1e-12)
        for name in ("phi", "ratio"):   # coordinate attributes survive the slab job and the assembly
            assert flow[name].attrs["units"] == "1" and flow[name].attrs["long_name"], name
        assert flow.n_solves.dtype == np.int64 and flow.tau.attrs["reduction"] == "nT"
    with xr.open_dataset(mas_run / f"results/analysis/master_curve/figMas99/{stem}.nc") as mc:
        for name in ("x", "y", "y_master", "mu2", "pe0", "x0", "x0_global", "collapse_metric", "in_collapse_range"):
            assert name in mc, name
        np.testing.assert_allclose(mc.y.isel(ratio=-1), 1.0)
        assert np.isfinite(mc.collapse_metric).all() and "collapse_phi_min" in mc.attrs
        assert mc.attrs["switch_kappa"] == 1.0 and mc.attrs["accuracy_preset"] == flow.attrs["accuracy_preset"]
        assert mc.phi.attrs["long_name"] == "packing fraction" and mc.ratio.attrs["long_name"] == "Pe / Pe_max"
        for key in PROVENANCE:
            assert mc.attrs.get(key), key
    png = mas_run / "results/figures/figMas99.png"
    assert png.exists() and png.stat().st_size > 5000
    assert list((mas_run / "results/benchmarks/master_curve").rglob("*.tsv"))
