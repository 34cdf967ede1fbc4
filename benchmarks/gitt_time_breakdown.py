"""Benchmark: where the time of a GITT solve goes, per accuracy preset.  Not a test: prints medians.

For each preset and each point (gas, near the transition, liquid, at their Bagnold Pe_max), one
sheared solve plus the stress integrals (``granflow.gitt.rheology.point``):

* the wall time of a solve (median over ``--repeats``);
* kernel calls per solve and the time inside them, measured in the same run by wrapping the solver's
  frozen kernel (``iteration._frozen_kernel``; the wrapper costs ~0.2 us a call against 20-500 us
  a call), hence the time per kernel call and the fraction of the solve spent in the kernel;
* the rest: the history sums of the time-doubling step, the stress integrals, Python overhead.

``--bagnold`` adds the solves per Bagnold point (the search with continuation along the figMu85 phi
grid, as in ``bagnold_solves.py``) for each preset: their mean and the predictor's cheap solves.
Run: ``python benchmarks/gitt_time_breakdown.py [--presets draft standard precise] [--repeats 3] [--bagnold]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from granflow.gitt.rheology import Accuracy, point
from granflow.mct import iteration
from granflow.presets import PRESET_NAMES, resolve

#: (phi, eps, Pe): gas, near the transition, liquid, near their Bagnold Pe_max
POINTS = [(0.05, 0.99, 0.062), (0.40, 0.85, 0.0234), (0.55, 0.85, 0.0019)]
FIGMU85 = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.34, 0.38, 0.42, 0.46, 0.5, 0.54, 0.58]


def timed_kernel_run(fn) -> tuple[float, int, float]:
    """``(wall, kernel calls, seconds inside the kernel)`` of ``fn()`` with the frozen kernel wrapped."""
    calls, inside = [0], [0.0]
    original = iteration._frozen_kernel

    def timing(kernel, t):
        kern = original(kernel, t)

        def wrapped(x):
            start = time.perf_counter()
            out = kern(x)
            inside[0] += time.perf_counter() - start
            calls[0] += 1
            return out
        return wrapped

    iteration._frozen_kernel = timing
    try:
        start = time.perf_counter()
        fn()
        wall = time.perf_counter() - start
    finally:
        iteration._frozen_kernel = original
    return wall, calls[0], inside[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--presets", nargs="+", default=[n for n in PRESET_NAMES if n != "reference"])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--bagnold", action="store_true")
    args = parser.parse_args()
    point(0.3, 0.85, 0.05)  # warm-up (numba compilation or cache load)
    print(f"{'preset':>9} {'phi':>5} {'eps':>5} {'Pe':>7} {'solve s':>8} {'kcalls':>7} {'us/kcall':>9} "
          f"{'kernel %':>8}")
    for name in args.presets:
        acc = Accuracy.from_knobs(resolve(name))
        for phi, eps, pe in POINTS:
            runs = [timed_kernel_run(lambda: point(phi, eps, pe, accuracy=acc)) for _ in range(args.repeats)]
            wall = statistics.median(r[0] for r in runs)
            calls = runs[0][1]
            per_call = statistics.median(r[2] / r[1] for r in runs)
            fraction = statistics.median(r[2] / r[0] for r in runs)
            print(f"{name:>9} {phi:5.2f} {eps:5.2f} {pe:7.2g} {wall:8.3f} {calls:7d} {per_call * 1e6:9.1f} "
                  f"{100 * fraction:8.1f}", flush=True)
    if args.bagnold:
        import granflow

        print(f"\nsolves per Bagnold point, figMu85 grid (eps = 0.85, {len(FIGMU85)} phi, one chain)")
        print(f"{'preset':>9} {'mean':>5} {'distribution':>24} {'predictor':>9} {'median s/point':>14}")
        for name in args.presets:
            ds = granflow.bagnold("gitt", FIGMU85, 0.85, preset=name).isel(eps=0)
            n = ds.n_solves.values.astype(int)
            dist = dict(zip(*np.unique(n, return_counts=True)))
            print(f"{name:>9} {n.mean():5.2f} {str({int(k): int(v) for k, v in dist.items()}):>24} "
                  f"{float(ds.n_predictor_solves.mean()):9.2f} {float(ds.wall_time.median()):14.2f}", flush=True)


if __name__ == "__main__":
    main()
