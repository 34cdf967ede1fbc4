"""The import graph (static, function-level imports included): the layers in order, no cycle, and a fresh
import of every module."""

import subprocess
import sys

from granflow.pipeline.hashes import import_graph, package_modules


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on_stack, result, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                result.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return result


def test_cycle_detector_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_the_import_graph_has_no_cycle_even_through_function_level_imports():
    graph = import_graph()
    # module-level and function-level imports are both edges
    assert "granflow.presets" in graph["granflow.gitt.rheology"] and "granflow.domain" in graph["granflow.api"]
    assert "granflow.registry" in graph["granflow.domain"]
    assert _cycles(graph) == []


def test_the_table_of_settings_and_the_grids_are_leaves():
    """granflow.presets imports no model code (only the grids, which import nothing of granflow): everything
    may import them at module level."""
    graph = import_graph()
    assert graph["granflow.presets"] == {"granflow.grids"}
    assert graph["granflow.grids"] == set()


#: The layers of the package, lowest first: a module imports only modules of its own layer or below.
#: Leaves (numerics and tables shared by everyone), the solver packages in dependency order, the
#: entry points, the analyses, the studies, the workflow side, the figures, the command line.
LAYERS = (
    ("granflow", "granflow.errors", "granflow.variables", "granflow.hard_spheres", "granflow.inelasticity",
     "granflow.io", "granflow.package_data", "granflow.xarray_dask", "granflow.progress", "granflow.parallel", "granflow.registry",
     "granflow.grids", "granflow.presets", "granflow.extrema", "granflow.knob_checks", "granflow.doc_blocks"),
    ("granflow.kinetic",),
    ("granflow.mct",),
    ("granflow.gitt",),
    ("granflow.dem",),
    ("granflow.domain", "granflow.api", "granflow.bagnold_state", "granflow.transitions"),
    ("granflow.analysis",),
    ("granflow.studies", "granflow.accuracy", "granflow.claims", "granflow.claims_summary", "granflow.claims_grains"),
    ("granflow.pipeline",),
    ("granflow.plotting",),
    ("granflow.cli", "granflow.__main__"),
)


def _layer(module: str) -> int:
    """Index in LAYERS of the longest prefix naming the module or a package holding it."""
    best = None
    for i, layer in enumerate(LAYERS):
        for prefix in layer:
            if module == prefix or module.startswith(prefix + ".") and prefix != "granflow":
                if best is None or len(prefix) > best[1]:
                    best = (i, len(prefix))
    if best is None:
        raise KeyError(f"{module} has no layer: add it to LAYERS")
    return best[0]


def test_layer_checker_finds_an_upward_edge():
    assert _layer("granflow.gitt.stress") == 3 and _layer("granflow") == 0
    graph = {"granflow.gitt.stress": {"granflow.analysis.timescale"}, "granflow.analysis.timescale": set()}
    assert [(a, b) for a, deps in graph.items() for b in deps if _layer(b) > _layer(a)] == [
        ("granflow.gitt.stress", "granflow.analysis.timescale")]


def test_every_import_goes_down_the_layers():
    """No package-level back-edge: the solvers (kinetic, mct, gitt, dem) import no entry point, domain check,
    analysis, study, workflow or plotting module; presets and grids are leaves."""
    graph = import_graph()
    upward = sorted((a, b) for a, deps in graph.items() for b in deps if _layer(b) > _layer(a))
    assert upward == []


def test_every_module_imports_first_in_a_fresh_interpreter():
    """Each module imported first (granflow.* purged from sys.modules before each): a cycle would raise."""
    names = [n for n in package_modules() if not n.endswith("__main__")]
    code = (
        "import importlib, sys\n"
        f"names = {names!r}\n"
        "for name in names:\n"
        "    for key in [k for k in sys.modules if k == 'granflow' or k.startswith('granflow.')]:\n"
        "        del sys.modules[key]\n"
        "    importlib.import_module(name)\n"
        "print(len(names))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert int(out.stdout.strip()) == len(names) > 30


#: Modules longer than LONG_MODULE lines whose docstring does not say why yet, each with the reason it is
#: left as it is.  Kept exact: the test fails once an entry is no longer needed.
LONG_UNEXPLAINED: dict[str, str] = {}
LONG_MODULE = 400


def test_a_long_module_says_why_in_its_docstring():
    """No module over LONG_MODULE lines unless its docstring says why ("... lines on purpose: ...")."""
    import ast

    unexplained = set()
    for name, path in package_modules().items():
        text = path.read_text()
        if text.count("\n") > LONG_MODULE and "on purpose" not in (ast.get_docstring(ast.parse(text)) or ""):
            unexplained.add(name)
    assert unexplained == set(LONG_UNEXPLAINED)
