"""What parsing the workflow costs: ``snakemake -n`` of the whole workflow against a one-rule Snakefile.

Both run side by side in the same session (alternating, ``--repeats`` times each, in a fresh temporary
directory with the repository's ``config.yaml``), so that the difference is the workflow's own cost (the
rules, the plan of the scenes, the rerun hashes) and not Snakemake's start-up or the machine's load.
Prints the median wall time of each and their difference (target: at most 0.5 s).

Run: ``python benchmarks/dry_run.py [--repeats 7] [--checkout DIR]`` (``--checkout``: another checkout's
workflow and package, e.g. a worktree of an older commit).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: the baseline: Snakemake, the same config file and one rule with one output
ONE_RULE = """configfile: "config.yaml"

rule all:
    output: "done.txt"
    shell: "touch {output}"
"""


def timed(cmd: list[str], cwd: Path, root: Path) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, check=True, capture_output=True, stdin=subprocess.DEVNULL,
                   env={**os.environ, "PYTHONPATH": str(root / "src")})
    return time.perf_counter() - start


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--checkout", type=Path, default=ROOT, help="the checkout to measure (default: this one)")
    args = parser.parse_args(argv)
    root = args.checkout.resolve()
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        shutil.copy(root / "config.yaml", work / "config.yaml")
        (work / "one_rule.smk").write_text(ONE_RULE)
        snakemake = [sys.executable, "-m", "snakemake", "-n", "--quiet"]
        runs = {"workflow": snakemake + ["--snakefile", str(root / "Snakefile")],
                "one rule": snakemake + ["--snakefile", str(work / "one_rule.smk")]}
        for cmd in runs.values():  # warm the file cache and the bytecode
            timed(cmd, work, root)
        times: dict[str, list[float]] = {name: [] for name in runs}
        for _ in range(args.repeats):
            for name, cmd in runs.items():
                times[name].append(timed(cmd, work, root))
    med = {name: statistics.median(t) for name, t in times.items()}
    for name, t in times.items():
        print(f"{name:9s} median {med[name]:.2f} s  (min {min(t):.2f}, max {max(t):.2f}, {len(t)} runs)")
    print(f"the workflow's own cost: {med['workflow'] - med['one rule']:.2f} s "
          f"(ratio {med['workflow'] / med['one rule']:.2f})")


if __name__ == "__main__":
    main()
