"""Benchmark: the two-time kernel of eqmMCT (``memory_kernel="two_time"``) against the one-time kernel.

Not a test: prints medians and ratios.  Two parts:

* cost: median wall time of one GITT solve (standard grid, ``h0 = 1e-6``, decay threshold 1e-6) with
  each kernel, alternating one-time and two-time solves in the same run, per (phi, Pe) near the Bagnold
  point and per points per block N; also the iterations (implicit-kernel calls) per solve;
* ``--bagnold``: the Bagnold point (eps = 0.85 by default) with both kernels at the same settings:
  Pe_max, mu, P/P0 and tau^K, and whether mu(phi) has an interior maximum.

* ``--mechanism``: the strain by which 90 % of tau^K and P^K has accumulated, and the strain at which
  Phi at the S(q) peak falls below 0.1, near the eps = 0.85 Bagnold points at phi = 0.5, 0.55.

Run: ``python benchmarks/gitt_two_time.py [--repeats 3] [--n 64 128] [--bagnold [--phi ...] [--grid M DQ]] [--mechanism]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from granflow.gitt.bagnold import bagnold_point
from granflow.gitt.rheology import Accuracy, point
from granflow.gitt.switches import Switches
from granflow.mct.timedoubling import SolverSettings

#: (phi, Pe) near the eps = 0.85 Bagnold points of the one-time kernel
CASES = [(0.2, 0.03), (0.4, 0.01), (0.55, 0.003)]
KERNELS = {"one_time": Switches(), "two_time": Switches(memory_kernel="two_time"),
           "two_time+adv": Switches(memory_kernel="two_time", coefficients="advected")}


def accuracy(n: int, grid=(100, 0.4)) -> Accuracy:
    return Accuracy(grid=tuple(grid), solver=SolverSettings(points_per_block=n, h0=1e-6, t_max=1e10,
                                                            decay_threshold=1e-6))


def cost(repeats: int, ns) -> None:
    print(f"{'N':>4} {'phi':>5} {'Pe':>7} {'one s':>7} {'two s':>7} {'ratio':>6} {'iter one':>8} {'iter two':>8} "
          f"{'mu one':>8} {'mu two':>8}")
    for n in ns:
        acc = accuracy(n)
        for phi, pe in CASES:
            walls = {"one_time": [], "two_time": []}
            res = {}
            for _ in range(repeats):
                for name in walls:
                    start = time.perf_counter()
                    res[name] = point(phi, 0.85, pe, "full", KERNELS[name], acc)
                    walls[name].append(time.perf_counter() - start)
            one, two = (statistics.median(walls[k]) for k in walls)
            print(f"{n:4d} {phi:5.2f} {pe:7.3g} {one:7.3f} {two:7.3f} {two / one:6.1f} "
                  f"{res['one_time']['iterations']:8d} {res['two_time']['iterations']:8d} "
                  f"{res['one_time']['mu']:8.4f} {res['two_time']['mu']:8.4f}", flush=True)


def bagnold(phis, eps: float, n: int, grid, names) -> None:
    acc = accuracy(n, grid)
    print(f"Bagnold points, eps = {eps}, N = {n}, grid {tuple(grid)}")
    print(f"{'kernel':>13} {'phi':>5} {'Pe_max':>9} {'mu':>7} {'P/P0':>6} {'tauK/tau':>8} {'solves':>6} {'status':>10} {'s':>6}")
    for name in names:
        mus = []
        for phi in phis:
            start = time.perf_counter()
            r = bagnold_point(phi, eps, "full", KERNELS[name], acc, rtol=1e-4)
            mus.append(r["mu"])
            print(f"{name:>13} {phi:5.2f} {r['pe_max']:9.3g} {r['mu']:7.4f} {r['pressure'] / r['pressure_0']:6.2f} "
                  f"{r['tau_kernel'] / r['tau']:8.3f} {r['n_solves']:6d} {r['status']:>10} "
                  f"{time.perf_counter() - start:6.1f}", flush=True)
        mus = np.asarray(mus)
        top = int(np.nanargmax(mus))
        inner = 0 < top < mus.size - 1
        print(f"{name:>13}: mu(phi) = {np.round(mus, 4).tolist()}; "
              + (f"interior maximum at phi = {phis[top]} (mu = {mus[top]:.4f})" if inner else "no interior maximum"),
              flush=True)


def mechanism(states, n: int) -> None:
    """Strain by which 90 % of tau^K and of P^K (first term) has accumulated, and when Phi at the S(q) peak < 0.1."""
    from scipy.integrate import cumulative_trapezoid

    from granflow.gitt.correlators import solve_sheared
    from granflow.gitt.stress import kernel_integrands

    print(f"{'kernel':>13} {'phi':>5} {'Pe':>8} {'strain90 tauK':>13} {'strain90 PK':>11} {'Phi_peak<0.1 at':>15}")
    for phi, pe in states:
        for name in ("one_time", "two_time+adv"):
            run = solve_sheared(phi, 0.85, pe, KERNELS[name], "standard", accuracy(n).solver)
            k, sol = run.kernel, run.solution
            terms = kernel_integrands(run, 0.85, KERNELS[name])
            strain = terms["strain"]
            tau, pk = (cumulative_trapezoid(terms[key], sol.t, initial=0) for key in ("tau_kernel", "pressure_kernel_1"))
            s90 = [strain[np.searchsorted(c / c[-1], 0.9)] for c in (tau, pk)]
            peak = sol.phi[:, int(np.argmax(k.s))]
            print(f"{name:>13} {phi:5.2f} {pe:8.3g} {s90[0]:13.2f} {s90[1]:11.2f} {strain[np.argmax(peak < 0.1)]:15.2f}",
                  flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--n", type=int, nargs="+", default=[64, 128])
    parser.add_argument("--bagnold", action="store_true")
    parser.add_argument("--phi", type=float, nargs="+", default=[0.2, 0.3, 0.4, 0.45, 0.5, 0.55])
    parser.add_argument("--eps", type=float, default=0.85)
    parser.add_argument("--grid", type=float, nargs=2, default=[100, 0.4], metavar=("M", "DQ"))
    parser.add_argument("--kernels", nargs="+", default=list(KERNELS), choices=list(KERNELS))
    parser.add_argument("--mechanism", action="store_true",
                        help="strain scales of the stress integrals near the eps = 0.85 Bagnold points")
    args = parser.parse_args()
    point(0.3, 0.85, 0.05, "full", KERNELS["two_time"], accuracy(16, (20, 2.0)))   # numba warm-up
    if args.mechanism:
        mechanism([(0.5, 0.0052), (0.55, 0.0018)], args.n[0])
    elif args.bagnold:
        bagnold(args.phi, args.eps, args.n[0], (int(args.grid[0]), args.grid[1]), args.kernels)
    else:
        cost(args.repeats, args.n)


if __name__ == "__main__":
    main()
