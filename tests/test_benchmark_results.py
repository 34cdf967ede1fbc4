"""Benchmark numbers quoted in the docs are generated from the benchmarks' saved result files
(benchmarks/results/), never typed: each block is what its ``--write`` command writes today."""

import importlib.util
import json
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _script(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_dry_run_table_is_made_from_the_run():
    dry_run = _script("dry_run")
    run = {"measured": "2026-12-22T08:40:00+00:00", "commit": "abc" * 8, "repeats": 3, "nice": "niceness 10",
           "load_before": [0.5, 1, 1], "load_after": [0.7, 1, 1],
           "times": {"the whole workflow": [[2.5, 2.4], [2.6, 2.5], [2.7, 2.6]],
                     "a one-rule Snakefile, same config": [[1.5, 1.5], [1.6, 1.6], [1.9, 1.7]]}}
    table = dry_run.markdown(run)
    assert "| the whole workflow | 2.60 s | 2.50 s | 2.70 s | 2.50 s | 2.40 s | 2.60 s |" in table
    assert "1.00 s wall, 0.90 s CPU" in table and "load average 0.50 before, 0.70 after" in table


def test_the_dry_run_block_is_current():
    """Run `python benchmarks/dry_run.py --write` after saving a run (`--save` does both)."""
    dry_run = _script("dry_run")
    block = dry_run.markdown(json.loads(dry_run.RESULT.read_text()))
    begin, end = dry_run.MARKERS
    assert f"{begin}\n\n{block}\n\n{end}" in (REPO / "benchmarks" / "README.md").read_text()

