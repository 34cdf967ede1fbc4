"""A real run of every gas-model scene with small grids in a temporary directory (GITT: test_run_gitt.py)."""

import json

import numpy as np
import pytest
import xarray as xr

from granflow.pipeline.scenes import load_scenes
from granflow.registry import GAS_MODELS

from .conftest import PROVENANCE, REPO, gas_targets, run_snakemake

pytestmark = pytest.mark.workflow


def _gas_targets():
    import yaml

    return gas_targets(yaml.safe_load((REPO / "config.yaml").read_text()))


@pytest.fixture(scope="module")
def workflow_run(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("gas_run")
    result = run_snakemake(workdir, "--cores", "2", *_gas_targets(),
                           configfiles=[REPO / "tests/workflow/config.test.yaml"], timeout=900)
    assert result.returncode == 0, result.stderr[-6000:]
    return workdir


def test_model_datasets_open_with_provenance(workflow_run):
    for model in GAS_MODELS:
        with xr.open_dataset(workflow_run / f"results/kinetic/{model}.nc") as ds:
            assert {"convention", "variant", "eps", "phi"} <= set(ds.dims), model
            assert list(ds.convention.values) == ["paper", "consistent"]
            assert ds.sizes["phi"] == 41
            assert 0.85 in ds.eps.values
            assert "mu" in ds and ds.mu.attrs["long_name"] and "units" in ds.mu.attrs
            assert np.isfinite(ds.mu.values).all(), model
            for key in PROVENANCE:
                assert ds.attrs.get(key), (model, key)
            assert json.loads(ds.attrs["software_versions"])["granflow"]


def test_eps_grid_holds_every_scene_eps(workflow_run):
    import yaml

    scenes = load_scenes(yaml.safe_load((REPO / "config.yaml").read_text()))
    for scene in scenes.values():
        if not scene.model_datasets:
            continue
        for model in scene.gas_models:
            with xr.open_dataset(workflow_run / f"results/kinetic/{model}.nc") as ds:
                assert all(np.isclose(ds.eps.values, e, rtol=0, atol=1e-12).any() for e in scene.eps), (scene.name, model)


def test_transitions_dataset(workflow_run):
    with xr.open_dataset(workflow_run / "results/kinetic/transitions.nc") as tr:
        assert {"convention", "case", "eps"} <= set(tr.dims)
        assert "phi_min" in tr and "config_sha256" in tr.attrs
        assert set(tr.case_model.values) == set(GAS_MODELS)


def test_every_scene_figure_exists(workflow_run):
    import yaml

    for name, scene in load_scenes(yaml.safe_load((REPO / "config.yaml").read_text())).items():
        if scene.category != "Gas models":
            continue
        for ext in ("png", "pdf"):
            path = workflow_run / f"results/figures/{name}.{ext}"
            assert path.exists() and path.stat().st_size > 5000, path
        assert (workflow_run / f"results/logs/figures/{name}.log").read_text().strip()


def test_rerun_is_a_no_op(workflow_run):
    result = run_snakemake(workflow_run, "-n", *_gas_targets(), configfiles=[REPO / "tests/workflow/config.test.yaml"])
    assert result.returncode == 0
    assert "Nothing to be done" in result.stdout + result.stderr


def test_cli_redraws_one_figure_without_snakemake(workflow_run):
    import subprocess
    import sys

    png = workflow_run / "results/figures/figLun1.png"
    png.unlink()
    result = subprocess.run([sys.executable, "-m", "granflow", "figure", "figLun1",
                             "--config", str(workflow_run / "config.yaml"),
                             "--config", str(REPO / "tests/workflow/config.test.yaml"),
                             "--workflow-dir", str(REPO / "workflow")],
                            cwd=workflow_run, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert png.exists() and png.stat().st_size > 5000


def test_a_corrupt_input_is_named_and_rebuilt_by_the_next_run(workflow_run):
    """A truncated model dataset stops the figure job that reads it (the message names the file and how it
    is rebuilt); the file was moved aside, so the next run rebuilds it and the figure."""
    path = workflow_run / "results/kinetic/sheared_enskog.nc"
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    target = "results/figures/figMuS1.png"
    first = run_snakemake(workflow_run, "--cores", "1", target, configfiles=[REPO / "tests/workflow/config.test.yaml"])
    out = first.stderr + first.stdout
    assert first.returncode != 0
    assert "input results/kinetic/sheared_enskog.nc is corrupt or truncated" in out, out[-3000:]
    assert "sheared_enskog.nc.corrupt" in out and "rebuilds it" in out
    assert not path.exists() and (workflow_run / "results/kinetic/sheared_enskog.nc.corrupt").exists()
    second = run_snakemake(workflow_run, "--cores", "1", target, configfiles=[REPO / "tests/workflow/config.test.yaml"])
    assert second.returncode == 0, second.stderr[-3000:]
    assert "kinetic_model" in second.stdout + second.stderr  # the dataset was rebuilt, then the figure
    with xr.open_dataset(path) as ds:
        assert ds.sizes["phi"] == 41 and set(np.unique(ds["status"].values)) <= {"closed_form", "undefined"}
