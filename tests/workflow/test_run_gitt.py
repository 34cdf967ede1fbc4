"""A real run of GITT and MCT scenes with the tiny settings of config.test.yaml in a temporary directory.

figPhi (fixed-Pe slabs with correlators, assembled by phi), figPeSto (Bagnold full and kernel slabs and
the closed-form Enskog curve from the sheared Enskog dataset) and quiescent_correlators (MCT): coarse
grid, 32 points per block, 2-4 phi per dataset, 2 phi per job. (The regime map's maximum finder is
tested in test_gitt_scenes.py.)
"""

import json
import os
import shutil

import numpy as np
import pytest
import xarray as xr

from .conftest import PROVENANCE, REPO, job_counts, run_snakemake

pytestmark = pytest.mark.workflow

SCENES = ("figPhi", "figPeSto", "quiescent_correlators")
TEST_CONFIG = REPO / "tests/workflow/config.test.yaml"


@pytest.fixture(scope="module")
def gitt_run(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("gitt_run")
    targets = [f"results/figures/{s}.png" for s in SCENES]
    result = run_snakemake(workdir, "--cores", "2", *targets, configfiles=[TEST_CONFIG], timeout=600)
    assert result.returncode == 0, result.stderr[-6000:]
    return workdir


def test_bagnold_datasets_carry_status_and_provenance(gitt_run):
    for effect, phis in (("full", [0.05, 0.2, 0.4, 0.55]), ("kernel", [0.05, 0.2])):
        with xr.open_dataset(gitt_run / f"results/gitt/bagnold/{effect}_eps0.99.nc") as ds:
            assert ds.phi.values.tolist() == phis  # union of the scenes' phi, assembled from 2-phi slabs
            for name in ("pe_max", "mu", "status", "converged", "n_solves", "blocks", "wall_time"):
                assert name in ds and ds[name].dims == ("eps", "phi"), name
            assert ds.converged.values.all() and set(ds.status.values.ravel()) == {"converged"}
            assert (ds.wall_time > 0).all() and (ds.n_solves >= 1).all()
            assert ds.n_solves.dtype == ds.blocks.dtype == np.int64
            assert ds.attrs["effect"] == effect and ds.attrs["grid_M"] == 50  # coarse, from the config
            assert json.loads(ds.attrs["gitt_accuracy"])["points_per_block"] == 32
            assert json.loads(ds.attrs["gitt_switches"])["kappa"] == 1.0
            for key in PROVENANCE:
                assert ds.attrs.get(key), key
            if len(phis) > 2:  # 2 phi per job, assembled
                assert len(ds.attrs["slabs"].split(", ")) == len(phis) // 2
            else:  # one slab: written by its job, no assembly
                assert "slabs" not in ds.attrs and "in one job" in ds.attrs["history"]
    # the enskog effect is closed form: no dataset, no job
    assert not list((gitt_run / "results/gitt").rglob("enskog*"))


def test_fixed_pe_correlators_assembled_across_slabs(gitt_run):
    with xr.open_dataset(gitt_run / "results/gitt/fixed_pe/full_eps0.85_pe2e-07_corr.nc") as ds:
        assert ds.phi.values.tolist() == [0.1, 0.3, 0.5]
        assert ds.phi_q.dims == ("eps", "phi", "pe", "t", "q")
        assert ds.t.attrs["units"] == "sigma sqrt(m/T)" and ds.t.attrs["long_name"] == "time"   # kept by the assembly
        assert ds.iterations.dtype == ds.blocks.dtype == np.int64
        for name in ("status", "converged", "iterations", "max_iterations", "blocks", "wall_time"):
            assert name in ds, name
        assert ds.converged.values.all() and (ds.iterations > 0).all()
        # each point decays to ~0 before its own end of time (NaN after it)
        for phi in ds.phi.values:
            corr = ds.phi_q.sel(phi=phi).squeeze().sel(q=7.0, method="nearest").values
            last = corr[np.isfinite(corr)][-1]
            assert abs(last) < 1e-3 and corr[0] == pytest.approx(1.0, abs=1e-3)
        assert ds.attrs["config_sha256"] and ds.attrs["git_commit"]


def test_mct_dataset(gitt_run):
    with xr.open_dataset(gitt_run / "results/mct/quiescent_correlators.nc") as ds:
        assert ds.phi.values.tolist() == [0.5, 0.53]
        assert sorted(ds.eps.values.tolist()) == [0.85, 1.0] and ds.sel(eps=1.0).d == 1e-9   # eps = 1 exactly
        assert "phi_q" in ds and "status" in ds and ds.attrs["config_sha256"]


def test_gitt_figures_exist_and_logs(gitt_run):
    for scene in SCENES:
        for ext in ("png", "pdf"):
            path = gitt_run / f"results/figures/{scene}.{ext}"
            assert path.exists() and path.stat().st_size > 5000, path
    slab_logs = list((gitt_run / "results/logs").rglob("slab*.log"))
    assert slab_logs and all("wrote results/gitt/slabs" in p.read_text() for p in slab_logs)
    assert list((gitt_run / "results/benchmarks").rglob("slab*.tsv"))


def test_cli_redraws_a_gitt_figure(gitt_run):
    import subprocess
    import sys

    png = gitt_run / "results/figures/figPeSto.png"
    png.unlink()
    result = subprocess.run([sys.executable, "-m", "granflow", "figure", "figPeSto",
                             "--config", str(gitt_run / "config.yaml"), "--config", str(TEST_CONFIG),
                             "--workflow-dir", str(REPO / "workflow")],
                            cwd=gitt_run, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert png.exists() and png.stat().st_size > 5000


def test_pipeline_api_and_cli_give_the_same_number(gitt_run):
    """The Bagnold point at phi = 0.2, eps = 0.99 of the pipeline (standard preset with the test config's
    grid = coarse and points_per_block = 32, as its attributes record).

    The pipeline's job solves its slab's phi as one continuation chain: granflow.bagnold over the same
    phi gives the same numbers bit for bit.  Alone, granflow.bagnold and `granflow bagnold gitt` agree bit
    for bit, and with the chain within the preset's pe_max_rtol (measured: 4e-8 in Pe_max, 1e-5 in mu)."""
    import subprocess
    import sys

    import granflow
    from granflow.presets import PRESETS

    knobs = dict(preset="standard", grid="coarse", points_per_block=32)
    with xr.open_dataset(gitt_run / "results/gitt/bagnold/full_eps0.99.nc") as ds:
        assert ds.attrs["accuracy_preset"] == "standard+overrides"
        assert json.loads(ds.attrs["accuracy_overrides"]) == {"grid_m": 50, "grid_dq": 0.8, "points_per_block": 32}
        rtol = float(ds.attrs["pe_max_rtol"])
        piped = {k: float(ds[k].sel(phi=0.2).squeeze()) for k in ("pe_max", "mu")}
    slab = next(p for p in sorted((gitt_run / "results/gitt/slabs/bagnold/full_eps0.99").glob("slab*.nc"))
                if 0.2 in xr.load_dataset(p).phi.values)
    chain = granflow.bagnold("gitt", xr.load_dataset(slab).phi.values, 0.99, **knobs)
    alone = granflow.bagnold("gitt", 0.2, 0.99, **knobs)
    out = subprocess.run([sys.executable, "-m", "granflow", "bagnold", "gitt", "--phi", "0.2", "--eps", "0.99",
                          "--preset", "standard", "--set", "grid=coarse", "--set", "points_per_block=32", "--json"],
                         capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)
    assert rtol == 1e-3 == PRESETS["standard"]["pe_max_rtol"]
    for k in ("pe_max", "mu"):
        assert piped[k] == float(chain[k].sel(phi=0.2)), k
        assert float(alone[k]) == cli[k], k
        assert piped[k] == pytest.approx(cli[k], rel=rtol), k


def test_result_files_get_the_permissions_of_the_umask(gitt_run):
    import os
    import stat

    mask = os.umask(0o022)
    os.umask(mask)
    files = list((gitt_run / "results").rglob("*.nc"))
    assert files and {stat.S_IMODE(p.stat().st_mode) for p in files} == {0o666 & ~mask}


def _rerun_after_edit(gitt_run, tmp_path, edited):
    """The rules ``snakemake -n`` schedules on the finished run once ``edited`` (package files) get a line
    appended in a copy of the package, beyond what it schedules with the unedited copy."""
    import granflow

    src = tmp_path / "src"
    shutil.copytree(os.path.dirname(granflow.__file__), src / "granflow",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(src)}
    targets = [f"results/figures/{s}.png" for s in SCENES]

    def scheduled():
        result = run_snakemake(gitt_run, "-n", *targets, configfiles=[TEST_CONFIG], env=env)
        assert result.returncode == 0, result.stderr[-3000:]
        out = result.stdout + result.stderr
        return set() if "Nothing to be done" in out else set(job_counts(result.stdout))

    baseline = scheduled()
    for rel in edited:
        with open(src / "granflow" / rel, "a") as f:
            f.write("# edited\n")
    return scheduled() - baseline


GITT_JOBS = {"gitt_bagnold_full", "gitt_bagnold_kernel", "gitt_fixed_pe_full", "gitt_assemble"}


def test_editing_the_enskog_stress_reruns_the_gitt_jobs(gitt_run, tmp_path):
    """gitt/stress.py imports the sheared Enskog stress: an edit there reruns every GITT job."""
    assert GITT_JOBS <= _rerun_after_edit(gitt_run, tmp_path, ["kinetic/sheared_enskog.py"])


def test_editing_the_gitt_stress_reruns_gitt_not_mct_or_gas_models(gitt_run, tmp_path):
    rerun = _rerun_after_edit(gitt_run, tmp_path, ["gitt/stress.py"])
    assert GITT_JOBS | {"figure_figPhi", "figure_figPeSto"} <= rerun
    assert not {"mct_quiescent", "kinetic_model", "figure_quiescent_correlators"} & rerun


def test_editing_a_drawing_module_reruns_its_figures_only(gitt_run, tmp_path):
    assert _rerun_after_edit(gitt_run, tmp_path, ["plotting/mct.py"]) == {"figure_quiescent_correlators"}
