"""The power balance of a dense sheared state against the time step (docs/dem.md §8).

One state (default phi = 0.5, eps = 0.7, L = 6, 10 snapshots per chunk, 3 + 9 strain units) at each number of
steps per contact: the energy-bookkeeping dissipation, the integrator's dashpot and the continuous dashpot, each
over the shear heating, with standard errors. The bookkeeping closes at every dt; the dashpot alone exceeds it by
an amount that shrinks with dt. Then one head-on collision per dt: the dashpot work over the kinetic energy lost.

    python benchmarks/dem_power_balance.py [--phi 0.5] [--eps 0.7] [--box 6] [--steps 25 50 100]
"""

from __future__ import annotations

import argparse
import time

from granflow.dem.collision import collision_energy_budget
from granflow.dem.contact import HookeanContact
from granflow.dem.protocol import ShearProtocol
from granflow.dem.shear import run_shear
from granflow.dem.steady_state import summarise

ESTIMATORS = ("power_balance", "power_balance_dashpot", "power_balance_snapshot")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--phi", type=float, default=0.5)
    p.add_argument("--eps", type=float, default=0.7)
    p.add_argument("--box", type=float, default=6.0)
    p.add_argument("--steps", type=int, nargs="+", default=[25, 50, 100])
    args = p.parse_args()
    print(f"phi = {args.phi:g}, eps = {args.eps:g}, L = {args.box:g}: estimator / shear heating (+- standard error)")
    print(f"{'steps/contact':>13} {'bookkeeping':>16} {'dashpot (integrator)':>21} {'dashpot (continuous)':>21} "
          f"{'collision work/loss - 1':>24} {'wall (s)':>9}")
    for steps in args.steps:
        protocol = ShearProtocol(box=args.box, steps_per_contact=steps, transient_strain=3.0, sample_strain=9.0,
                                 max_extensions=0, snapshots_per_chunk=10)
        start = time.perf_counter()
        s = summarise(run_shear(args.phi, args.eps, protocol, progress=False), protocol)
        wall = time.perf_counter() - start
        loss, work = collision_energy_budget(HookeanContact(args.eps, protocol.kn), steps)
        cells = " ".join(f"{s[k]:>10.4f} ± {s[k + '_err']:.4f}" for k in ESTIMATORS)
        print(f"{steps:>13} {cells} {work / loss - 1.0:>24.2e} {wall:>9.1f}", flush=True)


if __name__ == "__main__":
    main()
