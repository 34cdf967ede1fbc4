"""Helpers for the workflow tests: run Snakemake on the repository's Snakefile in a temporary directory."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def run_snakemake(workdir: Path, *args: str, configfiles=(), timeout: int = 600,
                  env: dict | None = None) -> subprocess.CompletedProcess:
    """``python -m snakemake`` on the repo Snakefile with ``workdir`` as working directory.

    ``config.yaml`` is copied into ``workdir`` (the ``configfile:`` directive resolves
    relative to it); extra ``configfiles`` are merged over it with absolute paths; ``env`` replaces the
    environment (e.g. a ``PYTHONPATH`` to an edited copy of the package).
    """
    workdir.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "config.yaml", workdir / "config.yaml")
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(REPO / "Snakefile"), "--directory", str(workdir)]
    if configfiles:
        cmd += ["--configfile", str(workdir / "config.yaml"), *(str(Path(c).resolve()) for c in configfiles)]
    cmd += list(args)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL, env=env)


def job_counts(stdout: str) -> dict[str, int]:
    """The ``Job stats`` table of a Snakemake (dry) run as ``{rule: count}``, without ``total``."""
    lines = stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("Job stats"))
    counts = {}
    for line in lines[start + 3:]:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            break
        counts[parts[0]] = int(parts[1])
    counts.pop("total", None)
    return counts


@pytest.fixture
def test_config() -> Path:
    return Path(__file__).with_name("config.test.yaml")


#: Global attributes every result file carries (granflow.io.provenance_attrs).
PROVENANCE = ("Conventions", "title", "source", "history", "references", "config_sha256", "config_yaml",
              "git_commit", "software_versions", "creation_time")


def gas_targets(config: dict) -> list[str]:
    """The gas-model datasets, the transitions and the figures of the gas-model scenes."""
    from granflow.pipeline.paths import figure_path, model_path, transitions_path
    from granflow.pipeline.scenes import load_scenes
    from granflow.registry import GAS_MODELS

    targets = [model_path(m) for m in GAS_MODELS] + [transitions_path()]
    for name, scene in load_scenes(config).items():
        if scene.category == "Gas models":
            targets += [figure_path(name, "png"), figure_path(name, "pdf")]
    return targets
