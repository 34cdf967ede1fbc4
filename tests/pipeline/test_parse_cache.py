"""What a parse reuses from the previous one (granflow.pipeline.parse_cache): the same hashes and the same
validated config as computed afresh, and nothing reused once a source, the schema or the config changes."""

import copy
import shutil
from pathlib import Path

import pytest
import yaml

from granflow.pipeline.hashes import PACKAGE, CodeHashes, file_imports, model_module
from granflow.pipeline.parse_cache import CachedCodeHashes, validate_config

REPO = Path(__file__).resolve().parents[2]
SCRIPTS = REPO / "workflow" / "scripts"
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    copy_ = tmp_path_factory.mktemp("src") / "granflow"
    shutil.copytree(PACKAGE, copy_, ignore=shutil.ignore_patterns("__pycache__"))
    return copy_


def test_the_cached_graph_gives_the_hashes_of_the_sources(package, tmp_path):
    cache = tmp_path / "graph.json"
    fresh = CodeHashes(SCRIPTS, package)
    first = CachedCodeHashes(SCRIPTS, package, cache)
    second = CachedCodeHashes(SCRIPTS, package, cache)
    assert first.parsed and not second.parsed  # the second parse reads every file's imports from the cache
    assert first.graph == second.graph == fresh.graph
    roots = [("gitt_slab.py", model_module("gitt")), ("figure.py",), ("granflow.dem.run_state",)]
    for root in roots:
        assert second.modules(*root) == fresh.modules(*root)
        assert second(*root) == fresh(*root)
    excluded = ("granflow.dem.steady_state",)
    assert second.modules("granflow.dem.run_state", exclude=excluded) == fresh.modules("granflow.dem.run_state", exclude=excluded)

    stress = package / "gitt" / "stress.py"
    with open(stress, "a") as f:  # an edit: that file alone is read again
        f.write("\nimport granflow.io\n")
    edited = CachedCodeHashes(SCRIPTS, package, cache)
    assert edited.parsed == ["granflow.gitt.stress"]
    assert edited.graph == {**fresh.graph, "granflow.gitt.stress": file_imports(stress, set(fresh.graph), "granflow.gitt.stress")}
    assert "granflow.io" in edited.graph["granflow.gitt.stress"] and edited(*roots[0]) != second(*roots[0])


def test_a_new_module_or_an_unreadable_cache_reads_every_file(package, tmp_path):
    cache = tmp_path / "graph.json"
    cache.write_text("{not json")
    (package / "new_module.py").write_text("from . import io\n")  # `from . import x` resolves by the module set
    try:
        again = CachedCodeHashes(SCRIPTS, package, cache)
        assert len(again.parsed) > 100 and again.graph["granflow.new_module"] == {"granflow.io"}
    finally:
        (package / "new_module.py").unlink()


def _config():
    return yaml.safe_load((REPO / "config.yaml").read_text())


def test_a_validated_config_is_reused_only_for_the_same_config_and_schema(tmp_path, monkeypatch):
    import snakemake.utils

    cache = tmp_path / "validated.txt"
    expected = _config()
    snakemake.utils.validate(expected, str(SCHEMA), set_default=True)
    first = _config()
    validate_config(first, SCHEMA, cache)
    assert first == expected and list(first) == list(expected)

    def refuse(*args, **kwargs):
        raise AssertionError("validated again")

    monkeypatch.setattr(snakemake.utils, "validate", refuse)
    second = _config()
    validate_config(second, SCHEMA, cache)  # from the cache
    assert second == expected and repr(second) == repr(expected)
    changed = _config()
    changed["gitt"]["slab_size"] = 3
    with pytest.raises(AssertionError, match="validated again"):
        validate_config(copy.deepcopy(changed), SCHEMA, cache)
    schema = tmp_path / "schema.yaml"
    schema.write_text(SCHEMA.read_text() + "\n# edited\n")
    with pytest.raises(AssertionError, match="validated again"):
        validate_config(_config(), schema, cache)


def test_an_invalid_config_is_refused_and_not_cached(tmp_path):
    from snakemake.exceptions import WorkflowError

    cache = tmp_path / "validated.txt"
    bad = _config()
    bad["gitt"]["slab_size"] = "five"
    with pytest.raises(WorkflowError):
        validate_config(bad, SCHEMA, cache)
    assert not cache.exists()
