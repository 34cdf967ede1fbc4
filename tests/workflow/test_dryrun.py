"""Dry runs (``snakemake -n``): the whole default workflow, and that one scene runs only what it declares."""

import pytest

from granflow.pipeline.plan import Plan
from granflow.pipeline.scenes import load_scenes
from granflow.registry import GAS_MODELS

from .conftest import REPO, job_counts, run_snakemake

pytestmark = pytest.mark.workflow


def _config():
    import yaml

    return yaml.safe_load((REPO / "config.yaml").read_text())


def test_dry_run_of_the_default_workflow(tmp_path):
    result = run_snakemake(tmp_path, "-n")
    assert result.returncode == 0, result.stderr + result.stdout
    counts = job_counts(result.stdout)
    scenes = load_scenes(_config())
    assert counts.pop("kinetic_model") == len(GAS_MODELS)
    assert counts.pop("transitions") == 1
    assert counts.pop("all") == 1
    assert counts.pop("mct_quiescent") == 1
    assert counts.pop("master_curve") == 2  # figMas99, figMas85
    assert counts.pop("toy_model_fit") == 1
    assert counts.pop("claims") == 1
    assert counts.pop("liquid_gas_transition") == 1
    # the liquid-gas study (workflow/rules/liquid_gas.smk): one job per reconstruction, its figures
    assert counts.pop("mu_decomposition") == 1 and counts.pop("reconstructions") == 1
    # the stored readings come from their versioned file: no job of theirs in `all`
    study = _config()["liquid_gas"]
    assert counts.pop("reconstruction") == len(set(study["reconstructions"]) - set(study["stored"])) > 0
    assert counts.pop("figure_mu_decomposition") == 1 and counts.pop("figure_reconstruction_map") == 1
    # against the grains (workflow/rules/grains.smk): the extra sets in `all`, the validity map, the stress split
    in_all = [own for own in _config()["liquid_gas"]["extra"].values() if own.get("in_all")]
    assert counts.pop("reconstruction_extra") == sum(len(own["reconstructions"]) for own in in_all)
    assert counts.pop("reconstructions_extra") == len(in_all)
    assert counts.pop("validity_map") == 1 and counts.pop("stress_split") == 1
    assert counts.pop("stress_split_reading") == 2
    for name in ("validity_map", "gitt_vs_grains", "stress_split"):
        assert counts.pop(f"figure_{name}") == 1, name
    # the calibration map: its figure from the versioned file, no fit (workflow/rules/calibration.smk)
    assert counts.pop("figure_calibration_map") == 1
    datasets = Plan(_config()).gitt_datasets
    assert counts.pop("gitt_assemble", 0) == sum(d.assembled for d in datasets.values())
    for rule in [r for r in counts if r.startswith("gitt_")]:
        run_effect = rule.removeprefix("gitt_")
        expected = sum(len(d.job_paths()) for d in datasets.values() if f"{d.run}_{d.effect}" == run_effect)
        assert counts.pop(rule) == expected, rule
    assert counts == {f"figure_{name}": 1 for name in scenes}
    for figure in ("figLun1", "figLun2", "figPS1", "figPS2", "figMuS1", "figMuS2", "figMuMu3",
                   *(f"figIMMMu{k}{i}" for k in ("", "e", "v") for i in (1, 2, 3)),
                   "figPhi", "figPhig", "figMu85", "figMu99", "figMuSto", "figPeSto", "figPeMath",
                   "regime_map_liquid_gas", "quiescent_correlators", "figMas99", "figMas85", "toy_model_fit",
                   "figRecap", "regime_map", "switch_pressure_sign", "switch_unadvected", "switch_both"):
        assert f"figure_{figure}" in counts, figure
    # phi slabs: several phi per job, never one job per point
    assert all(len(d.phi) / len(d.job_paths()) >= 3 for d in datasets.values())


def test_one_scene_runs_only_its_declared_jobs(tmp_path):
    result = run_snakemake(tmp_path, "-n", "results/figures/figMuS1.png")
    assert result.returncode == 0, result.stderr + result.stdout
    assert job_counts(result.stdout) == {"kinetic_model": 1, "figure_figMuS1": 1}
    assert "results/kinetic/sheared_enskog.nc" in result.stdout
    assert "gitt" not in result.stdout and "mct" not in result.stdout
    for other in ("dilute_elastic", "maxwell", "bgk", "transitions"):
        assert f"results/kinetic/{other}.nc" not in result.stdout


def test_scene_with_markers_also_needs_the_transitions(tmp_path):
    result = run_snakemake(tmp_path, "-n", "results/figures/figMuMu3.png")
    assert result.returncode == 0, result.stderr + result.stdout
    assert job_counts(result.stdout) == {"kinetic_model": 2, "transitions": 1, "figure_figMuMu3": 1}


