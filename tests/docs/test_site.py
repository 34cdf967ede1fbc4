"""The documentation site builds with warnings as errors, tutorials executed (docs/pipeline.md §9).

One build into a temporary directory (about 1.5-4 minutes on 2 cores: the tutorials run Snakemake
and GITT), then checks that the pages a reader needs are there and hold what was executed."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
pytestmark = [pytest.mark.workflow, pytest.mark.docs]
pytest.importorskip("myst_nb", reason="the docs extra (pip install -e '.[docs]')")
#: the build command of README.md and docs/pipeline.md §9
BUILD = "python -m sphinx -W --keep-going -b html docs docs/_build/html"


def test_build_command_is_documented():
    assert BUILD in (REPO / "README.md").read_text()
    assert BUILD in (REPO / "docs/pipeline.md").read_text()


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    argv = BUILD.split()
    assert argv[:3] == ["python", "-m", "sphinx"] and argv[-1] == "docs/_build/html"
    # the documented command, built into the temporary directory
    run = subprocess.run([sys.executable, *argv[1:-1], str(out / "html"), "-d", str(out / "doctrees")],
                         cwd=REPO, capture_output=True, text=True, timeout=1200, stdin=subprocess.DEVNULL)
    assert run.returncode == 0, (run.stdout[-3000:], run.stderr[-6000:])
    return out / "html"


def test_every_document_is_a_page(site):
    for doc in sorted((REPO / "docs").glob("*.md")):
        assert (site / f"{doc.stem}.html").is_file(), doc.name
    for tutorial in sorted((REPO / "docs/tutorials").glob("*.md")):
        assert (site / f"tutorials/{tutorial.stem}.html").is_file(), tutorial.name


def test_api_reference_has_the_entry_points_and_models(site):
    api = (site / "api.html").read_text()
    for name in ("granflow.evaluate", "granflow.sweep", "granflow.bagnold"):
        assert f'id="{name}"' in api or f"{name}(" in re.sub(r"<[^>]+>", "", api), name
    modules = {".".join(("granflow", *p.relative_to(REPO / "src/granflow").with_suffix("").parts)).removesuffix(".__init__")
               for p in (REPO / "src/granflow").rglob("*.py") if p.name != "__main__.py"}
    missing = sorted(m for m in modules - {"granflow"} if not (site / f"generated/{m}.html").is_file())
    assert not missing, f"modules without a page in the API reference (docs/api.md): {missing}"


def test_tutorials_hold_their_outputs(site):
    for tutorial in ("results", "new_study", "new_scene"):
        html = (site / f"tutorials/{tutorial}.html").read_text()
        assert "cell_output" in html and "<img" in html, f"{tutorial}: no executed output or figure"
    assert "mu_eps08" in (site / "tutorials/new_scene.html").read_text()


def test_results_page_has_the_claims_summary(site):
    text = re.sub(r"<[^>]+>", "", (site / "results.html").read_text())
    assert re.search(r"Of \d+ checkable statements of the paper", text)
    assert "statement of the paper" in text
