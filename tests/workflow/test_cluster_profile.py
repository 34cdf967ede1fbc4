"""The cluster profile exercised for real: the cluster-generic executor submits every job to a local 'queue'.

``workflow/profiles/local-cluster`` submits each job script through the cluster-generic executor
plugin with a submit command that runs it in the background and returns its pid as the job id, and
logs the sbatch line SLURM would get (the resource mapping of ``workflow/profiles/slurm``).
"""

import shutil

import pytest
import xarray as xr

from .conftest import REPO, run_snakemake

pytestmark = pytest.mark.workflow

PROFILE = REPO / "workflow/profiles/local-cluster"


def test_local_cluster_profile_runs_the_jobs_through_the_executor_plugin(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_cluster_generic")
    assert shutil.which("bash")
    target = "results/gitt/bagnold/kernel_eps0.99.nc"
    result = run_snakemake(tmp_path, "--workflow-profile", str(PROFILE), target,
                           configfiles=[REPO / "tests/workflow/config.test.yaml"], timeout=900)
    assert result.returncode == 0, result.stderr[-6000:]
    assert "with external jobid" in result.stderr + result.stdout
    submitted = (tmp_path / "results/logs/cluster/submissions.log").read_text().splitlines()
    rules = sorted(line.split("--job-name=")[1].split()[0] for line in submitted)
    assert rules == ["gitt_bagnold_kernel"]  # two phi: one slab, written as the dataset by its job
    slab = next(line for line in submitted if "gitt_bagnold_kernel" in line)
    assert "--cpus-per-task=1" in slab and "--mem=2000M" in slab and "--time=" in slab
    with xr.open_dataset(tmp_path / target) as ds:
        assert ds.converged.values.all() and ds.phi.values.tolist() == [0.05, 0.2]
    logs = list((tmp_path / "results/logs/gitt_bagnold_kernel").rglob("*.log"))
    assert logs and all(p.read_text().strip() for p in logs)
