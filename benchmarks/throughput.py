"""Benchmark: GITT solver throughput per accuracy preset (docs/numerics.md §6).  Not a test: prints medians and ratios.

Run:  python benchmarks/throughput.py [--repeats 5] [--quick]

For each preset (granflow.presets: draft, standard, precise, reference; ``--quick`` drops reference) and each
hard point (phi, eps, Pe), one sheared correlator solve plus the stress integrals
(``granflow.gitt.rheology.point``):

* solves per second (1 / median wall time over ``--repeats``),
* kernel calls per second (kernel calls of one solve, counted in a separate untimed run by wrapping
  the solver's frozen kernel, divided by the median wall time),
* time points per second (points ~ blocks N/2 + N/2) and kernel calls per time point,

each as a ratio to the baseline measured in the same run: the ``draft`` preset (the GITT defaults
before the presets) at the same point.
Then the bare kernel: calls per second of one frozen sheared kernel ``m(x)`` on the grids of the presets,
as a ratio to the standard grid (M = 100).  The machine is shared: expect ~30 % run-to-run noise.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from granflow.gitt.kernel import ShearedGranularKernel
from granflow.gitt.rheology import point
from granflow.mct import iteration
from granflow.gitt.rheology import Accuracy
from granflow.presets import resolve

#: (phi, eps, Pe): gas, near the transition and liquid at their default-preset Bagnold Pe_max, and liquid at low Pe
POINTS = [(0.05, 0.99, 0.062), (0.40, 0.85, 0.0234), (0.55, 0.85, 0.0019), (0.55, 0.99, 1e-5)]


def count_kernel_calls(fn) -> int:
    """Kernel calls made inside ``fn()``: wraps the solver's frozen kernel (``iteration._frozen_kernel``)."""
    calls = [0]
    original = iteration._frozen_kernel

    def counting(kernel, t):
        kern = original(kernel, t)

        def wrapped(x):
            calls[0] += 1
            return kern(x)
        return wrapped

    iteration._frozen_kernel = counting
    try:
        fn()
    finally:
        iteration._frozen_kernel = original
    return calls[0]


def median_time(fn, repeats: int) -> tuple[float, object]:
    walls, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - start)
    return statistics.median(walls), out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="draft, standard and precise only, 3 repeats")
    args = parser.parse_args()
    repeats = 3 if args.quick else args.repeats
    names = ["draft", "standard", "precise"] if args.quick else ["draft", "standard", "precise", "reference"]
    accs = {n: Accuracy.from_knobs(resolve(n)) for n in names}

    start = time.perf_counter()
    point(0.3, 0.85, 0.05, accuracy=Accuracy.from_knobs(resolve("draft", {"grid": (20, 2.0), "points_per_block": 16})))
    print(f"warm-up (numba compile or cache load): {time.perf_counter() - start:.2f} s")
    print(f"repeats: {repeats}; baseline: preset draft at the same point (same run)\n")
    print(f"{'phi':>5} {'eps':>5} {'Pe':>8} {'preset':>9} {'median s':>9} {'solves/s':>9} {'kcalls/s':>10} "
          f"{'points/s':>9} {'calls/pt':>8} {'solves/s ratio':>14} {'kcalls/s ratio':>14}")
    for phi, eps, pe in POINTS:
        rows = {}
        for name in names:
            acc = accs[name]
            wall, res = median_time(lambda: point(phi, eps, pe, accuracy=acc), repeats)
            calls = count_kernel_calls(lambda: point(phi, eps, pe, accuracy=acc))
            n_points = res["blocks"] * acc.solver.points_per_block // 2 + acc.solver.points_per_block // 2
            rows[name] = (wall, calls, n_points)
        base_wall, base_calls, _ = rows["draft"]
        for name in names:
            wall, calls, n_points = rows[name]
            print(f"{phi:5.2f} {eps:5.2f} {pe:8.2g} {name:>9} {wall:9.3f} {1 / wall:9.2f} {calls / wall:10.0f} "
                  f"{n_points / wall:9.0f} {calls / n_points:8.2f} {base_wall / wall:14.3f} "
                  f"{(calls / wall) / (base_calls / base_wall):14.3f}")
    print(f"\nbare sheared kernel m(x) at phi = 0.40, eps = 0.85, gammadot t = 1 (baseline: M = 100)")
    print(f"{'M':>5} {'dq':>6} {'us/call':>9} {'calls/s':>10} {'ratio':>7}")
    rng = np.random.default_rng(0)
    grids = sorted({(resolve(n)["grid_m"], resolve(n)["grid_dq"]) for n in names} | {(100, 0.4)})
    timing = {}
    for m, dq in grids:
        kern = ShearedGranularKernel(0.40, 0.85, 1.0, (m, dq))
        frozen = iteration._frozen_kernel(kern, 1.0)
        x = rng.uniform(0, 1, m)
        loops = max(20, int(2e6 / m ** 2))
        per = []
        for _ in range(repeats):
            start = time.perf_counter()
            for _ in range(loops):
                frozen(x)
            per.append((time.perf_counter() - start) / loops)
        timing[(m, dq)] = statistics.median(per)
    for (m, dq), t in timing.items():
        print(f"{m:5d} {dq:6.3f} {t * 1e6:9.1f} {1 / t:10.0f} {timing[(100, 0.4)] / t:7.2f}")


if __name__ == "__main__":
    main()
