"""What one parse of the Snakefile can reuse from the previous one: the import graph, the validated config.

:class:`~granflow.pipeline.hashes.CodeHashes` builds the static import graph of the package from the
sources (the ``ast`` of every module: the larger part of what a parse used to cost beyond Snakemake's own
work, docs/pipeline.md §1).  :class:`CachedCodeHashes` computes the same hashes and the same module sets,
with the imports of each file read from a cache keyed by the SHA-256 of its source, so that a parse
re-reads only the files edited since the last one; it also remembers the module set of each root it was
asked for (the rules ask for the same script's modules many times).

The cache is content-addressed, so it is never stale: an entry is used only for a file with exactly the
same bytes, under the same set of package modules (which decides what ``from package import name``
resolves to) and the same :mod:`granflow.pipeline.hashes` source (which decides what counts as an
import).  It lives in the package's ``__pycache__`` (like Python's bytecode), is written atomically and
skipped where that directory is not writable.

:func:`validate_config` validates the config against the schema with ``snakemake.utils.validate`` (which
also fills the schema's defaults, after reading the schema through Snakemake's YAML templating) and keeps
the result in the working directory's ``.snakemake/``; a later parse of the same config against the same schema, with the
same Snakemake and jsonschema, takes the validated config from there.

Only the Snakefile and ``workflow/rules/common.smk`` import this module, no job does: changing it reruns
nothing.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Iterable

from . import hashes
from .hashes import PACKAGE, CodeHashes, file_imports, package_modules

__all__ = ["CachedCodeHashes", "CACHE_NAME", "validate_config", "CONFIG_CACHE"]

#: the import-graph cache, in the package's ``__pycache__``
CACHE_NAME = "granflow-import-graph.json"
#: the validated config of the last parse, relative to the working directory
CONFIG_CACHE = Path(".snakemake") / "granflow" / "validated_config.txt"


def _sha256(path: Path) -> bytes:
    return hashlib.sha256(Path(path).read_bytes()).digest()


def _write_atomic(target: Path, text: str) -> None:
    """Write ``text`` to ``target`` through a temporary file (a concurrent parse reads the old or the new one);
    nothing where the directory cannot be written."""
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}-")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, target)
    except OSError:  # a read-only installation or working directory: parse without the cache
        return


def validate_config(config: dict, schema: str | Path, cache: Path | None = CONFIG_CACHE) -> None:
    """Validate ``config`` in place against ``schema`` with ``snakemake.utils.validate`` (defaults filled).

    If the last call with the same ``cache`` file validated the same config (by value, keys in the same
    order) against the same schema file with the same Snakemake and jsonschema versions, ``config`` is
    replaced by the config validated then, without running the validator.  The cache holds the key and
    the ``repr`` of the validated config, read back with :func:`ast.literal_eval` (only literals: a
    config that does not round-trip that way is validated every time).

    Raises
    ------
    snakemake.exceptions.WorkflowError
        From the validator, if ``config`` does not satisfy the schema (nothing is cached then).
    """
    from importlib.metadata import version

    from snakemake import __version__ as snakemake_version

    schema = Path(schema)
    key = hashlib.sha256("\0".join([repr(config), _sha256(schema).hex(), snakemake_version,
                                     version("jsonschema")]).encode()).hexdigest()
    if cache is not None:
        try:
            stored_key, text = Path(cache).read_text().split("\n", 1)
            if stored_key == key:
                validated = ast.literal_eval(text)
                config.clear()
                config.update(validated)
                return
        except (OSError, ValueError, SyntaxError):
            pass
    from snakemake.utils import validate

    validate(config, str(schema), set_default=True)
    if cache is not None:
        text = repr(config)
        try:
            if ast.literal_eval(text) != config:
                return
        except (ValueError, SyntaxError):
            return
        _write_atomic(Path(cache), f"{key}\n{text}")


class CachedCodeHashes(CodeHashes):
    """:class:`~granflow.pipeline.hashes.CodeHashes` with the import graph cached across parses.

    Parameters
    ----------
    scripts, package
        As :class:`~granflow.pipeline.hashes.CodeHashes`.
    cache : Path or None
        The cache file (default: ``<package>/__pycache__/granflow-import-graph.json``); None: no cache.

    Attributes
    ----------
    parsed : list of str
        The files whose imports were read from their source in this parse (not found in the cache).
    """

    def __init__(self, scripts: Path, package: Path = PACKAGE, cache: Path | None | str = "default"):
        self.scripts, self.package = Path(scripts), Path(package)
        self.cache = self.package / "__pycache__" / CACHE_NAME if cache == "default" else cache
        self.paths = package_modules(self.package)
        self._digests = {name: _sha256(path) for name, path in self.paths.items()}
        known = set(self.paths)
        key = hashlib.sha256("\n".join(sorted(known)).encode() + _sha256(Path(hashes.__file__))).hexdigest()
        entries = self._load(key)
        self.parsed: list[str] = []
        fresh = {}

        def imports(entry: str, path: Path, digest: bytes, name: str | None) -> set[str]:
            hit = entries.get(entry)
            if hit is not None and hit[0] == digest.hex():
                found = set(hit[1])
            else:
                found = file_imports(path, known, name)
                self.parsed.append(entry)
            fresh[entry] = [digest.hex(), sorted(found)]
            return found

        self.graph = {name: imports(name, path, self._digests[name], name) for name, path in self.paths.items()}
        self._script_imports = {}
        for path in sorted(self.scripts.glob("*.py")):
            self._script_imports[path.name] = imports(f"script:{path.name}", path, _sha256(path), None)
        self._modules: dict[tuple, frozenset[str]] = {}
        if fresh != entries:
            self._save(key, fresh)

    def _load(self, key: str) -> dict:
        if self.cache is None:
            return {}
        try:
            data = json.loads(Path(self.cache).read_text())
        except (OSError, ValueError):
            return {}
        return data.get("files", {}) if data.get("key") == key else {}

    def _save(self, key: str, entries: dict) -> None:
        if self.cache is None:
            return
        _write_atomic(Path(self.cache), json.dumps({"key": key, "files": entries}))

    def modules(self, *roots: str, exclude: Iterable[str] = ()) -> frozenset[str]:
        """As :meth:`CodeHashes.modules <granflow.pipeline.hashes.CodeHashes.modules>`, computed once per
        set of roots and exclusions."""
        key = (roots, tuple(sorted(exclude)))
        if key not in self._modules:
            start = set()
            for root in roots:
                if root.endswith(".py"):
                    if root not in self._script_imports:
                        self._script_imports[root] = file_imports(self.scripts / root, set(self.graph))
                    start |= self._script_imports[root]
                else:
                    start.add(root)
            self._modules[key] = frozenset(hashes.closure(self.graph, start, exclude))
        return self._modules[key]
