"""Benchmark of a sheared, GITT-like time-doubling solve.  Not a test: prints medians and ratios.

Run:  python benchmarks/mct_gitt.py [--repeats 5] [--baseline REV] [--glass]

The GITT use case: M = 100 standard grid, 64 points per block, h0 = 1e-6, early stop at
decay_threshold = 1e-6, and a kernel whose outer weight ``c(k_j(t))`` is a new vector at every t
(the same within the iterations at one t), here ``c`` at ``k sqrt(1 + (gammadot t)^2/3)`` as in
``granflow.gitt`` (mirrored below so that this file runs without it).

* The baseline is the solver and kernel of git revision ``--baseline`` (default: the commit before the
  speed-up), loaded from ``git show`` into this process, so both are timed in the same run on the same
  machine; every case alternates baseline and current solves and reports medians over ``--repeats``.
* Per case: median seconds per solve (baseline, current, ratio), stored points, kernel calls per
  solved point (counted on the current solver), and the largest difference of the two correlators.
* The numpy fallback (no numba) of the current solver and kernel, as a ratio to the current numba solve.
* ``--glass``: ``glass_transition(eps=1)`` with its defaults and with the test-suite bracket
  (lo=0.50, hi=0.53, xtol=1e-6), baseline (its glass.py and kernel) against current, one run each
  (the baseline takes ~15 s).
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from granflow.mct import iteration, kernels, statics, timedoubling
from granflow.mct.dynamics import sound_frequency_squared, enskog_damping

REPO = Path(__file__).resolve().parents[1]
BASELINE = "6fa1c4b"   # last commit before the GITT speed-up of the time-doubling solver
#: (phi, eps, Pe): glassy and liquid states, weak and strong shear
CASES = [(0.50, 0.9, 0.01), (0.52, 0.99, 1e-3), (0.58, 0.9, 0.01), (0.55, 0.9, 0.1), (0.60, 0.7, 1.0)]
SETTINGS = dict(points_per_block=64, h0=1e-6, t_max=1e10, decay_threshold=1e-6)


def load_revision(rev: str, name: str):
    """Module ``granflow.mct.<name>`` as it was at git revision ``rev`` (relative imports resolve to today's package).

    The source is written to a temporary folder so that numba can cache its compiled functions.
    """
    source = subprocess.run(["git", "-C", str(REPO), "show", f"{rev}:src/granflow/mct/{name}.py"],
                            check=True, capture_output=True, text=True).stdout
    folder = Path(tempfile.gettempdir()) / f"granflow-baseline-{rev}"
    folder.mkdir(exist_ok=True)
    path = folder / f"{name}.py"
    if not path.exists() or path.read_text() != source:
        path.write_text(source)
    modname = f"granflow.mct._baseline_{name}"
    spec = importlib.util.spec_from_file_location(modname, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[modname] = module
    spec.loader.exec_module(module)
    return module


def sheared_kernel_class(base):
    """The GITT kernel on top of ``base`` (a GranularMCTKernel class): ``w_j(t) = c(k_j sqrt(1 + (gammadot t)^2/3))``."""

    class Sheared(base):
        def __init__(self, phi, eps, gammadot, grid="standard"):
            super().__init__(phi, eps, grid)
            self.gammadot = float(gammadot)
            self.weights = 0

        def outer_weight(self, t):
            self.weights += 1
            if t == 0.0 or self.gammadot == 0.0:
                return self.c
            return statics.direct_correlation(self.q * np.sqrt(1.0 + (self.gammadot * t) ** 2 / 3.0), self.phi)

    return Sheared


class Counting:
    """Wraps a kernel and counts its calls (for kernel calls per point; not used for timing)."""

    def __init__(self, kernel):
        self.kernel, self.calls = kernel, 0

    def __call__(self, phi, t):
        self.calls += 1
        return self.kernel(phi, t)


def equation(module, kernel_cls, phi, eps, pe):
    kern = kernel_cls(phi, eps, pe * 24 * phi / np.sqrt(np.pi), "standard")
    s = kern.s
    omega2 = sound_frequency_squared(kern.q, s, eps)
    nu = enskog_damping(kern.q, phi, eps)
    return module.MemoryEquation(1.0 / omega2, nu / omega2, np.ones_like(omega2), kern), kern


def timed(solve, eq, settings):
    t0 = time.perf_counter()
    sol = solve(eq, settings)
    return time.perf_counter() - t0, sol


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--baseline", default=BASELINE, help="git revision of the baseline solver and kernel")
    parser.add_argument("--glass", action="store_true", help="also time glass_transition against the baseline")
    args = parser.parse_args()

    old_kernels = load_revision(args.baseline, "kernels")
    old_td = load_revision(args.baseline, "timedoubling")
    old_cls, new_cls = sheared_kernel_class(old_kernels.GranularMCTKernel), sheared_kernel_class(kernels.GranularMCTKernel)
    old_settings, new_settings = old_td.SolverSettings(**SETTINGS), timedoubling.SolverSettings(**SETTINGS)

    t0 = time.perf_counter()
    for module, cls, st in ((old_td, old_cls, old_settings), (timedoubling, new_cls, new_settings)):
        module.solve(equation(module, cls, *CASES[0])[0], st)
    print(f"warm-up (numba compile or cache load): {time.perf_counter() - t0:.2f} s; baseline = {args.baseline}")
    print(f"M=100 N=64 h0=1e-6 decay_threshold=1e-6, medians over {args.repeats} alternating repeats\n")
    print(f"{'phi':>5} {'eps':>5} {'Pe':>6} {'blocks':>6} {'points':>6} {'base s':>7} {'new s':>7} {'ratio':>6} "
          f"{'calls/pt':>8} {'base c/pt':>9} {'max|dphi|':>9} status")
    ratios = []
    for case in CASES:
        eq_old, _ = equation(old_td, old_cls, *case)
        eq_new, kern_new = equation(timedoubling, new_cls, *case)
        t_old, t_new = [], []
        for _ in range(args.repeats):
            dt, sol_old = timed(old_td.solve, eq_old, old_settings)
            t_old.append(dt)
            dt, sol_new = timed(timedoubling.solve, eq_new, new_settings)
            t_new.append(dt)
        counted_new = Counting(kern_new)
        counted_old = Counting(eq_old.kernel)
        eq_c = timedoubling.MemoryEquation(eq_new.A, eq_new.B, eq_new.W, counted_new)
        timedoubling.solve(eq_c, new_settings)
        old_td.solve(old_td.MemoryEquation(eq_old.A, eq_old.B, eq_old.W, counted_old), old_settings)
        solved = sol_new.t.size - new_settings.start_points
        solved_old = sol_old.t.size - old_settings.start_points
        n = min(sol_old.t.size, sol_new.t.size)
        diff = float(np.abs(sol_old.phi[:n] - sol_new.phi[:n]).max())
        mo, mn = statistics.median(t_old), statistics.median(t_new)
        ratios.append(mo / mn)
        print(f"{case[0]:5.2f} {case[1]:5.2f} {case[2]:6.3g} {sol_new.report.blocks:6d} {sol_new.t.size:6d} "
              f"{mo:7.3f} {mn:7.3f} {mo / mn:6.2f} {counted_new.calls / solved:8.2f} "
              f"{counted_old.calls / solved_old:9.2f} {diff:9.2e} {sol_new.report.status}")
    print(f"\nspeed-up (baseline/new), median over cases: {statistics.median(ratios):.2f}")

    if iteration.USE_NUMBA:   # the numpy fallback (no numba) of solver and kernel, same case
        eq_nb, _ = equation(timedoubling, new_cls, *CASES[0])
        t_nb = statistics.median(timed(timedoubling.solve, eq_nb, new_settings)[0] for _ in range(args.repeats))
        iteration.USE_NUMBA = False
        eq_np, _ = equation(timedoubling, new_cls, *CASES[0])
        eq_np.kernel.use_numba = False
        t_np = statistics.median(timed(timedoubling.solve, eq_np, new_settings)[0] for _ in range(args.repeats))
        iteration.USE_NUMBA = True
        print(f"numpy fallback (solver and kernel without numba), case {CASES[0]}: {t_np:.3f} s = "
              f"{t_np / t_nb:.2f} x numba")

    if args.glass:
        from granflow.mct import glass
        old_glass = load_revision(args.baseline, "glass")
        old_glass.GranularMCTKernel = old_kernels.GranularMCTKernel   # baseline kernel too
        calls = {"defaults (lo=0.40, hi=0.70, xtol=1e-8)": {},
                 "test-suite call (lo=0.50, hi=0.53, xtol=1e-6)": dict(lo=0.50, hi=0.53, xtol=1e-6)}
        for name, call in calls.items():
            for label, module in (("baseline", old_glass), ("new", glass)):
                t0 = time.perf_counter()
                res = module.glass_transition(eps=1.0, grid="standard", **call)
                print(f"glass_transition {name} {label:>8}: {time.perf_counter() - t0:6.2f} s, phi_c = {res['phi_c']:.9f}, "
                      f"lambda = {res['lambda']:.5f}, E = {res['eigenvalue']:.6f}")

if __name__ == "__main__":
    main()
