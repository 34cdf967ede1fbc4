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
