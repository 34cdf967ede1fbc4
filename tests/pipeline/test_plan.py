"""The plan of a workflow parse (granflow.pipeline.plan): the scenes are built once per parse."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from granflow.pipeline.plan import Plan

REPO = Path(__file__).resolve().parents[2]

_COUNT = """
import sys
from granflow.pipeline import scenes
builds = []
build = scenes.load_scenes
scenes.load_scenes = lambda config: builds.append(1) or build(config)
from snakemake.cli import main
try:
    main(sys.argv[1:])
except SystemExit as exit:
    assert not exit.code, exit.code
print("scene builds:", len(builds))
"""


@pytest.mark.workflow
def test_one_parse_of_the_workflow_builds_the_scenes_once(tmp_path):
    """`snakemake -n` of the whole workflow (and of one figure) builds the scenes exactly once."""
    (tmp_path / "config.yaml").write_text((REPO / "config.yaml").read_text())
    for targets in ([], ["results/figures/figMuS1.png"]):
        out = subprocess.run([sys.executable, "-c", _COUNT, "-n", "--quiet", "--snakefile", str(REPO / "Snakefile"),
                              "--directory", str(tmp_path), *targets], capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stderr[-3000:]
        assert "scene builds: 1" in out.stdout, out.stdout[-2000:]


def test_the_plan_derives_the_jobs_from_one_scene_build():
    config = yaml.safe_load((REPO / "config.yaml").read_text())
    plan = Plan(config)
    assert set(plan.scenes) == set(config["scenes"])
    # a dataset holds the union of the phi of the scenes using it (figMu99 and figPeSto share theirs)
    mu99 = plan.gitt_datasets["bagnold/full_eps0.99"]
    assert set(plan.scenes["figMu99"].phi) | set(plan.scenes["figPeSto"].phi) <= set(mu99.phi)
    assert mu99.path in plan.scene_inputs("figPeSto") and mu99.path in plan.liquid_gas_inputs.values()
    assert plan.gas_models == ["dilute_elastic", "sheared_enskog", "maxwell", "bgk"]
    assert "results/kinetic/sheared_enskog.nc" == plan.claims_inputs["sheared_enskog"]
    assert plan.model_eps("sheared_enskog").tolist() == sorted(set(plan.model_eps("sheared_enskog").tolist()))


def _dataset(n_phi, slab_size):
    from granflow.pipeline.gitt_jobs import GittDataset

    return GittDataset(stem="bagnold/full_eps0.85", run="bagnold", effect="full", eps=0.85, pe=(), correlators=False,
                       accuracy={}, switches={}, phi=tuple(0.01 * (i + 1) for i in range(n_phi)), slab_size=slab_size)


@pytest.mark.parametrize("n_phi, slab_size, sizes", [(21, 10, [7, 7, 7]), (25, 10, [9, 8, 8]), (15, 10, [8, 7]),
                                                     (10, 10, [10]), (3, 25, [3]), (11, 5, [4, 4, 3]), (3, 2, [2, 1])])
def test_slabs_are_the_fewest_of_at_most_slab_size_and_balanced(n_phi, slab_size, sizes):
    d = _dataset(n_phi, slab_size)
    slabs = d.slab_phi()
    assert [len(s) for s in slabs] == sizes
    assert [p for s in slabs for p in s] == list(d.phi)  # in order, each phi once


def test_a_dataset_of_one_slab_is_its_own_job_and_several_slabs_are_assembled():
    one, three = _dataset(10, 10), _dataset(21, 10)
    assert not one.assembled and one.slab_paths() == [] and one.job_paths() == [one.path]
    assert one.jobs() == {one.path: one.settings()} and "slab" not in one.settings() and "slabs" not in one.settings()
    assert three.assembled and three.job_paths() == three.slab_paths() and len(three.slab_paths()) == 3
    jobs = three.jobs()
    assert [j["slab"] for j in jobs.values()] == [0, 1, 2]
    assert [p for j in jobs.values() for p in j["phi"]] == list(three.phi)
    assert three.settings()["slabs"] == three.slab_paths() and three.path not in jobs
