"""Benchmark: the two bitwise-neutral speedups of the GITT solve, against the previous code in the same run.

1. history sums of the time-doubling step with the stored rows in the outer loop (contiguous reads)
   instead of q outer (:func:`granflow.mct.iteration._prepare_loop`; the previous loop is kept below);
2. the advected vertex ``c(k(t))`` evaluated for a whole block at once (``prepare_times``) instead of
   once per time point.

For each preset and point, the solve (``granflow.gitt.rheology.point``) runs with the previous code
(both off), with 1 only, and with both, alternating, ``--repeats`` times; prints the median wall times,
the speedups and whether mu, tau, P and the iteration count are bitwise equal.
Run: ``python benchmarks/solver_speedups.py [--presets standard precise] [--repeats 2]``.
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

POINTS = [(0.05, 0.99, 0.062), (0.40, 0.85, 0.0234), (0.55, 0.85, 0.0019)]


def _prepare_q_outer(phi, m, dphi, dm, i, c, w):
    """The previous history loop: q outer, k inner (strided reads of the (N, M) arrays)."""
    size = phi.shape[1]
    ib = i // 2
    j = i - ib
    rhs, den, cm, x = np.empty(size), np.empty(size), np.empty(size), np.empty(size)
    for q in range(size):
        r = m[i - ib, q] * phi[ib, q] - dphi[1, q] * m[i - 1, q] - dm[1, q] * phi[i - 1, q]
        for k in range(2, ib + 1):
            r += (m[i - k + 1, q] - m[i - k, q]) * dphi[k, q]
        for k in range(2, j + 1):
            r += (phi[i - k + 1, q] - phi[i - k, q]) * dm[k, q]
        den[q] = c[q, 0] + w[q] + dm[1, q]
        cm[q] = phi[0, q] - dphi[1, q]
        rhs[q] = -(c[q, 1] * phi[i - 1, q] + c[q, 2] * phi[i - 2, q] + c[q, 3] * phi[i - 3, q]) - r
        x[q] = (cm[q] * (3 * m[i - 1, q] - 3 * m[i - 2, q] + m[i - 3, q]) + rhs[q]) / den[q]
    return rhs, den, cm, x


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--presets", nargs="+", default=["standard", "precise"])
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    rows_loop, hook = iteration._prepare_loop, ShearedGranularKernel.prepare_times
    q_outer = iteration.njit(nogil=True)(_prepare_q_outer) if iteration.njit else _prepare_q_outer
    variants = {"previous": (q_outer, False), "rows": (rows_loop, False), "rows+block c": (rows_loop, True)}

    def use(name):
        loop, block = variants[name]
        iteration._prepare_loop = loop
        if block:
            ShearedGranularKernel.prepare_times = hook
        elif "prepare_times" in ShearedGranularKernel.__dict__:
            del ShearedGranularKernel.prepare_times

    for name in variants:  # warm-up: numba compilation of each loop
        use(name)
        point(0.3, 0.85, 0.05)
    print(f"{'preset':>8} {'phi':>5} {'eps':>5} {'previous s':>10} {'rows s':>7} {'both s':>7} "
          f"{'x rows':>6} {'x both':>6} bitwise")
    try:
        for preset in args.presets:
            acc = Accuracy.from_knobs(resolve(preset))
            for phi, eps, pe in POINTS:
                walls = {n: [] for n in variants}
                res = {}
                for _ in range(args.repeats):
                    for name in variants:
                        use(name)
                        start = time.perf_counter()
                        res[name] = point(phi, eps, pe, accuracy=acc)
                        walls[name].append(time.perf_counter() - start)
                med = {n: statistics.median(v) for n, v in walls.items()}
                same = all(res[n][k] == res["previous"][k] for n in variants for k in ("mu", "tau", "pressure", "iterations"))
                print(f"{preset:>8} {phi:5.2f} {eps:5.2f} {med['previous']:10.2f} {med['rows']:7.2f} {med['rows+block c']:7.2f} "
                      f"{med['previous'] / med['rows']:6.2f} {med['previous'] / med['rows+block c']:6.2f} {same}", flush=True)
    finally:
        use("rows+block c")


if __name__ == "__main__":
    main()
