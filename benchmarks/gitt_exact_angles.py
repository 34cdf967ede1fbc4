"""Benchmark: a Bagnold point with the exact angular integral (``stress_angles = "exact"``) against the printed one.

Times are CPU seconds of this process (``time.process_time``; the solver and the angular loop are single-threaded),
so that a busy machine does not inflate them.  ``ratio``: the median CPU time of the Bagnold search with ``stress_angles = "exact"`` over the median of the
printed search at the same (phi, eps), both measured in this run, their repeats alternating (target: <= 2 at the
``standard`` preset; a search takes 0.2-2 s, so use ``--repeats 7`` or more on a shared machine).
``--nodes``: the angular-node convergence, the Bagnold mu, P and Pe_max with ``n`` Gauss-Legendre nodes per x
panel of :mod:`granflow.gitt.stress_angles` (``3 n (n + 1)`` directions) against ``n = --reference-nodes``, and
the median time of the search.  ``--solve-nodes``: the same on one solve near the Bagnold point (phi = 0.40 at
Pe = 0.02 and 0.55 at 0.003): the time integrals of tau^K, P^K1, P^K2 against n = 40 and the median CPU time of
the angular sums (docs/numerics.md §4.2).

Run: ``nice -n 10 python benchmarks/gitt_exact_angles.py [--repeats 3] [--preset standard] [--nodes 4 6 8 12 16 24]
[--reference-nodes 32] [--phi 0.4 0.55] [--solve-nodes]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from granflow.gitt import stress, stress_angles
from granflow.gitt.bagnold import bagnold_point
from granflow.gitt.correlators import solve_sheared
from granflow.gitt.rheology import Accuracy, point
from granflow.gitt.switches import Switches

POINTS = [(0.3, 0.85), (0.4, 0.85), (0.5, 0.85), (0.55, 0.85)]
#: (phi, Pe, nodes) of ``--solve-nodes``: near the eps = 0.85 Bagnold points of the liquid and of the sheared glass.
SOLVES = [(0.4, 0.02, (4, 6, 8, 12, 16)), (0.55, 0.003, (4, 6, 8, 12, 16, 24, 32))]
EXACT = Switches(stress_angles="exact")


def _timed(repeats, *fns):
    """Median CPU seconds and last result of each of ``fns``, the repeats alternating between them (a drift of the
    machine's speed then falls on all alike)."""
    times, outs = [[] for _ in fns], [None] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            start = time.process_time()
            outs[i] = fn()
            times[i].append(time.process_time() - start)
    return [(statistics.median(t), out) for t, out in zip(times, outs)]


def solve_nodes(repeats: int) -> None:
    """The angular-node convergence on one solve per (phi, Pe) of :data:`SOLVES` against n = 40."""
    accuracy = Accuracy()
    print("\nangular nodes on one solve (eps = 0.85): time integrals against n = 40, median CPU s of the angular sums")
    print(f"{'phi':>5} {'Pe':>6} {'n':>3} {'dirs':>5} {'tau_K':>9} {'P_K1':>9} {'P_K2':>9} {'s':>7}")
    for phi, pe, nodes in SOLVES:
        run = solve_sheared(phi, 0.85, pe, EXACT, accuracy.grid_at(phi), accuracy.solver_at(phi, 0.85, EXACT.chi))

        def integrals(n):
            terms = stress._exact_angle_integrands(run, 0.85, EXACT, n)
            return {k: float(np.trapezoid(terms[k], run.solution.t)) for k in stress.KERNEL_TERMS}

        ref = integrals(40)
        for n in nodes:
            [(wall, got)] = _timed(repeats, lambda: integrals(n))
            print(f"{phi:5.2f} {pe:6.3f} {n:3d} {3 * n * (n + 1):5d} "
                  + " ".join(f"{got[k] / ref[k] - 1:+9.1e}" for k in stress.KERNEL_TERMS) + f" {wall:7.3f}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--preset", default=None, help="accuracy preset (default: granflow.presets.DEFAULT_PRESET)")
    parser.add_argument("--nodes", type=int, nargs="*", default=[], help="angular nodes per panel to compare")
    parser.add_argument("--reference-nodes", type=int, default=32)
    parser.add_argument("--node-repeats", type=int, default=1, help="repeats of each search of the node table")
    parser.add_argument("--phi", type=float, nargs="*", default=None)
    parser.add_argument("--solve-nodes", action="store_true", help="the node convergence on one solve, then stop")
    args = parser.parse_args()
    if args.solve_nodes:
        solve_nodes(args.repeats)
        return
    accuracy = Accuracy.from_options({"preset": args.preset})[0]
    points = [(p, 0.85) for p in args.phi] if args.phi else POINTS
    point(0.3, 0.85, 0.05, switches=EXACT)  # warm-up (numba cache, imports)
    print(f"nodes per panel {stress_angles.DEFAULT_NODES} (default)")
    print(f"{'phi':>5} {'eps':>5} {'mu printed':>10} {'mu exact':>9} {'solves p/e':>10} {'printed s':>9} {'exact s':>8} {'ratio':>6}")
    for phi, eps in points:
        (wp, rp), (we, re_) = _timed(args.repeats, lambda: bagnold_point(phi, eps, accuracy=accuracy),
                                     lambda: bagnold_point(phi, eps, switches=EXACT, accuracy=accuracy))
        print(f"{phi:5.2f} {eps:5.2f} {rp['mu']:10.4g} {re_['mu']:9.4g} {rp['n_solves']:4d}/{re_['n_solves']:<5d} "
              f"{wp:9.2f} {we:8.2f} {we / wp:6.2f}", flush=True)
    if not args.nodes:
        return
    default = stress_angles.DEFAULT_NODES
    print(f"\nangular-node convergence against n = {args.reference_nodes} (relative errors; time: median CPU s of the Bagnold search)")
    print(f"{'phi':>5} {'n':>3} {'dirs':>5} {'mu':>9} {'P':>9} {'Pe_max':>9} {'tau_K':>9} {'s':>7}")
    try:
        for phi, eps in points:
            stress_angles.DEFAULT_NODES = args.reference_nodes
            ref = bagnold_point(phi, eps, switches=EXACT, accuracy=accuracy)
            for n in args.nodes:
                stress_angles.DEFAULT_NODES = n
                [(wall, got)] = _timed(args.node_repeats, lambda: bagnold_point(phi, eps, switches=EXACT, accuracy=accuracy))
                err = {k: got[k] / ref[k] - 1 for k in ("mu", "pressure", "pe_max", "tau_kernel")}
                print(f"{phi:5.2f} {n:3d} {3 * n * (n + 1):5d} {err['mu']:+9.1e} {err['pressure']:+9.1e} "
                      f"{err['pe_max']:+9.1e} {err['tau_kernel']:+9.1e} {wall:7.2f}", flush=True)
    finally:
        stress_angles.DEFAULT_NODES = default


if __name__ == "__main__":
    main()
