"""Rerun hashes derived from the import graph (granflow.pipeline.hashes).

The real dry runs after an edit (a finished run, an edited copy of the package) are in
tests/workflow/test_run_gitt.py; here: the closure, the named exclusions, the dynamic imports, and that
every module a workflow script really loads is in its hash.
"""

import ast
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from granflow.pipeline.hashes import (DYNAMIC_IMPORTS, PACKAGE, CodeHashes, closure, draw_module, import_graph,
                                      model_module, package_modules)

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / "workflow" / "scripts"


@pytest.fixture(scope="module")
def code():
    return CodeHashes(SCRIPTS)


def test_closure_follows_imports_and_parent_packages_and_stops_at_exclusions():
    graph = {"granflow": {"granflow.x"}, "granflow.a": {"granflow.b.c"}, "granflow.b": set(),
             "granflow.b.c": {"granflow.d"}, "granflow.d": set(), "granflow.x": set()}
    assert closure(graph, ["granflow.a"]) == {"granflow", "granflow.a", "granflow.b", "granflow.b.c", "granflow.d"}
    # the package root is hashed, its lazy entry point granflow.x is not followed
    assert "granflow.x" not in closure(graph, ["granflow.a"])
    assert closure(graph, ["granflow.a"], exclude=["granflow.b.c"]) == {"granflow", "granflow.a"}
    with pytest.raises(KeyError, match="granflow.nope"):
        closure(graph, ["granflow.nope"])


def test_gitt_jobs_hash_what_gitt_imports(code):
    """The modules the hand-written lists used to miss (sheared Enskog stress, presets, stencils, resolution)."""
    gitt = code.modules("gitt_slab.py", model_module("gitt"))
    for name in ("kinetic.sheared_enskog", "presets", "mct.stencils", "gitt.resolution", "gitt.stress", "io"):
        assert f"granflow.{name}" in gitt, name
    assert not any(m.startswith(("granflow.plotting", "granflow.dem")) for m in gitt)
    accuracy = code.modules("accuracy_run.py")
    assert {"granflow.gitt.resolution", "granflow.mct.stencils", "granflow.presets"} <= accuracy
    # a figure hashes its drawing module and what it imports, not the other drawing modules
    mct_figure = code.modules("figure.py", draw_module("mct.correlators"))
    assert "granflow.plotting.mct" in mct_figure and "granflow.plotting.dem" not in mct_figure
    regime = code.modules("figure.py", draw_module("regime.map"))
    assert "granflow.analysis.liquid_gas" in regime


def test_gas_model_jobs_hash_their_model_only(code):
    enskog = code.modules("kinetic_model.py", model_module("sheared_enskog"))
    elastic = code.modules("kinetic_model.py", model_module("dilute_elastic"))
    assert "granflow.kinetic.sheared_enskog" in enskog
    assert "granflow.kinetic.dilute_elastic" in elastic
    assert not {"granflow.kinetic.maxwell", "granflow.kinetic.bgk"} & (enskog | elastic)
    assert "granflow.gitt.rheology" not in enskog | elastic


def _dem_run_excluded() -> tuple[str, ...]:
    """``DEM_RUN_EXCLUDED`` as workflow/rules/dem.smk defines it (the rules are not Python: read the assignment)."""
    for line in (REPO / "workflow" / "rules" / "dem.smk").read_text().splitlines():
        if line.startswith("DEM_RUN_EXCLUDED = "):
            return ast.literal_eval(line.split("=", 1)[1].strip())
    raise AssertionError("DEM_RUN_EXCLUDED not found in workflow/rules/dem.smk")


#: what a LAMMPS job runs: the engine, the protocol, the run loop, the contact law, the snapshot energy
#: bookkeeping, the driving and the driven set-up, the steady-state detection that extends a run, the parameter
#: checks, the Bagnold reference it reads.
DEM_SIMULATION = ("dem.run_state", "dem.engine", "dem.protocol", "dem.shear", "dem.contact", "dem.energy", "dem.driving",
                  "dem.driven_run", "dem.stationarity", "dem.validity", "dem.reference", "mct.dynamics", "io")
#: the analysis of the series and of the datasets, redone by the assemblies: an edit must rerun no simulation.
DEM_ANALYSIS = ("dem.flow_curve", "dem.steady_state", "dem.sampling", "dem.tables", "dem.comparison", "dem.agreement",
                "dem.size", "dem.knobs", "gitt.bagnold")


def test_the_dem_run_hashes_the_simulation_and_not_its_analysis(code):
    excluded = _dem_run_excluded()
    run = code.modules("granflow.dem.run_state", exclude=excluded)
    assert not set(excluded) & run
    assert {f"granflow.{m}" for m in DEM_SIMULATION} <= run
    assert not {f"granflow.{m}" for m in DEM_ANALYSIS} & run, sorted({f"granflow.{m}" for m in DEM_ANALYSIS} & run)
    assert set(excluded) <= code.modules("granflow.dem.run_state")


