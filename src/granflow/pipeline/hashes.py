"""Rerun hashes: a job's ``code`` param is the SHA-256 of every package module the job may import.

Snakemake reruns a job when one of its params changes, so the rules carry a hash of the code the job
runs (docs/pipeline.md §5).  The set of modules is *derived*, never listed by hand: it is the closure
of the imports of the job's workflow script over the static import graph of the package
(:func:`import_graph`: every ``import`` statement, function-level imports included, plus the parent
packages whose ``__init__`` a module import executes).  The graph is conservative: a function-level
import counts even if the job never calls that function.

Four places import by name at run time, which no static graph can see (:data:`DYNAMIC_IMPORTS`; a test
checks that no other module calls :func:`importlib.import_module`).  A rule names what they load as
extra roots: the model evaluated through :mod:`granflow.registry` (:func:`model_module`) and the
drawing module a figure rule calls through :mod:`granflow.plotting.figure` (:func:`draw_module`).

A job may also leave out code on purpose, named in the rule with its reason (``exclude=``): an excluded
module is neither hashed nor followed.  The only one today is the DEM split (workflow/rules/dem.smk):
a LAMMPS run does not hash the analysis of its raw series (re-done by the assembly) nor the
Enskog shear-rate estimate (it sets the unit of temperature only).
"""

from __future__ import annotations

import ast
import hashlib
from pathlib import Path
from typing import Iterable, Mapping

__all__ = ["PACKAGE", "DYNAMIC_IMPORTS", "module_name", "package_modules", "file_imports", "import_graph",
           "closure", "CodeHashes", "model_module", "draw_module"]

#: The granflow package directory this module belongs to (a temporary copy hashes itself).
PACKAGE = Path(__file__).resolve().parents[1]

#: Modules that import by name at run time, and how a job's hash covers what they load.
DYNAMIC_IMPORTS = {
    "granflow": "the lazy entry points granflow.evaluate / sweep / bagnold: its edges are not followed, "
                "workflow scripts import granflow.api and granflow.bagnold_state directly",
    "granflow.registry": "the evaluator of a model: the rule names the model (model_module)",
    "granflow.transitions": "the gas models scanned: the rule names them (model_module)",
    "granflow.plotting.figure": "the drawing module of a scene: the rule names it (draw_module)",
}


def module_name(path: Path, package: Path = PACKAGE) -> str:
    """Dotted name of a source file of ``package`` (``granflow/gitt/__init__.py`` -> ``granflow.gitt``)."""
    parts = Path(path).relative_to(package.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def package_modules(package: Path = PACKAGE) -> dict[str, Path]:
    """Every module of the package by dotted name."""
    return {module_name(p, package): p for p in sorted(package.rglob("*.py"))}


def file_imports(path: Path, known: set[str], name: str | None = None) -> set[str]:
    """The ``known`` modules a file imports anywhere (module level *and* inside functions).

    ``name`` is the file's dotted module name (needed to resolve relative imports; ``None`` for a file
    outside the package, such as a workflow script).  ``from package import submodule`` counts as an import
    of the submodule.
    """
    is_package = Path(path).name == "__init__.py"
    out = set()
    for node in ast.walk(ast.parse(Path(path).read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if name is None:
                    raise ValueError(f"{path}: relative import outside the package")
                base = name.split(".") if is_package else name.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            targets = [f"{module}.{a.name}" if f"{module}.{a.name}" in known else module for a in node.names]
        else:
            continue
        out.update(t for t in targets if t in known and t != name)
    return out


def import_graph(package: Path = PACKAGE) -> dict[str, set[str]]:
    """module -> the package modules it imports (static, function-level imports included)."""
    modules = package_modules(package)
    known = set(modules)
    return {name: file_imports(path, known, name) for name, path in modules.items()}


def _parents(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


def closure(graph: Mapping[str, set[str]], roots: Iterable[str], exclude: Iterable[str] = ()) -> set[str]:
    """Every module importing ``roots`` may load: the roots, what they import, transitively, and the parent
    packages of each (importing ``a.b.c`` runs ``a/__init__`` and ``a/b/__init__``).

    Modules in ``exclude`` are neither included nor followed; the edges of the modules in
    :data:`DYNAMIC_IMPORTS` that resolve by name (the package root) are not followed either.
    """
    exclude = set(exclude)
    unknown = (set(roots) | exclude) - set(graph)
    if unknown:
        raise KeyError(f"not modules of the package: {sorted(unknown)}")
    seen, todo = set(), [r for r in roots if r not in exclude]
    while todo:
        name = todo.pop()
        if name in seen or name in exclude:
            continue
        seen.add(name)
        todo += _parents(name)
        if name != "granflow":  # the root's lazy entry points (DYNAMIC_IMPORTS)
            todo += graph[name]
    return seen


def model_module(model: str) -> str:
    """The module of a model's evaluator (:data:`granflow.registry.MODELS`)."""
    from ..registry import MODELS

    return MODELS[model].split(":")[0]


def draw_module(draw: str) -> str:
    """The plotting module of a ``draw: <module>.<name>`` entry."""
    return f"granflow.plotting.{draw.split('.')[0]}"


class CodeHashes:
    """The rerun hashes of one workflow parse: the import graph is built once.

    Parameters
    ----------
    scripts : Path
        The directory of the workflow scripts (``workflow/scripts``).
    package : Path
        The granflow package directory whose sources are hashed.
    """

    def __init__(self, scripts: Path, package: Path = PACKAGE):
        self.scripts, self.package = Path(scripts), Path(package)
        self.paths = package_modules(self.package)
        self.graph = import_graph(self.package)
        self._digests: dict[str, bytes] = {}

    def modules(self, *roots: str, exclude: Iterable[str] = ()) -> frozenset[str]:
        """The modules a job may import.  A root is a workflow script (``"gitt_slab.py"``: the modules it
        imports) or a dotted module name (a module the job loads by name)."""
        start = set()
        for root in roots:
            if root.endswith(".py"):
                start |= file_imports(self.scripts / root, set(self.graph))
            else:
                start.add(root)
        return frozenset(closure(self.graph, start, exclude))

    def digest(self, modules: Iterable[str]) -> str:
        """SHA-256 (16 hex digits) of the sources of ``modules``, in name order."""
        h = hashlib.sha256()
        for name in sorted(modules):
            if name not in self._digests:
                self._digests[name] = hashlib.sha256(self.paths[name].read_bytes()).digest()
            h.update(name.encode() + b"\0" + self._digests[name])
        return h.hexdigest()[:16]

    def __call__(self, *roots: str, exclude: Iterable[str] = ()) -> str:
        """The ``code`` param of a job: :meth:`digest` of :meth:`modules`."""
        return self.digest(self.modules(*roots, exclude=exclude))
