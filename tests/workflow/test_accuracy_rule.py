"""Preset wiring: config.yaml names presets, a scene or evaluation naming a preset, the `accuracy` rule."""

import pytest
import xarray as xr
import yaml

from granflow import presets
from granflow.grids import grid_values
from granflow.pipeline.gitt_jobs import gitt_settings, pipeline_preset
from granflow.pipeline.scenes import load_scenes

from .conftest import PROVENANCE, REPO, job_counts, run_snakemake

pytestmark = pytest.mark.workflow
ACCURACY_CONFIG = REPO / "tests/workflow/config.accuracy.yaml"


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((REPO / "config.yaml").read_text())


def test_config_names_the_default_preset_and_copies_no_table(config):
    assert config["preset"] == presets.DEFAULT_PRESET == pipeline_preset(config)
    assert "presets" not in config
    assert not config["gitt"]["accuracy"] and not config["mct"]["accuracy"]
    assert "n_scan" not in config["transitions"]   # the preset's n_scan


def test_preset_resolution_in_scene_settings(config):
    acc, _ = gitt_settings(config)
    assert acc == {"preset": "standard", **presets.config_accuracy(presets.resolve("standard"))}
    acc, _ = gitt_settings(config, {"accuracy": {"preset": "precise"}})
    assert acc == {"preset": "precise", **presets.config_accuracy(presets.resolve("precise"))}
    acc, _ = gitt_settings(config, {"accuracy": {"points_per_block": 128}})
    assert acc["points_per_block"] == 128 and acc["h0"] == presets.PRESETS["standard"]["h0"]
    with pytest.raises(ValueError, match="preset"):
        gitt_settings(config, {"accuracy": {"preset": "fastest"}})


def test_accuracy_target_runs_only_the_study(tmp_path):
    result = run_snakemake(tmp_path, "-n", "accuracy")
    assert result.returncode == 0, result.stderr + result.stdout
    assert job_counts(result.stdout) == {"accuracy": 1, "accuracy_reference": 1, "accuracy_study": 2,
                                         "accuracy_combine": 1, "accuracy_presets": 1, "accuracy_gas": 1,
                                         "figure_accuracy_pareto": 1, "figure_accuracy_gas": 1}


def test_tiny_accuracy_study_real_run(tmp_path):
    result = run_snakemake(tmp_path, "-j2", "accuracy", configfiles=[ACCURACY_CONFIG])
    assert result.returncode == 0, result.stderr[-3000:] + result.stdout[-3000:]
    study = xr.load_dataset(tmp_path / "results/accuracy/study.nc")
    assert set(study.knob.values) == {"points_per_block", "pe_max_rtol"}
    assert all(a in study.attrs for a in PROVENANCE)
    ref = study.is_reference.values.astype(bool)
    assert float(abs(study.max_error_mu.values[ref]).max()) == 0.0          # the reference against itself
    assert float(study.max_error_mu.sel(knob="points_per_block").max()) > 0  # N = 16 is worse
    compared = xr.load_dataset(tmp_path / "results/accuracy/presets.nc")
    assert list(compared.name.values) == ["tiny"] and float(compared.total_wall_time.max()) > 0
    for name in ("accuracy_pareto", "accuracy_gas"):
        assert (tmp_path / f"results/figures/{name}.png").stat().st_size > 5000


def test_a_scene_naming_a_preset_gets_its_grid_densities(config):
    import copy

    cfg = copy.deepcopy(config)
    raw = cfg["scenes"]["figMas99"]
    raw["gitt"]["accuracy"] = {"preset": "standard"}     # standard: phi, Pe and eps densities 0.5
    raw["phi"] = {"start": 0.05, "stop": 0.4, "num": 8}
    scene = load_scenes(cfg)["figMas99"]
    assert len(scene.phi) == 4
    n_ratios = len(grid_values(config["scenes"]["figMas99"]["gitt"]["ratios"]))
    assert len(scene.gitt.ratios) == max(2, round(n_ratios * 0.5))
    assert scene.gitt.accuracy == {"preset": "standard", **presets.config_accuracy(presets.resolve("standard"))}
    # without a scene preset the written grids stay as they are
    plain = load_scenes(config)["figMas99"]
    assert len(plain.gitt.ratios) == n_ratios
