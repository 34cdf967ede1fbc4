"""GITT workloads of the reproduction timed on this checkout against an earlier git revision, in one run.

Run:  python benchmarks/gitt_revisions.py --baseline REV [--repeats 5] [--workloads bagnold two_time ...]

Not a test: prints medians and ratios.  ``git archive REV src`` is unpacked into a temporary folder; every
repeat runs each workload once with the baseline's package and once with this checkout's (alternating,
each in a fresh interpreter with ``PYTHONPATH`` set to that ``src``), after one untimed run of each that
fills numba's cache.  Only the workload is timed (CPU seconds of the process, measured inside it), not the
interpreter start-up.  For each workload: the median CPU seconds of both, their ratio, and the largest
relative difference of its results (Pe_max and mu of every point) between the two revisions.

Workloads (the `standard` preset, the granflow.gitt default):
* ``bagnold``: a Bagnold chain along phi = 0.2 ... 0.55 at eps = 0.85 (8 points, gas to liquid);
* ``two_time``: the ``two_time`` reconstruction at phi = 0.3, 0.5 (eps = 0.85);
* ``exact_angles``: the ``exact_angles`` reconstruction at phi = 0.3, 0.5 (eps = 0.85);
* ``flow``: a flow curve at phi = 0.3, eps = 0.85, x = 1e-4, 1e-2, 0.3, 1.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

#: each workload: code that sets ``values`` (a flat list of floats) from granflow, timed as a whole
WORKLOADS = {
    "bagnold": (
        "from granflow.gitt.bagnold import bagnold_chain\n"
        "res = bagnold_chain([0.2, 0.3, 0.38, 0.42, 0.46, 0.5, 0.52, 0.55], 0.85)\n"
        "values = [r['pe_max'] for r in res] + [r['mu'] for r in res]\n"),
    "two_time": (
        "from granflow.studies.reconstructions import study\n"
        "ds = study(['two_time'], [0.3, 0.5], [0.85])\n"
        "values = [float(v) for v in ds['pe_max'].values.ravel()] + [float(v) for v in ds['mu'].values.ravel()]\n"),
    "exact_angles": (
        "from granflow.studies.reconstructions import study\n"
        "ds = study(['exact_angles'], [0.3, 0.5], [0.85])\n"
        "values = [float(v) for v in ds['pe_max'].values.ravel()] + [float(v) for v in ds['mu'].values.ravel()]\n"),
    "flow": (
        "from granflow.gitt.flowcurve import flow_curve\n"
        "r = flow_curve(0.3, 0.85, [1e-4, 1e-2, 0.3, 1.0])\n"
        "values = [float(r['pe_max'])] + [float(v) for v in r['mu']]\n"),
}

_RUNNER = """
import json, time
t0 = time.process_time()
{code}
print(json.dumps({{"cpu": time.process_time() - t0, "values": [float(v) for v in values]}}))
"""


def export(rev: str) -> Path:
    """``src/`` of git revision ``rev`` in a temporary folder (kept for numba's cache between runs)."""
    sha = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short=12", rev], check=True, capture_output=True,
                         text=True).stdout.strip()
    folder = Path(tempfile.gettempdir()) / f"granflow-src-{sha}"
    if not (folder / "src" / "granflow").is_dir():
        archive = subprocess.run(["git", "-C", str(REPO), "archive", sha, "src"], check=True, capture_output=True).stdout
        with tarfile.open(fileobj=BytesIO(archive)) as tar:
            tar.extractall(folder, filter="data")
    return folder / "src"


def run(src: Path, workload: str) -> dict:
    """One workload in a fresh interpreter importing granflow from ``src``: its CPU seconds and results."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    out = subprocess.run([sys.executable, "-c", _RUNNER.format(code=WORKLOADS[workload])], env=env, check=True,
                         capture_output=True, text=True, cwd=tempfile.gettempdir()).stdout
    return json.loads(out.strip().splitlines()[-1])


def largest_difference(a: list[float], b: list[float]) -> float:
    """max |a - b| / |b| over the finite pairs (inf if only one of a pair is finite)."""
    worst = 0.0
    for x, y in zip(a, b):
        if x != x and y != y:
            continue
        if (x != x) != (y != y):
            return float("inf")
        worst = max(worst, abs(x - y) / max(abs(y), 1e-300))
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", required=True, help="git revision to compare against")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--workloads", nargs="+", default=list(WORKLOADS), choices=list(WORKLOADS))
    args = parser.parse_args()
    sides = {"baseline": export(args.baseline), "current": REPO / "src"}
    print(f"baseline {args.baseline} against the working tree; median CPU seconds of {args.repeats} alternating repeats")
    print("| workload | baseline (s) | current (s) | current / baseline | largest relative change of the results |")
    print("|---|---|---|---|---|")
    for workload in args.workloads:
        results = {side: run(src, workload) for side, src in sides.items()}   # untimed: numba's cache
        cpu = {side: [] for side in sides}
        for _ in range(args.repeats):
            for side, src in sides.items():
                results[side] = run(src, workload)
                cpu[side].append(results[side]["cpu"])
        base, cur = statistics.median(cpu["baseline"]), statistics.median(cpu["current"])
        change = largest_difference(results["current"]["values"], results["baseline"]["values"])
        print(f"| {workload} | {base:.2f} | {cur:.2f} | {cur / base:.2f} | {change:.1e} |", flush=True)


if __name__ == "__main__":
    main()
