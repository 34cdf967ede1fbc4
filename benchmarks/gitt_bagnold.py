"""Benchmark: one GITT Bagnold point at default accuracy (target: <= 5 s and <= 12 solves).

Prints, per (phi, eps, effect), the median wall time over repeats, the number of correlator solves,
and the ratio to a baseline measured in the same run: one sheared solve at (phi, eps, Pe_max).
Run: ``python benchmarks/gitt_bagnold.py [--repeats 3] [--preset standard]`` (default: the ``granflow.gitt``
defaults, i.e. the ``standard`` preset).
"""

from __future__ import annotations

import argparse
import statistics
import time

from granflow.gitt.bagnold import bagnold_point
from granflow.gitt.rheology import Accuracy, point
from granflow.gitt.rheology import Accuracy
from granflow.presets import resolve

POINTS = [(0.05, 0.99), (0.3, 0.85), (0.45, 0.85), (0.55, 0.85)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--preset", default=None, help="accuracy preset of granflow.presets (default: granflow.presets.DEFAULT_PRESET)")
    args = parser.parse_args()
    accuracy, rtol = Accuracy(), 1e-4
    if args.preset:
        accuracy = Accuracy.from_knobs(resolve(args.preset))
        rtol = accuracy.pe_max_rtol
    point(0.3, 0.85, 0.05)  # warm-up (numba cache, imports)
    print(f"{'phi':>5} {'eps':>5} {'effect':>7} {'Pe_max':>10} {'solves':>6} {'bagnold s':>10} {'solve s':>8} {'ratio':>6}")
    for phi, eps in POINTS:
        for effect in ("full", "kernel"):
            walls, result = [], None
            for _ in range(args.repeats):
                start = time.perf_counter()
                result = bagnold_point(phi, eps, effect, accuracy=accuracy, rtol=rtol)
                walls.append(time.perf_counter() - start)
            base = []
            for _ in range(args.repeats):
                start = time.perf_counter()
                point(phi, eps, result["pe_max"], effect, accuracy=accuracy)
                base.append(time.perf_counter() - start)
            wall, one = statistics.median(walls), statistics.median(base)
            print(f"{phi:5.2f} {eps:5.2f} {effect:>7} {result['pe_max']:10.4g} {result['n_solves']:6d} "
                  f"{wall:10.2f} {one:8.3f} {wall / one:6.1f}")


if __name__ == "__main__":
    main()
