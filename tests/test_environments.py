"""environment.yml, workflow/envs/*.yaml and the Dockerfile against pyproject.toml and the README.

Nothing here creates an environment or builds the image (no conda and no Docker engine on the test
machines): the files must parse, list exactly the packages and lower bounds of pyproject.toml, and
the container recipe must be the README's set-up command with the reproduction as its default command.
"""

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from packaging.requirements import Requirement

tomllib = pytest.importorskip("tomllib")

REPO = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())
#: PyPI name -> the conda-forge / bioconda package(s) that provide it
CONDA_NAMES = {"netcdf4": ["netcdf4"], "matplotlib": ["matplotlib-base"], "dask": ["dask", "distributed"]}
#: packages only the PyPI wheels provide as granflow uses them (LAMMPS and the MPI it links; docs/dem.md §1)
PIP_ONLY = {"lammps", "mpich"}


def _expected(requirements) -> dict[str, str]:
    """``{conda name: specifier}`` of pyproject requirement strings (``dask[distributed]`` -> dask, distributed)."""
    out = {}
    for text in requirements:
        req = Requirement(text)
        name = req.name.lower()
        for conda_name in ([name] if name in PIP_ONLY else CONDA_NAMES.get(name, [name])):
            out[conda_name] = str(req.specifier)
    return out


def _listed(env_file: Path) -> tuple[dict[str, str], dict[str, str], list[str]]:
    """(conda packages, pip packages, pip editable paths) of a conda environment file."""
    env = yaml.safe_load(env_file.read_text())
    assert set(env) <= {"name", "channels", "dependencies"}, env_file
    assert env["channels"] == ["conda-forge", "bioconda"], env_file
    conda, pip, editable = {}, {}, []
    for entry in env["dependencies"]:
        if isinstance(entry, dict):
            for line in entry["pip"]:
                if line.startswith("-e "):
                    editable.append(line[3:].strip())
                else:
                    req = Requirement(line)
                    pip[req.name.lower()] = str(req.specifier)
            continue
        name, spec = re.fullmatch(r"([A-Za-z0-9_.-]+)\s*(.*)", entry).groups()
        conda[name.lower()] = spec.replace(" ", "")
    return conda, pip, editable


def _check(env_file: Path, extras: list[str], editable: str):
    conda, pip, paths = _listed(env_file)
    project = PYPROJECT["project"]
    expected = _expected(project["dependencies"] + [r for e in extras for r in project["optional-dependencies"][e]])
    assert conda.pop("python") == project["requires-python"]
    assert conda.pop("pip") == ""
    assert {**conda, **pip} == expected, env_file.name
    assert set(pip) == PIP_ONLY & set(expected), "only the PyPI-only packages come from pip"
    assert paths == [editable]
    assert (env_file.parent / editable).resolve() == REPO, "the editable path is the project folder"


def test_environment_yml_is_pyproject_with_every_extra():
    _check(REPO / "environment.yml", list(PYPROJECT["project"]["optional-dependencies"]), ".")


@pytest.mark.parametrize("name, extras", [("granflow", []), ("dem", ["dem"])])
def test_workflow_envs_are_pyproject(name, extras):
    _check(REPO / f"workflow/envs/{name}.yaml", extras, "../..")
    # Snakemake creates the environment from a copy in <workdir>/.snakemake/conda/: ../.. from there is the
    # working directory, which is the project when Snakemake runs in it (docs/pipeline.md §10)
    assert len(Path(".snakemake/conda").parts) == len(Path("workflow/envs").parts)


def test_test_extra_holds_the_dem_and_docs_extras():
    extras = PYPROJECT["project"]["optional-dependencies"]
    assert set(extras["dem"]) | set(extras["docs"]) <= set(extras["test"])


def test_every_rule_names_its_environment():
    """Every ``script:`` and ``shell:`` of workflow/rules/*.smk has a ``conda:`` line; the DEM rules use dem.yaml."""
    for smk in sorted((REPO / "workflow/rules").glob("*.smk")):
        lines = smk.read_text().splitlines()
        env = "dem" if smk.name in ("dem.smk", "dem_flow.smk") else "granflow"
        for i, line in enumerate(lines):
            if line.strip() in ("script:", "shell:"):
                assert lines[i - 1].strip() == f'conda: "../envs/{env}.yaml"', f"{smk.name}:{i + 1}"
    envs = {p.name for p in (REPO / "workflow/envs").glob("*.yaml")}
    assert envs == {"granflow.yaml", "dem.yaml"}


@pytest.mark.workflow
def test_snakemake_lint_finds_an_environment_for_every_rule():
    run = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=REPO, capture_output=True, text=True,
                         timeout=300, stdin=subprocess.DEVNULL)
    text = run.stdout + run.stderr
    # exit 1 when it has lints (today: functions beside rules in liquid_gas.smk and dem.smk), 0 without
    assert run.returncode == 0 or (run.returncode == 1 and "Lints for" in text), text[-3000:]
    assert "Specify a conda environment" not in text


def _readme_setup() -> list[str]:
    """The commands of the README's quick-start block (``pip install ... && snakemake -j2``)."""
    readme = (REPO / "README.md").read_text()
    block = re.search(r"## Quick start.*?```bash\n(.*?)```", readme, re.S).group(1)
    return [c.strip() for c in block.strip().split("&&")]


def test_dockerfile_runs_the_readme_setup_and_the_reproduction():
    install, reproduce = _readme_setup()
    steps = [line.split(None, 1) for line in (REPO / "Dockerfile").read_text().splitlines()
             if line.strip() and not line.startswith("#")]
    keywords = [k for k, _ in steps]
    assert keywords == ["FROM", "RUN", "WORKDIR", "COPY", "RUN", "CMD"]
    runs = [v for k, v in steps if k == "RUN"]
    assert runs[-1] == install, "the last build step is the README's install command"
    assert runs[0].startswith("apt-get update && apt-get install -y --no-install-recommends git")
    (cmd,) = [v for k, v in steps if k == "CMD"]
    assert yaml.safe_load(cmd) == shlex.split(reproduce), "the default command is the README's reproduction"
    assert dict(steps)["FROM"].startswith("python:3.1")
    ignored = (REPO / ".dockerignore").read_text().split()
    assert "results/*" in ignored and "!results/README.md" in ignored
