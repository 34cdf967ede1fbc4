"""Resolution study: the dilute-gas kernel stress tau^K(phi) against the points per block N.

Dilute correlators are underdamped (nu_q ~ omega_c << Omega_q ~ q); the time-doubling grid damps the
oscillations once h Omega_q > 1, which cuts tau^K short.  Prints tau^K at phi = 0.04, 0.02, 0.01
(eps = 0.99, Pe = 0.05, effect kernel) and the exponent d log tau^K / d log phi for each N, with the
wall time.  Resolved, the exponent tends to 1 (tau^K ~ Pe phi).  The N = 64 and 256 cases are also a
test (tests/gitt/test_rheology.py).  Run: ``python benchmarks/gitt_dilute.py [--n 64 256 1024]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from granflow.gitt.rheology import Accuracy, point
from granflow.presets import resolve

PHI = np.array([0.04, 0.02, 0.01])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", type=int, nargs="+", default=[64, 256, 1024])
    args = parser.parse_args()
    print(f"{'N':>6} {'tau^K(0.04)':>12} {'tau^K(0.02)':>12} {'tau^K(0.01)':>12} {'exponent':>9} {'time s':>8}")
    for n in args.n:
        acc = Accuracy.from_knobs(resolve("draft", {"points_per_block": n}), "draft")
        start = time.perf_counter()
        tau = np.array([point(p, 0.99, 0.05, "kernel", accuracy=acc)["tau_kernel"] for p in PHI])
        wall = time.perf_counter() - start
        exponent = np.log(tau[0] / tau[-1]) / np.log(PHI[0] / PHI[-1])
        print(f"{n:6d} {tau[0]:12.4e} {tau[1]:12.4e} {tau[2]:12.4e} {exponent:9.3f} {wall:8.1f}")


if __name__ == "__main__":
    main()
