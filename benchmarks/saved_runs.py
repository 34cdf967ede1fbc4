"""The saved runs of the benchmarks whose numbers the docs quote (``benchmarks/results/*.json``).

A benchmark with ``--save`` keeps its run in one small JSON file and rewrites the block of the doc that
quotes it (between markers, :mod:`granflow.doc_blocks`); ``--write`` rewrites the block from the saved
run alone.  ``tests/test_benchmark_results.py`` checks that every block is what its run gives.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def commit(root: Path = ROOT) -> str:
    """The checkout's commit, with ``-dirty`` if its tracked files differ from it."""
    head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(root), "diff", "--quiet", "HEAD"]).returncode != 0
    return (head or "unknown") + ("-dirty" if dirty else "")


def described(value: str) -> str:
    """A commit as a block names it: 12 digits, and whether the run had uncommitted changes."""
    return value[:12] + (" with uncommitted changes" if value.endswith("-dirty") else "")


def load(result: Path) -> dict | None:
    """The saved run, None if none was saved yet."""
    return json.loads(result.read_text()) if result.exists() else None


def write(result: Path, doc: Path, markers: tuple[str, str], markdown: Callable[[dict | None], str],
          run: dict | None = None, save: bool = False) -> str:
    """Rewrite the block of ``doc`` from ``run`` (default: the saved ``result``, None if there is none);
    ``save`` first saves ``run``."""
    sys.path.insert(0, str(ROOT / "src"))
    from granflow.doc_blocks import write_block

    if save:
        result.parent.mkdir(exist_ok=True)
        result.write_text(json.dumps(run, indent=1) + "\n")
    block = markdown(load(result) if run is None else run)
    write_block(doc, markers, block)
    return block