def test_figPeSto_runs_gitt_bagnold_full_and_kernel_only(tmp_path):
    result = run_snakemake(tmp_path, "-n", "results/figures/figPeSto.png")
    assert result.returncode == 0, result.stderr + result.stdout
    counts = job_counts(result.stdout)
    datasets = Plan(_config()).gitt_datasets
    stems = {e: f"bagnold/{e}_eps0.99" for e in ("full", "kernel")}
    jobs = {e: len(datasets[s].job_paths()) for e, s in stems.items()}
    # the sheared Enskog dataset (viscosity, for the closed-form Enskog curve) is no GITT job
    assert counts.pop("gitt_assemble", 0) == sum(datasets[s].assembled for s in stems.values())
    assert counts == {"gitt_bagnold_full": jobs["full"], "gitt_bagnold_kernel": jobs["kernel"],
                      "kinetic_model": 1, "figure_figPeSto": 1}
    assert "enskog_eps" not in result.stdout and "fixed_pe" not in result.stdout
    for effect in ("full", "kernel"):
        assert f"results/gitt/bagnold/{effect}_eps0.99.nc" in result.stdout


def test_bagnold_datasets_are_shared_between_scenes(tmp_path):
    result = run_snakemake(tmp_path, "-n", *(f"results/figures/{s}.png" for s in ("figMuSto", "figPeSto", "figPeMath")))
    assert result.returncode == 0, result.stderr + result.stdout
    counts = job_counts(result.stdout)
    datasets = Plan(_config()).gitt_datasets
    stems = ("bagnold/full_eps0.99", "bagnold/kernel_eps0.99")  # one dataset per effect, not one per scene
    assert counts.pop("gitt_assemble", 0) == sum(datasets[s].assembled for s in stems)
    assert counts["gitt_bagnold_full"] + counts["gitt_bagnold_kernel"] == sum(len(datasets[s].job_paths()) for s in stems)


def test_schema_rejects_a_scene_without_a_known_draw_function(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenes:\n  figMuS1:\n    draw: gas.no_such_drawing\n")
    result = run_snakemake(tmp_path / "run", "-n", configfiles=[bad])
    assert result.returncode != 0
    assert "no_such_drawing" in result.stderr + result.stdout


def test_schema_rejects_a_bad_config(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenes:\n  figX:\n    figure: figX\n    models: [no_such_model]\n    eps: [0.85]\n")
    result = run_snakemake(tmp_path / "run", "-n", configfiles=[bad])
    assert result.returncode != 0
    assert "no_such_model" in result.stderr + result.stdout


def test_parsing_the_snakefile_imports_neither_xarray_nor_scipy(tmp_path):
    """``snakemake -n`` under ``python -X importtime``: the parse (Snakefile, common.smk, granflow.pipeline,
    granflow.presets) stays cheap; the heavy libraries load only inside the jobs."""
    import subprocess
    import sys

    (tmp_path / "config.yaml").write_text((REPO / "config.yaml").read_text())
    cmd = [sys.executable, "-X", "importtime", "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"),
           "--directory", str(tmp_path), "-n", "--quiet", "rules"]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert result.returncode == 0, result.stderr[-3000:]
    imported = {line.rsplit("|", 1)[-1].strip() for line in result.stderr.splitlines() if line.startswith("import time:")}
    assert "granflow.pipeline.plan" in imported  # the check sees the workflow's imports
    assert not {m for m in imported if m.split(".")[0] in ("xarray", "scipy", "matplotlib")}


def test_calibration_runs_in_its_own_target_and_its_figure_needs_no_gitt_run(tmp_path):
    result = run_snakemake(tmp_path, "-n", "calibration", "results/figures/calibration_map.png")
    assert result.returncode == 0, result.stderr + result.stdout
    names = _config()["calibration"]["names"]
    assert job_counts(result.stdout) == {"calibration_fit": len(names), "calibration_data": 1, "calibration": 1,
                                         "figure_calibration_map": 1}


def test_at_another_preset_all_computes_every_reading(tmp_path):
    # the versioned readings were computed at the study's default numerics: they stand in for those only
    result = run_snakemake(tmp_path, "-n", "--config", "preset=draft")
    assert result.returncode == 0, result.stderr + result.stdout
    assert job_counts(result.stdout)["reconstruction"] == len(_config()["liquid_gas"]["reconstructions"])


def test_the_stored_readings_run_in_their_own_target(tmp_path):
    result = run_snakemake(tmp_path, "-n", "liquid_gas_stored", "-R", "reconstructions_stored")
    assert result.returncode == 0, result.stderr + result.stdout
    stored = _config()["liquid_gas"]["stored"]
    assert job_counts(result.stdout) == {"reconstruction": len(stored), "reconstructions_stored": 1, "liquid_gas_stored": 1}
    for name in stored:
        assert f"reconstruction={name}" in result.stdout, name


def test_the_dem_flow_dry_run_works_outside_the_checkout(tmp_path):
    """The driven runs' ``bagnold`` param reads the package's Bagnold reference, not a path relative to the working
    directory (``-d`` elsewhere than the checkout: the parse used to fail with FileNotFoundError)."""
    result = run_snakemake(tmp_path, "-n", "dem_flow")
    assert result.returncode == 0, result.stderr[-3000:] + result.stdout[-3000:]
    assert set(job_counts(result.stdout)) == {"dem_driven_run", "dem_flow_assemble", "dem_driving_check",
                                              "dem_flow_reference", "dem_flow"}
