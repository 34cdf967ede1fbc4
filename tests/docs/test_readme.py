"""The README's code blocks, run: its Python block and every command of its bash blocks, in a temporary
project directory (links to the checkout's Snakefile and workflow/, a copy of config.yaml) where the
README's own "Rerun one figure" command (``snakemake -j2 results/figures/figMuS1.png``) has made the
results the others read. A command is either run here or listed in NOT_RUN with the reason."""

import json
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text()
pytestmark = pytest.mark.workflow

#: README commands this test does not run, and why
NOT_RUN = {
    'pip install -e ".[docs]"': "the set-up of the documentation tools (in the test extra)",
    "python -m sphinx -W --keep-going -b html docs docs/_build/html": "the site build: tests/docs/test_site.py runs it",
    'pip install -e ".[test]"': "the set-up (tests/test_environments.py: the Dockerfile runs it)",
    "snakemake -j2": "the full reproduction, about 3 minutes on 2 cores",
    "pytest": "this suite",
    "snakemake --report results/report.html": "reads the results of the full reproduction",
    "xdg-open results/report.html": "opens a browser",
}
#: the command that makes the results the others read (README "Rerun one figure")
FIRST = "snakemake -j2 results/figures/figMuS1.png"


def readme_blocks(language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", README, re.S | re.M)


def readme_commands() -> list[str]:
    """Every command of the bash blocks: one a line, comments cut, ``a && b`` split."""
    commands = []
    for block in readme_blocks("bash"):
        for line in block.splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            commands += [part.strip() for part in line.split("&&") if part.strip()]
    return list(dict.fromkeys(commands))


def _run(command: list[str], cwd: Path, timeout: int = 600) -> subprocess.CompletedProcess:
    env = {**os.environ, "MPLBACKEND": "Agg",
           "PYTHONPATH": os.pathsep.join(filter(None, [str(REPO / "src"), os.environ.get("PYTHONPATH")]))}
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


def _argv(command: str) -> list[str]:
    """The README command as an argv: ``python`` is this interpreter, ``snakemake`` its module."""
    argv = shlex.split(command)
    if argv[0] == "python":
        return [sys.executable, *argv[1:]]
    if argv[0] == "snakemake":
        return [sys.executable, "-m", "snakemake", *argv[1:]]
    raise ValueError(f"no rule to run {command!r}")


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    work = tmp_path_factory.mktemp("readme")
    shutil.copy(REPO / "config.yaml", work)
    for name in ("Snakefile", "workflow"):
        (work / name).symlink_to(REPO / name)
    run = _run(_argv(FIRST), work)
    assert run.returncode == 0, run.stderr[-4000:]
    return work


def test_every_command_is_run_or_excused():
    commands = readme_commands()
    assert FIRST in commands
    assert set(NOT_RUN) <= set(commands), "an excused command left the README: drop it from NOT_RUN"
    assert all(c.startswith(("python ", "snakemake ")) for c in commands if c not in NOT_RUN)


def test_rerun_one_figure_writes_png_and_pdf(project):
    for ext in ("png", "pdf"):
        assert (project / f"results/figures/figMuS1.{ext}").stat().st_size > 5000


@pytest.mark.parametrize("command", [c for c in readme_commands() if c not in NOT_RUN and c != FIRST])
def test_readme_command(project, command):
    run = _run(_argv(command), project)
    assert run.returncode == 0, f"{command}\n{run.stderr[-4000:]}"
    if "--json" in command:
        assert isinstance(json.loads(run.stdout), dict), run.stdout[-2000:]
    if command.endswith("--version"):
        assert re.search(r"\d+\.\d+", run.stdout)


def test_readme_python_blocks(project):
    blocks = readme_blocks("python")
    assert blocks, "the README has Python examples"
    for block in blocks:
        run = _run([sys.executable, "-c", block], project)
        assert run.returncode == 0, f"{block}\n{run.stderr[-4000:]}"
    assert "git_commit" in blocks[0] and run.stdout.strip(), "the provenance example prints something"
