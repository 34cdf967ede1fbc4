"""The figure mechanism: draw names, no backend selection at import, one code path for the CLI."""

import inspect
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from granflow.plotting.figure import DATASET_DRAW_MODULES, DRAW_MODULES, resolve_draw

REPO = Path(__file__).resolve().parents[2]
SCHEMA = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
DRAW_NAMES = SCHEMA["properties"]["scenes"]["additionalProperties"]["properties"]["draw"]["enum"]


def test_every_schema_draw_name_is_a_drawing_function():
    for name in DRAW_NAMES:
        func = resolve_draw(name)
        assert callable(func) and list(inspect.signature(func).parameters) == ["data"], name


def test_every_scene_drawing_function_is_listed_in_the_schema():
    import importlib

    listed = set(DRAW_NAMES)
    for module in DRAW_MODULES:
        if module in DATASET_DRAW_MODULES:  # not scenes: drawn from named datasets by their own rules
            continue
        mod = importlib.import_module(f"granflow.plotting.{module}")
        for attr in dir(mod):
            if attr.startswith("draw_") and getattr(mod, attr).__module__ == mod.__name__:
                assert f"{module}.{attr.removeprefix('draw_')}" in listed, f"{module}.{attr}"


def test_unknown_draw_names_are_refused():
    with pytest.raises(ValueError, match="module one of"):
        resolve_draw("nowhere.curves")
    with pytest.raises(ValueError, match="has no function draw_nothing"):
        resolve_draw("gas.nothing")


def test_importing_the_plotting_package_selects_no_backend():
    code = ("import sys, matplotlib; before = matplotlib.rcParams._get_backend_or_none(); "
            "import granflow.plotting.figure as f; [f.resolve_draw(n) for n in sys.argv[1:]]; "
            "import granflow.plotting.accuracy; "
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'; "
            "assert matplotlib.rcParams._get_backend_or_none() == before, 'backend changed'")
    result = subprocess.run([sys.executable, "-c", code, *DRAW_NAMES], capture_output=True, text=True,
                            env={"PATH": "", "MPLBACKEND": "svg", "PYTHONPATH": ":".join(sys.path)}, timeout=120)
    assert result.returncode == 0, result.stderr


def test_cli_figure_validates_the_config(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenes:\n  figMuS1:\n    eps: [0.85]\n    draw: gas.no_such_drawing\n")
    result = subprocess.run([sys.executable, "-m", "granflow", "figure", "figMuS1", "--config", str(REPO / "config.yaml"),
                             "--config", str(bad), "--workflow-dir", str(REPO / "workflow")],
                            cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and "no_such_drawing" in result.stderr and "invalid config" in result.stderr


def test_cli_figure_names_missing_results(tmp_path):
    result = subprocess.run([sys.executable, "-m", "granflow", "figure", "figMuS1", "--config", str(REPO / "config.yaml"),
                             "--workflow-dir", str(REPO / "workflow")], cwd=tmp_path, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 2 and "results/kinetic/sheared_enskog.nc" in result.stderr


def test_load_config_fills_the_schema_defaults():
    from granflow.pipeline.workflow_config import load_config

    config = load_config([REPO / "config.yaml"], REPO / "workflow")
    assert config["scenes"]["figMuS1"]["transitions"] is False  # default from the schema
    assert config["scenes"]["figMuS2"]["draw"] == "gas.curves"


def test_save_figure_solves_the_layout_once_and_keeps_it_for_every_format(tmp_path, monkeypatch):
    """The second format reuses the first save's axes positions; the figure keeps its layout engine."""
    from granflow.plotting.base import new_figure, save_figure

    fig = new_figure()
    ax = fig.add_subplot()
    ax.set_xlabel("a long label that the constrained layout must make room for")
    engine = fig.get_layout_engine()
    solved = []
    monkeypatch.setattr(type(engine), "execute", lambda self, f: solved.append(f) or None)
    paths = [tmp_path / "f.png", tmp_path / "f.pdf", tmp_path / "f.svg"]
    save_figure(fig, paths)
    assert all(p.stat().st_size > 0 for p in paths)
    assert solved == [fig]
    assert fig.get_layout_engine() is engine
