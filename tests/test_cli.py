"""Command line: eval --json, help, error handling."""

import json
import subprocess
import sys

import numpy as np
import pytest

import granflow
from granflow.cli import main
from granflow.presets import DEFAULT_PRESET


def test_eval_json_matches_evaluate(capsys):
    assert main(["eval", "sheared_enskog", "--phi", "0.2", "--eps", "0.85", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    ds = granflow.evaluate("sheared_enskog", 0.2, 0.85)
    assert record["phi"] == 0.2 and record["eps"] == 0.85
    for name in ds.data_vars:
        value = ds[name].item()
        assert record[name] == (value if isinstance(value, str) else pytest.approx(value, rel=1e-14)), name
    assert record["mu"] == pytest.approx(record["tau"] / record["pressure"], rel=1e-12)


@pytest.mark.parametrize("model", ["dilute_elastic", "sheared_enskog", "maxwell", "bgk"])
def test_eval_every_gas_model_and_option(capsys, model):
    variant = granflow.api.model_variants(model)[-1]
    argv = ["eval", model, "--phi", "0.3", "--d", "0.01", "--convention", "consistent", "--variant", variant, "--json"]
    assert main(argv) == 0
    record = json.loads(capsys.readouterr().out)
    expected = granflow.evaluate(model, 0.3, d=0.01, convention="consistent", variant=variant)
    assert record["mu"] == pytest.approx(float(expected["mu"]), rel=1e-14)
    assert record["d"] == pytest.approx(0.01) and np.isfinite(record["mu"])


def test_bad_input_exits_with_2(capsys):
    assert main(["eval", "maxwell", "--phi", "0.2", "--eps", "1.5", "--json"]) == 2
    assert "restitution" in capsys.readouterr().err


def test_help_lists_subcommands():
    out = subprocess.run([sys.executable, "-m", "granflow", "--help"], capture_output=True, text=True, check=True).stdout
    assert "eval" in out and "glass-transition" in out


def test_module_entry_point_prints_one_json_object():
    out = subprocess.run([sys.executable, "-m", "granflow", "eval", "dilute_elastic", "--phi", "0.2", "--eps", "0.85",
                          "--json"], capture_output=True, text=True, check=True).stdout
    assert out.count("\n") == 1 and json.loads(out)["model"] == "dilute_elastic"


def test_glass_transition_prints_the_solver_result(capsys, monkeypatch):
    """The CLI passes eps and grid through and prints the solver's dict as JSON (solver faked here)."""
    import types

    calls = []

    def glass_transition(eps, grid):
        calls.append((eps, grid))
        return {"eps": eps, "grid": grid, "phi_c": np.float64(0.516), "lambda": 0.735}

    fake = types.ModuleType("granflow.mct.glass")
    fake.glass_transition = glass_transition
    monkeypatch.setitem(sys.modules, "granflow.mct.glass", fake)
    import granflow.mct

    monkeypatch.setattr(granflow.mct, "glass", fake, raising=False)
    assert main(["glass-transition", "--eps", "0.85", "--json"]) == 0
    assert calls == [(0.85, "standard")]
    assert json.loads(capsys.readouterr().out) == {"eps": 0.85, "grid": "standard", "phi_c": 0.516, "lambda": 0.735}


def test_glass_transition_end_to_end():
    """The real solver through ``python -m granflow``: phi_c(eps = 0.85) above the elastic 0.51591213."""
    out = subprocess.run([sys.executable, "-m", "granflow", "glass-transition", "--eps", "0.85", "--json"],
                         capture_output=True, text=True, check=True, timeout=600).stdout
    result = json.loads(out)
    assert result["eps"] == 0.85
    assert 0.51591213 < result["phi_c"] < 0.6


def test_api_and_cli_give_the_same_gitt_bagnold_point_at_the_default_preset(capsys):
    """No preset named anywhere: both run `standard` and give the same number (the pipeline's default too,
    tests/workflow/test_accuracy_rule.py; the pipeline's own output: tests/workflow/test_run_gitt.py)."""
    assert main(["bagnold", "gitt", "--phi", "0.4", "--eps", "0.85", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    ds = granflow.bagnold("gitt", 0.4, 0.85)
    assert record["accuracy_preset"] == ds.attrs["accuracy_preset"] == DEFAULT_PRESET == "standard"
    for name in ("pe_max", "mu", "tau", "pressure"):
        assert record[name] == float(ds[name]), name


def test_eval_gitt_and_mct_from_the_command_line(capsys):
    argv = ["eval", "gitt", "--phi", "0.4", "--eps", "0.85", "--pe", "1e-3", "--preset", "draft",
            "--set", "grid=coarse", "--json"]
    assert main(argv) == 0
    record = json.loads(capsys.readouterr().out)
    ds = granflow.evaluate("gitt", 0.4, 0.85, 1e-3, preset="draft", grid="coarse")
    assert record["mu"] == float(ds.mu) and record["pe"] == 1e-3
    assert record["accuracy_preset"] == "draft+overrides"
    argv = ["eval", "mct", "--phi", "0.5", "--eps", "0.85", "--q", "7", "--set", "grid=coarse",
            "--set", "points_per_block=32", "--json"]   # coarse: q_i = (i + 1/2) 0.8
    assert main(argv) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["q"] == pytest.approx(6.8) and record["status"] in ("converged", "decayed")
    assert record["f_q"] == 0.0 or record["f_q"] < 1e-6          # phi = 0.5 < phi_c: liquid, f_q = 0
    assert "phi_q" in record["omitted"]                          # time-resolved: not a scalar
    assert main(["eval", "gitt", "--phi", "0.4", "--eps", "0.85", "--json"]) == 2   # GITT needs --pe
    assert "Peclet" in capsys.readouterr().err


def test_entry_points_stay_callable_whatever_was_imported_first():
    # the package imports its entry points lazily, whether or not their modules were imported first
    code = ("import granflow.bagnold_state, granflow; "
            "a = granflow.bagnold('sheared_enskog', 0.3, 0.85); b = granflow.bagnold('sheared_enskog', 0.3, 0.85); "
            "print(float(a.pe_max) == float(b.pe_max), callable(granflow.evaluate), callable(granflow.sweep))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["True", "True", "True"]


def _cli(*argv, cwd=None):
    return subprocess.run([sys.executable, "-m", "granflow", *argv], capture_output=True, text=True, cwd=cwd,
                          timeout=300, stdin=subprocess.DEVNULL)


@pytest.mark.parametrize("argv, expected", [
    (["bagnold", "gitt", "--phi", "0", "--eps", "0.85"], "phi = 0.0 outside the domain of model gitt"),
    (["bagnold", "gitt", "--phi", "1.5", "--eps", "0.85", "--json"], "phi = 1.5 outside the domain of model gitt"),
    (["bagnold", "gitt", "--phi", "0.3", "--eps", "0.85", "--variant", "total"], "does not take variant='total'"),
    (["eval", "maxwell", "--phi", "0.2", "--eps", "1.5"], "eps = 1.5"),
    (["figure", "figMuS1", "--config", "/nonexistent.yaml"], "/nonexistent.yaml"),
])
def test_cli_errors_are_one_line_without_traceback(argv, expected):
    result = _cli(*argv)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr and expected in result.stderr
    assert result.stderr.strip().splitlines()[-1].startswith("granflow: error:")


def test_cli_figure_outside_the_repository_finds_the_project(tmp_path):
    import shutil
    from pathlib import Path

    from granflow.pipeline.workflow_config import find_project

    repo = Path(__file__).resolve().parents[1]
    assert find_project(tmp_path) == repo  # nothing above tmp_path: the checkout granflow runs from
    project = tmp_path / "project"  # a copy of the project without results, entered from a subdirectory
    shutil.copytree(repo / "workflow" / "schemas", project / "workflow" / "schemas")
    shutil.copy(repo / "config.yaml", project / "config.yaml")
    (project / "deep" / "down").mkdir(parents=True)
    result = _cli("figure", "figMuS1", cwd=project / "deep" / "down")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert f"using the project in {project}" in result.stderr  # where it looks
    assert "missing results ['results/kinetic/sheared_enskog.nc']" in result.stderr


def test_an_unexpected_error_is_one_line_with_its_type(capsys, monkeypatch):
    import granflow.cli

    def boom(args):
        raise RuntimeError("something broke")

    parser = granflow.cli.build_parser()
    monkeypatch.setattr(granflow.cli, "build_parser", lambda: parser)
    parser._subparsers._group_actions[0].choices["glass-transition"].set_defaults(func=boom)
    assert main(["glass-transition", "--eps", "0.85"]) == 1
    assert capsys.readouterr().err.strip() == "granflow: error: RuntimeError: something broke"


def test_cli_extrapolate_is_an_explicit_opt_in(capsys):
    assert main(["eval", "sheared_enskog", "--phi", "0.7", "--eps", "0.85", "--json"]) == 2
    assert "extrapolate" in capsys.readouterr().err
    assert main(["eval", "sheared_enskog", "--phi", "0.7", "--eps", "0.85", "--extrapolate", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["mu"] == pytest.approx(float(granflow.evaluate("sheared_enskog", 0.7, 0.85, extrapolate=True).mu))
    assert main(["bagnold", "gitt", "--phi", "0.8", "--eps", "0.85", "--extrapolate"]) == 2  # never past close packing
    assert "not even with extrapolate=True" in capsys.readouterr().err


def test_grain_thinning_prints_one_row_per_common_phi(tmp_path, capsys):
    """The shipped DEM flow curves at eps = 0.85 against a GITT master-curve file on phi = 0.2, 0.4, 0.9."""
    import xarray as xr

    x = np.geomspace(1e-3, 1.0, 50)
    gitt = xr.Dataset({"x": (("phi", "ratio"), np.tile(x, (3, 1))), "y": (("phi", "ratio"), np.tile(x ** 0.9, (3, 1)))},
                      coords={"phi": [0.2, 0.4, 0.9], "ratio": x, "eps": 0.85})
    gitt.to_netcdf(tmp_path / "master.nc")
    assert main(["grain-thinning", str(tmp_path / "master.nc")]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| 0.")]
    assert [row.split("|")[1].strip() for row in rows] == ["0.2", "0.4"]