#: the LAMMPS session of a run (its set-up and chunk loop, the engine, the driving fix), which no analysis executes
DEM_LAMMPS = ("dem.shear", "dem.engine", "dem.driving")


def test_the_dem_analysis_hashes_no_lammps_session(code):
    """The assemblies and the flow curves read state files: an edit of the run loop reruns the runs, not them."""
    analysis = code.modules("dem_assemble.py", "dem_compare.py", "dem_size.py", "dem_knobs.py", "dem_reference.py",
                            "dem_flow.py")
    assert {"granflow.dem.protocol", "granflow.dem.energy", "granflow.dem.steady_state"} <= analysis
    assert not {f"granflow.{m}" for m in DEM_LAMMPS} & analysis, sorted({f"granflow.{m}" for m in DEM_LAMMPS} & analysis)


def test_hash_changes_with_the_source_of_a_hashed_module_only(tmp_path):
    copy = tmp_path / "granflow"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    gitt, mct_figure = ("gitt_slab.py", model_module("gitt")), ("figure.py", draw_module("mct.correlators"))
    before = CodeHashes(SCRIPTS, copy)
    hashes = before(*gitt), before(*mct_figure)
    assert "granflow.gitt.stress" not in before.modules(*mct_figure)
    for edited in ("kinetic/sheared_enskog.py", "gitt/stress.py"):
        with open(copy / edited, "a") as f:
            f.write("# edited\n")
        after = CodeHashes(SCRIPTS, copy)
        assert after(*gitt) != hashes[0], edited
        hashes = after(*gitt), hashes[1]
    with open(copy / "gitt" / "stress.py", "a") as f:
        f.write("# edited again\n")
    assert CodeHashes(SCRIPTS, copy)(*mct_figure) == after(*mct_figure)


def test_every_dynamic_import_is_named():
    """Only the modules of DYNAMIC_IMPORTS import by name: any other would load code no hash covers."""
    found = set()
    for name, path in package_modules().items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute) and node.attr in ("import_module", "__import__"):
                found.add(name)
            elif isinstance(node, ast.Name) and node.id == "__import__":
                found.add(name)
    assert found == set(DYNAMIC_IMPORTS)


def test_no_workflow_script_uses_the_lazy_entry_points():
    """``granflow.evaluate(...)`` in a script would load a module through the package root, whose edges the
    hash does not follow."""
    for script in SCRIPTS.glob("*.py"):
        for node in ast.walk(ast.parse(script.read_text())):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
                assert node.value.id != "granflow", f"{script.name}: granflow.{node.attr}"


#: (script, the modules it loads by name) as the rules hash them
SCRIPT_ROOTS = {
    "kinetic_model.py": [model_module(m) for m in ("dilute_elastic", "sheared_enskog", "maxwell", "bgk")],
    "transitions.py": [model_module(m) for m in ("dilute_elastic", "sheared_enskog", "maxwell", "bgk")],
    "gitt_slab.py": [model_module("gitt")],
    "mct_quiescent.py": [model_module("mct")],
    "figure.py": [draw_module(m) for m in ("gas", "gitt", "mct", "analysis", "regime", "accuracy", "dem",
                                           "liquid_gas")],
}


def test_what_a_script_really_imports_is_in_its_hash(code):
    """In a fresh interpreter, import what each workflow script imports (and the modules it loads by name),
    then compare sys.modules with the static closure: a module loaded but not hashed would be a stale result."""
    graph = import_graph()
    scripts = {}
    for script in sorted(SCRIPTS.glob("*.py")):
        tree = ast.parse(script.read_text())
        stmts = [ast.unparse(n) for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))
                 and any(a.name.startswith("granflow") for a in n.names) or isinstance(n, ast.ImportFrom)
                 and (n.module or "").startswith("granflow")]
        extra = SCRIPT_ROOTS.get(script.name, [])
        if script.name.startswith("dem_"):
            pytest.importorskip("lammps")
        scripts[script.name] = (stmts + [f"import {m}" for m in extra], sorted(code.modules(script.name, *extra)))
    prog = (
        "import importlib, json, sys\n"
        f"scripts = {json.dumps({k: v[0] for k, v in scripts.items()})}\n"
        "out = {}\n"
        "for name, stmts in scripts.items():\n"
        "    for key in [k for k in sys.modules if k == 'granflow' or k.startswith('granflow.')]:\n"
        "        del sys.modules[key]\n"
        "    for s in stmts:\n"
        "        exec(s, {})\n"
        "    out[name] = sorted(k for k in sys.modules if k == 'granflow' or k.startswith('granflow.'))\n"
        "print(json.dumps(out))\n"
    )
    res = subprocess.run([sys.executable, "-c", prog], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    loaded = json.loads(res.stdout.splitlines()[-1])
    assert set(loaded) == set(scripts) and len(loaded) >= 14
    for name, modules in loaded.items():
        missing = set(m for m in modules if m in graph) - set(scripts[name][1])
        assert not missing, f"{name} loads {sorted(missing)}, which its hash does not cover"
