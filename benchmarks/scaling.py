"""Benchmark: how GITT cost grows with the work (docs/numerics.md §6).  Not a test: prints medians and fitted exponents.

Run:  python benchmarks/scaling.py [--repeats 3] [--quick]

At one point (phi = 0.40, eps = 0.85, Pe = 0.0234, near its Bagnold Pe_max), starting from the
``draft`` preset (standard grid, N = 64: the GITT defaults before the presets), the median wall time of one ``granflow.gitt.rheology.point`` against

* M, the number of wavenumbers at the fixed cutoff M dq = 40,
* N, the points per block,
* the number of grid points of ``granflow.evaluate("gitt", phi=[...], ...)`` (synchronous scheduler),

each with the least-squares log-log slope (the exponent p of time ~ work^p), the local slope between
neighbours (fixed costs flatten the small end) and the ratio to the smallest case (the baseline,
measured in the same run).  Expected: M^(1-2) (kernel O(M^2), history
O(N M)), N^(1-2) (history sums O(N) per point times N/2 points per block), points^1.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import granflow
from granflow.gitt.rheology import point
from granflow.gitt.rheology import Accuracy
from granflow.presets import gitt_options, resolve

PHI, EPS, PE = 0.40, 0.85, 0.0234
BASE = "draft"


def median_time(fn, repeats: int) -> float:
    walls = []
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - start)
        if isinstance(out, dict) and not out["converged"]:
            print(f"  warning: not converged ({out['status']})")
    return statistics.median(walls)


def slope(x, y) -> float:
    """Least-squares slope of log y against log x."""
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def report(label: str, xs, times) -> None:
    print(f"\n{label}: exponent {slope(xs, times):.2f} (log-log least squares over the range)")
    print(f"{label:>8} {'median s':>9} {'ratio':>7} {'local exponent':>14}")
    for k, (x, t) in enumerate(zip(xs, times)):
        local = f"{slope(xs[k - 1:k + 1], times[k - 1:k + 1]):14.2f}" if k else f"{'':>14}"
        print(f"{x:8g} {t:9.3f} {t / times[0]:7.2f} {local}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="smaller ranges")
    args = parser.parse_args()
    ms = [25, 50, 100, 200] if args.quick else [25, 50, 100, 200, 400]
    ns = [16, 32, 64, 128, 256] if args.quick else [16, 32, 64, 128, 256, 512, 1024]
    counts = [1, 2, 4] if args.quick else [1, 2, 4, 8]
    point(0.3, 0.85, 0.05, accuracy=Accuracy.from_knobs(resolve("draft", {"grid": (20, 2.0), "points_per_block": 16})))
    print(f"point phi={PHI} eps={EPS} Pe={PE}; preset {BASE} otherwise; medians of {args.repeats}")

    times = []
    for m in ms:
        acc = Accuracy.from_knobs(resolve(BASE, {"grid": (m, 40.0 / m)}))
        times.append(median_time(lambda: point(PHI, EPS, PE, accuracy=acc), args.repeats))
    report("M", ms, times)

    times = []
    for n in ns:
        acc = Accuracy.from_knobs(resolve(BASE, {"points_per_block": n}))
        times.append(median_time(lambda: point(PHI, EPS, PE, accuracy=acc), args.repeats))
    report("N", ns, times)

    opts = gitt_options(resolve(BASE))
    times = []
    for c in counts:
        phis = list(np.linspace(0.38, 0.42, c))
        times.append(median_time(lambda: granflow.evaluate("gitt", phis, EPS, PE, **opts), args.repeats))
    report("points", counts, times)


if __name__ == "__main__":
    main()
